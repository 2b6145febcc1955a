#!/usr/bin/env python3
"""Command-line contract of MODEL.md §10: output formats, exit statuses, error messages, files.

usage: test_cli.py TERRA_BINARY MODELS_DIR      (Python standard library only)
"""
import csv
import json
import math
import os
import random
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import check, finish  # noqa: E402

TERRA, MODELS = sys.argv[1], sys.argv[2]
COLUMNS = ["slip", "load_N", "theta1_rad", "theta_m_rad", "theta2_rad", "sinkage_m", "drawbar_pull_N",
           "torque_Nm", "thrust_N", "resistance_N", "dp_over_w", "efficiency"]


def run(*args):
    return subprocess.run([TERRA, *args], capture_output=True, text=True, timeout=120)


def model(*names):
    out = []
    for n in names:
        for sub in ("soils", "wheels", "contact"):
            p = os.path.join(MODELS, sub, n + ".toml")
            if os.path.exists(p):
                out.append(p)
    return out


tmp = tempfile.mkdtemp(prefix="terra_cli_")
DRY = model("dry_sand", "205_55_R16_slick", "seed_paper")

# help
p = run("--help")
check("help", p.returncode == 0 and "solve" in p.stdout and "sweep" in p.stdout, p.stdout[:200])
for sub in ("solve", "sweep"):
    p = run(sub, "--help")
    check(sub + " help", p.returncode == 0 and "--model" in p.stdout)
p = run()
check("no subcommand is an error", p.returncode == 2)

# solve, json
p = run("solve", "--model", *DRY, "--load", "1000", "--slip", "0.2", "--json")
check("solve json exit", p.returncode == 0, p.stderr)
j = json.loads(p.stdout)
check("solve json keys", list(j)[:12] == COLUMNS and "load_check_N" in j, list(j))
check("solve load residual", abs(j["load_check_N"] - 1000) <= 1e-9 * 1000)
check("solve dp = H - R", abs(j["drawbar_pull_N"] - (j["thrust_N"] - j["resistance_N"])) < 1e-9 * 1000)
p = run("solve", "--model", *DRY, "--load", "1000", "--slip", "-0.3", "--json")
check("skid efficiency is null", json.loads(p.stdout)["efficiency"] is None)
p = run("solve", "--model", *DRY, "--load", "1000", "--slip", "0.2")
check("solve human", p.returncode == 0 and "drawbar pull" in p.stdout and " N" in p.stdout)

# sweep: table, CSV, PNG
out, png = os.path.join(tmp, "s.csv"), os.path.join(tmp, "s.png")
p = run("sweep", "--model", *DRY, "--load", "500,1000", "--slip", "0:0.6:0.01", "--out", out, "--plot", png)
check("sweep exit", p.returncode == 0, p.stderr)
check("sweep table has units", "[N]" in p.stdout and "[mm]" in p.stdout)
lines = open(out).read().splitlines()
check("sweep csv names its slip convention", lines[0].startswith("# slip_convention: terra"), lines[0])
rows = list(csv.DictReader(l for l in lines if not l.startswith("#")))
check("sweep csv header", list(rows[0].keys()) == COLUMNS, list(rows[0].keys()))
check("sweep csv rows", len(rows) == 2 * 61, len(rows))
check("sweep csv finite", all(math.isfinite(float(r[k])) for r in rows for k in COLUMNS if r[k] != ""))
check("sweep png", open(png, "rb").read(8) == b"\x89PNG\r\n\x1a\n")
check("no temporary files left", sorted(os.listdir(tmp)) == ["s.csv", "s.png"], os.listdir(tmp))
p = run("sweep", "--quiet")
check("sweep on bundled defaults", p.returncode == 0, p.stderr)

# the fast path agrees with the reference path on operating points nobody chose
rng = random.Random(5)
soils = ["dry_sand", "lete_sand", "sandy_loam", "clayey_soil", "snow", "lunar_nominal", "toyoura_sand"]
for k in range(12):
    soil = rng.choice(soils)
    files = model(soil, rng.choice(["205_55_R16_slick", "205_55_R16_treaded", "ishigami2007"]),
                  rng.choice(["seed_paper", "wong_reece"]))
    slip = round(rng.uniform(-0.8, 0.85), 3)
    load = round(rng.uniform(20, 3000), 1)
    a = run("solve", "--model", *files, "--load", str(load), "--slip", str(slip), "--json")
    b = run("solve", "--model", *files, "--load", str(load), "--slip", str(slip), "--json", "--reference")
    if a.returncode != 0 or b.returncode != 0:
        check("unseen %s both fail alike" % soil, a.returncode == b.returncode, a.stderr + b.stderr)
        continue
    x, y = json.loads(a.stdout), json.loads(b.stdout)
    check("unseen theta1 %s W=%s i=%s" % (soil, load, slip),
          abs(x["theta1_rad"] - y["theta1_rad"]) <= 1e-6 * y["theta1_rad"], (x["theta1_rad"], y["theta1_rad"]))
    check("unseen DP", abs(x["drawbar_pull_N"] - y["drawbar_pull_N"]) <= 1e-6 * (load + abs(y["drawbar_pull_N"])))

