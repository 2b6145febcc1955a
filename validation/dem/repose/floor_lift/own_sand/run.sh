#!/usr/bin/env bash
# The floor as a base covered with the same sand (issue 15, session 16): `--floor sand` gives the
# sand-floor contact each level's own e, mu_s and mu_r, instead of one fixed floor (steel's, or
# the calibrated sand's 1.89 / 0.283 of ../floor_sand*.json). Table 2's six levels and the
# calibrated point at full size, counted from the settled height, seeds 1 and 2 in parallel
# (about a minute of both cores a point). Then the coarse test as `--coarse` runs it (the seed's
# count, no --fill-settled), 4 seeds a point, on both floors (a few seconds a run).
# usage: run.sh [TERRA_BINARY]
set -euo pipefail
bin="${1:+$(realpath "$1")}"  # before the cd: a path relative to where it was called from
cd "$(dirname "$0")"
source ../../profiles/common.sh "$bin"
levels=("1 0.15 0.44 0.05" "2 0.27 0.852 0.1" "3 0.39 1.264 0.15" "4 0.51 1.676 0.2" "5 0.63 2.088 0.25"
        "6 0.75 2.5 0.3" "calibrated 0.638 1.89 0.283")
for l in "${levels[@]}"; do
  read -r name a b c <<< "$l"
  run "level${name}.json" --floor sand --seeds 2 --first-seed 1 --threads 2 --restitution "$a" --static-friction "$b" \
    --rolling-friction "$c"
done
for floor in steel sand; do
  for l in "${levels[@]}"; do
    read -r name a b c <<< "$l"
    out="coarse_${floor}_level${name}.json"
    [ -s "$out" ] && continue
    nice -n 8 "$terra" dem repose --coarse --json --no-plot --floor "$floor" --seeds 4 --first-seed 1 --threads 2 \
      --restitution "$a" --static-friction "$b" --rolling-friction "$c" > "$out.tmp"
    mv "$out.tmp" "$out"
  done
done
# the calibrated point's seeds 3 and 4 (the seed's own count is 4 runs)
run levelcalibrated_seeds34.json --floor sand --seeds 2 --first-seed 3 --threads 2 --restitution 0.638 --static-friction 1.89 \
  --rolling-friction 0.283
