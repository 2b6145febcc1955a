#!/usr/bin/env bash
# Regenerates validation/dem/repose: the full-size seed test (R = 2 mm, 50 mm cylinder filled to
# 150 mm, lifted at 0.5 m/s; seed 3.3.1) at the seed's Table 2 levels 1-6 and at its calibrated
# point (0.638, 1.89, 0.283), with `terra dem repose`, then table.md from the JSON files.
# On the steel floor (the full-size default before session 16; now a floor of the same sand).
# usage: run.sh [TERRA_BINARY] [SEEDS_CALIBRATED] [SEEDS_PER_LEVEL] [THREADS]
# One full-size run takes ~3 CPU minutes (5100 spheres, ~290 000 steps).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
terra="${1:-$here/../../../build/terra}"
seeds_cal="${2:-2}"
seeds_lvl="${3:-1}"
threads="${4:-1}"
cd "$here"
"$terra" dem repose --floor steel --restitution 0.638 --static-friction 1.89 --rolling-friction 0.283 --seeds "$seeds_cal" \
  --threads "$threads" --json --plot calibrated.png --progress > calibrated.json.tmp && mv calibrated.json.tmp calibrated.json
# Table 2 (steepest ascent) levels: No. A (e) B (mu_s) C (mu_r) seed angle
while read -r no a b c seed_angle; do
  "$terra" dem repose --floor steel --restitution "$a" --static-friction "$b" --rolling-friction "$c" --seeds "$seeds_lvl" \
    --threads "$threads" --json --no-plot --progress > "level$no.json.tmp" && mv "level$no.json.tmp" "level$no.json"
done <<'LEVELS'
2 0.27 0.852 0.1 12.05
4 0.51 1.676 0.2 23.17
6 0.75 2.5 0.3 34.1
1 0.15 0.44 0.05 9.41
3 0.39 1.264 0.15 17.45
5 0.63 2.088 0.25 29.85
LEVELS
/usr/bin/python3 - <<'PY'
import json, os
rows = [("1", 0.15, 0.44, 0.05, 9.41), ("2", 0.27, 0.852, 0.1, 12.05), ("3", 0.39, 1.264, 0.15, 17.45),
        ("4", 0.51, 1.676, 0.2, 23.17), ("5", 0.63, 2.088, 0.25, 29.85), ("6", 0.75, 2.5, 0.3, 34.1),
        ("calibrated", 0.638, 1.89, 0.283, 31.95)]
out = ["| level | A (e) | B (mu_s) | C (mu_r) | seed angle [deg] | ours mean +- sd [deg] | runs | fit r2 | fill [mm] |",
       "|---|---|---|---|---|---|---|---|---|"]
for name, a, b, c, seed in rows:
    path = "calibrated.json" if name == "calibrated" else "level%s.json" % name
    if not os.path.exists(path) or os.path.getsize(path) == 0:
        out.append("| %s | %g | %g | %g | %.2f | not run | 0 | | |" % (name, a, b, c, seed))
        continue
    d = json.load(open(path))
    sd = d["angle_sd_deg"]
    ours = "%.2f +- %.2f" % (d["angle_mean_deg"], sd) if sd is not None else "%.2f" % d["angle_mean_deg"]
    r2 = sum(r["fit_r2"] for r in d["runs"]) / len(d["runs"])
    fill = sum(r["fill_height_m"] for r in d["runs"]) / len(d["runs"]) * 1e3
    out.append("| %s | %g | %g | %g | %.2f | %s | %d | %.2f | %.0f |" % (name, a, b, c, seed, ours, d["seeds"], r2, fill))
open("table.md", "w").write("\n".join(out) + "\n")
print("\n".join(out))
PY
