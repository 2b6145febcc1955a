#!/usr/bin/env bash
# Table 2's six levels and the calibrated point at full size on the steel floor, seed 1, with the
# heap's ring profile in the JSON (the same runs as ../settled/level*.json and the first seed of
# ../settled/calibrated.json: their angles agree bit for bit), then readings.py.
# usage: run.sh [TERRA_BINARY]     (about 15 min of one core: 7 runs of 1.5-3 CPU minutes)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
terra="${1:-$here/../../../../build/terra}"
cd "$here"
while read -r no a b c; do
  [ -s "profile_$no.json" ] && continue
  nice -n 8 "$terra" dem repose --floor steel --seeds 1 --first-seed 1 --threads 1 --fill-settled --restitution "$a" \
    --static-friction "$b" --rolling-friction "$c" --json --no-plot > "profile_$no.json.tmp"
  mv "profile_$no.json.tmp" "profile_$no.json"
done <<'LEVELS'
calibrated 0.638 1.89 0.283
1 0.15 0.44 0.05
2 0.27 0.852 0.1
3 0.39 1.264 0.15
4 0.51 1.676 0.2
5 0.63 2.088 0.25
6 0.75 2.5 0.3
LEVELS
/usr/bin/python3 "$here/readings.py" "$here"
