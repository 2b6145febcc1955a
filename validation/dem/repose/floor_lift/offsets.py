#!/usr/bin/env python3
"""How terra's full-size angles depart from the seed's over Table 2's six levels and the calibrated
point, on each floor (issue 15): the offset terra − seed per point, its mean and sd over the seven
points, and the line terra = a + b · seed fitted by least squares. A slope b near 1 with a small
scatter means the offset does not depend on the sand's parameters (it comes from the test's set-up
or its reading); a slope away from 1 means the floor changes how the angle follows the sand.

usage: offsets.py [DIR]      (DIR: this folder; prints a Markdown table and writes DIR/offsets.png with matplotlib)
"""
import json
import os
import statistics
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from analysis import SEED, against_seed, save_png  # noqa: E402

d = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
settled = os.path.join(d, "..", "settled")
FILES = {"steel": lambda p: ([os.path.join(settled, "calibrated.json")] if p == "calibrated" else
                             [os.path.join(settled, "level%s.json" % p), os.path.join(d, "steel_level%s_seed2.json" % p)]),
         "sand-friction": lambda p: ([os.path.join(d, "floor_sand.json")] if p == "calibrated" else
                                     [os.path.join(d, "floor_sand_level%s.json" % p),
                                      os.path.join(d, "floor_sand_level%s_seed2.json" % p)]),
         # --floor sand (session 16): each run's floor has that run's own e, mu_s, mu_r
         "same sand": lambda p: [os.path.join(d, "own_sand", "level%s.json" % p)]}


def angles(paths, key):
    out = []
    for path in paths:
        with open(path) as f:
            out += [r[key] for r in json.load(f)["runs"]]
    return out


points = {}
print("| floor | measure | " + " | ".join(SEED) + " | mean ± sd of the offset | rms | terra = a + b · seed |")
print("|---" * (len(SEED) + 5) + "|")
for floor, files in FILES.items():
    for key, label in (("angle_deg", "surface fit"), ("silhouette_angle_deg", "silhouette")):
        terra = [statistics.mean(angles(files(p), key)) for p in SEED]
        seed = list(SEED.values())
        c = against_seed(terra, seed)
        a, b = c["a"], c["b"]
        points[(floor, label)] = (seed, terra, a, b)
        rms = (sum(o * o for o in c["offsets"]) / len(c["offsets"])) ** 0.5
        print("| %s | %s | %s | %+.2f ± %.2f | %.2f | a %+.2f, b %.3f (residual sd %.2f) |" % (
            floor, label, " | ".join("%+.2f" % o for o in c["offsets"]), c["mean"], c["sd"], rms, a, b, c["residual_sd"]))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

fig, ax = plt.subplots(figsize=(6.4, 6))
for (floor, label), (seed, terra, a, b) in points.items():
    if label != "surface fit":
        continue
    colour = {"steel": "tab:grey", "sand-friction": "tab:brown", "same sand": "tab:green"}[floor]
    ax.plot(seed, terra, "o", color=colour, label="%s floor: terra = %+.2f + %.3f seed" % (floor, a, b))
    ax.plot([5, 37], [a + b * 5, a + b * 37], "-", color=colour, lw=1)
    ax.plot([seed[-1]], [terra[-1]], "*", ms=14, color=colour)
ax.plot([5, 37], [5, 37], "k--", lw=1, label="terra = seed")
ax.fill_between([5, 37], [2, 34], [8, 40], color="k", alpha=0.07, label="± 3 deg (Table 2 acceptance)")
ax.set_xlabel("seed's angle (EDEM, Table 2 and the calibrated point) [deg]")
ax.set_ylabel("terra, full size, surface fit (mean of the seeds) [deg]")
ax.set_title("Repose at full size: Table 2's levels and the calibrated point (star)", fontsize=10)
ax.grid(alpha=0.3)
ax.legend(fontsize=8)
save_png(fig, os.path.join(d, "offsets.png"))
