#!/usr/bin/env bash
# The default-scale soil-bin experiment of issue 6 (README "DEM soil bin"): both tires swept over
# 0-60 % slip on bed seed 1; the 30 % point repeated on beds 2 and 3 (mean +- sd over seeds); a run
# of each tire at 30 % with every figure; the model on the virtual bevameter's soil of the same sand
# beside the sweeps (terra compare; also with the plates' law at 1 m/s); each sweep diagnosed
# against that model (terra diagnose). Writes validation/dem/bin/default/.
#   bash validation/dem/bin/run.sh [TERRA] [WORK]
# WORK (default /tmp/terra_bin_default) keeps the settled beds and the sweeps' point stores: a rerun,
# or a run after an interruption, computes only what is missing. About 10 min a point on one core
# of this 2-core machine: 14 sweep points + 4 repeats + 2 runs + 2 beds, about 2 h on 2 threads.
# default/ was made before issue 15 (instant start, sand-rubber 0.5, sinkage from the mean surface
# only); a rerun now drives with the 0.1 s ramp, the calibrated friction 0.20 and the P4x66 tread
# (today's defaults) and new (v2) point stores; run_calibrated.sh is the shorter sweep made so.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
terra=$(realpath "${1:-build/terra}")
work=$(realpath -m "${2:-/tmp/terra_bin_default}")
out=$here/default
mkdir -p "$work" "$out"
for t in slick treaded; do
  "$terra" dem sweep --scale default --tire $t --slips 0:0.6:0.1 --out "$work/$t" --work "$work/beds" --threads 2 --progress
  mkdir -p "$out/$t"
  cp "$work/$t/sweep.csv" "$work/$t/sweep.png" "$work/$t/points.csv" "$work/$t"/series_slip*_seed1.csv "$out/$t/"
  python3 "$here/../sweep_to_data.py" "$out/$t/sweep.csv" "$out/${t}_data.csv" \
    "terra dem sweep --scale default --tire $t --slips 0:0.6:0.1 (bed seed 1)"
done
# The 30 % point on three beds (seeds 1-3; seed 1 is the sweep's point): the spread over beds.
for t in slick treaded; do
  "$terra" dem sweep --scale default --tire $t --slips 0.3 --seeds 3 --out "$work/$t" --work "$work/beds" --threads 2 \
    --progress --json > "$out/$t/seeds_slip0.3.json"
  cp "$work/$t/sweep.csv" "$out/$t/seeds_slip0.3.csv"
  for s in 2 3; do
    mkdir -p "$out/$t/slip0.300_seed$s"
    cp "$work/$t/slip0.300_seed$s"/*.png "$out/$t/slip0.300_seed$s/"
  done
done
# One run of each tire at 30 % on bed 1 with every figure (flow field, side view, grain paths) and the VTK files.
for t in slick treaded; do
  "$terra" dem bin --scale default --tire $t --slip 0.3 --out "$work/bin_$t" --work "$work/beds" --json > "$out/$t/bin_slip0.3.json"
  mkdir -p "$out/$t/slip0.300_seed1"
  cp "$work/bin_$t"/*.png "$work/bin_$t/flow.vtk" "$out/$t/slip0.300_seed1/"
done
bash "$here/compare_diagnose.sh" "$terra" "$out"
