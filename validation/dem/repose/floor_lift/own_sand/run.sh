#!/usr/bin/env bash
# The floor as a base covered with the same sand (issue 15, session 16): `--floor sand` gives the
# sand-floor contact each level's own e, mu_s and mu_r, instead of one fixed floor (steel's, or
# the calibrated sand's 1.89 / 0.283 of ../floor_sand*.json). Table 2's six levels and the
# calibrated point at full size, counted from the settled height, seeds 1 and 2 in parallel
# (about 5 min of both cores a point, 35 min in all).
# usage: run.sh [TERRA_BINARY]
set -euo pipefail
cd "$(dirname "$0")"
source ../../profiles/common.sh "${1:-}"
levels=("1 0.15 0.44 0.05" "2 0.27 0.852 0.1" "3 0.39 1.264 0.15" "4 0.51 1.676 0.2" "5 0.63 2.088 0.25"
        "6 0.75 2.5 0.3" "calibrated 0.638 1.89 0.283")
for l in "${levels[@]}"; do
  read -r name a b c <<< "$l"
  run "level${name}.json" --floor sand --seeds 2 --first-seed 1 --threads 2 --restitution "$a" --static-friction "$b" \
    --rolling-friction "$c"
done
