#!/usr/bin/env bash
# Firmware CI: installs QEMU, binutils, flip-link and defmt-print if missing; checks the golden
# vectors (unsigned and signed runs) are what the simulator exports; replays them in QEMU on both
# boards; checks that a corrupted vector fails; runs the fixed-memory audit; and runs the signed
# image, which replays the signed runs' vectors too (every frame signed bit for bit as the host
# signed it, every peer's signature verified) and checks that altered signatures are rejected.
set -euo pipefail
cd "$(dirname "$0")/.."
source firmware/install-tools.sh

echo "--- golden vectors equal a fresh export"
mkdir -p target/vectors
sim="cargo run --release -q -p ftic-host-sim --bin ftic-sim --"
for f in fig6b fig6c fig6d; do
  $sim vector --builtin "$f" --uid 2 --unsigned --out "target/vectors/${f}_car2.bin" >/dev/null
  cmp "target/vectors/${f}_car2.bin" "firmware/vectors/${f}_car2.bin"
done
$sim vector --random 15831 --uid 32 --unsigned --out target/vectors/random15831_car32.bin >/dev/null
cmp target/vectors/random15831_car32.bin firmware/vectors/random15831_car32.bin
$sim vector --builtin fig6b --uid 2 --signed --out target/vectors/fig6b_car2_signed.bin >/dev/null
cmp target/vectors/fig6b_car2_signed.bin firmware/vectors/fig6b_car2_signed.bin
$sim vector --random 15831 --uid 32 --signed --out target/vectors/random15831_car32_signed.bin >/dev/null
cmp target/vectors/random15831_car32_signed.bin firmware/vectors/random15831_car32_signed.bin

cd firmware
echo "--- replay on mps2-an386 (Cortex-M4F)"
FTIC_QEMU_TIMEOUT=120 cargo run --release

echo "--- fixed-memory audit"
cargo build --release
./check-size.sh

echo "--- replay on netduinoplus2 (STM32F405)"
cargo build --release --no-default-features --features board-netduinoplus2
FTIC_QEMU_MACHINE=netduinoplus2 FTIC_QEMU_TIMEOUT=120 ./qemu-run.sh target/thumbv7em-none-eabihf/release/ftic-firmware

echo "--- the cost images of docs/PERFORMANCE.md still build (they run under -icount there, not here)"
cargo check -q --release --features cost
cargo check -q --profile release-signed --features cost,signed

echo "--- a corrupted vector must fail"
if FTIC_QEMU_TIMEOUT=120 cargo run --release --features corrupt-vector; then
  echo "the corrupted vector was accepted" >&2
  exit 1
fi

echo "--- signed frames: the signed runs' vectors replay bit for bit (the MCU's P-256 signs as the"
echo "    host signs and verifies the host's signatures), altered signatures are rejected, and the"
echo "    size-optimized signed image fits its 128 KiB flash budget"
FTIC_QEMU_TIMEOUT=300 cargo run --profile release-signed --features signed
cargo build --profile release-signed --features signed
# the signed image's budget is 128 KiB (docs/MEMORY.md; it no longer fits 64 KiB since PROTOCOL §17)
SIGNED=1 BUDGET=131072 ELF=target/thumbv7em-none-eabihf/release-signed/ftic-firmware ./check-size.sh --budget-only

