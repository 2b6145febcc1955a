#!/usr/bin/env bash
# The column's packing (issue 15, session 15): the calibrated point with the column prepared at a
# lower sand-sand friction (mu_s 0.3 or 0.1, no rolling friction: denser), lifted with the sand's
# own, counted from the settled height; beside the same runs prepared with the sand's own friction.
# Coarse (R 2.5 mm, 50 mm fill; seconds), the screen (R 2.5 mm, E 5 MPa, the full 150 mm column;
# about a minute a set of 4); with "full" also full size (2 seeds, 5-10 min of one core a run).
# usage: run.sh [TERRA_BINARY] [full]
set -euo pipefail
cd "$(dirname "$0")"
source ../common.sh "${1:-}"
run coarse_own.json --coarse --seeds 4
run coarse_fill0.3.json --coarse --seeds 4 --fill-friction 0.3 --fill-rolling-friction 0
run coarse_fill0.1.json --coarse --seeds 4 --fill-friction 0.1 --fill-rolling-friction 0
run screen_own.json --youngs-modulus 5e6 --radius 0.0025 --seeds 4 --threads 1
run screen_fill0.3.json --youngs-modulus 5e6 --radius 0.0025 --seeds 4 --threads 1 --fill-friction 0.3 --fill-rolling-friction 0
if [ "${2:-}" = full ]; then
  run full_fill0.3.json --seeds 2 --first-seed 1 --threads 2 --fill-friction 0.3 --fill-rolling-friction 0
fi
