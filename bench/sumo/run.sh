#!/usr/bin/env bash
# Side by side with SUMO (not part of CI): the same four-arm intersection (one incoming and one
# outgoing lane per arm, 200 m arms), the same arrivals (N cars per lane, evenly spaced over
# DURATION seconds, the same random routes), the same step (100 ms), both headless on this
# machine. Reports vehicle-steps per second for SUMO and for ftic-sim twice — with its default
# sensors (the four cars nearest the intersection on each lane, `[sensors] nearest_per_lane`) and
# with the paper's (every car within 200 m seen by every car, `nearest_per_lane = 0`) — and the
# ratios, for several N. ftic-sim runs unsigned (the outcome is the same signed, PROTOCOL §14; SUMO
# simulates no radio security either); SIGNED=1 runs it with its default signed frames.
#
#   bench/sumo/run.sh            # N = 10 25 50 over 120 s, 500 over 5000 s and 10000 s, 3 repetitions (median)
#   N_LIST="10 100:600" REPS=5 bench/sumo/run.sh     # N or N:DURATION per entry
#   N_LIST=50 REPS=1 KEEP=target/sumo-bench bench/sumo/run.sh   # keeps target/sumo-bench/{scenario,paper}.toml
set -euo pipefail
cd "$(dirname "$0")/../.."
N_LIST="${N_LIST:-10 25 50 500:5000 500:10000}"
DURATION="${DURATION:-120}"
REPS="${REPS:-3}"
source bench/sumo/install.sh
cargo build --release -q -p ftic-host-sim --bin ftic-sim
# KEEP=DIR keeps the generated networks, routes and ftic scenarios (scenario.toml is the last N's)
if [ -n "${KEEP:-}" ]; then
  work="$KEEP"; mkdir -p "$work"
else
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
fi

python3 - "$work" <<'PY'
import sys
w = sys.argv[1]
# arm k (1..4) counter-clockwise from the south, 200 m out
pos = {1: (0, -200), 2: (200, 0), 3: (0, 200), 4: (-200, 0)}
with open(f"{w}/nodes.nod.xml", "w") as f:
    f.write('<nodes>\n  <node id="C" x="0" y="0" type="priority"/>\n')
    for k, (x, y) in pos.items():
        f.write(f'  <node id="N{k}" x="{x}" y="{y}" type="priority"/>\n')
    f.write('</nodes>\n')
with open(f"{w}/edges.edg.xml", "w") as f:
    f.write('<edges>\n')
    for k in pos:
        f.write(f'  <edge id="in{k}" from="N{k}" to="C" numLanes="1" speed="13.89"/>\n')
        f.write(f'  <edge id="out{k}" from="C" to="N{k}" numLanes="1" speed="13.89"/>\n')
    f.write('</edges>\n')
PY
netconvert --node-files "$work/nodes.nod.xml" --edge-files "$work/edges.edg.xml" --no-turnarounds true -o "$work/net.net.xml" >/dev/null 2>&1

median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
# car-slots per second of one ftic-sim run of scenario $1
ftic_rate() {
  local start end json cs sign=--unsigned
  [ -n "${SIGNED:-}" ] && sign=--signed
  start=$(date +%s.%N)
  json=$(./target/release/ftic-sim run "$1" "$sign" --json || true)
  end=$(date +%s.%N)
  cs=$(printf '%s' "$json" | python3 -c 'import json,sys; print(json.load(sys.stdin)["car_slots"])')
  python3 -c "print($cs / ($end - $start))"
}
printf '%6s %8s %9s %12s %14s %8s %15s %8s\n' N duration vehicles sumo_steps_s ftic_steps_s ratio paper_sensors_s ratio
for entry in $N_LIST; do
  N=${entry%%:*}
  DUR=$DURATION
  [ "$entry" != "$N" ] && DUR=${entry#*:}
  python3 - "$work" "$N" "$DUR" <<'PY'
import sys, random
w, n, dur = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
rng = random.Random(42)
cars = []
for lane in range(1, 5):
    for i in range(n):
        t = round(i * dur / n, 1)
        turn = rng.randint(1, 3)
        cars.append((t, lane, (lane - 1 + turn) % 4 + 1))
cars.sort()
with open(f"{w}/rou.xml", "w") as f:
    f.write('<routes>\n  <vType id="car" length="4.5" accel="2.0" decel="6.0" maxSpeed="12.0" sigma="0"/>\n')
    for i, (t, c, nl) in enumerate(cars):
        f.write(f'  <vehicle id="v{i}" type="car" depart="{t}" departSpeed="max" departLane="first">\n    <route edges="in{c} out{nl}"/>\n  </vehicle>\n')
    f.write('</routes>\n')
for name, sensors in (("scenario", ""), ("paper", "[sensors]\nnearest_per_lane = 0\n\n")):
    with open(f"{w}/{name}.toml", "w") as f:
        f.write(f'name = "sumo-{n}"\nseed = 1\nmax_slots = {int(dur * 10) + 6000}\n\n{sensors}')
        for i, (t, c, nl) in enumerate(cars):
            f.write(f'[[cars]]\nuid = {i + 1}\nclane = {c}\nnlane = {nl}\ndistance_m = 200.0\nspeed = 12.0\narrival_slot = {int(t * 10) + 1}\n\n')
PY
  sumo_rates=(); ftic_rates=(); paper_rates=()
  for r in $(seq "$REPS"); do
    out=$(sumo -n "$work/net.net.xml" -r "$work/rou.xml" --step-length 0.1 --no-step-log true --duration-log.statistics true --no-warnings true 2>&1)
    ups=$(printf '%s\n' "$out" | sed -n 's/.*UPS: \([0-9.]*\).*/\1/p' | head -1)
    sumo_rates+=("${ups:-0}")
    ftic_rates+=("$(ftic_rate "$work/scenario.toml")")
    paper_rates+=("$(ftic_rate "$work/paper.toml")")
  done
  s=$(printf '%s\n' "${sumo_rates[@]}" | median)
  f=$(printf '%s\n' "${ftic_rates[@]}" | median)
  o=$(printf '%s\n' "${paper_rates[@]}" | median)
  printf '%6s %8s %9s %12.0f %14.0f %8.2f %15.0f %8.2f\n' "$N" "$DUR" "$((4 * N))" "$s" "$f" \
    "$(python3 -c "print($f / max($s, 1e-9))")" "$o" "$(python3 -c "print($o / max($s, 1e-9))")"
done
