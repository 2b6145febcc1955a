#!/usr/bin/env python3
"""`terra dem repose --coarse`: the angle rises across the seed's Table 2 levels 2, 4, 6 (restitution,
static and rolling friction rising together), the JSON keys, the PNG side view, the CSV monitor, and bad options
(exit 2, the message names the option, its value and the rule).

usage: test_repose_cli.py TERRA_BINARY [SEEDS_PER_LEVEL]      (Python standard library only)
"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import check, finish  # noqa: E402

TERRA = sys.argv[1]
SEEDS = sys.argv[2] if len(sys.argv) > 2 else "2"


def run(*args, timeout=500):
    return subprocess.run([TERRA, "dem", "repose", *args], capture_output=True, text=True, timeout=timeout)


tmp = tempfile.mkdtemp(prefix="terra_repose_")
levels = (("2", "0.27", "0.852", "0.1"), ("4", "0.51", "1.676", "0.2"), ("6", "0.75", "2.5", "0.3"))
angles = []
for no, e, mus, mur in levels:
    png = os.path.join(tmp, "level%s.png" % no)
    r = run("--coarse", "--restitution", e, "--static-friction", mus, "--rolling-friction", mur, "--seeds", SEEDS,
            "--threads", "2", "--json", "--plot", png)
    check("level %s exit 0" % no, r.returncode == 0, r.stderr)
    d = json.loads(r.stdout) if r.returncode == 0 else {}
    for key in ("angle_mean_deg", "angle_sd_deg", "angles_deg", "settings", "particles", "runs"):
        check("key " + key, key in d, sorted(d))
    check("angles per seed", len(d.get("angles_deg", [])) == int(SEEDS), d.get("angles_deg"))
    st = d.get("settings", {})
    check("settings echo", st.get("rolling_friction") == float(mur) and st.get("coarse") is True, st)
    check("png written", os.path.exists(png) and os.path.getsize(png) > 1000 and not os.path.exists(png + ".tmp"))
    angles.append(d.get("angle_mean_deg", float("nan")))
    print("level %s (e %s, mu_s %s, mu_r %s): %s deg, per seed %s" % (no, e, mus, mur, d.get("angle_mean_deg"),
                                                                       d.get("angles_deg")))
check("angle rises 2 -> 4", angles[0] < angles[1], angles)
check("angle rises 4 -> 6", angles[1] < angles[2], angles)
check("angle rises clearly 2 -> 6 (> 3 deg)", angles[2] - angles[0] > 3.0, angles)

r = run("--coarse", "--seeds", "1", "--no-plot")
check("table", r.returncode == 0 and "angle of repose" in r.stdout and "seed" in r.stdout, r.stdout + r.stderr)

# The floor is a setting (the seed names no material for it): a floor with the sand's own friction
# holds the heap's foot, and the heap stands steeper than on steel (coarse, 2 seeds: 31.2 against
# 33.6 deg when written, with the lift and cylinder settings changed as well).
steel = run("--coarse", "--seeds", "2", "--threads", "2", "--no-plot", "--json")
sandy = run("--coarse", "--seeds", "2", "--threads", "2", "--no-plot", "--json", "--floor-friction", "1.89",
            "--floor-rolling-friction", "0.283", "--lift-speed", "0.4", "--cylinder-friction", "0.3")
check("floor runs exit 0", steel.returncode == 0 and sandy.returncode == 0, steel.stderr + sandy.stderr)
if steel.returncode == 0 and sandy.returncode == 0:
    a, b = json.loads(steel.stdout), json.loads(sandy.stdout)
    st = b["settings"]
    check("floor settings echo", (st["floor_static_friction"], st["floor_rolling_friction"], st["lift_speed_m_s"],
                                  st["cylinder_static_friction"]) == (1.89, 0.283, 0.4, 0.3), st)
    check("default floor is steel", (a["settings"]["floor_static_friction"], a["settings"]["floor_rolling_friction"])
          == (0.5, 0.05), a["settings"])
    check("a sand-like floor holds a steeper heap (> 1 deg)", b["angle_mean_deg"] > a["angle_mean_deg"] + 1.0,
          (a["angles_deg"], b["angles_deg"]))

# --floor sand: a base covered with the same sand, the sand-floor contact the sand's own (whatever
# the level), echoed as run; the heap stands steeper than on steel (coarse, 2 seeds: 31.2 against
# 33.1 deg when written).
own = run("--coarse", "--seeds", "2", "--threads", "2", "--no-plot", "--json", "--floor", "sand")
check("floor sand exit 0", own.returncode == 0, own.stderr)
if own.returncode == 0 and steel.returncode == 0:
    a, c = json.loads(steel.stdout), json.loads(own.stdout)
    st = c["settings"]
    check("floor sand echo", (st["floor"], st["floor_restitution"], st["floor_static_friction"], st["floor_rolling_friction"])
          == ("sand", st["restitution"], st["static_friction"], st["rolling_friction"]), st)
    check("default floor echo", (a["settings"]["floor"], a["settings"]["floor_restitution"]) == ("steel", 0.6), a["settings"])
    check("a floor of the same sand holds a steeper heap (> 1 deg)", c["angle_mean_deg"] > a["angle_mean_deg"] + 1.0,
          (a["angles_deg"], c["angles_deg"]))
# At full size the default floor is of the same sand: its frictions come only with --floor steel.
r = run("--floor-friction", "1.2", "--no-plot")
check("full size: --floor-friction without --floor steel exits 2", r.returncode == 2 and "--floor-friction" in r.stderr
      and "1.2" in r.stderr and "--floor steel" in r.stderr, (r.returncode, r.stderr))

# Sizes and time step are settings: radii uniform in R (1 +- 0.2) and a tenth of the Rayleigh time of
# the smallest sphere (about 0.8 R of ~870), so the step is 0.1 / 0.2 x 0.8 = 0.40 of the default's.
fine = run("--coarse", "--seeds", "1", "--no-plot", "--json", "--radius-spread", "0.2", "--time-step-fraction", "0.1")
check("spread run exit 0", fine.returncode == 0 and steel.returncode == 0, fine.stderr)
if fine.returncode == 0 and steel.returncode == 0:
    c, a = json.loads(fine.stdout), json.loads(steel.stdout)
    check("spread and step echo", (c["settings"]["radius_spread"], c["settings"]["rayleigh_fraction"]) == (0.2, 0.1)
          and (a["settings"]["radius_spread"], a["settings"]["rayleigh_fraction"]) == (0.0, 0.2), c["settings"])
    # The ring profile: rings one diameter wide, none above the heap's top, and the foot the first
    # ring past the peak whose mean is below one diameter.
    run0, dia = a["runs"][0], 2.0 * a["settings"]["radius_m"]
    pr, pz = run0["profile_r_m"], run0["profile_z_m"]
    check("profile rings", len(pr) == len(pz) > 5 and all(abs(b - a_ - dia) < 1e-9 for a_, b in zip(pr, pr[1:])), pr[:4])
    check("profile below the heap's top", max(pz) <= run0["heap_height_m"] + 1e-12, (max(pz), run0["heap_height_m"]))
    k_peak = pz.index(max(pz))
    k_foot = next(k for k in range(k_peak + 1, len(pz)) if pz[k] < dia)
    check("profile foot is the heap's radius", abs(pr[k_foot] - 0.5 * dia - run0["heap_radius_m"]) < 1e-9,
          (pr[k_foot], run0["heap_radius_m"]))
    ratio = c["settings"]["time_step_s"] / a["settings"]["time_step_s"]
    check("the step follows the smallest sphere (0.400 to 0.405 of the default's)", 0.400 <= ratio <= 0.405, ratio)

# The lift criterion: by default the column is lifted at rest (kinetic energy per sphere below
# 1e-4 m g R); with --lift-energy-ratio 100 as soon as it has fallen, so earlier and with more energy.
early = run("--coarse", "--seeds", "1", "--no-plot", "--json", "--lift-energy-ratio", "100")
check("early lift exit 0", early.returncode == 0 and steel.returncode == 0, early.stderr)
if early.returncode == 0 and steel.returncode == 0:
    e, a = json.loads(early.stdout)["runs"][0], json.loads(steel.stdout)["runs"][0]
    check("lift ratio echo", (json.loads(early.stdout)["settings"]["lift_energy_ratio"],
                               json.loads(steel.stdout)["settings"]["lift_energy_ratio"]) == (100, 1e-4), e)
    check("default lift at rest", 0 < a["lift_energy_ratio"] < 1e-4 and a["lift_start_s"] > 0.1, a)
    check("early lift is earlier and less at rest", e["lift_start_s"] < a["lift_start_s"]
          and e["lift_energy_ratio"] > 1e-4, (e["lift_start_s"], a["lift_start_s"], e["lift_energy_ratio"]))

# --lift-time 0: the lift starts at once, the column still falling from its insertion.
now = run("--coarse", "--seeds", "1", "--no-plot", "--json", "--lift-time", "0")
check("lift at once exit 0", now.returncode == 0, now.stderr)
if now.returncode == 0:
    n = json.loads(now.stdout)
    check("lift time echo", n["settings"]["lift_time_s"] == 0 and json.loads(steel.stdout)["settings"]["lift_time_s"] == -1,
          n["settings"])
    check("fill friction echo (default: the sand's own, -1)",
          (json.loads(steel.stdout)["settings"]["fill_static_friction"], json.loads(steel.stdout)["settings"]["fill_rolling_friction"])
          == (-1, -1), json.loads(steel.stdout)["settings"])
    check("lift at once starts at t 0 and still makes a heap", n["runs"][0]["lift_start_s"] == 0
          and n["angle_mean_deg"] > 5, (n["runs"][0]["lift_start_s"], n["angle_mean_deg"]))

# The CSV monitor: every 0.01 s the floor and cylinder loads; at rest the floor carries the sand.
prefix = os.path.join(tmp, "mon")
r = run("--coarse", "--seeds", "1", "--first-seed", "3", "--no-plot", "--json", "--monitor", prefix)
check("monitor run exit 0", r.returncode == 0, r.stderr)
csv_path = prefix + ".seed3.csv"
rows = []
if os.path.exists(csv_path):
    with open(csv_path) as f:
        header = f.readline().strip().split(",")
        rows = [dict(zip(header, map(float, line.split(",")))) for line in f]
check("monitor columns", rows and "floor_fz_N" in rows[0] and "cylinder_fz_N" in rows[0], rows[:1])
times = [row["t_s"] for row in rows]
check("monitor every 0.01 s", len(rows) > 50 and all(0.009 < b - a < 0.02 for a, b in zip(times, times[1:])), times[:5])
if r.returncode == 0 and rows:
    d = json.loads(r.stdout)
    st = d["settings"]
    weight = d["particles"] * st["density_kg_m3"] * 4.0 / 3.0 * 3.141592653589793 * st["radius_m"] ** 3 * 9.81
    check("floor carries the heap's weight at rest (2 %)", abs(-rows[-1]["floor_fz_N"] - weight) < 0.02 * weight,
          (rows[-1]["floor_fz_N"], weight))
    check("the lifted cylinder is clear at rest", rows[-1]["cylinder_contacts"] == 0, rows[-1])

for args, option, value in ((["--seeds", "0"], "--seeds", "0"), (["--threads", "0"], "--threads", "0"),
                            (["--restitution", "1.5"], "--restitution", "1.5"),
                            (["--static-friction", "-1"], "--static-friction", "-1"),
                            (["--rolling-friction", "-0.2"], "--rolling-friction", "-0.2"),
                            (["--plot", os.path.join(tmp, "missing", "x.png")], "--plot", "missing"),
                            (["--monitor", os.path.join(tmp, "missing", "m")], "--monitor", "missing"),
                            (["--youngs-modulus", "10"], "--youngs-modulus", "10"),
                            (["--radius", "-0.002"], "--radius", "-0.002"),
                            (["--fill-height", "0.3"], "--fill-height", "0.3"),
                            (["--lift-speed", "0"], "--lift-speed", "0"),
                            (["--cylinder-friction", "-0.5"], "--cylinder-friction", "-0.5"),
                            (["--floor-friction", "-1"], "--floor-friction", "-1"),
                            (["--floor-rolling-friction", "-0.1"], "--floor-rolling-friction", "-0.1"),
                            (["--floor", "wood"], "--floor", "wood"),
                            (["--floor", "sand", "--floor-friction", "1"], "--floor", "sand"),
                            (["--radius-spread", "0.5"], "--radius-spread", "0.5"),
                            (["--time-step-fraction", "0.7"], "--time-step-fraction", "0.7"),
                            (["--lift-energy-ratio", "0"], "--lift-energy-ratio", "0"),
                            (["--lift-time", "9"], "--lift-time", "9"),
                            (["--fill-friction", "-0.5"], "--fill-friction", "-0.5"),
                            (["--fill-rolling-friction", "-2"], "--fill-rolling-friction", "-2")):
    r = run("--coarse", *args)
    check("bad %s exit 2" % option, r.returncode == 2, (r.returncode, r.stderr))
    check("bad %s message" % option, option in r.stderr and value in r.stderr and "must" in r.stderr, r.stderr)

finish()
