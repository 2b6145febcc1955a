#!/usr/bin/env bash
# The model beside a pair of soil-bin sweeps (terra compare, on the virtual bevameter's soil of the
# same sand and on its plates' law at 1 m/s) and each sweep diagnosed against that model (terra
# diagnose). Used by run.sh and run_calibrated.sh.
#   bash compare_diagnose.sh TERRA OUT    (OUT holds slick/sweep.csv, treaded/sweep.csv, {slick,treaded}_data.csv)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
terra=$1
models=$(cd "$here/../../../models" && pwd)
soil=$(cd "$here/../bevameter" && pwd)/default_seed1.toml
cd "$2"
"$terra" compare --dem slick=slick/sweep.csv --dem treaded=treaded/sweep.csv --soil "$soil" \
  --plot compare.png --csv compare.csv | tee compare.txt
"$terra" compare --dem slick=slick/sweep.csv --dem treaded=treaded/sweep.csv --soil "${soil%.toml}_plates1.toml" \
  --plot compare_plates1.png --csv compare_plates1.csv | tee compare_plates1.txt
for t in slick treaded; do
  "$terra" diagnose --data ${t}_data.csv --model "$soil" "$models/wheels/205_55_R16_$t.toml" \
    "$models/contact/seed_paper.toml" --fit k_phi --folds 3 --speed 5 --plot diagnose_$t.png --out-model diagnose_${t}_fitted.toml \
    | tee diagnose_$t.txt
done