# bad input: exit 2, message names field, value, rule (and file where there is one)
def bad(name, args, *parts):
    p = run(*args)
    check(name + " exit 2", p.returncode == 2, "rc=%d %s" % (p.returncode, p.stderr))
    for part in parts:
        check("%s mentions %r" % (name, part), part in p.stderr, p.stderr)

bad("slip", ["solve", "--model", *DRY, "--load", "1000", "--slip", "1.2"], "slip", "1.2", "slip <= 1")
bad("skid slip", ["solve", "--model", *DRY, "--load", "1000", "--slip", "-1.5", "--slip-convention", "skid"], "slip",
    "-1.5", "-1 <= slip <= 1")
bad("slip convention", ["solve", "--model", *DRY, "--load", "1000", "--slip", "0.2", "--slip-convention", "wong"],
    "--slip-convention", "wong", "terra", "skid")
bad("lock with a slip term", ["solve", "--model", *DRY, "--set", "contact.b=0.3", "--load", "1000", "--slip", "-1",
                              "--slip-convention", "skid"], "contact.b", "locked wheel")

# the two slip conventions: the same operating point, the lock and spinning in place
a = json.loads(run("solve", "--model", *DRY, "--load", "1000", "--slip", "-0.7", "--slip-convention", "skid",
                   "--json").stdout)
b = json.loads(run("solve", "--model", *DRY, "--load", "1000", "--slip", repr(-0.7 / 0.3), "--json").stdout)
check("skid -0.7 is terra's -7/3", abs(a["theta1_rad"] - b["theta1_rad"]) <= 1e-9 * b["theta1_rad"] and
      a["slip"] == -0.7 and a["slip_convention"] == "skid" and b["slip_convention"] == "terra", (a, b))
for s in ("-1", "1"):
    p = run("solve", "--model", *DRY, "--load", "1000", "--slip", s, "--slip-convention", "skid", "--json")
    check("solve at skid %s" % s, p.returncode == 0 and json.loads(p.stdout)["slip"] == float(s), p.stderr)
p = run("sweep", "--model", *DRY, "--slip", "-1:0.9:0.05", "--slip-convention", "skid", "--out", out, "--plot", png,
        "--quiet")
lines = open(out).read().splitlines()
rows = list(csv.DictReader(l for l in lines if not l.startswith("#")))
check("sweep from the lock to drive", p.returncode == 0 and lines[0].startswith("# slip_convention: skid") and
      len(rows) == 39 and float(rows[0]["slip"]) == -1.0 and float(rows[-1]["slip"]) == 0.9, (p.stderr, len(rows)))
z = [float(r["sinkage_m"]) for r in rows]
check("a braked wheel sinks deeper than a driven one", z[0] > z[20] and z[0] > z[-1], z)
bad("load", ["solve", "--model", *DRY, "--load", "-5", "--slip", "0.2"], "load_N", "-5", "> 0")
bad("set n", ["solve", "--model", *DRY, "--set", "soil.n=-1", "--load", "1000", "--slip", "0.2"],
    "soil.n", "-1", "0 < n <= 3", "--set soil.n=-1")
bf = os.path.join(tmp, "bad.toml")
open(bf, "w").write("[soil]\nshear_modulus = 0\n")
bad("file value", ["solve", "--model", *DRY, bf, "--load", "1000", "--slip", "0.2"],
    "soil.shear_modulus", "bad.toml:2", "must be > 0")
open(bf, "w").write("[wheel]\nradius = 0.3\nwidht = 0.2\n")
bad("unknown key", ["solve", "--model", *DRY, bf, "--load", "1000", "--slip", "0.2"], "widht", "bad.toml:3")
bad("missing file", ["solve", "--model", "/nonexistent.toml", "--load", "1000", "--slip", "0.2"], "/nonexistent.toml")
bad("buried", ["solve", "--model", *DRY, "--load", "1e7", "--slip", "0.2"], "wheel buried")
bad("slip range", ["sweep", "--model", *DRY, "--slip", "0:x:0.1"], "slip", "not a number")
bad("peak", ["solve", "--model", *DRY, "--set", "contact.b=2", "--load", "1000", "--slip", "0.4"], "[0, 1]")
bad("unwritable", ["sweep", "--model", *DRY, "--out", "/nonexistent/dir/x.csv"], "/nonexistent/dir/x.csv")

