#!/usr/bin/env bash
# The CI-sized repose test (ReposeSettings::coarse(): R 2.5 mm, fill 50 mm, 870 spheres, E 5 MPa)
# at the seed's Table 2 levels 1-6 and its calibrated point, SEEDS seeds each -> table_coarse.md: the
# azimuthal surface fit and, beside it, the seed's side-silhouette angle (4 views a run).
# usage: run_coarse.sh [TERRA_BINARY] [SEEDS] [THREADS]     (~4 CPU seconds a run)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
terra="${1:-$here/../../../build/terra}"
seeds="${2:-4}"
threads="${3:-2}"
cd "$here"
rows=""
while read -r no a b c seed_angle; do
  out=$("$terra" dem repose --coarse --restitution "$a" --static-friction "$b" --rolling-friction "$c" \
        --seeds "$seeds" --threads "$threads" --json --no-plot)
  rows="$rows$no $a $b $c $seed_angle $(echo "$out" | /usr/bin/python3 -c '
import json, sys
d = json.load(sys.stdin)
print("%.2f %.2f %s %.2f %.2f" % (d["angle_mean_deg"], d["angle_sd_deg"] or 0.0, ",".join("%.1f" % x for x in d["angles_deg"]),
                                 d["silhouette_angle_mean_deg"], d["silhouette_angle_sd_deg"] or 0.0))')
"
done <<'LEVELS'
1 0.15 0.44 0.05 9.41
2 0.27 0.852 0.1 12.05
3 0.39 1.264 0.15 17.45
4 0.51 1.676 0.2 23.17
5 0.63 2.088 0.25 29.85
6 0.75 2.5 0.3 34.1
calibrated 0.638 1.89 0.283 31.95
LEVELS
{
  echo "| level | A (e) | B (mu_s) | C (mu_r) | seed angle [deg] | terra coarse mean +- sd [deg] | side silhouette mean +- sd [deg] | runs |"
  echo "|---|---|---|---|---|---|---|---|"
  echo -n "$rows" | while read -r no a b c s m sd all sm ssd; do
    echo "| $no | $a | $b | $c | $s | $m +- $sd ($all) | $sm +- $ssd | $seeds |"
  done
} > table_coarse.md.tmp && mv table_coarse.md.tmp table_coarse.md
cat table_coarse.md
