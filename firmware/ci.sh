#!/usr/bin/env bash
# Firmware CI: installs QEMU, binutils, flip-link and defmt-print if missing; checks the golden
# vectors (and the P-256 test vector) are what the simulator exports; replays them in QEMU on both
# boards; checks that a corrupted vector fails; runs the fixed-memory audit; and runs the replay
# with the `signed` feature, whose P-256 self-test against the host's signature must pass.
set -euo pipefail
cd "$(dirname "$0")/.."
source firmware/install-tools.sh

echo "--- golden vectors equal a fresh export"
mkdir -p target/vectors
sim="cargo run --release -q -p ftic-host-sim --bin ftic-sim --"
for f in fig6b fig6c fig6d; do
  $sim vector --builtin "$f" --uid 2 --out "target/vectors/${f}_car2.bin" >/dev/null
  cmp "target/vectors/${f}_car2.bin" "firmware/vectors/${f}_car2.bin"
done
$sim vector --random 15831 --uid 32 --out target/vectors/random15831_car32.bin >/dev/null
cmp target/vectors/random15831_car32.bin firmware/vectors/random15831_car32.bin

echo "--- the P-256 test vector equals a fresh export from the host"
cargo run --release -q -p ftic-host-sim --example p256_vector > target/vectors/crypto_vector.rs
rustfmt --edition 2021 target/vectors/crypto_vector.rs
cmp target/vectors/crypto_vector.rs firmware/src/crypto_vector.rs

cd firmware
echo "--- replay on mps2-an386 (Cortex-M4F)"
FTIC_QEMU_TIMEOUT=120 cargo run --release

echo "--- fixed-memory audit"
cargo build --release
./check-size.sh

echo "--- replay on netduinoplus2 (STM32F405)"
cargo build --release --no-default-features --features board-netduinoplus2
FTIC_QEMU_MACHINE=netduinoplus2 FTIC_QEMU_TIMEOUT=120 ./qemu-run.sh target/thumbv7em-none-eabihf/release/ftic-firmware

echo "--- a corrupted vector must fail"
if FTIC_QEMU_TIMEOUT=120 cargo run --release --features corrupt-vector; then
  echo "the corrupted vector was accepted" >&2
  exit 1
fi

echo "--- signed frames: the MCU's P-256 verifies the host's signature and signs bit for bit like it;"
echo "    the size-optimized signed image fits the flash budget"
FTIC_QEMU_TIMEOUT=300 cargo run --profile release-signed --features signed
cargo build --profile release-signed --features signed
ELF=target/thumbv7em-none-eabihf/release-signed/ftic-firmware ./check-size.sh --budget-only

