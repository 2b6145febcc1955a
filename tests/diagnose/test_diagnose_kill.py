#!/usr/bin/env python3
"""`terra diagnose --batch` killed midway and resumed (issue 8 item 3 for diagnose over many files).

Writes 24 synthetic data files with `terra synth` (each MODEL.md §7 effect, none, several seeds and
loads), diagnoses them uninterrupted into directory A, then again into B, which is SIGKILLed at
random moments (three kills, each after at least one more file is done; the directory is polled),
and restarted each time. Checks:
  - no finished result is lost: every result present at a kill is still there, byte for byte;
  - no half-written file: every result JSON parses and every row is stored in rows.jsonl, no
    temporary is counted, and the stale temporaries are gone after the restart;
  - the restarts rerun nothing that was done (their progress says "done before");
  - the final results equal the uninterrupted ones (every JSON field but the wall time; the
    summary CSV byte for byte);
  - a batch directory of other settings is refused (exit 2, naming the setting).

usage: test_diagnose_kill.py TERRA_BINARY        (Python standard library only)
The environment variable TERRA_KILL_SEED fixes the random kill moments (it is printed either way).
"""
import glob
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import check, finish  # noqa: E402

TERRA = sys.argv[1]


tmp = tempfile.mkdtemp(prefix="terra_diagnose_kill_")
effects = ["slip_sinkage=0.5", "stress_peak_shift=0.1", "exit_rebound=0.2", "bulldozing=0.8", "tread_radius=0.01", None]
files = []
for k in range(24):
    path = os.path.join(tmp, "data%02d.csv" % k)
    cmd = [TERRA, "synth", "--load", "800,1000,1200" if k % 2 == 0 else "1000", "--seed", str(k + 1),
           "--out", path]
    if effects[k % len(effects)]:
        cmd += ["--effect", effects[k % len(effects)]]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    check("synth %d exit 0" % k, r.returncode == 0, r.stderr)
    files.append(path)


def batch(out):
    return [TERRA, "diagnose", "--batch", out, "--progress", "--data"] + files


def results(out):
    """name -> bytes of every finished result (its JSON exists)."""
    done = {}
    for j in glob.glob(os.path.join(out, "*.json")):
        if os.path.basename(j) == "batch.json":
            continue
        with open(j, "rb") as f:
            done[os.path.basename(j)] = f.read()
    return done


def without_time(text):
    d = json.loads(text)
    d.pop("seconds", None)
    return d


a = os.path.join(tmp, "A")
t0 = time.monotonic()
r = subprocess.run(batch(a), capture_output=True, text=True, timeout=900)
duration = time.monotonic() - t0
check("uninterrupted exit 0", r.returncode == 0, r.stderr[-2000:])
ref = results(a)
check("uninterrupted: one result per file", len(ref) == len(files), sorted(ref))
with open(os.path.join(a, "summary.csv")) as f:
    ref_summary = f.read()
check("summary: a header and one row per file", len(ref_summary.strip().split("\n")) == len(files) + 1, ref_summary)
check("several effects named", len({row.split(",")[3] for row in ref_summary.strip().split("\n")[1:]}) >= 4, ref_summary)

