#!/usr/bin/env python3
"""LIGGGHTS' `rolling_friction cdt` against the analytic stops that terra's CdtRolling meets
(tests/dem/test_dem_contact.cpp, "Rolling laws, analytic stops"): two spheres with fixed centres
(`fix setforce 0 0 0`, at rest) and a fixed overlap, mu_s = 0, no gravity, and one sphere on a
plane, each run in LIGGGHTS 3.8 and read back from a dump of every step:

- the same spin (both about y): cdt never brakes them (the relative spin is zero);
- opposite spins: each stops at t = I w0 / (mu_r F_n R*), R* = R/2 between equal spheres;
- a torsional spin (one sphere about the normal, the other at rest), torsionTorque on: the torque
  shares it, both at w0/2 at t = I (w0/2) / (mu_r F_n R*); torsionTorque off: untouched;
- a sphere spinning on a plane (rolling): it stops at t = I w0 / (mu_r F_n R), R* = R on a wall.

F_n = 4/3 E* sqrt(R*) delta^1.5 (Hertz, the elastic force that cdt reads). Within 1 % of the
analytic times (the step is 0.15 % of the shortest). Without LIGGGHTS on PATH this test FAILS,
naming the program (CI installs it: .ci/install-deps).

usage: test_liggghts_rolling.py        (Python standard library only)
"""
import math
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import check, finish  # noqa: E402

R, DELTA, RHO, E, NU, MU_R, DT = 2e-3, 1e-5, 2650.0, 1e7, 0.3, 0.3, 1e-6
W0 = 10.0
MASS = RHO * 4.0 / 3.0 * math.pi * R ** 3
INERTIA = 0.4 * MASS * R * R
E_STAR = E / (2.0 * (1.0 - NU * NU))  # two bodies of the same material (the wall is type 1 too)


def hertz(r_eff):
    return 4.0 / 3.0 * E_STAR * math.sqrt(r_eff) * DELTA ** 1.5


def deck(spins, torsion, wall, steps):
    """in.spin and spin.data of one case: spins [(wx, wy, wz), ...]; the normal is x (pair) or z (wall)."""
    atoms, vels = [], []
    if wall:
        atoms.append("1 1 %.17g %.17g 0 0 %.17g" % (2 * R, RHO, R - DELTA))
    else:
        for k, x in enumerate((-(R - DELTA / 2), R - DELTA / 2)):
            atoms.append("%d 1 %.17g %.17g %.17g 0 0" % (k + 1, 2 * R, RHO, x))
    for k, w in enumerate(spins):
        vels.append("%d 0 0 0 %.17g %.17g %.17g" % ((k + 1,) + tuple(w)))
    data = ("LIGGGHTS data\n\n%d atoms\n1 atom types\n\n-0.01 0.01 xlo xhi\n-0.01 0.01 ylo yhi\n%s zlo zhi\n\n"
            "Atoms\n\n%s\n\nVelocities\n\n%s\n") % (len(atoms), "0 0.01" if wall else "-0.01 0.01", "\n".join(atoms), "\n".join(vels))
    tq = "on" if torsion else "off"
    model = "model hertz tangential history rolling_friction cdt"
    text = "\n".join([
        "atom_style sphere", "atom_modify map array", "boundary f f f", "newton off", "communicate single vel yes", "units si",
        "read_data spin.data", "neighbor 0.001 bin", "neigh_modify delay 0",
        "fix m1 all property/global youngsModulus peratomtype %.17g" % E,
        "fix m2 all property/global poissonsRatio peratomtype %.17g" % NU,
        "fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5",
        "fix m4 all property/global coefficientFriction peratomtypepair 1 0.0",
        "fix m5 all property/global coefficientRollingFriction peratomtypepair 1 %.17g" % MU_R,
        "pair_style gran %s torsionTorque %s" % (model, tq), "pair_coeff * *",
        "timestep %.17g" % DT,
        ("fix floor all wall/gran %s primitive type 1 zplane 0.0 torsionTorque %s" % (model, tq)) if wall else "",
        "fix integ all nve/sphere", "fix hold all setforce 0.0 0.0 0.0",
        "dump d all custom 1 spin.dump id omegax omegay omegaz", "dump_modify d sort id",
        "run %d" % steps, ""])
    return text, data


