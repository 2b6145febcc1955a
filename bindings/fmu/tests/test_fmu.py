"""The wheel FMU against terra solve, through a C master (fmu_master.c).

    test_fmu.py FMU_MASTER TERRA_WHEEL.fmu TERRA_CLI WORK_DIR

Checks, each of which fails the test:
- the master's description check (well-formed XML, every declared variable read back at its start,
  no undeclared value reference, an unknown GUID refused, fixed parameters and outputs not settable);
- Co-Simulation and Model Exchange outputs equal `terra solve --json --exact` to 1e-12 relative at
  driving, braked and locked points in both slip conventions, cold; warm-started steps to 1e-9;
- the slip from omega and v;
- bad parameters give fmi2Error with a logged message naming the field (or the file);
- a quarter vehicle braked to the stop on the FMU at 1 kHz stops within 1 % of `terra brake`'s
  distance (explicit Euler in the master against terra's RK4).
"""
import json
import math
import os
import subprocess
import sys

master, fmu, cli, work = sys.argv[1:5]
os.makedirs(work, exist_ok=True)
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def run_master(*args, expect_ok=True):
    p = subprocess.run([master, fmu, os.path.join(work, "fmu"), *args], capture_output=True, text=True)
    if expect_ok and p.returncode != 0:
        print(p.stdout, p.stderr)
        raise SystemExit(f"fmu_master {' '.join(args)} exited {p.returncode}")
    return p


def close(a, b, rel):
    return a == b or abs(a - b) <= rel * max(abs(a), abs(b))


KEYS = {"drawbar_pull": "drawbar_pull_N", "torque": "torque_Nm", "sinkage": "sinkage_m", "theta1": "theta1_rad",
        "theta_m": "theta_m_rad", "theta2": "theta2_rad", "thrust": "thrust_N", "resistance": "resistance_N",
        "dp_over_w": "dp_over_w", "load_check": "load_check_N"}


def terra_solve(load, slip, convention):
    args = [cli, "solve", "--load", repr(load), "--slip", repr(slip), "--json", "--exact"]
    if convention == 1:
        args += ["--slip-convention", "skid"]
    return json.loads(subprocess.run(args, capture_output=True, text=True, check=True).stdout)


# 1. The description and the binary.
p = run_master("check")
print(p.stdout.strip())
check("PASS" in p.stdout, "the master's check")

# 2. Outputs against terra solve: terra's convention first, then the skid convention (locked rows).
cases = [(load, slip, 0) for load in (500.0, 1000.0, 2500.0) for slip in (0.2, -0.6, -0.2, 0.0, 0.05, 0.5, 0.9)]
cases += [(load, slip, 1) for load in (500.0, 1000.0, 2500.0) for slip in (-1.0, -0.7, -0.3, 0.3, 1.0)]
case_file = os.path.join(work, "cases.txt")
with open(case_file, "w") as f:
    f.writelines(f"{load!r} {slip!r} {c}\n" for load, slip, c in cases)
expected = [terra_solve(*c) for c in cases]
for kind in ("solve", "me"):
    rows = [json.loads(line) for line in run_master(kind, case_file, "0").stdout.splitlines()]
    check(len(rows) == len(cases), f"{kind}: {len(rows)} rows for {len(cases)} cases")
    worst = 0.0
    for row, want, case in zip(rows, expected, cases):
        check(row["status"] == 0, f"{kind} {case}: status {row['status']}")
        for ours, theirs in KEYS.items():
            a, b = row[ours], want[theirs]
            worst = max(worst, abs(a - b) / max(abs(a), abs(b), 1e-300))
            check(close(a, b, 1e-12), f"{kind} {case}: {ours} {a!r} against terra solve's {b!r}")
        skid = want["slip"] if case[2] == 1 else (case[1] if case[1] >= 0 else case[1] / (1 - case[1]))
        check(close(row["skid"], skid, 1e-12), f"{kind} {case}: skid {row['skid']!r}, expected {skid!r}")
    print(f"{kind}: {len(rows)} points, worst relative difference from terra solve {worst:.3g}")

