#!/usr/bin/env python3
"""The calibrated sweeps beside the seed (issue 15): drawbar pull, sinkage (touch reference) and
torque against slip for both tires, with the seed's 30 % figures (Fig. 19 and §6: 73 / 116 N,
18 / 21 mm) and their acceptance bands, and the sweeps made before issue 15 (default/) for
contrast. Points that fail the steady test are drawn hollow.

usage: plot_calibrated.py DIR     (DIR holds slick/sweep.csv and treaded/sweep.csv; writes DIR/calibrated.png)
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

d = sys.argv[1]
here = os.path.dirname(os.path.abspath(__file__))


def load(path):
    rows = list(csv.DictReader(open(path)))
    col = lambda k: [float(r[k]) for r in rows]  # noqa: E731
    out = {k: col(k) for k in ("slip", "drawbar_pull_N", "drawbar_pull_N_sd", "torque_Nm", "torque_Nm_sd")}
    if "sinkage_touch_m" in rows[0]:
        out["z"] = [1e3 * v for v in col("sinkage_touch_m")]
        out["z_sd"] = [1e3 * v for v in col("sinkage_touch_m_sd")]
        out["steady"] = [r["steady"] in ("1", "true") for r in rows]
    else:  # before issue 15: the mean-surface reference only
        out["z"] = [1e3 * v for v in col("sinkage_m")]
        out["z_sd"] = [1e3 * v for v in col("sinkage_m_sd")]
        out["steady"] = [True] * len(rows)
    return out


seed = {"slick": (73.0, 15.0, 18.0), "treaded": (116.0, 25.0, 21.0)}
colour = {"slick": "tab:blue", "treaded": "tab:red"}
fig, ax = plt.subplots(1, 3, figsize=(15, 4.6))
for t in ("slick", "treaded"):
    s = load(os.path.join(d, t, "sweep.csv"))
    c = colour[t]
    old = os.path.join(here, "default", t, "sweep.csv")
    for k, (key, sd) in enumerate((("drawbar_pull_N", "drawbar_pull_N_sd"), ("z", "z_sd"), ("torque_Nm", "torque_Nm_sd"))):
        ax[k].errorbar(s["slip"], s[key], yerr=s[sd], color=c, capsize=3, lw=1.5, label="terra DEM, %s (μ 0.20)" % t)
        for x, y, ok in zip(s["slip"], s[key], s["steady"]):
            ax[k].plot([x], [y], "o", color=c, mfc=c if ok else "white", ms=6)
        if os.path.exists(old):
            o = load(old)
            ax[k].plot(o["slip"], o[key], "--", color=c, alpha=0.45, lw=1,
                       label="before issue 15, %s (μ 0.5, instant start%s)" % (t, ", mean-surface z" if k == 1 else ""))
    dp, tol, z = seed[t]
    ax[0].errorbar([0.3], [dp], yerr=[tol], fmt="s", color=c, mfc="white", ms=8, capsize=5,
                   label="seed, %s (EDEM, Fig. 19)" % t)
    ax[1].errorbar([0.3], [z], yerr=[4.0], fmt="s", color=c, mfc="white", ms=8, capsize=5, label="seed, %s" % t)
ax[0].set_ylabel("drawbar pull [N]")
ax[1].set_ylabel("sinkage below the touch height [mm]")
ax[2].set_ylabel("drive torque [N m]")
for a in ax:
    a.set_xlabel("slip")
    a.axhline(0.0, color="0.7", lw=0.8)
    a.grid(alpha=0.3)
ax[0].legend(fontsize=7, loc="upper left")
ax[1].legend(fontsize=7, loc="upper left")
fig.suptitle("205/55 R16 on the seed's sand, W 1000 N, 5 m/s, default scale (R 6 mm), bed 1: "
             "mean ± sd over the steady window; hollow: not steady")
fig.tight_layout()
tmp = os.path.join(d, "calibrated.png.tmp.png")
fig.savefig(tmp, dpi=110)
os.replace(tmp, os.path.join(d, "calibrated.png"))
print("wrote", os.path.join(d, "calibrated.png"))