def run_case(tmp, name, spins, torsion=False, wall=False, steps=2000):
    d = os.path.join(tmp, name)
    os.makedirs(d)
    text, data = deck(spins, torsion, wall, steps)
    open(os.path.join(d, "in.spin"), "w").write(text)
    open(os.path.join(d, "spin.data"), "w").write(data)
    p = subprocess.run(["liggghts", "-in", "in.spin", "-log", "log.spin"], cwd=d, capture_output=True, text=True, timeout=300)
    ok = p.returncode == 0 and "ERROR" not in p.stdout
    check("liggghts runs %s" % name, ok, (p.stdout + p.stderr)[-1200:])
    series = {}  # atom id -> [(step, (wx, wy, wz))]
    if ok:
        step, lines = None, open(os.path.join(d, "spin.dump")).read().split("\n")
        k = 0
        while k < len(lines):
            if lines[k].startswith("ITEM: TIMESTEP"):
                step = int(lines[k + 1])
                k += 2
            elif lines[k].startswith("ITEM: ATOMS"):
                k += 1
                while k < len(lines) and lines[k] and not lines[k].startswith("ITEM"):
                    w = lines[k].split()
                    series.setdefault(int(w[0]), []).append((step, tuple(float(v) for v in w[1:4])))
                    k += 1
            else:
                k += 1
    return series


def crossing(series, axis, level, sign=1.0):
    """When sign * the spin component along axis reaches level (s): from the straight line fitted by
    least squares to the constant-torque decay while it is above level + 10 % of w0 (near the stop
    the constant torque makes the spin chatter about it by one step's change, which a first
    crossing would misread)."""
    pts = [(DT * step, sign * w[axis]) for step, w in series if sign * w[axis] > level + 0.1 * W0]
    if len(pts) < 10:
        return None
    n = len(pts)
    mt = sum(t for t, _ in pts) / n
    mw = sum(w for _, w in pts) / n
    slope = sum((t - mt) * (w - mw) for t, w in pts) / sum((t - mt) ** 2 for t, _ in pts)
    if not slope < 0.0:
        return None
    return mt + (level - mw) / slope


def near(a, b, tol=0.01):
    return a is not None and abs(a - b) <= tol * abs(b)


if shutil.which("liggghts") is None:
    check("liggghts on PATH (install it: .ci/install-deps installs liggghts and openmpi-bin)", False, os.environ.get("PATH"))
    finish()

tmp = tempfile.mkdtemp(prefix="terra_liggghts_rolling_")
r_pair = R / 2.0
t_pair = INERTIA * W0 / (MU_R * hertz(r_pair) * r_pair)

s = run_case(tmp, "same", [(0, W0, 0), (0, W0, 0)])
if s:
    end = [s[1][-1][1][1], s[2][-1][1][1]]
    # within 1 %: LIGGGHTS applies the tangential damping once, in the run's setup (no history yet,
    # so the spring is not above the zero cap of mu_s = 0): a 0.2 % kick, then nothing
    steady = all(abs(a[1][1] - b[1][1]) < 1e-12 for a, b in zip(s[1][1:], s[1][2:]))
    check("same spin: cdt never brakes it (within 1 %; constant after the setup step)",
          all(abs(w - W0) < 0.01 * W0 for w in end) and steady, end)

s = run_case(tmp, "opposite", [(0, W0, 0), (0, -W0, 0)])
if s:
    t1 = crossing(s[1], 1, 0.0)
    t2 = crossing(s[2], 1, 0.0, sign=-1.0)
    check("opposite spins: both stop at I w0 / (mu_r F R*) within 1 %", near(t1, t_pair) and near(t2, t_pair), (t1, t2, t_pair))

s = run_case(tmp, "torsion_on", [(W0, 0, 0), (0, 0, 0)], torsion=True)
if s:
    t_half = 0.5 * t_pair
    t1 = crossing(s[1], 0, 0.5 * W0)
    end = [s[1][-1][1][0], s[2][-1][1][0]]
    check("torsion on: the spin shared, w0/2 at I (w0/2) / (mu_r F R*) within 1 %", near(t1, t_half), (t1, t_half))
    check("torsion on: both end at w0/2 within 1 %", all(abs(w - 0.5 * W0) <= 0.01 * 0.5 * W0 for w in end), end)

s = run_case(tmp, "torsion_off", [(W0, 0, 0), (0, 0, 0)], torsion=False)
if s:
    end = [s[1][-1][1][0], s[2][-1][1][0]]
    check("torsion off: the spin about the normal is not braked", abs(end[0] - W0) < 0.01 * W0 and abs(end[1]) < 0.01 * W0, end)

s = run_case(tmp, "plane", [(0, W0, 0)], wall=True)
if s:
    t_plane = INERTIA * W0 / (MU_R * hertz(R) * R)
    t1 = crossing(s[1], 1, 0.0)
    check("a sphere on a plane stops at I w0 / (mu_r F R) within 1 %", near(t1, t_plane), (t1, t_plane))

shutil.rmtree(tmp, ignore_errors=True)
finish()
