#!/usr/bin/env python3
"""`terra rsm`: the seed paper's Box-Behnken calibration through the command line (Table 3 runs ->
the equation and Table 4 ANOVA, the optimum for 31.579 deg), the design run sheets, and bad input
(exit 2, the message names the field, the value, the rule and the file).

usage: test_rsm_cli.py TERRA_BINARY      (Python standard library only)
"""
import csv
import io
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import check, finish  # noqa: E402

TERRA = sys.argv[1]
HERE = os.path.dirname(os.path.abspath(__file__))
SEED = os.path.join(HERE, "..", "..", "validation", "calibrate", "seed_table3.csv")
FACTORS = ["--factor", "restitution=0.51:0.75", "--factor", "static_friction=1.676:2.5",
           "--factor", "rolling_friction=0.2:0.3"]


def run(*args):
    return subprocess.run([TERRA, "rsm", *args], capture_output=True, text=True, timeout=120)


def printed(got, want, decimals):
    """got equals the paper's number to the precision it is printed with."""
    return got is not None and abs(got - want) <= 0.5 * 10 ** -decimals + 1e-9


# --- fit: the equation and Table 4 ------------------------------------------------------------------
r = run("fit", "--data", SEED, *FACTORS, "--response", "repose_deg", "--json")
check("fit exit 0", r.returncode == 0, r.stderr)
d = json.loads(r.stdout) if r.returncode == 0 else {}
coded = d.get("coefficients_coded", {})
check("coefficient keys in Design-Expert order",
      list(coded) == ["1", "A", "B", "C", "AB", "AC", "BC", "A2", "B2", "C2"], list(coded))
check("coefficients_actual keys", list(d.get("coefficients_actual", {})) == list(coded))
for key, want, dec in [("1", 28.93, 2), ("A", 1.09, 2), ("B", -0.3188, 4), ("C", 5.15, 2), ("AB", 1.45, 2),
                       ("AC", 2.15, 2), ("BC", 0.215, 3), ("A2", -1.81, 2), ("B2", -1.75, 2), ("C2", -1.27, 2)]:
    check("coefficient %s" % key, printed(coded.get(key), want, dec), coded.get(key))
rows = {a["source"]: a for a in d.get("anova", [])}
check("anova sources", list(rows) == ["model", "A", "B", "C", "AB", "AC", "BC", "A2", "B2", "C2", "residual",
                                      "lack_of_fit", "pure_error", "total"], list(rows))
if rows:
    check("model SS", printed(rows["model"]["ss"], 287.15, 2) and rows["model"]["df"] == 9)
    check("model MS", printed(rows["model"]["ms"], 31.91, 2))
    check("model p < 0.0001", rows["model"]["p"] < 1e-4)
    check("residual MS, df", printed(rows["residual"]["ms"], 0.6885, 4) and rows["residual"]["df"] == 7)
    check("residual SS 4.820 (Table 4 prints 4.812, not MS x df)", printed(rows["residual"]["ss"], 4.820, 3))
    check("residual f, p null", rows["residual"]["f"] is None and rows["residual"]["p"] is None)
    check("lack of fit", printed(rows["lack_of_fit"]["ss"], 3.63, 2) and rows["lack_of_fit"]["df"] == 3 and
          printed(rows["lack_of_fit"]["p"], 0.1036, 4), rows["lack_of_fit"])
    check("pure error", printed(rows["pure_error"]["ss"], 1.19, 2) and rows["pure_error"]["df"] == 4)
    check("total", printed(rows["total"]["ss"], 291.97, 2) and rows["total"]["df"] == 16)
    for term, p in [("A", 0.0075), ("B", 0.3132), ("AB", 0.0100), ("AC", 0.0013), ("BC", 0.6203), ("A2", 0.0029),
                    ("B2", 0.0035), ("C2", 0.0161)]:
        check("p %s" % term, printed(rows[term]["p"], p, 4), rows[term]["p"])
    check("p C < 0.0001", rows["C"]["p"] < 1e-4)
    for term, ss, dec in [("A", 9.50, 2), ("B", 0.8128, 4), ("C", 212.49, 2), ("BC", 0.1849, 4)]:
        check("SS %s" % term, printed(rows[term]["ss"], ss, dec), rows[term]["ss"])
