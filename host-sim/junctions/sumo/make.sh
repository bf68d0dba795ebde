#!/usr/bin/env bash
# Writes the SUMO networks of the built-in junctions (docs/JUNCTIONS.md) from their node, edge
# and connection files with netconvert: right-hand traffic, internal lanes, no U-turns, no
# signals. Run it after editing one of the inputs; CI checks that the committed networks are what
# it writes.
set -euo pipefail
cd "$(dirname "$0")"
source ../../../bench/sumo/install.sh
out=${1:-.}
mkdir -p "$out"
for n in cross t cross2 five; do
  extra=(); [ -f "$n.con.xml" ] && extra=(--connection-files "$n.con.xml")
  # the paper's cross keeps the co-simulation's 3.5 m lanes
  [ "$n" = cross ] && extra+=(--default.lanewidth 3.5)
  netconvert --node-files "$n.nod.xml" --edge-files "$n.edg.xml" "${extra[@]}" \
    --no-turnarounds --default.junctions.radius 6 --no-warnings \
    --output-file "$out/$n.net.xml" >/dev/null
  # the header names the date, the machine's paths and options: not part of the network
  sed -i '/^<!-- generated on/,/^-->/d' "$out/$n.net.xml"
done
