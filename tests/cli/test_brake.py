#!/usr/bin/env python3
"""`terra brake`: the three braking cases stop, the outputs (table, CSV, PNG, JSON) and bad input.

usage: test_brake.py TERRA
"""
import csv
import json
import os
import subprocess
import sys
import tempfile

terra = sys.argv[1]
failures = []


def check(name, ok, detail=""):
    print(("ok   " if ok else "FAIL ") + name + ("" if ok else ": %s" % (detail,)))
    if not ok:
        failures.append(name)


def run(*args, cwd=None):
    return subprocess.run([terra, "brake", *args], capture_output=True, text=True, cwd=cwd, timeout=300)


with tempfile.TemporaryDirectory() as d:
    p = run("--out", "b.csv", "--plot", "b.png", cwd=d)
    check("exit 0", p.returncode == 0, p.stderr)
    check("table names the cases", all(c in p.stdout for c in ("step", "ramp", "abs")), p.stdout)
    lines = open(os.path.join(d, "b.csv")).read().splitlines()
    check("CSV names its slip convention", lines[0].startswith("# slip_convention: skid"), lines[0])
    rows = list(csv.DictReader(l for l in lines if not l.startswith("#")))
    cases = {r["case"] for r in rows}
    check("CSV holds every case", cases == {"step", "ramp", "abs"}, cases)
    last = {r["case"]: r for r in rows}
    check("every case ends stopped and locked", all(float(r["speed_mps"]) == 0.0 and r["locked"] == "1"
                                                    for r in last.values()), last)
    check("the skid stays in [-1, 0]", all(-1.0 <= float(r["skid"]) <= 1e-12 for r in rows))
    check("PNG", open(os.path.join(d, "b.png"), "rb").read(8) == b"\x89PNG\r\n\x1a\n")
    check("no temporary files left", sorted(os.listdir(d)) == ["b.csv", "b.png"], os.listdir(d))
    j = json.loads(run("--json", "--case", "step,abs", "--v0", "8").stdout)
    dist = {c["case"]: c["stopping_distance_m"] for c in j["cases"]}
    check("JSON: the locked wheel stops sooner than the ABS one on sand", dist["step"] < dist["abs"], dist)
    check("JSON: a stop from 8 m/s takes metres", all(1.0 < v < 30.0 for v in dist.values()), dist)
    fine = json.loads(run("--json", "--case", "step", "--v0", "8", "--dt", "0.00025").stdout)["cases"][0]
    check("the stopping distance at 1 ms is within 1 mm of 0.25 ms",
          abs(fine["stopping_distance_m"] - dist["step"]) < 1e-3, (fine["stopping_distance_m"], dist["step"]))
    for args, words in ((["--case", "coast"], ["--case", "coast"]), (["--target-skid", "0.2"], ["target_skid"]),
                        (["--dt", "0"], ["dt"]), (["--v0", "-1"], ["v0"]), (["--brake-torque", "-5"], ["brake_torque"])):
        p = run(*args)
        check("bad %s: exit 2 naming it" % " ".join(args), p.returncode == 2 and all(w in p.stderr for w in words),
              (p.returncode, p.stderr))

print("%d failures" % len(failures))
sys.exit(1 if failures else 0)
