#!/usr/bin/env python3
"""`terra compare`: DEM sweeps (sweep.csv as terra dem sweep writes it) beside the analytic model. The
model columns must equal `terra solve` at the same slip and load for each tire (slick, and treaded
through its tread); the DEM columns are the file's; the PNG and CSV are written; malformed sweep
files and options exit 2 naming the file, the line or option, and the rule.

usage: test_compare.py TERRA_BINARY MODELS_DIR      (Python standard library only)
"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import check, finish  # noqa: E402

TERRA, MODELS = sys.argv[1], sys.argv[2]


tmp = tempfile.mkdtemp(prefix="terra_compare_")
header = "slip,seeds,drawbar_pull_N,drawbar_pull_N_sd,vertical_force_N,vertical_force_N_sd,torque_Nm,torque_Nm_sd,sinkage_m,sinkage_m_sd\n"
sweeps = {}
for name, dp in (("slick", (-40.0, 60.0, 80.0)), ("treaded", (-30.0, 90.0, 120.0))):
    path = os.path.join(tmp, name + ".csv")
    with open(path, "w") as f:
        f.write(header)
        for slip, d in zip((0.0, 0.2, 0.4), dp):
            f.write("%g,2,%g,5,1000,20,%g,3,0.018,0.001\n" % (slip, d, 0.4 * d + 20))
    sweeps[name] = path
soil = os.path.join(MODELS, "soils", "dry_sand.toml")
png, csv = os.path.join(tmp, "c.png"), os.path.join(tmp, "c.csv")
r = subprocess.run([TERRA, "compare", "--dem", "slick=" + sweeps["slick"], "--dem", "treaded=" + sweeps["treaded"],
                    "--soil", soil, "--load", "1000", "--plot", png, "--csv", csv, "--json"], capture_output=True, text=True)
check("compare exit 0", r.returncode == 0, r.stderr)
d = json.loads(r.stdout) if r.returncode == 0 else {"tires": []}
check("two tires", [t["tire"] for t in d["tires"]] == ["slick", "treaded"], d)
for t in d["tires"]:
    wheel = os.path.join(MODELS, "wheels", "205_55_R16_%s.toml" % t["tire"])
    contact = os.path.join(MODELS, "contact", "seed_paper.toml")
    for p in t["points"]:
        s = subprocess.run([TERRA, "solve", "--model", soil, wheel, contact, "--load", "1000", "--slip", str(p["slip"]), "--json"],
                           capture_output=True, text=True)
        ref = json.loads(s.stdout) if s.returncode == 0 else {}
        for ours, theirs in (("model_drawbar_pull_N", "drawbar_pull_N"), ("model_torque_Nm", "torque_Nm"),
                             ("model_sinkage_m", "sinkage_m")):
            check("%s slip %g %s = solve" % (t["tire"], p["slip"], ours),
                  theirs in ref and abs(p[ours] - ref[theirs]) <= 1e-6 * max(1.0, abs(ref[theirs])), (p[ours], ref.get(theirs)))
    check("%s DEM columns from the file" % t["tire"], t["points"][1]["dem_drawbar_pull_N"] in (60.0, 90.0)
          and t["points"][1]["dem_drawbar_pull_N_sd"] == 5.0, t["points"][1])
check("treaded model beats slick at 0.4 slip (the tread's equivalent radius)",
      d["tires"][1]["points"][2]["model_drawbar_pull_N"] > d["tires"][0]["points"][2]["model_drawbar_pull_N"] if len(d["tires"]) == 2 else False)
check("png written", os.path.exists(png) and os.path.getsize(png) > 1000)
check("csv written", os.path.exists(csv) and open(csv).read().count("\n") == 8 and
      open(csv).readline().startswith("# slip_convention: terra"))

bad = os.path.join(tmp, "bad.csv")
with open(bad, "w") as f:
    f.write(header + "0.1,2,abc,5,1000,20,1,3,0.018,0.001\n")
nocol = os.path.join(tmp, "nocol.csv")
with open(nocol, "w") as f:
    f.write("slip,drawbar_pull_N\n0.1,5\n")
for args, needles in ((["--dem", "slick=" + bad], (bad, "line 2", "abc", "must")),
                      (["--dem", "slick=" + nocol], (nocol, "torque_Nm", "must")),
                      (["--dem", "slick"], ("--dem", "NAME=FILE")),
                      (["--dem", "slick=" + sweeps["slick"], "--load", "-5"], ("--load", "-5", "must"))):
    r = subprocess.run([TERRA, "compare", "--soil", soil, "--no-plot", *args], capture_output=True, text=True)
    check("bad %s exit 2" % args[-1], r.returncode == 2, (r.returncode, r.stderr))
    check("bad %s message" % args[-1], all(n in r.stderr for n in needles), r.stderr)

finish()