seed = int(os.environ.get("TERRA_KILL_SEED", str(random.randrange(1 << 30))))
rng = random.Random(seed)
print("kill seed %d (TERRA_KILL_SEED), uninterrupted run %.2f s" % (seed, duration), flush=True)
b = os.path.join(tmp, "B")
kills = 0
for attempt in range(3):
    before = len(results(b))
    if before >= len(files):
        break
    proc = subprocess.Popen(batch(b), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    # wait for at least one more finished file, then a random extra moment
    deadline = time.monotonic() + 600
    while len(results(b)) <= before and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.005)
    time.sleep(rng.uniform(0.0, 0.4) * duration)
    if proc.poll() is None:
        proc.send_signal(signal.SIGKILL)
        kills += 1
    proc.wait()
    done = results(b)
    # nothing half-written: every JSON parses, every row stored (rows.jsonl) is one complete line
    # (but for a torn last one, which the restart drops)
    with open(os.path.join(b, "rows.jsonl")) as f:
        stored = f.read().split("\n")
    check("kill %d: rows.jsonl has its key line" % attempt, stored[0].startswith("# key: terra diagnose batch rows v1;"),
          stored[0])
    rows = {}
    for line in stored[1:-1]:
        try:
            rec = json.loads(line)
            rows[rec["name"]] = rec["row"]
        except (ValueError, KeyError, TypeError):
            check("kill %d: stored row parses" % attempt, False, line)
    for name, text in done.items():
        try:
            json.loads(text)
            ok = True
        except ValueError:
            ok = False
        check("kill %d: %s parses" % (attempt, name), ok)
        check("kill %d: %s has its row" % (attempt, name), name[:-5] in rows, sorted(rows))
        if name[:-5] in rows:
            check("kill %d: %s row one line" % (attempt, name), "\n" not in rows[name[:-5]] and rows[name[:-5]].endswith(name),
                  rows[name[:-5]])
    # a restart keeps every finished result byte for byte and reruns none of them
    saved = dict(done)
    with open(os.path.join(b, ".fake.json.tmp999"), "w") as f:  # a stale temporary, as a kill mid-write leaves
        f.write('{"half": ')
    r = subprocess.run(batch(b), capture_output=True, text=True, timeout=900)
    check("restart %d exit 0" % attempt, r.returncode == 0, r.stderr[-2000:])
    check("restart %d: stale temporary removed" % attempt, not os.path.exists(os.path.join(b, ".fake.json.tmp999")))
    after = results(b)
    for name, text in saved.items():
        check("restart %d: %s kept byte for byte" % (attempt, name), after.get(name) == text)
    reused = r.stderr.count("(done before)")
    check("restart %d: the %d finished files not rerun" % (attempt, len(saved)), reused == len(saved),
          (reused, len(saved), r.stderr[-1500:]))
    # the next kill starts from a partial state again: remove the last results of this run
    if attempt < 2:
        fresh = sorted(set(after) - set(saved))
        for name in fresh[len(fresh) // 2:]:
            os.remove(os.path.join(b, name))

final = results(b)
check("final: one result per file", sorted(final) == sorted(ref), (sorted(final), sorted(ref)))
for name in ref:
    if name in final:
        check("final: %s equals the uninterrupted result" % name, without_time(final[name]) == without_time(ref[name]))
with open(os.path.join(b, "summary.csv")) as f:
    check("final: summary.csv equals the uninterrupted one", f.read() == ref_summary)
check("at least one kill landed mid-run", kills >= 1, kills)

# a directory of the earlier layout (each row in DIR/NAME.row, no rows.jsonl) resumes: every file
# done before, the rows moved into rows.jsonl, the same summary
legacy = os.path.join(tmp, "L")
os.makedirs(legacy)
for name, text in final.items():
    with open(os.path.join(legacy, name), "wb") as f:
        f.write(text)
with open(os.path.join(b, "batch.json"), "rb") as src, open(os.path.join(legacy, "batch.json"), "wb") as dst:
    dst.write(src.read())
for line in ref_summary.strip().split("\n")[1:]:
    with open(os.path.join(legacy, line.rsplit(",", 1)[1][:-5] + ".row"), "w") as f:
        f.write(line + "\n")
r = subprocess.run(batch(legacy), capture_output=True, text=True, timeout=900)
check("earlier layout: exit 0", r.returncode == 0, r.stderr[-2000:])
check("earlier layout: nothing rerun", r.stderr.count("(done before)") == len(files), r.stderr[-1500:])
with open(os.path.join(legacy, "summary.csv")) as f:
    check("earlier layout: the same summary", f.read() == ref_summary)
with open(os.path.join(legacy, "rows.jsonl")) as f:
    check("earlier layout: rows moved into rows.jsonl", len(f.read().strip().split("\n")) == len(files) + 1)

# another batch's directory is refused, naming the setting; nothing in it changes
r = subprocess.run(batch(b)[:-len(files)] + files[:2] + ["--alpha", "0.05"], capture_output=True, text=True, timeout=120)
check("other settings: exit 2", r.returncode == 2, (r.returncode, r.stderr))
check("other settings: names alpha and both values", "alpha" in r.stderr and "0.01" in r.stderr and "0.05" in r.stderr,
      r.stderr)
check("other settings: results untouched", results(b) == final)
# bad input stops the batch before any work
bad = os.path.join(tmp, "bad.csv")
with open(bad, "w") as f:
    f.write("slip,load_N,drawbar_pull_N\n0.1,1000,nan\n")
c = os.path.join(tmp, "C")
r = subprocess.run([TERRA, "diagnose", "--batch", c, "--data", files[0], bad], capture_output=True, text=True, timeout=120)
check("bad file: exit 2", r.returncode == 2, (r.returncode, r.stderr))
check("bad file: named", "bad.csv" in r.stderr, r.stderr)
check("bad file: nothing diagnosed", results(c) == {}, sorted(results(c)))
r = subprocess.run([TERRA, "diagnose", "--data", files[0], files[1]], capture_output=True, text=True, timeout=120)
check("several files without --batch: exit 2", r.returncode == 2 and "--batch" in r.stderr, r.stderr)

finish("%d kills" % kills)