warm = [json.loads(line) for line in run_master("solve", case_file, "1").stdout.splitlines()]
worst = max(abs(r[k] - w[v]) / max(abs(w[v]), 1e-300) for r, w in zip(warm, expected) for k, v in KEYS.items()
            if w[v] != 0.0)
print(f"warm-started steps: worst relative difference {worst:.3g}")
check(worst <= 1e-9, f"warm start differs by {worst:.3g} (> 1e-9)")

# 3. The slip from the speeds: omega r = v / 0.8 is slip 0.2.
r = 0.316
v = 2.0
omega = v / (0.8 * r)
row = json.loads(run_master("speeds", "1000", repr(omega), repr(v)).stdout.splitlines()[-1])
skid = (omega * r - v) / max(v, omega * r)
want = terra_solve(1000.0, skid, 1)
check(close(row["skid"], skid, 1e-15), f"speeds: skid {row['skid']!r}, expected {skid!r}")
check(close(row["drawbar_pull"], want["drawbar_pull_N"], 1e-12), "speeds: drawbar pull")
row = json.loads(run_master("speeds", "1000", "0", "3").stdout.splitlines()[-1])
check(row["skid"] == -1.0 and row["status"] == 0, f"speeds: a locked wheel is skid -1 ({row})")

# 4. Bad parameters.
for kind, name, value, named in [("real", "soil.n", "-1", "soil.n"), ("real", "wheel.radius", "0", "wheel.radius"),
                                 ("real", "soil.friction_angle_deg", "nan", "soil.friction_angle_deg"),
                                 ("real", "wheel.width", "-0.2", "wheel.width"),
                                 ("integer", "soil.pressure_law", "7", "soil.pressure_law"),
                                 ("file", "model_file", "/nonexistent/soil.toml", "/nonexistent/soil.toml")]:
    p = run_master("bad", kind, name, value, expect_ok=False)
    check(p.returncode == 0 and named in p.stdout, f"bad {name} = {value}: {p.stdout.strip()} {p.stderr.strip()}")
    print(p.stdout.strip())

# 5. A quarter vehicle braking on the FMU at 1 kHz beside terra brake.
model = "soils/lete_sand.toml;wheels/205_55_R16_slick.toml;contact/seed_paper.toml"
ours = json.loads(run_master("brake", "10", "400", "1.5", "3000", model).stdout.splitlines()[-1])
theirs = json.loads(subprocess.run([cli, "brake", "--case", "step", "--json"], capture_output=True, text=True,
                                   check=True).stdout)["cases"][0]
print(f"braking on the FMU at 1 kHz: {ours['stopping_distance']:.4f} m in {ours['stopping_time']:.4f} s, "
      f"locked at {ours['lock_time']:.3f} s; terra brake: {theirs['stopping_distance_m']:.4f} m in "
      f"{theirs['stopping_time_s']:.4f} s, locked at {theirs['lock_time_s']:.3f} s")
check(close(ours["stopping_distance"], theirs["stopping_distance_m"], 0.01), "stopping distance within 1 %")
check(close(ours["stopping_time"], theirs["stopping_time_s"], 0.01), "stopping time within 1 %")
check(abs(ours["lock_time"] - theirs["lock_time_s"]) <= 0.005, "lock time within 5 ms")

# 6. And launching under a torque step and the power limit, beside terra launch (its final speed and
#    distance from the summary's table: case step).
ours = json.loads(run_master("launch", "0.1", "400", "1.5", "1000", "30000", "4", model).stdout.splitlines()[-1])
table = subprocess.run([cli, "launch", "--case", "step"], capture_output=True, text=True, check=True).stdout
step = next(line.split() for line in table.splitlines() if line.split()[:1] == ["step"])
final_v, distance = float(step[2]), float(step[3])
print(f"launching on the FMU at 1 kHz: {ours['final_speed']:.4f} m/s after {ours['distance']:.4f} m; "
      f"terra launch: {final_v:.4f} m/s after {distance:.4f} m")
check(close(ours["final_speed"], final_v, 0.01), "launch final speed within 1 %")
check(close(ours["distance"], distance, 0.01), "launch distance within 1 %")

if failures:
    print(f"{len(failures)} failed")
    sys.exit(1)
print("PASS")
