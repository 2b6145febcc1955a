#!/usr/bin/env python3
"""`terra solve --json` against the independent reference cases of models/MODEL.md.

usage: test_model_cases.py TERRA_BINARY [--cases model_cases.csv] [--min-cases N]
       test_model_cases.py TERRA_BINARY --external CHECKER [--min-cases N] [--compare-cases CSV]

The cases (tests/reference/model_cases.csv, one operating point per row: a soil, a wheel, a contact
rule, at most one effect of MODEL.md §7, a load and a slip) were computed outside this project by
adaptive quadrature (relative 1e-11) and a bracketing root finder. braked_cases.csv (deep skid, the
locked wheel and the wheel spinning in place, in both slip conventions; its optional columns
slip_convention and braked_shear) was computed by make_braked_cases.py, the model written again
from MODEL.md in Python on scipy, nothing shared with the C++. Every case is solved here and
held to the tolerances of models/MODEL.md §12 ("Property tests"):
  theta1, theta_m, theta2, sinkage   1e-6 relative (the angles: of theta1)
  drawbar pull, thrust, resistance   1e-6 of (W + |value|)
  torque                             1e-6 of (W r + |T|)
  load_check_N                       |W(theta1) - W| <= 1e-9 W (MODEL.md §6)
The test fails on any miss, any non-zero exit of terra, output that is not JSON, and on fewer than
--min-cases cases read (default 80, the whole file) or a repeated case number.

--external runs another checker of the same cases (the copy of ../shared/checks/model_cases.py
that sits beside the project where it has one): it passes only when that checker exits 0 and
reports at least --min-cases passed and 0 failed; --compare-cases also requires its CSV to be the
same as the repository's copy. Python standard library only.
"""
import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
REL = 1e-6      # the agreement with the reference stated in models/MODEL.md §12
LOAD = 1e-9     # MODEL.md §6: the solve meets the load to 1e-9 W


def model_file(c):
    """The case's model as one TOML text (models/MODEL.md §9)."""
    soil = ["[soil]", 'name = "%s"' % c["soil"], 'pressure_law = "%s"' % c["pressure_law"], "n = %s" % c["n"]]
    if c["pressure_law"] == "bekker":
        soil += ["k_c = %s" % c["k_c"], "k_phi = %s" % c["k_phi"], "density = 1600.0"]
    elif c["pressure_law"] == "reece":
        soil += ["k_c_prime = %s" % c["k_c_prime"], "k_phi_prime = %s" % c["k_phi_prime"], "density = %s" % c["density"]]
    else:
        raise ValueError("case %s: pressure_law '%s'" % (c["case"], c["pressure_law"]))
    soil += ["cohesion = %s" % c["cohesion"], "friction_angle_deg = %s" % c["friction_angle_deg"],
             "shear_modulus = %s" % c["shear_modulus"]]
    wheel = ["[wheel]", 'name = "reference case %s"' % c["case"], "radius = %s" % c["radius"], "width = %s" % c["width"]]
    if float(c["lug_height"]) > 0.0:
        wheel += ["[wheel.tread]", "lug_height = %s" % c["lug_height"],
                  "equivalence_coefficient = %s" % c["equivalence_coefficient"]]
    contact = ["[contact]", "a = %s" % c["a"], "b = %s" % c["b"], "c = %s" % c["c"]]
    if c.get("braked_shear"):
        contact.append('braked_shear = "%s"' % c["braked_shear"])
    effects = ["[effects]", "%s = %s" % (c["effect"], c["effect_value"])] if c["effect"] else []
    return "\n".join(soil + [""] + wheel + [""] + contact + [""] + effects) + "\n"


def tolerances(c):
    W, r, t1 = float(c["load_N"]), float(c["radius"]), abs(float(c["theta1_rad"]))
    rel = lambda key: REL * abs(float(c[key]))
    of_load = lambda key: REL * (W + abs(float(c[key])))
    return {"theta1_rad": rel("theta1_rad"), "theta_m_rad": REL * t1, "theta2_rad": REL * t1,
            "sinkage_m": rel("sinkage_m"), "drawbar_pull_N": of_load("drawbar_pull_N"),
            "thrust_N": of_load("thrust_N"), "resistance_N": of_load("resistance_N"),
            "torque_Nm": REL * (W * r + abs(float(c["torque_Nm"])))}


