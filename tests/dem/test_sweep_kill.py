#!/usr/bin/env python3
"""`terra dem sweep` killed midway and resumed (issue 8 item 3 for the DEM sweep).

Runs a smoke-scale sweep of three slips uninterrupted into directory A; runs it again into B,
SIGKILLs it at a random moment after at least one point has been stored (the store is polled),
restarts it, and checks:
  - no finished point is lost: every row present at the kill is still there, unchanged;
  - no half-written file: every stored row is complete, no temporary or partial series is left;
  - the restart did not rerun the stored points;
  - the final points equal the uninterrupted ones exactly (every column but the wall time).

usage: test_sweep_kill.py TERRA_BINARY        (Python standard library only)
The environment variable TERRA_KILL_SEED fixes the random kill moment (it is printed either way).
"""
import json
import os
import random
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import check, finish, kill_when  # noqa: E402

TERRA = sys.argv[1]


def rows(path):
    """The complete data rows of a point store (key and header lines skipped), and a torn tail."""
    try:
        with open(path) as f:
            data = f.read()
    except FileNotFoundError:
        return [], ""
    lines = data.split("\n")
    return [line for line in lines[2:-1]], lines[-1]


tmp = tempfile.mkdtemp(prefix="terra_sweep_kill_")
beds = os.path.join(tmp, "beds")
args = lambda out: [TERRA, "dem", "sweep", "--scale", "smoke", "--slips", "0:0.2:0.1", "--out", out, "--work", beds,
                    "--json", "--progress", "--no-plot"]
a = os.path.join(tmp, "A")
r = subprocess.run(args(a), capture_output=True, text=True, timeout=900)
check("uninterrupted exit 0", r.returncode == 0, r.stderr[-2000:])
ref, _ = rows(os.path.join(a, "points.csv"))
check("uninterrupted: three points", len(ref) == 3, ref)

seed = int(os.environ.get("TERRA_KILL_SEED", str(random.randrange(1 << 30))))
rng = random.Random(seed)
b = os.path.join(tmp, "B")
store = os.path.join(b, "points.csv")
killed, delay = kill_when(args(b), lambda: len(rows(store)[0]) >= 1, rng, 4.0, poll=0.05)
at_kill, torn = rows(store)
print("kill seed %d: killed %s after the first point + %.2f s; %d points stored, torn tail %r" %
      (seed, killed, delay, len(at_kill), torn[:40]), flush=True)
check("killed while running (not finished)", killed and len(at_kill) < 3, (killed, len(at_kill)))
check("no torn row", torn == "", torn)

r = subprocess.run(args(b), capture_output=True, text=True, timeout=900)
check("resumed exit 0", r.returncode == 0, r.stderr[-2000:])
d = json.loads(r.stdout) if r.returncode == 0 else {}
final, torn = rows(store)
check("resume kept every stored point unchanged", final[:len(at_kill)] == at_kill, (at_kill, final))
check("resume did not rerun stored points", d.get("resumed_points") == len(at_kill) and len(d.get("runs", [])) == 3 - len(at_kill),
      (d.get("resumed_points"), len(d.get("runs", []))))
key = lambda row: row.split(",")[:-1]  # every column but the wall time
check("final points equal the uninterrupted ones", sorted(map(key, final)) == sorted(map(key, ref)), (final, ref))
left = [f for f in os.listdir(b) if f.endswith(".part") or f.endswith(".tmp") or ".ckpt" in f]
check("no partial files left", not left, left)

# A point killed in flight (SIGKILL mid-drive) resumes from its last checkpoint (every 0.05 s of
# simulated time), not from its lowering, and ends with the bytes of the uninterrupted run.
c = os.path.join(tmp, "C")
argc = [TERRA, "dem", "sweep", "--scale", "smoke", "--slips", "0.2", "--out", c, "--work", beds, "--json", "--progress", "--no-plot"]
series = os.path.join(c, "series_slip0.200_seed1.csv")


def driving():
    try:
        with open(series + ".part") as f:
            drive_rows = sum(1 for line in f if line.rstrip().endswith(",3"))
    except FileNotFoundError:
        return False
    return drive_rows >= 10 and os.path.exists(series + ".ckpt.run")


killed, delay = kill_when(argc, driving, rng, 0.5, poll=0.02)
print("mid-drive kill: killed %s after 10 drive samples + %.2f s" % (killed, delay), flush=True)
check("killed mid-drive (the point not finished)", killed and not os.path.exists(series), (killed, os.listdir(c)))
check("a checkpoint was left", os.path.exists(series + ".ckpt.run"), os.listdir(c))
r = subprocess.run(argc, capture_output=True, text=True, timeout=900)
check("mid-drive resume exit 0", r.returncode == 0, r.stderr[-2000:])
# the progress lines are thinned to about one a second: a restart from the lowering shows one of it
check("resumed from the checkpoint, not from the lowering", " lower t = " not in r.stderr and " drive t = " in r.stderr,
      r.stderr[:600])
ref_series = open(os.path.join(a, "series_slip0.200_seed1.csv"), "rb").read()
check("the resumed point's series equals the uninterrupted one byte for byte",
      os.path.exists(series) and open(series, "rb").read() == ref_series, len(ref_series))
crow, _ = rows(os.path.join(c, "points.csv"))
aref = [row for row in ref if row.startswith("0.2")]
check("its point equals the uninterrupted one (every column but the wall time)",
      len(crow) == 1 and len(aref) == 1 and key(crow[0]) == key(aref[0]), (crow, aref))
left = [f for f in os.listdir(c) if f.endswith(".part") or f.endswith(".tmp") or ".ckpt" in f]
check("the checkpoint removed once the point is stored", not left, left)

# a damaged checkpoint of a point is refused naming its file (exit 2), never a silent restart
d = os.path.join(tmp, "D")
os.makedirs(d)
with open(os.path.join(d, "series_slip0.100_seed1.csv.ckpt.run"), "wb") as f:
    f.write(b"TERRABIN\x01\x00")
r = subprocess.run([TERRA, "dem", "sweep", "--scale", "smoke", "--slips", "0.1", "--out", d, "--work", beds, "--no-plot"],
                   capture_output=True, text=True, timeout=900)
check("a damaged point checkpoint exits 2 naming it", r.returncode == 2 and "series_slip0.100_seed1.csv.ckpt.run" in r.stderr,
      (r.returncode, r.stderr[-600:]))

finish()
