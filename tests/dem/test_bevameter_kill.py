#!/usr/bin/env python3
"""`terra dem bevameter` killed midway and resumed: the run store (WORK/bevameter_runs).

Runs the smoke-scale bevameter (three engine runs: one per plate, one of the three trays)
uninterrupted into A; copies A's settled bed into B, runs it there, SIGKILLs
it at a random moment after the first run has been stored, restarts it, and checks:
  - no finished run is lost: every run stored at the kill (a line of the store
    WORK/bevameter_runs/bevameter_HASH.runs) is still there, byte for byte;
  - a stored run equals the uninterrupted test's (every field but its wall time);
  - no half-written run: each stored run is complete (its items first, 'end' last; a torn last
    line is no run);
  - the restart did not rerun the stored runs (the JSON's runs_from_store);
  - the result equals the uninterrupted one exactly (every number but the wall times and paths);
  - a damaged stored run is refused (exit 2), naming the file and what is wrong, not read as data;
    so is a store of another test's key;
  - a store of the earlier layout (a file per run) resumes, its runs moved into the store.

usage: test_bevameter_kill.py TERRA_BINARY        (Python standard library only)
The environment variable TERRA_KILL_SEED fixes the random kill moment (it is printed either way).
"""
import json
import os
import random
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import check, finish, kill_when  # noqa: E402

TERRA = sys.argv[1]


def args(d):
    return [TERRA, "dem", "bevameter", "--scale", "smoke", "--seed", "2", "--threads", "1", "--json",
            "--progress", "--out", os.path.join(d, "soil.toml"), "--work", os.path.join(d, "beds")]


def store_files(d):
    s = os.path.join(d, "beds", "bevameter_runs")
    return [os.path.join(s, f) for f in sorted(os.listdir(s)) if f.endswith(".runs")] if os.path.isdir(s) else []


def run_files(d):
    """The stored runs: items -> the run's record (complete lines after the key line)."""
    out = {}
    for path in store_files(d):
        with open(path, "rb") as h:
            lines = h.read().split(b"\n")
        for line in lines[1:-1]:
            out[line.split(b";")[0]] = line
    return out


# The numbers of a result, without what differs between two runs of the same test: wall times,
# paths, whether the bed or the runs came from a cache.
VOLATILE = ("seconds", "soil_file", "checkpoint", "plot", "from_cache", "runs_from_store")


def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if not any(w in k for w in VOLATILE)}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x


tmp = tempfile.mkdtemp(prefix="terra_bevameter_kill_")
a = os.path.join(tmp, "A")
os.makedirs(a)
r = subprocess.run(args(a), capture_output=True, text=True, timeout=900)
check("uninterrupted exit 0", r.returncode == 0, r.stderr[-2000:])
ref = json.loads(r.stdout) if r.returncode == 0 else {}
ref_files = run_files(a)
runs = ref.get("runs", 0)
check("uninterrupted: at least two runs, each stored", runs >= 2 and len(ref_files) == runs, (runs, sorted(ref_files)))
check("uninterrupted: nothing from the store", ref.get("runs_from_store") == 0, ref.get("runs_from_store"))
check("one store, its key line first", len(store_files(a)) == 1 and
      open(store_files(a)[0], "rb").read().startswith(b"# key: terra bevameter run v1; terra sand bed v2; seed 2;"),
      store_files(a))
for name, data in ref_files.items():
    check("stored run %s: items first, end last" % name, data.startswith(b"run of ") and data.endswith(b"; end"), data[:120])

# The same again, into B from A's bed, killed after the first stored run.
b = os.path.join(tmp, "B")
os.makedirs(os.path.join(b, "beds"))
for f in os.listdir(os.path.join(a, "beds")):
    if f.startswith("bed_"):
        shutil.copy(os.path.join(a, "beds", f), os.path.join(b, "beds", f))
seed = int(os.environ.get("TERRA_KILL_SEED", str(random.randrange(1 << 30))))
rng = random.Random(seed)
killed, delay = kill_when(args(b), lambda: bool(run_files(b)), rng, 1.5)
at_kill = run_files(b)
print("kill seed %d: killed %s %.2f s after the first stored run; %d of %d runs stored" % (seed, killed, delay, len(at_kill),
                                                                                      runs), flush=True)
