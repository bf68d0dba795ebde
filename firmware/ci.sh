#!/usr/bin/env bash
# Firmware CI: installs QEMU, binutils, flip-link and defmt-print if missing; checks the golden
# vectors (unsigned and signed runs) are what the simulator exports; replays them in QEMU on both
# boards with the product image — signed frames, built for speed: every frame signed bit for bit
# as the host signed it, every peer's signature verified, altered signatures rejected; checks that
# a corrupted vector fails; runs the fixed-memory audit; and replays the unsigned runs' vectors with
# the unsigned image (the paper's model) within its 64 KiB.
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
echo "--- the product image (signed frames, built for speed) on mps2-an386 (Cortex-M4F): every vector"
echo "    replayed bit for bit, the signed runs' too (the MCU's P-256 signs as the host signs and"
echo "    verifies the host's signatures), and altered signatures rejected after each signed run"
FTIC_QEMU_TIMEOUT=300 cargo run --release

echo "--- fixed-memory audit of the product image (128 KiB flash, 16 KiB static RAM)"
cargo build --release
./check-size.sh

echo "--- the product image on netduinoplus2 (STM32F405)"
cargo build --release --no-default-features --features board-netduinoplus2,signed
FTIC_QEMU_MACHINE=netduinoplus2 FTIC_QEMU_TIMEOUT=300 ./qemu-run.sh target/thumbv7em-none-eabihf/release/ftic-firmware

echo "--- the cost images of docs/PERFORMANCE.md still build (they run under -icount there, not here)"
cargo check -q --release --features cost
cargo check -q --release --no-default-features --features board-mps2-an386,cost

echo "--- a corrupted vector must fail"
if FTIC_QEMU_TIMEOUT=300 cargo run --release --features corrupt-vector; then
  echo "the corrupted vector was accepted" >&2
  exit 1
fi

echo "--- the unsigned image (the paper's model, no P-256): the unsigned runs' vectors, 64 KiB flash"
FTIC_QEMU_TIMEOUT=120 cargo run --release --no-default-features --features board-mps2-an386
cargo build --release --no-default-features --features board-mps2-an386
UNSIGNED=1 BUDGET=65536 ./check-size.sh --budget-only