check("R2", printed(d.get("r2"), 0.9835, 4))
check("R2 adj", printed(d.get("r2_adj"), 0.9623, 4))
check("CV %", printed(d.get("cv_percent"), 3.11, 2))
check("adequate precision", printed(d.get("adeq_precision"), 22.9452, 4))
check("predicted R2 present", isinstance(d.get("r2_pred"), float))
# the actual-unit polynomial predicts 31.57 at the paper's optimum
ca = d.get("coefficients_actual", {})
x = {"A": 0.638, "B": 1.89, "C": 0.283}
pred = ca.get("1", 0) + sum(ca.get(t, 0) * x[t] for t in "ABC") + \
    sum(ca.get(a + b, 0) * x[a] * x[b] for a, b in ["AB", "AC", "BC"]) + sum(ca.get(t + "2", 0) * x[t] ** 2 for t in "ABC")
check("prediction at the paper's optimum 31.57", printed(pred, 31.57, 2), pred)

# --- the table ---------------------------------------------------------------------------------------
r = run("fit", "--data", SEED, *FACTORS, "--response", "repose_deg")
check("table exit 0", r.returncode == 0, r.stderr)
for text in ("Model", "287.15", "Lack of Fit", "0.1036", "Pure Error", "Cor Total", "291.97", "0.9835", "0.9623",
             "22.9452", "A-restitution", "A²"):
    check("table shows %s" % text, text in r.stdout)

# --- optimisation ------------------------------------------------------------------------------------
r = run("fit", "--data", SEED, *FACTORS, "--response", "repose_deg", "--json", "--target", "31.579")
check("target exit 0", r.returncode == 0, r.stderr)
o = json.loads(r.stdout) if r.returncode == 0 else {}
check("target met", o.get("target_met") is True)
check("optimum predicted", abs(o.get("optimum_predicted", 0) - 31.579) < 1e-3, o.get("optimum_predicted"))
check("optimum desirability", o.get("optimum_desirability", 0) > 0.9999)
opt = o.get("optimum", {})
check("optimum keys", list(opt) == ["restitution", "static_friction", "rolling_friction"], opt)
sols = o.get("solutions", [])
check("10 solutions", len(sols) == 10, len(sols))
check("solutions on target", all(abs(s["predicted"] - 31.579) < 1e-3 for s in sols))
check("optimum nearest the centre", all(s["distance_coded"] >= o.get("optimum_distance_coded", 9) - 1e-9 for s in sols))
rng = o.get("solution_ranges", {})
for name, v in [("restitution", 0.638), ("static_friction", 1.89), ("rolling_friction", 0.283)]:
    lo, hi = rng.get(name, [1, 0])
    check("paper's %s inside the solution range" % name, lo <= v <= hi, (lo, hi))
r = run("fit", "--data", SEED, *FACTORS, "--response", "repose_deg", "--target", "31.579")
check("target table", r.returncode == 0 and "Nearest the design centre" in r.stdout, r.stderr)

# --- designs -----------------------------------------------------------------------------------------
with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "bbd.csv")
    r = run("design", *FACTORS, "--type", "box-behnken", "--center-points", "5", "--seed", "3", "--out", out)
    check("design exit 0", r.returncode == 0, r.stderr)
    with open(out) as f:
        sheet = list(csv.DictReader(line for line in f if not line.startswith("#")))
    check("17 runs", len(sheet) == 17, len(sheet))
    check("run order 1..17 in order", [int(s["run_order"]) for s in sheet] == list(range(1, 18)))
    check("std order a permutation", sorted(int(s["std_order"]) for s in sheet) == list(range(1, 18)))
    by_std = sorted(sheet, key=lambda s: int(s["std_order"]))
    check("std 1 = (-1,-1,0) = (0.51, 1.676, 0.25)",
          [float(by_std[0][c]) for c in ("A_coded", "B_coded", "C_coded")] == [-1, -1, 0] and
          abs(float(by_std[0]["restitution"]) - 0.51) < 1e-12 and abs(float(by_std[0]["rolling_friction"]) - 0.25) < 1e-12)
    r2 = run("design", *FACTORS, "--type", "box-behnken", "--seed", "3")
    check("same seed, same sheet", r2.returncode == 0 and r2.stdout.split("\n", 2)[2] == open(out).read().split("\n", 2)[2])
    r3 = run("design", *FACTORS, "--type", "box-behnken", "--seed", "4")
    check("other seed, other order", r3.stdout != r2.stdout)
    # the sheet plus a response column fits back
    fit_csv = os.path.join(tmp, "runs.csv")
    seed_rows = list(csv.DictReader(line for line in open(SEED) if not line.startswith("#")))
    resp = {int(s["std"]): s["repose_deg"] for s in seed_rows}
    with open(fit_csv, "w") as f:
        f.write("# the Table 3 responses on a terra rsm design sheet\nrestitution,static_friction,rolling_friction,y\n")
        for s in sheet:
            f.write("%s,%s,%s,%s\n" % (s["restitution"], s["static_friction"], s["rolling_friction"], resp[int(s["std_order"])]))
    r = run("fit", "--data", fit_csv, *FACTORS, "--response", "y", "--json")
    check("run order does not change the fit", r.returncode == 0 and
          printed(json.loads(r.stdout)["adeq_precision"], 22.9452, 4), r.stderr)

