#!/usr/bin/env bash
# The cross-code check of README.md here, on one law (issue 32): the smoke-scale soil bin (slick,
# 30 % slip) run by terra under LIGGGHTS' own law (--rolling-law cdt --tangential-cap liggghts)
# and, from the same settled bed, by LIGGGHTS 3.8 on RANKS MPI ranks (the deck terra dem export
# writes), on beds 1-3, with cdt's torsion off (LIGGGHTS' default) and on; then the coarse repose
# heap of seed 1 (torsion on: without it grains spinning on the floor keep the heap from resting,
# in both codes). Prints the table of README.md's "The same law in both codes".
#   bash validation/dem/liggghts/crosscheck.sh OUT [TERRA]      (RANKS=2 by default)
# About 25 min on 2 cores: a smoke point is ~10 s of terra and ~30 s of LIGGGHTS, the heap ~3 s of
# terra and ~15 min of LIGGGHTS. Runs already in OUT are not made again.
set -euo pipefail
out=${1:?usage: crosscheck.sh OUT [TERRA]}
terra=$(realpath "${2:-build/terra}")
ranks=${RANKS:-2}
law=(--rolling-law cdt --tangential-cap liggghts)
mkdir -p "$out"
cd "$out"
for tors in off on; do
  extra=()
  [ "$tors" = on ] && extra=(--rolling-torsion)
  for seed in 1 2 3; do
    tag=${tors}_$seed
    [ -s "terra_$tag.json" ] || "$terra" dem bin --tire slick --slip 0.3 --scale smoke --first-seed "$seed" "${law[@]}" "${extra[@]}" \
      --out "terra_$tag" --work beds --json --no-plot >"terra_$tag.json"
    if [ ! -s "liggghts_$tag.json" ]; then
      "$terra" dem export --engine liggghts --experiment bin --tire slick --slip 0.3 --scale smoke --first-seed "$seed" "${law[@]}" \
        "${extra[@]}" --out "liggghts_$tag" --work beds >/dev/null
      "liggghts_$tag/run.sh" "$ranks" >"liggghts_$tag/run.out" 2>&1
      "$terra" dem import --engine liggghts "liggghts_$tag" --json >"liggghts_$tag.json"
    fi
  done
done
[ -s terra_repose.json ] || "$terra" dem repose --coarse --seeds 1 --first-seed 1 "${law[@]}" --rolling-torsion --json --no-plot \
  >terra_repose.json
if [ ! -s liggghts_repose.json ]; then
  "$terra" dem export --engine liggghts --experiment repose --scale coarse --first-seed 1 "${law[@]}" --rolling-torsion \
    --out liggghts_repose >/dev/null
  liggghts_repose/run.sh "$ranks" >liggghts_repose/run.out 2>&1
  "$terra" dem import --engine liggghts liggghts_repose --json >liggghts_repose.json
fi
python3 - <<'PY'
import json, statistics as st
def load(f):
    return json.load(open(f))
print("%-8s %-9s %-28s %-22s %-22s" % ("torsion", "code", "pull N (beds 1, 2, 3)", "torque N m", "sinkage mm"))
for tors in ("off", "on"):
    means = {}
    for code in ("terra", "liggghts"):
        runs = [load("%s_%s_%d.json" % (code, tors, s)) for s in (1, 2, 3)]
        cols = [[r["drawbar_pull_N"] for r in runs], [r["torque_Nm"] for r in runs], [1e3 * r["sinkage_m"] for r in runs]]
        means[code] = [st.mean(c) for c in cols]
        print("%-8s %-9s %-28s %-22s %-22s" % (tors, code, ", ".join("%.1f" % v for v in cols[0]) + " (%.1f)" % means[code][0],
                                                "%.1f" % means[code][1], "%.2f" % means[code][2]))
    t, l = means["terra"], means["liggghts"]
    print("%-8s %-9s pull %+.1f N (%.0f %% of LIGGGHTS'), torque %+.1f %%, sinkage %+.2f mm" % (
        tors, "terra-LIG", t[0] - l[0], 100 * abs(t[0] - l[0]) / abs(l[0]), 100 * (t[1] - l[1]) / l[1], t[2] - l[2]))
tr, lr = load("terra_repose.json"), load("liggghts_repose.json")
print("coarse heap, seed 1: terra silhouette %.2f deg (surface fit %.2f), LIGGGHTS silhouette %.2f +- %.2f deg" % (
    tr["silhouette_angle_mean_deg"], tr["angle_mean_deg"], lr["silhouette_angle_mean_deg"], lr["silhouette_angle_sd_deg"]))
PY