# synth and diagnose (MODEL.md §8, §10)
data = os.path.join(tmp, "meas.csv")
p = run("synth", "--model", *DRY, "--effect", "bulldozing=8e4", "--load", "3000,5000", "--slip", "0.02:0.74:0.08",
        "--noise", "0.03", "--seed", "4", "--out", data)
check("synth exit", p.returncode == 0, p.stderr)
rows = list(csv.DictReader(l for l in open(data) if not l.startswith("#")))
check("synth rows", len(rows) == 20, len(rows))
check("synth columns", set(rows[0]) == {"slip", "load_N", "drawbar_pull_N", "torque_Nm", "sinkage_m",
                                         "sigma_drawbar_pull_N", "sigma_torque_Nm", "sigma_sinkage_m"}, list(rows[0]))
check("synth provenance", "bulldozing=80000" in open(data).read())
p2 = run("synth", "--model", *DRY, "--effect", "bulldozing=8e4", "--load", "3000,5000", "--slip", "0.02:0.74:0.08",
         "--noise", "0.03", "--seed", "4")
check("synth same seed, same data", p2.stdout == open(data).read())
out_model = os.path.join(tmp, "fitted.toml")
plot = os.path.join(tmp, "diag.png")
p = run("diagnose", "--model", *DRY, "--data", data, "--json", "--out-model", out_model, "--plot", plot)
check("diagnose exit", p.returncode == 0, p.stderr)
j = json.loads(p.stdout)
for key in ("effect", "effects", "refits", "suggested_fit", "held", "noise", "chi2", "steps", "parameters",
            "rmse_before", "rmse_after", "holdout_rmse_before", "holdout_rmse_after", "candidates"):
    check("diagnose json has " + key, key in j, list(j))
check("diagnose names bulldozing", j["effect"] == "bulldozing", j["effect"])
check("diagnose parameter", abs(j["parameters"]["bulldozing"] - 8e4) < 4 * j["standard_errors"]["bulldozing"],
      (j["parameters"], j["standard_errors"]))
# the catalogue on driving rows of a slick wheel without a speed: 8 effects (not rate, lug_thrust or the
# three that differ only on braked rows) and 5 base refits
check("diagnose candidates", len(j["candidates"]) == 13 and all("name" in c and "holdout_rmse" in c and "plausible" in c
                                                               for c in j["candidates"]), j["candidates"])
qual = [c["significant"] and c["practical"] and c["plausible"] for c in j["candidates"]]
check("candidates ranked: those that qualify first, by F", qual == sorted(qual, reverse=True) and
      [c["f_statistic"] for c in j["candidates"] if c["significant"] and c["practical"] and c["plausible"]] ==
      sorted((c["f_statistic"] for c in j["candidates"] if c["significant"] and c["practical"] and c["plausible"]),
             reverse=True))
check("effects lists the set", j["effects"][:1] == [j["effect"]] and j["steps"][0]["chosen"] == "bulldozing",
      (j["effects"], j["steps"][0]["chosen"]))
check("noise from the sigma columns", all(v["source"] == "column" for v in j["noise"].values()), j["noise"])
check("gap shrinks", j["holdout_rmse_after"] <= 0.5 * j["holdout_rmse_before"], (j["holdout_rmse_before"],
                                                                                 j["holdout_rmse_after"]))
for f in (plot, os.path.join(tmp, "diag-residuals.png"), os.path.join(tmp, "diag-rmse.png")):
    check("diagnose wrote " + os.path.basename(f), os.path.exists(f) and open(f, "rb").read(4) == b"\x89PNG")
text = open(out_model).read()
check("out-model has the effect and its sd", "bulldozing = " in text and "bulldozing_sd = " in text, text[-300:])
a = run("solve", "--model", out_model, "--load", "3000", "--slip", "0.3", "--json")
b = run("solve", "--model", *DRY, "--set", "effects.bulldozing=%r" % j["parameters"]["bulldozing"],
        "--load", "3000", "--slip", "0.3", "--json")
check("out-model solves", a.returncode == 0 and b.returncode == 0, a.stderr + b.stderr)
if a.returncode == 0 and b.returncode == 0:
    check("out-model is the fitted model", abs(json.loads(a.stdout)["drawbar_pull_N"] -
                                               json.loads(b.stdout)["drawbar_pull_N"]) < 1e-6)
