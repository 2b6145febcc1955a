#!/usr/bin/env bash
# Table 2's levels at full size on the steel floor, counted from the settled height, one seed each (issue 15).
cd "$(dirname "$0")"  # writes levelN.json here; TERRA overrides the binary
while read -r no a b c seed_angle; do
  [ -s level$no.json ] && continue
  nice -n 8 "${TERRA:-../../../../build/terra}" dem repose --floor steel --restitution "$a" --static-friction "$b" --rolling-friction "$c" --seeds 1 \
    --threads 1 --fill-settled --json --plot level$no.png --progress > level$no.json.tmp && mv level$no.json.tmp level$no.json
done <<'LEVELS'
5 0.63 2.088 0.25 29.85
4 0.51 1.676 0.2 23.17
6 0.75 2.5 0.3 34.1
3 0.39 1.264 0.15 17.45
2 0.27 0.852 0.1 12.05
1 0.15 0.44 0.05 9.41
LEVELS
