#!/usr/bin/env bash
# The whole chain at the smoke scale (seconds to minutes on 2 cores): the virtual bevameter on the
# bin's sand -> a soil file; DEM slip sweeps of both tires on the same sand; terra compare of the
# sweeps against the model on that soil; terra diagnose of each sweep (the missing effect).
#   bash validation/dem/compare_smoke/run.sh [TERRA]      (default: build/terra)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
terra=$(realpath "${1:-build/terra}")
models=$here/../../../models
work=$(mktemp -d)
cd "$here"
"$terra" dem bevameter --scale smoke --threads 2 --out sand_smoke.toml --plot bevameter_smoke.png --work "$work/beds"
for t in slick treaded; do
  "$terra" dem sweep --scale smoke --tire $t --slips 0:0.6:0.1 --out "$work/$t" --work "$work/beds" --threads 2
  cp "$work/$t/sweep.csv" ${t}_sweep.csv
  cp "$work/$t/sweep.png" ${t}_sweep.png
  # the sweep as measured data (MODEL.md §8): sigma = the sd of the steady-phase samples
  python3 ../sweep_to_data.py ${t}_sweep.csv ${t}_data.csv \
    "terra dem sweep --scale smoke --tire $t --slips 0:0.6:0.1 (one seed)"
done
"$terra" compare --dem slick=slick_sweep.csv --dem treaded=treaded_sweep.csv --soil sand_smoke.toml \
  --plot compare.png --csv compare.csv | tee compare.txt
for t in slick treaded; do
  "$terra" diagnose --data ${t}_data.csv --model sand_smoke.toml "$models/wheels/205_55_R16_$t.toml" \
    "$models/contact/seed_paper.toml" --fit k_phi --folds 3 --plot diagnose_$t.png --out-model diagnose_${t}_fitted.toml \
    | tee diagnose_$t.txt
done
rm -rf "$work"