r = run("design", "--factor", "restitution=0.15:0.75", "--factor", "static_friction=0.44:2.5",
        "--factor", "rolling_friction=0.05:0.3", "--type", "steepest-ascent", "--levels", "6")
path = list(csv.DictReader(io.StringIO("".join(l + "\n" for l in r.stdout.splitlines() if not l.startswith("#")))))
check("steepest ascent: Table 2 levels", len(path) == 6 and
      [float(p["static_friction"]) for p in path] == [0.44, 0.852, 1.264, 1.676, 2.088, 2.5], r.stdout)
r = run("design", *FACTORS, "--type", "ccd")
check("ccd 20 runs", r.returncode == 0 and len([l for l in r.stdout.splitlines() if l[:1].isdigit()]) == 20)
r = run("design", *FACTORS, "--type", "factorial", "--levels", "3")
check("3-level factorial 27 runs", r.returncode == 0 and len([l for l in r.stdout.splitlines() if l[:1].isdigit()]) == 27)

# --- bad input -----------------------------------------------------------------------------------------
def bad(name, args, *words):
    r = run(*args)
    check(name + " exit 2", r.returncode == 2, (r.returncode, r.stderr))
    for w in words:
        check(name + " names " + w, w in r.stderr, r.stderr)


bad("factor not in CSV", ["fit", "--data", SEED, "--factor", "bogus=0:1", "--response", "repose_deg"],
    "bogus", "seed_table3.csv", "column")
bad("LOW >= HIGH", ["fit", "--data", SEED, "--factor", "restitution=0.75:0.51", "--response", "repose_deg"],
    "restitution", "0.75:0.51", "LOW < HIGH")
bad("response not in CSV", ["fit", "--data", SEED, *FACTORS, "--response", "angle"], "angle", "column")
with tempfile.TemporaryDirectory() as tmp:
    lines = open(SEED).read().splitlines()
    i = next(k for k, l in enumerate(lines) if l.startswith("5,"))
    lines[i] = "5,0.51,2.088,zero,21.82"
    p = os.path.join(tmp, "bad.csv")
    open(p, "w").write("\n".join(lines) + "\n")
    bad("non-numeric cell", ["fit", "--data", p, *FACTORS, "--response", "repose_deg"],
        "bad.csv:%d" % (i + 1), "rolling_friction", "zero", "number")
    p2 = os.path.join(tmp, "few.csv")
    open(p2, "w").write("\n".join(lines[:i]) + "\n")
    bad("too few runs", ["fit", "--data", p2, *FACTORS, "--response", "repose_deg"], "few.csv", "too few runs")
bad("target outside the range", ["fit", "--data", SEED, *FACTORS, "--response", "repose_deg", "--target", "50"],
    "target", "50")
bad("bbd with 2 factors", ["design", "--factor", "a=0:1", "--factor", "b=0:1", "--type", "box-behnken"], "3 to 7")
bad("unknown design", ["design", *FACTORS, "--type", "latin"], "--type", "latin")
bad("factor syntax", ["design", "--factor", "a=0", "--type", "factorial"], "NAME=LOW:HIGH")

finish()
