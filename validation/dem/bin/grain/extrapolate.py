#!/usr/bin/env python3
"""Grain-size study of the soil bin (validation/dem/bin §8): pull, torque and sinkage at 30 % slip
against the grain radius R, fitted by a line in R and extrapolated to the seed's R = 2 mm.

Inputs (the sweep stores' points.csv, one row per bed):
  R 6 mm:   ../calibrated/{slick,treaded}/points_30.csv (bed 1) and ../calibrated/beds23/{tire}/points.csv
            (beds 2, 3: only for the bed-to-bed spread)
  R < 6 mm: {tire}_R{R}mm_points.csv in this folder (bed 1), whatever sizes are present; where a
            longer bin's point {tire}_R{R}mm_bin{L}_points.csv is present and steady it is taken
            instead (the 1.5 m bin's window is too short at some sizes to pass the steady test).

Each size's value carries sigma^2 = SE^2 + s_bed^2: SE the standard error of the steady window's mean
(sd / sqrt(samples); the samples are correlated, so this is a lower bound) and s_bed the sample sd over
the three R 6 mm beds (the draw of one bed, taken as the same at every size). The line is fitted by
weighted least squares; with three or more sizes its covariance is scaled by chi^2/dof when that is
above 1, so a curved trend widens the band instead of hiding. The value at R 2 mm is printed with
its standard error, and beside it, with three sizes, the parabola through them (the curvature's
share of the uncertainty).

usage: extrapolate.py [OUT.png]        (/usr/bin/python3 with numpy and matplotlib)
"""
import csv
import glob
import math
import os
import re
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SEED = {"slick": {"drawbar_pull_N": (73, 15), "sinkage_touch_mm": (18, 4)},
        "treaded": {"drawbar_pull_N": (116, 25), "sinkage_touch_mm": (21, 4)}}
QUANTITIES = (("drawbar_pull_N", "drawbar pull [N]", 1.0, "drawbar_pull_sd_N"),
              ("torque_Nm", "torque [N m]", 1.0, "torque_sd_Nm"),
              ("sinkage_touch_mm", "sinkage, touch reference [mm]", 1e3, "sinkage_sd_m"),
              ("sinkage_mm", "sinkage, below the mean surface [mm]", 1e3, "sinkage_sd_m"))
R_SEED = 2.0  # mm


def rows(path):
    with open(path) as f:
        lines = [line for line in f if not line.startswith("#")]
    return list(csv.DictReader(lines))


def value(row, key, scale):
    src = {"sinkage_touch_mm": "sinkage_touch_m", "sinkage_mm": "sinkage_m"}.get(key, key)
    return scale * float(row[src])


def study(tire):
    """{R_mm: row} for bed 1 at each size, and the R 6 mm beds' rows."""
    sizes = {6.0: rows(os.path.join(HERE, "..", "calibrated", tire, "points_30.csv"))[0]}
    for path in glob.glob(os.path.join(HERE, "%s_R*mm_points.csv" % tire)):
        radius = float(re.search(r"_R([0-9.]+)mm_points", path).group(1))
        sizes[radius] = rows(path)[0]
    for path in sorted(glob.glob(os.path.join(HERE, "%s_R*mm_bin*_points.csv" % tire))):
        radius = float(re.search(r"_R([0-9.]+)mm_bin", path).group(1))
        row = rows(path)[0]
        if row.get("steady", "").strip().lower() in ("true", "1", "yes"):
            sizes[radius] = row
    beds = [sizes[6.0]] + rows(os.path.join(HERE, "..", "calibrated", "beds23", tire, "points.csv"))
    return dict(sorted(sizes.items(), reverse=True)), beds


def fit_line(r, y, s):
    """Weighted line y = a + b R; returns (a, b, cov, chi2, dof)."""
    w = 1.0 / np.asarray(s) ** 2
    A = np.vstack([np.ones_like(r), r]).T
    cov = np.linalg.inv(A.T @ (A * w[:, None]))
    a, b = cov @ (A.T @ (w * y))
    chi2 = float(np.sum(w * (y - a - b * r) ** 2))
    dof = len(r) - 2
    if dof > 0 and chi2 / dof > 1.0:
        cov = cov * chi2 / dof
    return a, b, cov, chi2, dof


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "grain_size.png")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    print("| tire | quantity | " + " | ".join("R %g" % r for r in (6, 4.5, 3.5)) +
          " | line at R 2 (± SE) | parabola at R 2 | chi2/dof | seed |")
    print("|---" * 9 + "|")
    for tire, colour in (("slick", "tab:blue"), ("treaded", "tab:red")):
        sizes, beds = study(tire)
        r = np.array(list(sizes))
        for ax, (key, label, scale, sd_key) in zip(axes.flat, QUANTITIES):
            y = np.array([value(row, key, scale) for row in sizes.values()])
            se = np.array([scale * float(row[sd_key]) / math.sqrt(float(row["steady_samples"]))
                           for row in sizes.values()])
            bed = [value(row, key, scale) for row in beds]
            s_bed = float(np.std(bed, ddof=1)) if len(bed) > 1 else 0.0
            sigma = np.sqrt(se ** 2 + s_bed ** 2)
            steady = [row["steady"] in ("1", "true") for row in sizes.values()]
            a, b, cov, chi2, dof = fit_line(r, y, sigma)
            at2 = a + b * R_SEED
            se2 = math.sqrt(cov[0, 0] + 2 * R_SEED * cov[0, 1] + R_SEED ** 2 * cov[1, 1])
            parab = float(np.polyval(np.polyfit(r, y, 2), R_SEED)) if len(r) >= 3 else float("nan")
            seed = SEED[tire].get(key)
            cells = {rr: "%.1f%s" % (yy, "" if st else "*") for rr, yy, st in zip(r, y, steady)}
            print("| %s | %s | %s | %.1f ± %.1f | %s | %s | %s |" % (
                tire, label, " | ".join(cells.get(rr, "") for rr in (6.0, 4.5, 3.5)), at2, se2,
                "%.1f" % parab if math.isfinite(parab) else "", "%.2f" % (chi2 / dof) if dof > 0 else "",
                "%g ± %g" % seed if seed else ""))
            for rr, yy, ss, st in zip(r, y, sigma, steady):
                ax.errorbar([rr], [yy], yerr=[ss], fmt="o" if st else "s", mfc=colour if st else "white",
                            color=colour, capsize=3)
            grid = np.linspace(R_SEED, max(r), 50)
            ax.plot(grid, a + b * grid, "-", color=colour, label="%s: line, %.1f ± %.1f at R 2" % (tire, at2, se2))
            band = np.sqrt(cov[0, 0] + 2 * grid * cov[0, 1] + grid ** 2 * cov[1, 1])
            ax.fill_between(grid, a + b * grid - band, a + b * grid + band, color=colour, alpha=0.15)
            if seed:
                ax.errorbar([R_SEED - 0.08 if tire == "slick" else R_SEED + 0.08], [seed[0]], yerr=[seed[1]],
                            fmt="*", ms=12, color=colour, capsize=4, label="seed, %s (R 2 mm, EDEM)" % tire)
            ax.set_xlabel("grain radius R [mm]")
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    fig.suptitle("Soil bin at 30 % slip against grain size (filled: steady; open: not steady by the drift test)")
    fig.tight_layout()
    fig.savefig(out + ".tmp.png", dpi=110)
    os.replace(out + ".tmp.png", out)
    print("wrote", out)


if __name__ == "__main__":
    main()
