#!/usr/bin/env python3
"""`terra calibrate repose` killed midway and resumed (issue 7 item 4's acceptance).

Runs the closed loop uninterrupted into directory A; runs it again into directory B, SIGKILLs it at a
random moment after at least one run has been stored (the store is polled), restarts it, and checks:
  - no stored run is lost: every record present at the kill is still there, with the same value;
  - no half-written file: no temporary files left, every store line parses, no run stored twice;
  - the restart read the stored runs back (and did not repeat them);
  - the final JSON answer (and the material file) equal the uninterrupted ones exactly;
  - the loop converged: |verification mean - target| <= max(1 deg, 2 standard errors);
  - a store of other settings is refused (exit 2, naming --work and the setting).

usage: test_calibrate_kill.py TERRA_BINARY [CONFIGURATION ARGS...]
  e.g. ... --coarse --levels 5 --center-points 2 --verify 2          (the DEM repose test, Release)
       ... --response quadratic --delay 0.05 --levels 5 ...           (the analytic stand-in, sanitizers)
The environment variable TERRA_KILL_SEED fixes the random kill moment (it is printed either way).
Python standard library only.
"""
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import check, finish  # noqa: E402

TERRA = sys.argv[1]
CONFIG = sys.argv[2:]
TARGET = 31.579
BASE = [TERRA, "calibrate", "repose", "--target", str(TARGET),
        "--factor", "restitution=0.15:0.75", "--factor", "static_friction=0.44:2.5",
        "--factor", "rolling_friction=0.05:0.3", "--json", "--progress", *CONFIG]


def store_lines(path):
    """The complete lines of the store (a torn last line, without its newline, is returned apart)."""
    try:
        with open(path, "rb") as f:
            data = f.read().decode()
    except FileNotFoundError:
        return [], ""
    lines = data.split("\n")
    return lines[:-1], lines[-1]


def records(lines):
    out = {}
    for line in lines[1:]:
        if not line:
            continue
        r = json.loads(line)
        key = (r["phase"], r["index"], r["replicate"])
        out.setdefault(key, []).append(r)
    return out


def temporaries(d):
    return [n for n in os.listdir(d) if n.startswith(".") and ".tmp" in n]


