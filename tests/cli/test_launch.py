#!/usr/bin/env python3
"""terra launch: exit status, CSV columns, the PNG, the launch story and bad options.

Usage: test_launch.py TERRA_BINARY   (Python standard library only)
"""
import csv
import os
import subprocess
import sys
import tempfile

COLUMNS = ["case", "time_s", "speed_mps", "wheel_speed_radps", "slip", "drawbar_pull_N", "soil_torque_Nm",
           "motor_torque_Nm", "sinkage_m"]
TARGET = 0.3  # the default --target-slip

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def run(terra, args, cwd):
    return subprocess.run([terra, "launch", *args], cwd=cwd, capture_output=True, text=True, timeout=300)


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    terra = os.path.abspath(sys.argv[1])
    with tempfile.TemporaryDirectory() as d:
        r = run(terra, ["--out", "x.csv", "--plot", "x.png"], d)
        check(r.returncode == 0, f"terra launch exits 0 (got {r.returncode}: {r.stderr.strip()})")
        if r.returncode != 0:
            return 1
        for case in ("step", "ramp", "controller"):
            check(any(line.split()[:1] == [case] for line in r.stdout.splitlines()), f"summary has a row for {case}")
        with open(os.path.join(d, "x.png"), "rb") as f:
            check(f.read(8) == b"\x89PNG\r\n\x1a\n", "x.png is a PNG")
        with open(os.path.join(d, "x.csv"), newline="") as f:
            first = f.readline()
            check(first.startswith("# slip_convention: terra"), f"CSV names its slip convention ({first.strip()})")
            rows = list(csv.DictReader(f))
            header = list(rows[0].keys()) if rows else []
        check(header == COLUMNS, f"CSV columns {header}")
        by_case = {}
        for row in rows:
            by_case.setdefault(row["case"], []).append({k: float(v) for k, v in row.items() if k != "case"})
        check(sorted(by_case) == ["controller", "ramp", "step"], f"CSV cases {sorted(by_case)}")
        for case, s in by_case.items():
            check(len(s) == 4001 and abs(s[-1]["time_s"] - 4.0) < 1e-9, f"{case}: 4001 samples to 4 s")
        peak = {c: max(q["slip"] for q in s) for c, s in by_case.items()}
        check(peak["step"] > 0.9, f"step spins the wheel up: peak slip {peak['step']:.5f}")
        check(peak["ramp"] < peak["step"] - 0.05, f"ramp peak slip {peak['ramp']:.5f} < step {peak['step']:.5f} - 0.05")
        ctrl = by_case["controller"]
        half = [q for q in ctrl if q["time_s"] >= 2.0]
        err = sum(abs(q["slip"] - TARGET) for q in half) / len(half)
        # validation/README.md §3: mean error 7e-10 (the CSV's 10 digits resolve 1e-10); asserted below 2e-9
        check(err < 2e-9, f"controller mean |slip - {TARGET}| over the last half = {err:.3g} < 2e-9")
        # The launch table of validation/README.md §3 (peak slip, final speed, distance, final wheel speed), to its
        # last digit: each figure within half a unit of it.
        table = {"step": (0.943, 12.2, 26.0, 55), "ramp": (0.842, 11.2, 21.4, None), "controller": (0.300, 9.7, 19.3, 44)}
        summary = {}
        for line in r.stdout.splitlines():
            f = line.split()
            if f[:1] and f[0] in table and len(f) >= 5:
                summary[f[0]] = [float(x) for x in f[1:5]]
        for case, (peak_slip, speed, distance, omega) in table.items():
            got = summary.get(case)
            check(got is not None, f"summary row of {case}")
            if got is None:
                continue
            check(abs(got[0] - peak_slip) <= 5e-4, f"{case}: peak slip {got[0]} is the README's {peak_slip}")
            check(abs(got[1] - speed) <= 0.05, f"{case}: final speed {got[1]} m/s is the README's {speed}")
            check(abs(got[2] - distance) <= 0.05, f"{case}: distance {got[2]} m is the README's {distance}")
            if omega is not None:
                check(abs(got[3] - omega) <= 0.5, f"{case}: final wheel speed {got[3]} rad/s is the README's {omega}")
        check(all(0.0 <= q["motor_torque_Nm"] <= 1000.0 for q in ctrl), "controller torque within [0, T_max]")
        step = by_case["step"]
        check(step[-1]["speed_mps"] > step[0]["speed_mps"], "the step case gains speed")

        for args, option, value in ((["--mass", "-3"], "--mass", "-3"), (["--case", "step,drift"], "--case", "drift"),
                                    (["--target-slip", "1.5"], "--target-slip", "1.5")):
            r = run(terra, args + ["--quiet"], d)
            msg = r.stderr.strip()
            check(r.returncode == 2 and f"'{option}'" in msg and value in msg,
                  f"{' '.join(args)}: exit 2 naming the option and value (got {r.returncode}: {msg})")
    print(f"{len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
