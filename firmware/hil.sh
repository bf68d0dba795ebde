#!/usr/bin/env bash
# The ECU in the loop (docs/FIRMWARE.md): builds the `hil` firmware image, checks its memory
# budgets, and drives one car of live simulations by it under QEMU, over its UART:
# - fig6b, fig6c, fig6d and the lossy random round 15831, lockstep: report and trace byte-identical
#   to the host-only run (and 0 collisions, or the run exits non-zero);
# - the lossy round with a corrupted serial line: the ECU counts the errors, the car ends safe, and
#   the run equals the one with the ECU's code in process (--hil-loopback);
# - the ECU's work per slot in instructions (-icount shift=0);
# - real time: 1 000+ slots of T = 100 ms with three other cars, 0 deadline misses;
# - fig6c on the second board (netduinoplus2, STM32F405 USART1).
# Installs QEMU, binutils, flip-link and the target if missing. HIL_REALTIME=only runs the
# real-time part alone (with the mps2-an386 image it builds), HIL_REALTIME=skip everything but
# it: CI runs the wall-clock part beside its sweeps, which run at a lower priority (.ci/run).
set -euo pipefail
parts="${HIL_REALTIME:-all}"
cd "$(dirname "$0")/.."
source firmware/install-tools.sh

out=target/hil
mkdir -p "$out"
cargo build --release -q -p ftic-host-sim --bin ftic-sim
sim=target/release/ftic-sim
# what cargo builds, and the copy of the mps2-an386 image the runs use: the STM32 build writes
# the same path, and a copy outlives it (the lockstep part then needs no second mps2 build)
built=firmware/target/thumbv7em-none-eabihf/release-hil/ftic-firmware
image="$out/ftic-firmware-mps2-an386"

realtime_run() {
  echo "--- real time: T = 100 ms of wall clock, 1 000+ slots, three other cars"
  "$sim" run firmware/hil/long-approach.toml --unsigned --json > "$out/realtime.host.json"
  realtime() { # one wall-clock run; fails on a deadline miss (ftic-sim exits 2) or another outcome
    "$sim" run firmware/hil/long-approach.toml --unsigned --json --hil 2 --hil-image "$image" --hil-realtime \
      > "$out/realtime.ecu.json" 2> "$out/realtime.ecu.txt" || { cat "$out/realtime.ecu.txt"; return 1; }
    cat "$out/realtime.ecu.txt"
    cmp "$out/realtime.host.json" "$out/realtime.ecu.json"
  }
  # QEMU keeps wall-clock time on a shared host: a scheduling hiccup of the host (not of the image)
  # can push replies past their 100 ms slot (docs/FIRMWARE.md). Up to three tries tell such a
  # hiccup from an image that is too slow, which misses every time; what the MCU needs per slot is
  # the deterministic instruction count of the lockstep part.
  realtime || { echo "real-time run missed deadlines; second try" >&2; realtime; } \
    || { echo "real-time run missed deadlines again; third try" >&2; realtime; }
  slots=$(sed -n 's/.*slots \([0-9]*\) sent.*/\1/p' "$out/realtime.ecu.txt")
  [ "$slots" -ge 1000 ] || { echo "only $slots real-time slots" >&2; exit 1; }
}

if [ "$parts" = only ]; then
  (cd firmware && cargo build -q --profile release-hil --no-default-features --features board-mps2-an386,hil)
  cp "$built" "$image"
  realtime_run
  echo "ECU in the loop in real time OK"
  exit 0
fi

echo "--- the hil images and their memory budgets"
# each image copied aside after its build: one target directory, so the second build reuses the
# first one's dependencies (and the mps2-an386 one is fresh after a real-time run built it)
(cd firmware && cargo build -q --profile release-hil --no-default-features --features board-mps2-an386,hil)
cp "$built" "$image"
(cd firmware && cargo build -q --profile release-hil --no-default-features --features board-netduinoplus2,hil)
cp "$built" "$out/ftic-firmware-netduinoplus2"
# budget: 128 KiB, as for the product image (docs/MEMORY.md; the goal, 64 KiB, is not met)
elf="$PWD/$image"
(cd firmware && NO_VECTORS=1 BUDGET=131072 ELF="$elf" ./check-size.sh --budget-only)

same() { # name, ftic-sim source args..., then -- and the HIL args
  local name=$1; shift
  local src=() hil=()
  while [ "$1" != -- ]; do src+=("$1"); shift; done; shift
  hil=("$@")
  "$sim" run "${src[@]}" --json --trace "$out/$name.host.jsonl" > "$out/$name.host.json"
  "$sim" run "${src[@]}" --json --trace "$out/$name.ecu.jsonl" "${hil[@]}" > "$out/$name.ecu.json" 2> "$out/$name.ecu.txt"
  cmp "$out/$name.host.json" "$out/$name.ecu.json"
  cmp "$out/$name.host.jsonl" "$out/$name.ecu.jsonl"
  echo "$name: report and trace identical with the ECU in the loop ($(grep -o 'slots [0-9]* sent' "$out/$name.ecu.txt"))"
}

echo "--- lockstep: identical to the host-only run"
for f in fig6b fig6c fig6d; do
  same "$f" --builtin "$f" --unsigned -- --hil 2 --hil-image "$image"
done
same random15831 --random 15831 --unsigned -- --hil 32 --hil-image "$image"

echo "--- a corrupted serial line: errors counted, slots lost, the car ends safe; the same run as"
echo "    with the ECU's code in process (the faults are seeded, the lost slots the same)"
faults=(--random 15831 --unsigned --hil 32 --hil-link-faults 0.1 --hil-timeout-ms 500)
"$sim" run "${faults[@]}" --hil-image "$image" --json --trace "$out/faults.ecu.jsonl" \
  > "$out/faults.ecu.json" 2> "$out/faults.ecu.txt"
"$sim" run "${faults[@]}" --hil-loopback --json --trace "$out/faults.loopback.jsonl" \
  > "$out/faults.loopback.json" 2> "$out/faults.loopback.txt"
cat "$out/faults.ecu.txt"
cmp "$out/faults.ecu.json" "$out/faults.loopback.json"
cmp "$out/faults.ecu.jsonl" "$out/faults.loopback.jsonl"
errors=$(sed -n 's/.*link errors: \([0-9]*\) counted by the ECU.*/\1/p' "$out/faults.ecu.txt")
[ "${errors:-0}" -gt 0 ] || { echo "the ECU counted no link errors" >&2; exit 1; }

echo "--- the ECU's work per slot in instructions (QEMU -icount shift=0)"
"$sim" run --random 15831 --unsigned --hil 32 --hil-image "$image" --hil-icount --json 2>&1 >/dev/null | grep -E 'instructions|stack'

[ "$parts" = skip ] || realtime_run

echo "--- the second board: netduinoplus2 (STM32F405, USART1)"
same fig6c-netduinoplus2 --builtin fig6c --unsigned -- --hil 2 --hil-machine netduinoplus2 \
  --hil-image "$out/ftic-firmware-netduinoplus2"
echo "ECU in the loop OK"
