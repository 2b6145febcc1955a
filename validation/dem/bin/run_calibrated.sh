#!/usr/bin/env bash
# Issue 15's sweeps at the calibrated defaults (sand-rubber friction 0.20, the P4x66 tread): both
# tires at 0, 20, 40 and 60 % slip and at 30 % (the calibration's point) on bed seed 1, merged into
# one sweep per tire, set beside the seed's figures (plot_calibrated.py) and beside the model on the
# virtual bevameter's soil (terra compare), and each diagnosed against that model (terra diagnose).
# Writes validation/dem/bin/calibrated/.
#   bash validation/dem/bin/run_calibrated.sh [TERRA] [WORK]
# WORK (default /tmp/terra_bin_calibrated) keeps the settled bed and the point stores: a rerun, or a
# run after an interruption, computes only what is missing. A point is 10-15 min of one idle core.
# TREADED (default `treaded`) is the treaded tire given to --tire: `terra dem tire --tread treaded`
# writes the same mesh as an STL, which is how the calibration ran it (validation/dem/bin §6).
# SLIPS (default 0:0.6:0.2) are the sweep's slips besides the 30 % point; MORE_SLIPS (default
# 0.1:0.8:0.35) the treaded tire's further ones, a third store, and HIGH_SLIPS (default
# 0.7:0.75:0.05) its high-slip ones between 60 and 80 %, a fourth (one core each, beside a rerun
# of 80 % with this binary in WORK/treaded_80again, which the data do not use: a check).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
terra=$(realpath "${1:-build/terra}")
work=$(realpath -m "${2:-/tmp/terra_bin_calibrated}")
treaded=${TREADED:-treaded}
slips=${SLIPS:-0:0.6:0.2}  # the sweep's slips besides 0.3 (a shorter range gathers what has finished)
more=${MORE_SLIPS:-0.1:0.8:0.35}  # the treaded tire's further slips (0.1, 0.45, 0.8; two points at a time)
high=${HIGH_SLIPS:-0.7:0.75:0.05}  # and 0.7, 0.75 (issue 30: where the pull rises again)
out=$here/calibrated
mkdir -p "$work" "$out"
# one store: sweep TIRE SLIPS STORE THREADS (a default-scale sweep of the tire into WORK/STORE)
sweep() {
  nice -n 10 "$terra" dem sweep --scale default --tire "$1" --slips "$2" --out "$work/$3" \
    --work "$work/beds" --threads "$4" --progress
}
for t in slick treaded; do
  tire=$t
  [ "$t" = treaded ] && tire=$treaded
  # the two stores run side by side, one core each
  sweep "$tire" "$slips" "${t}_sweep" 1 &
  sweep "$tire" 0.3 "${t}_30" 1 &
  wait
  # the treaded tire's sweep filled in (issue 30: five points named nothing at the Bonferroni level)
  stores="$work/${t}_sweep/sweep.csv $work/${t}_30/sweep.csv"
  if [ "$t" = treaded ]; then
    sweep "$tire" "$more" "${t}_more" 2
    sweep "$tire" "$high" "${t}_high" 1 &
    sweep "$tire" 0.8 "${t}_80again" 1 &
    wait
    stores="$stores $work/${t}_more/sweep.csv $work/${t}_high/sweep.csv"
  fi
  mkdir -p "$out/$t"
  # one sweep.csv, rows in slip order (both stores share the header)
  python3 - $stores "$out/$t/sweep.csv" <<'EOF'
import csv, sys
rows, header = [], None
for src in sys.argv[1:-1]:
    r = list(csv.reader(open(src)))
    header = header or r[0]
    assert r[0] == header, (src, r[0], header)
    rows += r[1:]
rows.sort(key=lambda x: float(x[0]))
with open(sys.argv[-1] + ".tmp", "w", newline="") as f:
    csv.writer(f, lineterminator="\n").writerows([header] + rows)
import os; os.replace(sys.argv[-1] + ".tmp", sys.argv[-1])
EOF
  made="terra dem sweep --scale default --tire $t --slips $slips and --slips 0.3"
  for s in sweep 30 more high; do
    [ -d "$work/${t}_$s" ] || continue
    cp "$work/${t}_$s/points.csv" "$out/$t/points_$s.csv"
    cp "$work/${t}_$s"/series_slip*_seed1.csv "$out/$t/"
  done
  [ "$t" = treaded ] && made="$made and --slips $more --threads 2 and --slips $high"
  python3 "$here/../sweep_to_data.py" "$out/$t/sweep.csv" "$out/${t}_data.csv" "$made (bed seed 1, friction 0.20)"
done
cd "$out"
# the plot is optional (matplotlib); the tables are not
"${PYTHON:-python3}" "$here/plot_calibrated.py" . || echo "plot_calibrated.py: no plot (matplotlib missing?)"
bash "$here/compare_diagnose.sh" "$terra" "$out"
