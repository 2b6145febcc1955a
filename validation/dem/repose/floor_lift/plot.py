#!/usr/bin/env python3
"""The full-size repose test against the two settings the seed leaves open (issue 15): the angle at
the calibrated point against the cylinder's lift speed (steel floor), and Table 2's six levels on the
steel floor (../settled/) and on a floor with the calibrated sand's friction (here), beside the
seed's angles and the acceptance bands (± 2 deg at the calibrated point, ± 3 deg at the levels).

usage: plot.py [DIR]      (DIR: this folder; writes DIR/floor_lift.png)
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

d = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
settled = os.path.join(d, "..", "settled")
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from analysis import SEED  # noqa: E402

SEED_LEVELS = {int(k): v for k, v in SEED.items() if k != "calibrated"}
SEED_CAL = SEED["calibrated"]


def load(path):
    with open(path) as f:
        return json.load(f)


def runs(j, key):
    return [r[key] for r in j["runs"]]


fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.8))

# Left: angle against lift speed at the calibrated point, steel floor.
speeds, fits, sils = [], [], []
for name, v in (("lift0.05", 0.05), ("lift0.1", 0.1), ("lift0.25", 0.25), ("lift1.0", 1.0)):
    p = os.path.join(d, name + ".json")
    if os.path.exists(p):
        j = load(p)
        speeds.append(v)
        fits.append(runs(j, "angle_deg"))
        sils.append(runs(j, "silhouette_angle_deg"))
j = load(os.path.join(settled, "calibrated.json"))
speeds.append(0.5)
fits.append(runs(j, "angle_deg"))
sils.append(runs(j, "silhouette_angle_deg"))
order = sorted(range(len(speeds)), key=lambda k: speeds[k])
for k in order:
    ax1.plot([speeds[k]] * len(fits[k]), fits[k], "o", color="C0", alpha=0.5)
    ax1.plot([speeds[k]] * len(sils[k]), sils[k], "s", color="C1", alpha=0.5)
mean = lambda xs: sum(xs) / len(xs)  # noqa: E731
ax1.plot([speeds[k] for k in order], [mean(fits[k]) for k in order], "-", color="C0", label="surface fit (mean)")
ax1.plot([speeds[k] for k in order], [mean(sils[k]) for k in order], "--", color="C1", label="side silhouette (mean)")
p = os.path.join(d, "floor_sand.json")
if os.path.exists(p):
    j = load(p)
    ax1.plot([0.5] * len(j["runs"]), runs(j, "angle_deg"), "^", color="C2", label="floor with the sand's friction (fit)")
ax1.axhspan(SEED_CAL - 2, SEED_CAL + 2, color="0.85", label="seed 31.95 +- 2 deg (EDEM, 0.5 m/s)")
ax1.axvline(0.5, color="0.5", lw=0.8)
ax1.set_xscale("log")
ax1.set_xlabel("lift speed [m/s]")
ax1.set_ylabel("angle of repose [deg]")
ax1.set_title("calibrated point (0.638, 1.89, 0.283), full size, steel floor")
ax1.legend(fontsize=8)

# Right: Table 2's levels, steel floor and the sand-friction floor.
lv = sorted(SEED_LEVELS)
ax2.errorbar(lv, [SEED_LEVELS[k] for k in lv], yerr=[3] * len(lv), fmt="k_", capsize=4, label="seed +- 3 deg")
steel = lambda k: [os.path.join(settled, "level%d.json" % k), os.path.join(d, "steel_level%d_seed2.json" % k)]  # noqa: E731
sand = lambda k: [os.path.join(d, "floor_sand_level%d.json" % k), os.path.join(d, "floor_sand_level%d_seed2.json" % k)]  # noqa: E731
for paths, colour, label in ((steel, "C0", "steel floor"), (sand, "C2", "floor with the sand's friction")):
    xs, ys = [], []
    for k in lv:
        angles = [a for p in paths(k) if os.path.exists(p) for a in load(p)["angles_deg"]]
        if angles:
            ax2.plot([k] * len(angles), angles, "o", color=colour, alpha=0.4, ms=4)
            xs.append(k)
            ys.append(mean(angles))
    ax2.plot(xs, ys, "o-", color=colour, label=label + " (mean over seeds)")
ax2.set_xlabel("Table 2 level")
ax2.set_ylabel("angle of repose, surface fit [deg]")
ax2.set_title("steepest-ascent levels, full size, 0.5 m/s")
ax2.legend(fontsize=8)
fig.tight_layout()
out = os.path.join(d, "floor_lift.png")
fig.savefig(out + ".tmp.png", dpi=110)
os.replace(out + ".tmp.png", out)
print("wrote", out)
