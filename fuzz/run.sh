#!/usr/bin/env bash
# Runs every fuzz target for a fixed time (default 60 s each) from the committed seed corpus.
# Needs: cargo install cargo-fuzz; a nightly toolchain.   Usage: fuzz/run.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")"
secs="${1:-60}"
for t in decode_frame controller_step ecu_link; do
  mkdir -p "corpus/$t" "artifacts/$t"
  # work on a copy so the committed seed corpus stays small
  work=$(mktemp -d)
  cp -r "corpus/$t/." "$work/"
  cargo +nightly fuzz run "$t" "$work" -- -max_total_time="$secs" -max_len=4096 -artifact_prefix="artifacts/$t/" 2>&1 | tail -n 3
  rm -rf "$work"
done
