#!/usr/bin/env python3
"""The two unknowns of the soil bin, calibrated at the default scale (issue 15; README "DEM soil bin").

usage: calibrate.py TERRA WORK [--stage friction|all] [--scale default|smoke]
(--scale smoke: the same procedure on the CI's coarse bin, seconds a point: a check of the
procedure itself, not of the seed's numbers.)

1. The sand-rubber static friction mu, on the slick tire at 30 % slip, W 1000 N, bed seed 1, to the
   seed's drawbar pull of 73 N (acceptance 73 +- 15 N): the bracket mu = 0.20 and 0.25 (two points
   side by side), then secant steps on DP(mu) from the two points nearest 73 N, mu rounded to
   0.005 (finer is below the point's noise), until |DP - 73| <= 15 N or 4 points have run.
2. With mu fixed, the tread, chosen from a family stated before any tread ran: transverse grooves
   16.5 mm wide at the surface, walls drafted 10 deg, (count x depth) in
       T60x8 (the earlier default), T30x8, T60x4, T30x4,
   and a passenger pattern P4x66: 4 circumferential grooves 10 mm wide, 8 mm deep, and 66 lateral
   grooves (pitch 30 mm) 6 mm wide, 8 mm deep, as a 205/55 R16 summer tire has,
   by the treaded tire's pull at 30 % alone (seed 116 N; acceptance 116 +- 25 N and
   treaded/slick >= 1.3). Rule: the chosen tread is the candidate whose pull is nearest 116 N among
   those with treaded/slick >= 1.3 (none: the one with the largest ratio). T60x8, T30x4 (the
   transverse family's ends) and P4x66 run first; when none meets 116 +- 25 N, T30x8 and T60x4
   (between the ends) run too. Sinkage and torque are predictions and play no part.

Every point is a `terra dem sweep --slips 0.3` with its own point store in WORK/<name>/ (a rerun
reads it back: nothing finished runs again); WORK/beds holds the settled bed. Writes
WORK/calibration.csv (every point) and prints the choice.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

ap = argparse.ArgumentParser()
ap.add_argument("terra")
ap.add_argument("work")
ap.add_argument("--stage", choices=("friction", "all"), default="all")
ap.add_argument("--scale", choices=("default", "smoke"), default="default")
args = ap.parse_args()
TERRA = os.path.abspath(args.terra)
WORK = os.path.abspath(args.work)
STAGE, SCALE = args.stage, args.scale
TARGET_SLICK, TOL_SLICK = 73.0, 15.0
TARGET_TREAD, TOL_TREAD, RATIO = 116.0, 25.0, 1.3
# name: terra dem tire options
FAMILY = {n: ["--grooves", str(c), "--groove-depth", str(d), "--groove-width", "0.0165", "--circ-grooves", "0"]
          for n, c, d in (("T60x8", 60, 0.008), ("T30x8", 30, 0.008), ("T60x4", 60, 0.004), ("T30x4", 30, 0.004))}
FAMILY["P4x66"] = ["--grooves", "66", "--groove-width", "0.006", "--groove-depth", "0.008", "--circ-grooves", "4",
                   "--circ-groove-width", "0.010", "--circ-groove-depth", "0.008"]
rows = []


def point(name, tire, mu):
    out = os.path.join(WORK, name)
    cmd = [TERRA, "dem", "sweep", "--scale", SCALE, "--tire", tire, "--slips", "0.3", "--rubber-friction", "%g" % mu,
           "--out", out, "--work", os.path.join(WORK, "beds"), "--threads", "1", "--json"]
    r = subprocess.run(["nice", "-n", "19", *cmd], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("%s failed: %s" % (" ".join(cmd), r.stderr[-2000:]))
    p = json.loads(r.stdout)["points"][0]
    row = {"name": name, "tire": os.path.basename(tire), "rubber_friction": mu, "drawbar_pull_N": p["drawbar_pull_N"],
           "torque_Nm": p["torque_Nm"], "sinkage_m": p["sinkage_m"], "sinkage_touch_m": p["sinkage_touch_m"],
           "vertical_force_N": p["vertical_force_N"], "steady": p["steady"], "command": " ".join(cmd[1:])}
    rows.append(row)
    print("%-14s mu %.3f: DP %.1f N, T %.1f N m, z %.1f mm (touch %.1f mm), steady %s" % (
        name, mu, row["drawbar_pull_N"], row["torque_Nm"], 1e3 * row["sinkage_m"], 1e3 * row["sinkage_touch_m"],
        row["steady"]), flush=True)
    return row


def slick(mu):
    return point("slick_mu%.3f" % mu, "slick", mu)


def calibrate_friction():
    with ThreadPoolExecutor(2) as ex:
        pts = list(ex.map(slick, (0.20, 0.25)))
    while min(abs(p["drawbar_pull_N"] - TARGET_SLICK) for p in pts) > TOL_SLICK and len(pts) < 4:
        a, b = sorted(pts, key=lambda p: abs(p["drawbar_pull_N"] - TARGET_SLICK))[:2]
        slope = (b["drawbar_pull_N"] - a["drawbar_pull_N"]) / (b["rubber_friction"] - a["rubber_friction"])
        mu = a["rubber_friction"] + (TARGET_SLICK - a["drawbar_pull_N"]) / slope if slope > 0 else a["rubber_friction"] - 0.05
        mu = max(0.005, round(mu / 0.005) * 0.005)
        if any(abs(mu - p["rubber_friction"]) < 1e-9 for p in pts):
            break
        pts.append(slick(mu))
    best = min(pts, key=lambda p: abs(p["drawbar_pull_N"] - TARGET_SLICK))
    print("calibrated sand-rubber friction %.3f: slick DP %.1f N (seed 73 +- 15 N)" % (best["rubber_friction"],
                                                                                    best["drawbar_pull_N"]))
    return best


def tread(name, mu):
    stl = os.path.join(WORK, name + ".stl")
    subprocess.run([TERRA, "dem", "tire", "--tread", "treaded", *FAMILY[name], "--out", stl], check=True, capture_output=True)
    return point("%s_mu%.3f" % (name, mu), stl, mu)


def choose_tread(best):
    mu, dp_slick = best["rubber_friction"], best["drawbar_pull_N"]
    first = ("T60x8", "T30x4", "P4x66")
    with ThreadPoolExecutor(2) as ex:
        done = dict(zip(first, ex.map(lambda n: tread(n, mu), first)))

    def pick():
        ok = {n: r for n, r in done.items() if r["drawbar_pull_N"] >= RATIO * dp_slick}
        if not ok:
            return max(done, key=lambda n: done[n]["drawbar_pull_N"])
        return min(ok, key=lambda n: abs(ok[n]["drawbar_pull_N"] - TARGET_TREAD))

    if abs(done[pick()]["drawbar_pull_N"] - TARGET_TREAD) > TOL_TREAD:
        with ThreadPoolExecutor(2) as ex:
            done.update(zip(("T30x8", "T60x4"), ex.map(lambda n: tread(n, mu), ("T30x8", "T60x4"))))
    n = pick()
    print("chosen tread %s: DP %.1f N (seed 116 +- 25 N), treaded/slick %.2f (>= 1.3)" % (
        n, done[n]["drawbar_pull_N"], done[n]["drawbar_pull_N"] / dp_slick))


os.makedirs(WORK, exist_ok=True)
best = calibrate_friction()
if STAGE == "all":
    choose_tread(best)
with open(os.path.join(WORK, "calibration.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)
