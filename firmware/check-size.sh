#!/usr/bin/env bash
# Fixed-memory audit of the release image (the signed product image, `cargo build --release`):
# compares text/data/bss with the checked-in ftic-firmware.size (fails on growth past MARGIN
# percent) and checks the budgets (docs/MEMORY.md): application flash (text minus the golden
# vectors) <= 128 KiB, static RAM (data + bss) <= 16 KiB.
# Usage: firmware/check-size.sh [--update | --budget-only]   (BUDGET=bytes overrides the 128 KiB
# application flash budget — the unsigned image's is 64 KiB; ELF=path overrides the image; with
# --budget-only only the budgets are checked, not the growth against ftic-firmware.size; NO_VECTORS=1
# for an image without the golden vectors, such as the ECU-in-the-loop image; UNSIGNED=1 for the
# unsigned image, which holds only the unsigned runs' vectors, not vectors/*_signed.bin)
set -euo pipefail
cd "$(dirname "$0")"
MARGIN="${MARGIN:-5}"
BUDGET="${BUDGET:-131072}"
elf=${ELF:-target/thumbv7em-none-eabihf/release/ftic-firmware}
size_tool=$(command -v arm-none-eabi-size || command -v llvm-size)
read -r text data bss _ < <("$size_tool" "$elf" | awk 'NR==2 {print $1, $2, $3, $4}')
if [ "${UNSIGNED:-0}" = 1 ]; then
  vectors=$(find vectors -name '*.bin' ! -name '*_signed.bin' -exec cat {} + | wc -c)
else
  vectors=$(cat vectors/*.bin | wc -c)
fi
[ "${NO_VECTORS:-0}" = 1 ] && vectors=0
app_flash=$((text + data - vectors))
ram=$((data + bss))
printf 'text %d  data %d  bss %d  (golden vectors %d)  application flash %d / %d  static RAM %d / 16384\n' \
  "$text" "$data" "$bss" "$vectors" "$app_flash" "$BUDGET" "$ram"
if [ "${1:-}" = "--update" ]; then
  "$size_tool" "$elf" | sed 's|target/thumbv7em-none-eabihf/release/||' > ftic-firmware.size
  echo "updated ftic-firmware.size"
  exit 0
fi
fail=0
if [ "${1:-}" = "--budget-only" ]; then
  [ "$app_flash" -le "$BUDGET" ] || { echo "application flash $app_flash > $BUDGET B" >&2; fail=1; }
  [ "$ram" -le 16384 ] || { echo "static RAM $ram > 16 KiB" >&2; fail=1; }
  exit "$fail"
fi
read -r otext odata obss _ < <(awk 'NR==2 {print $1, $2, $3, $4}' ftic-firmware.size)
for pair in "text $text $otext" "data $data $odata" "bss $bss $obss"; do
  set -- $pair
  limit=$(( $3 + $3 * MARGIN / 100 + 64 ))
  if [ "$2" -gt "$limit" ]; then
    echo "$1 grew from $3 to $2 bytes (more than ${MARGIN} %): update ftic-firmware.size if intended (check-size.sh --update)" >&2
    fail=1
  fi
done
[ "$app_flash" -le "$BUDGET" ] || { echo "application flash $app_flash > $BUDGET B" >&2; fail=1; }
[ "$ram" -le 16384 ] || { echo "static RAM $ram > 16 KiB" >&2; fail=1; }
exit "$fail"
