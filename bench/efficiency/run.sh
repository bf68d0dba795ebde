#!/usr/bin/env bash
# Efficiency side by side with SUMO (docs/EFFICIENCY.md): the same Poisson demand on the four
# arms, run by ftic (perfect channel, the paper's harsh correlated channel xi = 0.9, no radio)
# and by SUMO's allway_stop, traffic_light and priority junctions; time loss per car and
# throughput, measured the same way for both. Installs SUMO from the distribution's packages if
# it is missing. Extra arguments go to `ftic-sim efficiency` (e.g. --rates 0.05,0.1 --seeds 5).
#
#   bench/efficiency/run.sh                      # writes docs/efficiency/efficiency.{csv,svg}
#   bench/efficiency/run.sh --out /tmp/eff --seeds 1 --duration 120
set -euo pipefail
cd "$(dirname "$0")/../.."
source bench/sumo/install.sh
cargo run --release -q -p ftic-host-sim --bin ftic-sim -- efficiency "$@"