check("killed while running (not finished)", killed and 1 <= len(at_kill) < runs, (killed, len(at_kill)))
timeless = lambda data: [l for l in data.split(b"; ") if not l.startswith(b"wall_seconds ")]
check("stored runs equal the uninterrupted ones (but their wall times)",
      all(k in ref_files and timeless(ref_files[k]) == timeless(v) for k, v in at_kill.items()), sorted(at_kill))

r = subprocess.run(args(b), capture_output=True, text=True, timeout=900)
check("resumed exit 0", r.returncode == 0, r.stderr[-2000:])
d = json.loads(r.stdout) if r.returncode == 0 else {}
after = run_files(b)
check("resume kept every stored run unchanged", all(after.get(k) == v for k, v in at_kill.items()), sorted(after))
check("resume did not rerun the stored runs", d.get("runs_from_store") == len(at_kill), (d.get("runs_from_store"), len(at_kill)))
check("resume: every run stored", sorted(after) == sorted(ref_files), (sorted(after), sorted(ref_files)))
check("resumed result equals the uninterrupted one", strip(d) == strip(ref),
      [k for k in strip(ref) if strip(ref).get(k) != strip(d).get(k)])
soil_a = [l for l in open(os.path.join(a, "soil.toml")).read().splitlines() if " s on " not in l]
soil_b = [l for l in open(os.path.join(b, "soil.toml")).read().splitlines() if " s on " not in l] if d else []
check("resumed soil file equals the uninterrupted one (but its wall time)", soil_a == soil_b)
store = os.path.join(b, "beds", "bevameter_runs")
left = [f for f in os.listdir(store) if not f.endswith(".runs")]
check("no temporary files left after the resume", not left, left)

# A store of the earlier layout (each run in a file of its own, bevameter_<FNV-1a of its key>.run)
# resumes: every run read back, none rerun, moved into the store; the same result.
def fnv1a(data):
    h = 0xcbf29ce484222325
    for c in data:
        h = ((h ^ c) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    return h


e = os.path.join(tmp, "E")
shutil.copytree(os.path.join(a, "beds"), os.path.join(e, "beds"))
for path in store_files(e):
    lines = open(path, "rb").read().split(b"\n")
    settings = lines[0][len(b"# key: "):]
    for record in lines[1:-1]:
        items, rest = record.split(b"; ", 1)
        key = settings + b"; " + items
        with open(os.path.join(os.path.dirname(path), "bevameter_%016x.run" % fnv1a(key)), "wb") as f:
            f.write(b"# key: " + key + b"\n" + rest.replace(b"; ", b"\n") + b"\n")
    os.remove(path)
r = subprocess.run(args(e), capture_output=True, text=True, timeout=900)
check("earlier layout: exit 0", r.returncode == 0, r.stderr[-2000:])
d = json.loads(r.stdout) if r.returncode == 0 else {}
check("earlier layout: every run read back, none rerun", d.get("runs_from_store") == runs, d.get("runs_from_store"))
check("earlier layout: the runs moved into the store", run_files(e) == ref_files, sorted(run_files(e)))
check("earlier layout: the same result", strip(d) == strip(ref))

# A damaged stored run is refused, naming the file, its line and the field, never read as data.
c = os.path.join(tmp, "C")
shutil.copytree(os.path.join(a, "beds"), os.path.join(c, "beds"))
path = store_files(c)[0]
victim = os.path.basename(path)
text = open(path).read()
lines = text.split("\n")
fields = lines[1].split("; ")
bad = next(i for i, l in enumerate(fields) if l.startswith("x_m "))
fields[bad] = "x_m 0.5 oops"
lines[1] = "; ".join(fields)
open(path, "w").write("\n".join(lines))
r = subprocess.run(args(c), capture_output=True, text=True, timeout=900)
check("damaged stored run: exit 2", r.returncode == 2, (r.returncode, r.stderr[-1000:]))
check("damaged stored run: names the file, the line and the field", victim + ":2" in r.stderr and "x_m" in r.stderr,
      r.stderr[-1000:])
open(path, "w").write(text.replace("# key: terra bevameter run v1;", "# key: terra bevameter run v0;", 1))
r = subprocess.run(args(c), capture_output=True, text=True, timeout=900)
check("foreign key: exit 2", r.returncode == 2, (r.returncode, r.stderr[-1000:]))
check("foreign key: names the file and the rule", victim in r.stderr and "delete the file" in r.stderr, r.stderr[-1000:])

shutil.rmtree(tmp, ignore_errors=True)
finish()