p = run("diagnose", "--model", *DRY, "--data", data)
check("diagnose text", p.returncode == 0 and "Missing effect: bulldozing" in p.stdout and "held out" in p.stdout,
      p.stdout[-800:])
clean = os.path.join(tmp, "clean.csv")
run("synth", "--model", *DRY, "--load", "3000,5000", "--slip", "0.02:0.74:0.08", "--noise", "0.03", "--seed", "9",
    "--channels", "drawbar_pull,sinkage", "--out", clean)
p = run("diagnose", "--model", *DRY, "--data", clean, "--json", "--fit", "k_phi")
check("no effect: none", p.returncode == 0 and json.loads(p.stdout)["effect"] == "none", p.stdout[:300] + p.stderr)
if p.returncode == 0:
    j = json.loads(p.stdout)
    check("none: after equals before", j["rmse_after"] == j["rmse_before"] and "k_phi" in j["parameters"])

one = os.path.join(tmp, "one.csv")
open(one, "w").write("slip,load_N,sinkage_m\n0.1,1000,0.02\n")
p = run("diagnose", "--model", *DRY, "--data", one, "--fit", "k_phi", "--json")
check("one row: none, no held-out error", p.returncode == 0 and json.loads(p.stdout)["effect"] == "none"
      and json.loads(p.stdout)["holdout_rmse_before"] is None, p.stdout[:300] + p.stderr)

bad_data = os.path.join(tmp, "bad.csv")
open(bad_data, "w").write("# test\nslip,load_N,sinkage_m\n0.1,1000,0.02\n0.2,1000,-0.5\n")
bad("data value", ["diagnose", "--model", *DRY, "--data", bad_data], "bad.csv:4", "sinkage_m", "-0.5", ">= 0")
open(bad_data, "w").write("slip,load_N,sinkage\n0.1,1000,0.02\n")
bad("data column", ["diagnose", "--model", *DRY, "--data", bad_data], "bad.csv:1", "sinkage", "not a column")
bad("data missing", ["diagnose", "--model", *DRY, "--data", "/nonexistent.csv"], "/nonexistent.csv")
bad("fit name", ["diagnose", "--model", *DRY, "--data", data, "--fit", "k_phy"], "--fit", "k_phy", "base parameter")
bad("fit effect", ["diagnose", "--model", *DRY, "--data", data, "--fit", "bulldozing"], "bulldozing", "candidate")
bad("alpha", ["diagnose", "--model", *DRY, "--data", data, "--alpha", "2"], "alpha", "0 < alpha < 1")
bad("sigma channel", ["diagnose", "--model", *DRY, "--data", data, "--sigma", "pull=1"], "--sigma", "pull=1",
    "drawbar_pull_N")
bad("sigma value", ["diagnose", "--model", *DRY, "--data", data, "--sigma", "sinkage_m=-1"], "--sigma",
    "sinkage_m=-1", "> 0")
bad("min gain", ["diagnose", "--model", *DRY, "--data", data, "--min-gain", "1.5"], "min_gain", "1.5",
    "0 <= min_gain < 1")
nosig = os.path.join(tmp, "nosig.csv")
run("synth", "--model", *DRY, "--load", "3000", "--slip", "0:0.6:0.12", "--noise", "0.03", "--seed", "9",
    "--no-sigma", "--out", nosig)
p = run("diagnose", "--model", *DRY, "--data", nosig, "--json", "--fit", "k_phi", "--sigma", "sinkage_m=0.002")
check("stated sigma", p.returncode == 0 and json.loads(p.stdout)["noise"]["sinkage_m"] == {"source": "stated",
                                                                                          "sigma": 0.002, "dof": None}
      and json.loads(p.stdout)["noise"]["drawbar_pull_N"]["source"] == "differences", p.stdout[:300] + p.stderr)
p = run("diagnose", "--model", *DRY, "--data", nosig, "--fit", "k_phi")
check("text: noise model and chi^2", p.returncode == 0 and "Noise model" in p.stdout and "chi^2" in p.stdout
      and "differences over slip" in p.stdout and "consistent with the noise" in p.stdout, p.stdout[:600])
# braked rows in the skid convention: synth writes the file's own convention line, diagnose reads it
braked = os.path.join(tmp, "braked.csv")
p = run("synth", "--model", *DRY, "--effect", "skid_sinkage=0.15", "--slip-convention", "skid", "--slip=-1,-0.7,-0.4,0,0.3,0.6",
        "--load", "2000", "--replicates", "3", "--load-scatter", "0.05", "--no-sigma", "--noise", "0.02", "--seed", "2",
        "--out", braked)
