#!/usr/bin/env bash
# When the lift starts (issue 15, session 15): the calibrated point and Table 2's levels 1, 4, 6 on
# the steel floor, lifted before the column has come to rest. The default lifts at rest (kinetic
# energy per sphere < 1e-4 m g R, ../../settled/); here at t = 0.1 s (the column still falling, its
# energy ~14 m g R a sphere) and, for the calibrated point, as soon as it has fallen (t >= sqrt(2H/g):
# --lift-energy-ratio 1). About 25 min of one core: 9 runs of 1.5-3 CPU minutes.
# usage: run.sh [TERRA_BINARY]
set -euo pipefail
cd "$(dirname "$0")"
source ../common.sh "${1:-}"
run calibrated_at_fall_seeds12.json --threads 1 --seeds 2 --first-seed 1 --lift-energy-ratio 1
run calibrated_t0.1_seeds12.json --threads 1 --seeds 2 --first-seed 1 --lift-time 0.1
run calibrated_t0.1_seeds34.json --threads 1 --seeds 2 --first-seed 3 --lift-time 0.1
run level1_t0.1.json --threads 1 --seeds 1 --first-seed 1 --lift-time 0.1 --restitution 0.15 --static-friction 0.44 --rolling-friction 0.05
run level4_t0.1.json --threads 1 --seeds 1 --first-seed 1 --lift-time 0.1 --restitution 0.51 --static-friction 1.676 --rolling-friction 0.2
run level6_t0.1.json --threads 1 --seeds 1 --first-seed 1 --lift-time 0.1 --restitution 0.75 --static-friction 2.5 --rolling-friction 0.3