def read_cases(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def run_cases(terra, rows):
    """Solve every case; returns the list of failures (one line each)."""
    failures = []
    with tempfile.TemporaryDirectory(prefix="terra_ref_") as tmp:
        for c in rows:
            path = os.path.join(tmp, "case_%s.toml" % c["case"])
            with open(path, "w") as f:
                f.write(model_file(c))
            convention = c.get("slip_convention") or "terra"
            speed = ["--speed", c["speed_m_s"]] if c.get("speed_m_s") else []  # the effects that read v
            p = subprocess.run([terra, "solve", "--model", path, "--load", c["load_N"], "--slip", c["slip"], "--json",
                                "--slip-convention", convention] + speed, capture_output=True, text=True, timeout=120)
            what = "case %s (%s%s, W %s N, %s %s)" % (c["case"], c["soil"], ", " + c["effect"] if c["effect"] else "",
                                                      c["load_N"], "i" if convention == "terra" else "s", c["slip"])
            if p.returncode != 0:
                failures.append("%s: exit %d: %s" % (what, p.returncode, (p.stderr or p.stdout).strip()[:300]))
                continue
            try:
                got = json.loads(p.stdout)
            except ValueError:
                failures.append("%s: not JSON: %r" % (what, p.stdout[:300]))
                continue
            for key, tol in tolerances(c).items():
                want, have = float(c[key]), got.get(key)
                if not isinstance(have, (int, float)) or not math.isfinite(have) or abs(have - want) > tol:
                    failures.append("%s: %s = %r, reference %.12g (tolerance %.3g)" % (what, key, have, want, tol))
            if got.get("slip_convention") != convention or got.get("slip") != float(c["slip"]):
                failures.append("%s: the JSON's slip %r in %r, asked %s in %s" % (
                    what, got.get("slip"), got.get("slip_convention"), c["slip"], convention))
            W, check = float(c["load_N"]), got.get("load_check_N")
            if not isinstance(check, (int, float)) or not abs(check - W) <= LOAD * W:
                failures.append("%s: load_check_N = %r, must be within %.0e of W = %g" % (what, check, LOAD, W))
    return failures


def external(args):
    """Run another checker of the same cases; pass on exit 0 with >= min passed and 0 failed."""
    p = subprocess.run([sys.executable, args.external, "--terra", args.terra], capture_output=True, text=True,
                       timeout=1800)
    out = p.stdout + p.stderr
    print(out.strip())
    m = re.search(r"^(\d+) passed, (\d+) failed\s*$", p.stdout, re.MULTILINE)
    problems = []
    if p.returncode != 0:
        problems.append("%s exited %d" % (args.external, p.returncode))
    if not m:
        problems.append("no 'N passed, M failed' summary line")
    elif int(m.group(1)) < args.min_cases or int(m.group(2)) != 0:
        problems.append("%s passed, %s failed: need >= %d passed and 0 failed" % (m.group(1), m.group(2), args.min_cases))
    if args.compare_cases:
        theirs = os.path.join(os.path.dirname(os.path.abspath(args.external)), "..", "reference", "model_cases.csv")
        with open(theirs, "rb") as a, open(args.compare_cases, "rb") as b:
            if a.read() != b.read():
                problems.append("%s differs from the repository's copy %s" % (theirs, args.compare_cases))
    for q in problems:
        print("FAIL " + q)
    print("external checker: %s" % ("ok" if not problems else "FAILED"))
    return 1 if problems else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("terra")
    ap.add_argument("--cases", default=os.path.join(HERE, "model_cases.csv"))
    ap.add_argument("--min-cases", type=int, default=80)
    ap.add_argument("--external")
    ap.add_argument("--compare-cases")
    args = ap.parse_args()
    if not os.access(args.terra, os.X_OK):
        print("FAIL no executable at %s" % args.terra)
        return 1
    if args.external:
        return external(args)
    rows = read_cases(args.cases)
    numbers = [c["case"] for c in rows]
    problems = []
    if len(rows) < args.min_cases:
        problems.append("%d cases in %s, need at least %d" % (len(rows), args.cases, args.min_cases))
    if len(set(numbers)) != len(numbers):
        problems.append("repeated case numbers in %s" % args.cases)
    problems += run_cases(args.terra, rows)
    for q in problems:
        print("FAIL " + q)
    bad_cases = {q.split(":")[0].split(" (")[0] for q in problems if q.startswith("case ")}
    print("%d cases: %d agree with the reference, %d do not; %d problems" %
          (len(rows), len(rows) - len(bad_cases), len(bad_cases), len(problems)))
    return 1 if problems or not rows else 0


if __name__ == "__main__":
    sys.exit(main())
