#!/usr/bin/env python3
"""`terra dem bench`: JSON keys, --replicate, --vtk, the timing bed of validation/dem/bench, and bad
options (exit 2, the message names the option, its value and the rule; a bad data file names file:line).

usage: test_bench_cli.py TERRA_BINARY      (Python standard library only)
"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import check, finish  # noqa: E402

TERRA = sys.argv[1]


def run(*args):
    return subprocess.run([TERRA, "dem", "bench", *args], capture_output=True, text=True, timeout=120)


tmp = tempfile.mkdtemp(prefix="terra_bench_")
data = os.path.join(tmp, "small.data")
# 4 x 4 x 2 spheres of diameter 4 mm resting on the floor and on each other (overlaps near the
# 0.3 um that gravity gives, so the top layer does not bounce off), box 20 mm periodic.
lines = []
k = 0
for layer in range(2):
    for j in range(4):
        for i in range(4):
            k += 1
            lines.append("%d 1 0.004 2650 %.7f %.7f %.7f 0 0 0" % (k, 0.0025 + 0.005 * i, 0.0025 + 0.005 * j,
                                                                    0.0019997 + 0.0039997 * layer))
with open(data, "w") as f:
    f.write("LAMMPS data file\n\n%d atoms\n1 atom types\n\n0 0.02 xlo xhi\n0 0.02 ylo yhi\n0 0.1 zlo zhi\n\n"
            "Atoms # sphere\n\n%s\n" % (k, "\n".join(lines)))

vtk = os.path.join(tmp, "state.vtk")
r = run("--data", data, "--steps", "50", "--threads", "2", "--json", "--vtk", vtk)
check("exit 0", r.returncode == 0, r.stderr)
d = json.loads(r.stdout) if r.returncode == 0 else {}
for key in ("particle_steps_per_second", "particles", "steps", "threads", "seconds", "contacts_per_particle"):
    check("key " + key, key in d, sorted(d))
check("particles", d.get("particles") == 32, d.get("particles"))
check("steps", d.get("steps") == 50 and d.get("threads") == 2, d)
check("rate positive", d.get("particle_steps_per_second", 0) > 0, d)
check("contacts", d.get("contacts_per_particle", 0) > 0.5, d.get("contacts_per_particle"))
check("floor contacts", d.get("floor_contacts") == 16, d.get("floor_contacts"))
check("vtk written", os.path.exists(vtk) and not os.path.exists(vtk + ".tmp"))
with open(vtk) as f:
    head = f.read(200)
check("vtk header", head.startswith("# vtk DataFile Version 3.0") and "POLYDATA" in head, head)

r = run("--data", data, "--steps", "10", "--replicate", "2,3", "--json")
d = json.loads(r.stdout) if r.returncode == 0 else {}
check("replicate", d.get("particles") == 32 * 6 and d.get("replicate") == [2, 3], r.stdout + r.stderr)

r = run("--data", data, "--steps", "10")
check("table", r.returncode == 0 and "particle-steps per second" in r.stdout, r.stdout + r.stderr)
r = run("--data", data, "--steps", "200", "--progress", "--json")
check("progress goes to stderr only", r.returncode == 0 and json.loads(r.stdout)["steps"] == 200, r.stderr)

for args, option, value in ((["--threads", "0"], "--threads", "0"), (["--steps", "0"], "--steps", "0"),
                            (["--replicate", "0,2"], "--replicate", "0,2"), (["--replicate", "3"], "--replicate", "3"),
                            (["--dt", "-1e-6"], "--dt", "-1e-06"), (["--scheme", "magic"], "--scheme", "magic")):
    r = run("--data", data, *args)
    check("bad %s exit 2" % option, r.returncode == 2, (r.returncode, r.stderr))
    check("bad %s message" % option, option in r.stderr and value in r.stderr and "must" in r.stderr, r.stderr)

r = run("--data", os.path.join(tmp, "missing.data"))
check("missing data exit 2", r.returncode == 2 and "--data" in r.stderr and "missing.data" in r.stderr, r.stderr)

# The timing bed of validation/dem/bench (tests/dem/bench.sh): as its README states, 20,825 spheres
# of 4 mm resting with about 4.2 contacts each, some of them on the floor.
bed = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "validation", "dem", "bench", "settled.data")
r = run("--data", bed, "--steps", "5", "--threads", "2", "--json")
d = json.loads(r.stdout) if r.returncode == 0 else {}
check("bench bed exit 0", r.returncode == 0, r.stderr)
check("bench bed: 20825 spheres", d.get("particles") == 20825, d.get("particles"))
check("bench bed: about 4.2 contacts per sphere", 4.15 <= d.get("contacts_per_particle", 0) < 4.25,
      d.get("contacts_per_particle"))
check("bench bed: floor contacts", d.get("floor_contacts", 0) > 1000, d.get("floor_contacts"))
check("bench bed: batch by default", d.get("batch") is True, d.get("batch"))
# The contacts one pair after the other (the reference path): the same state to the printed digits.
r = run("--data", bed, "--steps", "5", "--threads", "2", "--json", "--one-by-one")
e = json.loads(r.stdout) if r.returncode == 0 else {}
check("--one-by-one", r.returncode == 0 and e.get("batch") is False, r.stdout + r.stderr)
check("--one-by-one: the same kinetic energy", e.get("kinetic_energy_J") == d.get("kinetic_energy_J"),
      (e.get("kinetic_energy_J"), d.get("kinetic_energy_J")))

bad = os.path.join(tmp, "bad.data")
with open(bad, "w") as f:
    f.write("t\n\n1 atoms\n1 atom types\n0 0.02 xlo xhi\n0 0.02 ylo yhi\n0 0.1 zlo zhi\n\nAtoms # sphere\n\n"
            "1 1 0.004 2650 0.01 0.01\n")
r = run("--data", bad)
check("bad data exit 2", r.returncode == 2 and "bad.data:11" in r.stderr and "Atoms" in r.stderr, r.stderr)

finish()