check("synth in the skid convention", p.returncode == 0 and open(braked).readline().startswith("# slip_convention: skid"),
      p.stderr)
p = run("diagnose", "--model", *DRY, "--data", braked, "--json", "--fit", "k_phi")
if p.returncode == 0:
    j = json.loads(p.stdout)
    check("diagnose reads the file's convention and names the skid effect", j["slip_convention"] == "skid" and
          "skid_sinkage" in j["effects"] and j["noise"]["sinkage_m"]["source"] == "replicates", (j["effects"], j["noise"]))
    check("diagnose on the lock skips the rules written in i",
          any("slip_sinkage" in x and "locked" in x for x in j["skipped"]), j.get("skipped"))
else:
    check("diagnose braked exit", False, p.stderr)
bad("data convention contradicted", ["diagnose", "--model", *DRY, "--data", braked, "--slip-convention", "terra"],
    "--slip-convention", "differs from the file's own")
open(bad_data, "w").write("slip,load_N,sinkage_m\n0.1,1e7,0.02\n")
bad("data buried", ["diagnose", "--model", *DRY, "--data", bad_data], "bad.csv:2", "buried")
# the rate effect: synth --speed writes speed_m_s; diagnose reads it, or --speed; no speed: skipped
fast = os.path.join(tmp, "rate.csv")
p = run("synth", "--model", *DRY, "--effect", "rate=0.3", "--load", "3000", "--slip", "0.05:0.55:0.1",
        "--speed", "0.5,1.5,3", "--noise", "0.01", "--seed", "3", "--out", fast)
check("synth --speed exit", p.returncode == 0, p.stderr)
rows = list(csv.DictReader(l for l in open(fast) if not l.startswith("#")))
check("synth --speed rows and column", len(rows) == 18 and sorted({r["speed_m_s"] for r in rows}) == ["0.5", "1.5", "3"],
      rows[:2])
check("synth provenance names rate", "rate=0.3" in open(fast).read())
p = run("diagnose", "--model", *DRY, "--data", fast, "--json")
check("diagnose speed column: rate named", p.returncode == 0 and json.loads(p.stdout)["effect"] == "rate",
      p.stdout[:400] + p.stderr)
slow = os.path.join(tmp, "slow.csv")
run("synth", "--model", *DRY, "--load", "3000", "--slip", "0.05:0.55:0.1", "--noise", "0.01", "--seed", "3",
    "--out", slow)
p = run("diagnose", "--model", *DRY, "--data", slow, "--json", "--max-steps", "1")
check("no speed: rate skipped with its reason", p.returncode == 0 and
      any(s.startswith("rate: the data hold no speed") for s in json.loads(p.stdout)["skipped"])
      and all(c["name"] != "rate" for c in json.loads(p.stdout)["candidates"]), p.stdout[-400:] + p.stderr)
p = run("diagnose", "--model", *DRY, "--data", slow, "--json", "--max-steps", "1", "--speed", "2")
check("--speed: rate evaluated", p.returncode == 0 and
      not any(s.startswith("rate:") for s in json.loads(p.stdout)["skipped"])
      and any(c["name"] == "rate" for c in json.loads(p.stdout)["candidates"]), p.stdout[-400:] + p.stderr)
bad("diagnose speed negative", ["diagnose", "--model", *DRY, "--data", slow, "--speed", "-1"], "--speed", "-1",
    "must be >= 0")
bad("diagnose speed with column", ["diagnose", "--model", *DRY, "--data", fast, "--speed", "1"], "--speed",
    "speed_m_s column", "rate.csv")
open(bad_data, "w").write("slip,load_N,speed_m_s,sinkage_m\n0.1,1000,1,0.02\n0.2,1000,-0.5,0.03\n")
bad("data speed negative", ["diagnose", "--model", *DRY, "--data", bad_data], "bad.csv:3", "speed_m_s", "-0.5",
    "must be >= 0")
bad("synth speed negative", ["synth", "--model", *DRY, "--speed", "-2"], "speed", "-2", ">= 0")
bad("synth effect", ["synth", "--model", *DRY, "--effect", "bulldozer=1"], "--effect", "bulldozer=1")
bad("synth noise", ["synth", "--model", *DRY, "--noise", "-1"], "noise", "-1", ">= 0")
bad("synth channels", ["synth", "--model", *DRY, "--channels", "dp"], "--channels", "dp")

finish()
