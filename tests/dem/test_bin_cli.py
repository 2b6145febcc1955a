#!/usr/bin/env python3
"""`terra dem tire / bin / sweep` at the smoke scale: the tire STL; a sweep at 0 and 30 % slip whose
physics could fail (the tire carries the load within 10 % at steady state, drawbar pull rises from
0 to 30 % slip, the driven tire sinks more than the lowered one... see checks); the sweep resumes
from its point store without rerunning a finished point and refuses a store made with other
settings; `dem bin` with an STL tire writes its summary, series, PNGs and VTK; bad options exit 2
naming the option, its value and the rule.

usage: test_bin_cli.py TERRA_BINARY      (Python standard library only)
"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import check, finish  # noqa: E402

TERRA = sys.argv[1]


def run(*args, timeout=900):
    return subprocess.run([TERRA, "dem", *args], capture_output=True, text=True, timeout=timeout)


tmp = tempfile.mkdtemp(prefix="terra_bin_")
beds = os.path.join(tmp, "beds")

# The tire as STL.
stl = os.path.join(tmp, "treaded.stl")
r = run("tire", "--tread", "treaded", "--out", stl, "--json")
check("tire exit 0", r.returncode == 0, r.stderr)
d = json.loads(r.stdout) if r.returncode == 0 else {}
check("tire triangles", d.get("triangles", 0) > 1000 and d.get("grooves") == 66 and d.get("circ_grooves") == 4, d)
check("tire stl written", os.path.exists(stl) and os.path.getsize(stl) == 84 + 50 * d.get("triangles", 0))

# The sweep: 0 and 30 % slip.
out = os.path.join(tmp, "sweep")
args = ("sweep", "--scale", "smoke", "--slips", "0:0.3:0.3", "--out", out, "--work", beds, "--json", "--threads", "2")
r = run(*args)
check("sweep exit 0", r.returncode == 0, r.stderr)
d = json.loads(r.stdout) if r.returncode == 0 else {}
pts = d.get("points", [])
check("two points", len(pts) == 2, pts)
for key in ("drawbar_pull_N", "drawbar_pull_N_sd", "vertical_force_N", "vertical_force_N_sd", "torque_Nm", "torque_Nm_sd",
            "sinkage_m", "sinkage_m_sd", "sinkage_touch_m", "sinkage_touch_m_sd", "steady"):
    check("key " + key, all(key in p for p in pts), pts)
check("steady is true or false", all(isinstance(p.get("steady"), bool) for p in pts), pts)
for run_ in d.get("runs", []):
    for key in ("steady", "drawbar_pull_drift_N", "drawbar_pull_drift_ci_N", "sinkage_drift_m", "sinkage_drift_ci_m",
                "touch_z_m", "lowered_sinkage_touch_m"):
        check("run key " + key, key in run_, sorted(run_))
    # the touch height is where the highest grain under the tire is met: above the mean surface + r
    check("touch sinkage >= sinkage from the mean surface at slip %g" % run_["slip"],
          run_["sinkage_touch_m"] >= run_["sinkage_m"], run_)
    check("the drift's interval is positive at slip %g" % run_["slip"], run_["drawbar_pull_drift_ci_N"] > 0, run_)
    check("steady iff both drifts within their interval at slip %g" % run_["slip"],
          run_["steady"] == (abs(run_["drawbar_pull_drift_N"]) <= run_["drawbar_pull_drift_ci_N"]
                             and abs(run_["sinkage_drift_m"]) <= run_["sinkage_drift_ci_m"]), run_)
check("the rubber's contact in the JSON", set(d.get("rubber", {})) == {"restitution", "static_friction", "rolling_friction"},
      d.get("rubber"))
sweep_rubber = d.get("rubber", {})
if len(pts) == 2:
    p0, p3 = pts
    print("slip 0: DP %.1f N, Fz %.1f N, T %.1f N m, z %.1f mm" % (p0["drawbar_pull_N"], p0["vertical_force_N"],
                                                               p0["torque_Nm"], 1e3 * p0["sinkage_m"]))
    print("slip 0.3: DP %.1f N, Fz %.1f N, T %.1f N m, z %.1f mm" % (p3["drawbar_pull_N"], p3["vertical_force_N"],
                                                                 p3["torque_Nm"], 1e3 * p3["sinkage_m"]))
    for p in pts:
        check("carries the load within 10 %% at slip %g" % p["slip"], abs(p["vertical_force_N"] - 1000.0) < 100.0, p)
        check("sinks at slip %g" % p["slip"], p["sinkage_m"] > 0.0, p)
    check("drawbar pull rises from 0 to 30 % slip", p3["drawbar_pull_N"] > p0["drawbar_pull_N"] + 50.0, (p0, p3))
    check("a driven tire needs more torque at 30 % slip", p3["torque_Nm"] > p0["torque_Nm"], (p0, p3))
    check("towed at 0 slip: rolling resistance (DP < 0)", p0["drawbar_pull_N"] < 0.0, p0)
for f in ("points.csv", "sweep.csv", "sweep.png", "series_slip0.000_seed1.csv", "series_slip0.300_seed1.csv"):
    check("sweep wrote " + f, os.path.exists(os.path.join(out, f)), os.listdir(out) if os.path.isdir(out) else out)
for point in ("slip0.000_seed1", "slip0.300_seed1"):  # each point's figures and flow field
    for f in ("force.png", "sinkage.png", "flow.png", "flow.vtk", "side.png", "trajectories.png"):
        path = os.path.join(out, point, f)
        check("sweep wrote %s/%s" % (point, f), os.path.exists(path) and os.path.getsize(path) > 500, path)
check("no partial series left", not any(f.endswith(".part") or f.endswith(".tmp") for f in os.listdir(out)))

# Resume: nothing to run again, the same numbers.
r = run(*args)
check("resume exit 0", r.returncode == 0, r.stderr)
d2 = json.loads(r.stdout) if r.returncode == 0 else {}
check("resume reran nothing", d2.get("resumed_points") == 2 and d2.get("runs") == [], d2.get("runs"))
check("resume: the same points", d2.get("points") == pts, (d2.get("points"), pts))

# A store made with other settings is refused.
r = run("sweep", "--scale", "smoke", "--slips", "0:0.3:0.3", "--out", out, "--work", beds, "--load", "900")
check("other settings refused (exit 2)", r.returncode == 2 and "other settings" in r.stderr and "points.csv" in r.stderr,
      (r.returncode, r.stderr))

# The sand-rubber friction is in the store's key (a store of another friction is refused), and it
# is the slick tire's lever: at 30 % slip a higher friction than the calibrated default gives more pull.
r = run("sweep", "--scale", "smoke", "--slips", "0:0.3:0.3", "--out", out, "--work", beds, "--rubber-friction", "0.5")
check("other rubber friction refused (exit 2)", r.returncode == 2 and "points.csv" in r.stderr, (r.returncode, r.stderr))
high = os.path.join(tmp, "high")
r = run("bin", "--scale", "smoke", "--slip", "0.3", "--out", high, "--work", beds, "--json", "--no-plot", "--rubber-friction", "0.5")
check("bin at rubber friction 0.5 exit 0", r.returncode == 0, r.stderr)
dh = json.loads(r.stdout) if r.returncode == 0 else {}
if len(pts) == 2 and dh:
    print("slip 0.3, rubber friction 0.5: DP %.1f N (default %.1f N)" % (dh["drawbar_pull_N"], pts[1]["drawbar_pull_N"]))
    check("the default is the calibrated 0.2", sweep_rubber.get("static_friction") == 0.2, sweep_rubber)
    check("higher rubber friction, more pull", dh["drawbar_pull_N"] > pts[1]["drawbar_pull_N"] + 20.0, (dh, pts[1]))
    check("the friction reported", dh["rubber"]["static_friction"] == 0.5, dh.get("rubber"))

# A store of the first version (instant start, no rubber settings in its key) is refused, naming it.
old = os.path.join(tmp, "old")
os.makedirs(old)
with open(os.path.join(old, "points.csv"), "w") as f:
    f.write("# key: terra dem sweep v1; terra sand bed v1; seed 0; ...\n")
r = run("sweep", "--scale", "smoke", "--slips", "0.3", "--out", old, "--work", beds)
check("v1 store refused (exit 2)", r.returncode == 2 and "points.csv" in r.stderr and "v1" in r.stderr, (r.returncode, r.stderr))

# One run with the STL tire: the summary, series, PNGs, VTK.
one = os.path.join(tmp, "bin")
r = run("bin", "--scale", "smoke", "--tire", stl, "--slip", "0.3", "--out", one, "--work", beds, "--json")
check("bin with an STL tire exit 0", r.returncode == 0, r.stderr)
d = json.loads(r.stdout) if r.returncode == 0 else {}
for key in ("drawbar_pull_N", "drawbar_pull_N_sd", "vertical_force_N", "torque_Nm", "sinkage_m", "sinkage_m_sd", "runs"):
    check("bin key " + key, key in d, sorted(d))
for f in ("force.png", "sinkage.png", "flow.png", "flow.vtk", "side.png", "trajectories.png", "final.vtk", "tire_final.stl",
          "series_slip0.300_seed1.csv"):
    check("bin wrote " + f, os.path.exists(os.path.join(one, f)) and os.path.getsize(os.path.join(one, f)) > 200, f)
with open(os.path.join(one, "series_slip0.300_seed1.csv")) as f:
    header = f.readline().strip().split(",")
    rows = [dict(zip(header, map(float, line.split(",")))) for line in f]
times = [row["t_s"] for row in rows]
check("series every 0.01 s", len(rows) > 20 and all(0.009 < b - a < 0.011 for a, b in zip(times, times[1:])), times[:4])
check("series has both stages", {row["stage"] for row in rows} == {2.0, 3.0}, set(row["stage"] for row in rows))

for args, option, value in ((["bin", "--slip", "1.2"], "--slip", "1.2"), (["bin", "--scale", "huge"], "--scale", "huge"),
                            (["bin", "--tire", "wooden"], "--tire", "wooden"), (["sweep", "--seeds", "0"], "--seeds", "0"),
                            (["tire", "--tread", "treaded", "--groove-width", "0.5"], "--groove-width", "0.5"),
                            (["bin", "--rubber-friction", "-0.2"], "--rubber-friction", "-0.2"),
                            (["bin", "--rubber-restitution", "0"], "--rubber-restitution", "0"),
                            (["bin", "--ramp-time", "-1"], "--ramp-time", "-1"),
                            (["bin", "--bin-length", "-1"], "--bin-length", "-1"),
                            (["bin", "--grain-radius", "0"], "--grain-radius", "0"),
                            (["bin", "--scale", "smoke", "--ramp-time", "5"], "--ramp-time", "5")):
    r = run(*args, "--out", os.path.join(tmp, "bad"))
    check("bad %s exit 2" % option, r.returncode == 2, (r.returncode, r.stderr))
    check("bad %s message" % option, option in r.stderr and value in r.stderr and "must" in r.stderr, r.stderr)

finish()
