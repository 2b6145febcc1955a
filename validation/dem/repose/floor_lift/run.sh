#!/usr/bin/env bash
# The full-size repose test against the settings the seed leaves open or that govern the collapse
# (issue 15): the floor's friction (the seed names no floor material; these runs are on steel, the default
# until session 16, with its friction changed)
# and the cylinder's lift speed (the seed's 0.5 m/s). Counted from the settled height, as
# ../settled/. Writes NAME.json / NAME.png here, skips those already written, then floor_lift.png.
# usage: run.sh [TERRA_BINARY]     (about an hour of both cores: 25 runs of 2-8 CPU minutes each)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
terra="${1:-$here/../../../../build/terra}"
cd "$here"
one() {
  local name=$1
  shift
  [ -s "$name.json" ] && return 0
  nice -n 8 "$terra" dem repose --floor steel --fill-settled --json --plot "$name.png" --progress "$@" > "$name.json.tmp"
  mv "$name.json.tmp" "$name.json"
}
sand_floor=(--floor-friction 1.89 --floor-rolling-friction 0.283)  # the calibrated sand's own mu_s and mu_r
one floor_sand --seeds 2 --threads 2 "${sand_floor[@]}"
for v in 0.1 0.25 1.0 0.05; do one "lift$v" --seeds 2 --threads 2 --lift-speed "$v"; done
# Table 2's levels (No. A B C) on the same floor, seeds 1 and 2; seed 2 on the steel floor too (its
# seed 1 is ../settled/level*.json)
while read -r no a b c; do
  level=(--threads 1 --restitution "$a" --static-friction "$b" --rolling-friction "$c")
  one "floor_sand_level$no" --seeds 1 "${level[@]}" "${sand_floor[@]}"
  one "floor_sand_level${no}_seed2" --seeds 1 --first-seed 2 "${level[@]}" "${sand_floor[@]}"
  one "steel_level${no}_seed2" --seeds 1 --first-seed 2 "${level[@]}"
done <<'LEVELS'
5 0.63 2.088 0.25
4 0.51 1.676 0.2
6 0.75 2.5 0.3
3 0.39 1.264 0.15
2 0.27 0.852 0.1
1 0.15 0.44 0.05
LEVELS
/usr/bin/python3 "$here/plot.py" "$here"
