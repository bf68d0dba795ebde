#!/usr/bin/env bash
# ftic in SUMO over TraCI (docs/SUMO.md), as CI runs it, on every junction of the built-in set
# (docs/JUNCTIONS.md): a short Poisson demand (>= 40 vehicles, every movement of the junction)
# co-simulated with a perfect and with the paper's harsh correlated channel, and with a perfect
# channel and a quarter of the cars driven by SUMO itself (cars without V2V, `--humans 0.25`).
# Each run must end with 0 collisions in SUMO's oracle and in ftic's monitor, 0 rear-end
# contacts, every vehicle arrived, a minimum PET reported, and the oracle's self-test (a forced
# crash SUMO must see) passed; `ftic-sim sumo` exits non-zero otherwise. Installs SUMO if missing.
#   bench/cosim/run.sh [DURATION_S] [JUNCTION ...]
# (default: cross t cross2 five, 120 s of demand each, 150 s on five: enough for its 20 movements)
set -euo pipefail
cd "$(dirname "$0")/../.."
source bench/sumo/install.sh
duration="${1:-}"
shift || true
junctions=("$@")
[ ${#junctions[@]} -gt 0 ] || junctions=(cross t cross2 five)
cargo build --release -q -p ftic-host-sim --bin ftic-sim
for j in "${junctions[@]}"; do
  # the junction's movements, as ftic reads it ("... N movements, M zones")
  movements=$(target/release/ftic-sim junction "$j" | head -1 | sed -E 's/.* ([0-9]+) movements.*/\1/')
  d="$duration"; [ -n "$d" ] || { [ "$j" = five ] && d=150 || d=120; }
  # perfect and harsh channel with ftic cars only, then a quarter of the cars driven by SUMO itself
  for run in perfect:0 harsh:0 perfect:0.25; do
    radio=${run%%:*}; humans=${run#*:}
    out="target/cosim-$j-$radio-$humans"
    target/release/ftic-sim sumo --junction "$j" --demand "0.1:1:$radio" --duration "$d" \
      --humans "$humans" --out "$out" --json > "$out.json"
    python3 - "$out.json" "$j $radio $humans" "$movements" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
routes = {(c["route"]) for c in r["ftic"]["cars"]}
print(f"{sys.argv[2]}: {r['vehicles']} vehicles ({r['humans']} driven by SUMO), {len(routes)} movements, {r['arrived']} arrived, "
      f"SUMO collisions {r['sumo_collisions']}, ftic collisions {r['ftic']['collisions']}, rear-end {r['ftic']['rear_end']}, "
      f"min TTC {r['min_ttc_s']} s, min PET {r['min_pet_s']} s, {r['slots']} slots in {r['wall_s']:.1f} s")
assert r["vehicles"] >= 40, "fewer than 40 vehicles"
assert len(routes) == int(sys.argv[3]), f"not every movement of the junction: {sorted(routes)}"
assert r["sumo_collisions"] == 0 and r["ftic"]["collisions"] == 0 and r["ftic"]["rear_end"] == 0
assert r["arrived"] == r["vehicles"], "a vehicle did not arrive"
assert r["min_pet_s"] is not None, "no PET measured"
assert r["oracle"]["collisions"] >= 1
PY
  done
done
echo "co-simulation OK"
