#!/usr/bin/env bash
# The cross-code check of README.md here: the smoke-scale soil bin run by terra and, from the same
# settled bed, by LIGGGHTS 3.8 on RANKS MPI ranks (exported by terra dem export), at 0 and 30 % slip,
# with the seed's sand-sand rolling friction (0.283) and with none (--sand-rolling-friction 0: the
# run that isolates the rolling law, the one place where the two codes' contact laws differ).
#   bash validation/dem/liggghts/crosscheck.sh OUT [TERRA]      (RANKS=2 by default; nice -n 19 inside)
set -euo pipefail
out=${1:?usage: crosscheck.sh OUT [TERRA]}
terra=${2:-build/terra}
ranks=${RANKS:-2}
mkdir -p "$out"
for mur in seed 0; do
  extra=()
  [ "$mur" = seed ] || extra=(--sand-rolling-friction "$mur")
  for slip in 0 0.3; do
    tag=mur_${mur}_slip_${slip}
    nice -n 19 "$terra" dem bin --tire slick --slip "$slip" --scale smoke "${extra[@]}" --out "$out/terra_$tag" \
      --work "$out/beds_$mur" --json --no-plot >"$out/terra_$tag.json"
    nice -n 19 "$terra" dem export --engine liggghts --experiment bin --tire slick --slip "$slip" --scale smoke "${extra[@]}" \
      --out "$out/liggghts_$tag" --work "$out/beds_$mur"
    nice -n 19 "$out/liggghts_$tag/run.sh" "$ranks" >"$out/liggghts_$tag/run.out" 2>&1
    "$terra" dem import --engine liggghts "$out/liggghts_$tag" --json >"$out/liggghts_$tag.json"
  done
done
python3 - "$out" <<'PY'
import json, sys, os
out = sys.argv[1]
print("%-5s %-5s %22s %22s %22s %22s" % ("mu_r", "slip", "pull N (terra / LIG)", "torque N m", "sinkage mm", "touch sinkage mm"))
for mur in ("seed", "0"):
    for slip in ("0", "0.3"):
        tag = "mur_%s_slip_%s" % (mur, slip)
        t = json.load(open(os.path.join(out, "terra_%s.json" % tag)))
        l = json.load(open(os.path.join(out, "liggghts_%s.json" % tag)))
        print("%-5s %-5s %10.1f / %-10.1f %10.1f / %-10.1f %10.1f / %-10.1f %10.1f / %-10.1f" % (
            "0.283" if mur == "seed" else mur, slip, t["drawbar_pull_N"], l["drawbar_pull_N"], t["torque_Nm"], l["torque_Nm"],
            1e3 * t["sinkage_m"], 1e3 * l["sinkage_m"], 1e3 * t["sinkage_touch_m"], 1e3 * l["sinkage_touch_m"]))
PY
