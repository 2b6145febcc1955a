#!/usr/bin/env python3
"""Other readings of the same full-size heaps (issue 15): the angle of Table 2's six levels and the
calibrated point (steel floor, seed 1) read off the heap's ring profile (`profile_r_m`,
`profile_z_m`: the azimuthal mean of the free surface in rings one diameter wide) in several ways,
each compared with the seed's angles by the offset terra − seed and the line terra = a + b · seed.

Readings: the line fitted to the profile over a window [lo, hi] × the foot radius (terra's own
fit uses the surface cells over [0.3, 0.85]); the chord between the heights 0.75 H and 0.25 H of
the profile (H its highest ring); the cone atan(H / foot radius).

usage: readings.py [DIR]      (DIR: this folder, profile_<point>.json; prints a Markdown table and
                               writes DIR/readings.png with matplotlib)
"""
import json
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from analysis import SEED, against_seed, save_png, slope  # noqa: E402

d = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))


def window(lo, hi):
    def read(run):
        r, z, foot = run["profile_r_m"], run["profile_z_m"], run["heap_radius_m"]
        pts = [(x, y) for x, y in zip(r, z) if lo * foot <= x <= hi * foot]
        return math.degrees(math.atan(-slope([p[0] for p in pts], [p[1] for p in pts])))
    return read


def chord(run):
    r, z = run["profile_r_m"], run["profile_z_m"]
    k = z.index(max(z))
    h = z[k]

    def at(level):  # radius where the profile falls through level, past the peak (linear between rings)
        for i in range(k, len(z) - 1):
            if z[i] >= level > z[i + 1]:
                return r[i] + (r[i + 1] - r[i]) * (z[i] - level) / (z[i] - z[i + 1])
        return float("nan")
    return math.degrees(math.atan(0.5 * h / (at(0.25 * h) - at(0.75 * h))))


def cone(run):
    return math.degrees(math.atan(max(run["profile_z_m"]) / run["heap_radius_m"]))


READINGS = [("terra's fit (surface cells, 0.3-0.85 foot)", lambda run: run["angle_deg"]),
            ("profile line, 0.3-0.85 foot", window(0.3, 0.85)),
            ("profile line, 0.1-0.5 foot", window(0.1, 0.5)),
            ("profile line, 0.2-0.6 foot", window(0.2, 0.6)),
            ("profile line, 0.5-0.9 foot", window(0.5, 0.9)),
            ("chord 0.75 H to 0.25 H", chord),
            ("cone atan(H / foot)", cone)]

runs = {}
for p in SEED:
    with open(os.path.join(d, "profile_%s.json" % p)) as f:
        runs[p] = json.load(f)["runs"][0]

print("| reading | " + " | ".join(SEED) + " | offset mean ± sd | terra = a + b · seed |")
print("|---" * (len(SEED) + 3) + "|")
table = {}
seed = list(SEED.values())
for name, read in READINGS:
    terra = [read(runs[p]) for p in SEED]
    c = against_seed(terra, seed)
    table[name] = terra
    print("| %s | %s | %+.2f ± %.2f | a %+.2f, b %.3f (residual sd %.2f) |" % (
        name, " | ".join("%.2f" % t for t in terra), c["mean"], c["sd"], c["a"], c["b"], c["residual_sd"]))
print("| seed (EDEM) | %s | | |" % " | ".join("%.2f" % s for s in seed))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(13, 5.2))
for p, colour in zip(SEED, plt.cm.viridis([i / (len(SEED) - 1) for i in range(len(SEED))])):
    run = runs[p]
    ax1.plot([1e3 * x for x in run["profile_r_m"]], [1e3 * y for y in run["profile_z_m"]], "-", color=colour,
             label="%s (seed %.1f deg, fit %.1f)" % (p, SEED[p], run["angle_deg"]))
ax1.set_xlim(0, 130)
ax1.set_xlabel("r [mm]")
ax1.set_ylabel("ring mean of the surface [mm]")
ax1.set_title("Heap profiles, steel floor, seed 1 (level: seed's angle, terra's fit)", fontsize=10)
ax1.grid(alpha=0.3)
ax1.legend(fontsize=7)
for name, terra in table.items():
    ax2.plot(seed, terra, "o-" if name.startswith("terra") else ".--", label=name, lw=1)
ax2.plot([5, 37], [5, 37], "k-", lw=1.5, label="terra = seed")
ax2.set_xlabel("seed's angle [deg]")
ax2.set_ylabel("terra's reading [deg]")
ax2.set_title("Readings of the same heaps against the seed's angles", fontsize=10)
ax2.grid(alpha=0.3)
ax2.legend(fontsize=7)
save_png(fig, os.path.join(d, "readings.png"))