tmp = tempfile.mkdtemp(prefix="terra_kill_")
seed = int(os.environ.get("TERRA_KILL_SEED", str(int(time.time() * 1000) % 100000)))
rng = random.Random(seed)
print("configuration:", " ".join(CONFIG), "| kill seed", seed, flush=True)
try:
    A, B = os.path.join(tmp, "A"), os.path.join(tmp, "B")

    # --- uninterrupted ----------------------------------------------------------------------------
    t0 = time.monotonic()
    a = subprocess.run(BASE + ["--work", A], capture_output=True, text=True, timeout=900)
    t_a = time.monotonic() - t0
    check("uninterrupted: exit 0", a.returncode == 0, a.stderr[-2000:])
    answer_a = json.loads(a.stdout) if a.returncode == 0 else {}
    print("uninterrupted: %.1f s, %s runs" % (t_a, answer_a.get("runs")), flush=True)
    check("progress line on stderr", "runs " in a.stderr and "ETA" in a.stderr and "elapsed" in a.stderr, a.stderr[-500:])

    # --- converged within the stated tolerance ------------------------------------------------------
    if answer_a:
        v = answer_a["stages"][-1]["verification"]
        check("converged", answer_a["converged"] is True)
        check("tolerance is max(1, 2 SE)", abs(v["tolerance_deg"] - max(1.0, 2.0 * v["se_deg"])) < 1e-12, v)
        check("verification mean within the tolerance of the target",
              abs(answer_a["verification_mean_deg"] - TARGET) <= answer_a["tolerance_deg_final"],
              (answer_a["verification_mean_deg"], answer_a["tolerance_deg_final"]))
        check("material file written", os.path.exists(os.path.join(A, "calibrated_sand.toml")))
        check("runs in the store = runs of the answer",
              sum(len(x) for x in records(store_lines(os.path.join(A, "runs.jsonl"))[0]).values()) == answer_a["runs"])
        print("calibrated:", answer_a["calibrated"], "verification %.3f +- %.3f deg" %
              (answer_a["verification_mean_deg"], answer_a["verification_sd_deg"]), flush=True)

    # --- killed at a random moment after the first stored run, then resumed ----------------------
    store_b = os.path.join(B, "runs.jsonl")
    at_kill, torn = [], ""
    for attempt in range(4):
        shutil.rmtree(B, ignore_errors=True)
        p = subprocess.Popen(BASE + ["--work", B], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        start = time.monotonic()
        while len(store_lines(store_b)[0]) < 2 and p.poll() is None and time.monotonic() - start < 600:
            time.sleep(0.005)
        t_first = time.monotonic() - start
        # a random moment in the rest of the run (estimated from the uninterrupted one), shorter each attempt
        time.sleep(rng.uniform(0.0, max(0.0, 0.7 * (t_a - t_first)) / (attempt + 1)))
        if p.poll() is None:
            p.send_signal(signal.SIGKILL)
            p.communicate()
            at_kill, torn = store_lines(store_b)
            break
        p.communicate()
        print("attempt %d finished before the kill; again with a shorter delay" % attempt, flush=True)
    check("killed midway", len(at_kill) >= 2, "the run always finished before the kill")
    before = records(at_kill)
    n_before = sum(len(x) for x in before.values())
    print("killed with %d runs stored%s" % (n_before, " and a torn last line" if torn else ""), flush=True)

    t0 = time.monotonic()
    b = subprocess.run(BASE + ["--work", B], capture_output=True, text=True, timeout=900)
    print("resumed: %.1f s" % (time.monotonic() - t0), flush=True)
    check("resumed: exit 0", b.returncode == 0, b.stderr[-2000:])
    check("resumed: says so", ("resuming: %d finished runs" % n_before) in b.stderr, b.stderr[:500])
    check("same answer as uninterrupted (exact)", b.stdout == a.stdout,
          "\n%s\n%s" % (a.stdout[:3000], b.stdout[:3000]))
    check("same material file", open(os.path.join(A, "calibrated_sand.toml")).read() ==
          open(os.path.join(B, "calibrated_sand.toml")).read() if b.returncode == 0 else False)
    check("same result.json", open(os.path.join(A, "result.json")).read() ==
          open(os.path.join(B, "result.json")).read() if b.returncode == 0 else False)

    after_lines, after_torn = store_lines(store_b)
    check("store ends with a complete line", after_torn == "", repr(after_torn))
    try:
        after = records(after_lines)
        parses = True
    except (ValueError, KeyError) as e:
        after, parses = {}, False
        print(e)
    check("store parses", parses)
    check("store header kept", after_lines[:1] == at_kill[:1])
    check("no run stored twice", all(len(x) == 1 for x in after.values()),
          [k for k, x in after.items() if len(x) > 1])
    lost = [k for k in before if k not in after]
    changed = [k for k in before if k in after and
               (after[k][0]["value"], after[k][0]["seed"], after[k][0]["factors"]) !=
               (before[k][0]["value"], before[k][0]["seed"], before[k][0]["factors"])]
    check("no stored run lost", not lost, lost)
    check("stored runs unchanged", not changed, changed)
    if answer_a:
        check("every run of the answer stored", sum(len(x) for x in after.values()) == answer_a["runs"])
    check("no temporary files left", not temporaries(B) and not temporaries(A), temporaries(B) + temporaries(A))

    # --- another calibration's store is refused ------------------------------------------------------
    other = [x if x != str(TARGET) else "30" for x in BASE]
    r = subprocess.run(other + ["--work", A], capture_output=True, text=True, timeout=120)
    check("other settings refused: exit 2", r.returncode == 2, (r.returncode, r.stderr[-500:]))
    check("other settings refused: message", "'--work'" in r.stderr and "another calibration" in r.stderr and
          "setting 'target' is 31.579 there, 30 now" in r.stderr and "restart the store" in r.stderr, r.stderr)
finally:
    shutil.rmtree(tmp, ignore_errors=True)

finish()
