#!/usr/bin/env python3
"""`terra dem collide`: JSON keys and values (Chung & Ooi 2011 Tests 1 and 4), the table, and a bad
option (exit 2, the message names the option and its value).

usage: test_collide.py TERRA_BINARY      (Python standard library only)
"""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import check, finish  # noqa: E402

TERRA = sys.argv[1]


def run(*args):
    return subprocess.run([TERRA, "dem", "collide", *args], capture_output=True, text=True, timeout=60)


def close(got, want, tol):
    return got is not None and abs(got - want) <= tol * abs(want)


GLASS = ["--radius", "0.01", "--youngs-modulus", "48e9", "--poisson", "0.2", "--density", "2800", "--speed", "20"]
ALUMINA = ["--radius", "0.0025", "--youngs-modulus", "380e9", "--poisson", "0.23", "--density", "4000",
           "--speed", "3.9", "--plane", "--restitution", "0.98", "--friction", "0.092"]

# Test 1, glass: two spheres R 10 mm at ±10 m/s.
r = run(*GLASS, "--json")
check("glass exit 0", r.returncode == 0, r.stderr)
d = json.loads(r.stdout) if r.returncode == 0 else {}
for key in ("max_overlap_m", "max_force_N", "contact_time_s", "restitution_out", "tangential_restitution",
            "spin_out_rad_s", "tangential_velocity_out_m_s", "time_step_s"):
    check("key " + key, key in d, sorted(d))
check("glass max overlap", close(d.get("max_overlap_m"), 274.11e-6, 5e-3), d.get("max_overlap_m"))
check("glass max force", close(d.get("max_force_N"), 10.697e3, 5e-3), d.get("max_force_N"))
check("glass contact time", close(d.get("contact_time_s"), 40.34e-6, 5e-3), d.get("contact_time_s"))
check("glass restitution", close(d.get("restitution_out"), 1.0, 1e-4), d.get("restitution_out"))
check("normal impact: no tangential restitution", d.get("tangential_restitution", 0) is None)
check("normal impact: no spin", d.get("spin_out_rad_s") == 0)

# Test 4 at 45 degrees: gross sliding on a rigid plane.
r = run(*ALUMINA, "--angle", "45", "--json")
check("oblique exit 0", r.returncode == 0, r.stderr)
d = json.loads(r.stdout) if r.returncode == 0 else {}
check("oblique tangential restitution", close(d.get("tangential_restitution"), 0.8178, 1e-2),
      d.get("tangential_restitution"))
check("oblique spin", close(d.get("spin_out_rad_s"), 502.3, 1e-2), d.get("spin_out_rad_s"))

# Without --json: a short table.
r = run(*GLASS)
check("table exit 0", r.returncode == 0, r.stderr)
check("table rows", "max overlap" in r.stdout and "contact time" in r.stdout, r.stdout)

# Bad input: exit 2 and the message names the option and its value.
bad = list(GLASS)
bad[1] = "-0.01"
r = run(*bad, "--json")
check("bad radius exit 2", r.returncode == 2, r.returncode)
check("bad radius message", "--radius" in r.stderr and "-0.01" in r.stderr, r.stderr)
r = run(*GLASS, "--restitution", "1.5")
check("bad restitution exit 2", r.returncode == 2 and "--restitution" in r.stderr and "1.5" in r.stderr, r.stderr)
r = run("--radius", "0.01")
check("missing option exit 2", r.returncode == 2, r.returncode)

finish()
