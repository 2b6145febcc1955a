#!/usr/bin/env python3
"""The diagnose workflow against data with hidden effects (issues 3 and 14, acceptance).

For every case below and every seed, `terra synth` writes measured-format data from the bundled
model with the case's hidden effect(s) (or none), noise and channels; `terra diagnose --json` must
name them. Asserts, over all seeds:
  - the hidden effect (both, where two) among the named `effects` in >= 95 % of the effect cases,
  - no §7 effect named in >= 98 % of the effect-free cases (false alarms <= 2 %; a base-parameter
    refit, e.g. of a K put off on purpose, is not a false alarm),
  - where an effect is named, held-out normalised RMSE after <= half of before (every case).
With fewer than 20 seeds (the sanitizer run's 3) the two rates are a sub-sample: each fails only
where it is significantly worse than its goal (one-sided exact binomial test, 5 %); the held-out
check stays per case.
The cases include 6-point single-load sets at 3 % noise with and without sigma columns, a base
parameter off and not refitted (K 2x), and two effects at once.
The time of each diagnosis is reported, not asserted (speed is shown by the benchmark
tests/bench/terra_bench.cpp, BM_diagnose_20_points_catalogue).
With --power FILE.png it also measures how the rate of naming each effect falls as its size
shrinks (all channels, two loads, the same noise), writes the curve and adds its table to the report.
Usage: study.py TERRA [--seeds N] [--jobs N] [--cases K,...] [--report FILE.md] [--csv FILE.csv] [--power FILE.png]
"""
import argparse
import math
import concurrent.futures
import csv
import json
import os
import subprocess
import sys
import tempfile

# name, hidden effect(s) (or None), extra synth args, diagnose --fit, extra --set for the diagnosed model
LOADS = "3000,5000"
SLIPS = "0.02:0.74:0.08"          # 10 slips x 2 loads = 20 points, 60 cells
NOISE = "0.03"                    # 1 sigma = 3 % of each channel's RMS
THREE_LOADS = ["--load", "2000,3500,5000", "--slip", "0.02:0.74:0.12"]   # 21 points: leave one load out
SIX = ["--load", "3000", "--slip", "0:0.6:0.12"]                          # 6 points at one load (a typical paper)
SIX_NS = SIX + ["--no-sigma"]                                             # ... and no sigma columns
K_OFF = ["soil.shear_modulus=0.05"]                                       # K 2x off, not refitted
LUGS = ["wheel.tread.lug_height=0.008", "wheel.tread.lug_count=60"]       # the slick given 8 mm lugs, 60 of them
LUG_SYNTH = [x for s in LUGS for x in ("--set", s)]
# braked rows: 9 slips from skid -0.8 to drive 0.8 in the skid convention, at the two loads (18 points)
BRAKED = ["--slip-convention", "skid", "--slip", "-0.8:0.8:0.2"]
# a rig test: 9 set points from the locked wheel to 0.9, 3 trials each, the load measured per trial
# (5 % scatter, not held), no sigma columns, no torque channel: the noise from the replicates
RIG = ["--slip-convention", "skid", "--slip", "-1,-0.7,-0.5,-0.2,0,0.25,0.5,0.75,0.9", "--load", "2000",
       "--replicates", "3", "--load-scatter", "0.05", "--no-sigma", "--channels", "drawbar_pull,sinkage"]
CASES = [
    ("slip_sinkage",      "slip_sinkage=0.08",       [], "", []),
    ("stress_peak_shift", "stress_peak_shift=0.05",  [], "", []),
    ("exit_rebound",      "exit_rebound=0.03",       [], "", []),
    ("bulldozing",        "bulldozing=6e4",          [], "", []),
    ("tread_radius",      "tread_radius=0.01",       [], "", []),
    ("slip_shear_modulus", "slip_shear_modulus=1.0", [], "", []),
    # the rate effect: 7 slips at one load, each at three forward speeds (a speed_m_s column)
    ("rate",              "rate=0.3",                ["--load", "3000", "--slip", "0.02:0.74:0.12",
                                                      "--speed", "0.5,1.5,3"], "", []),
    # a base parameter that is off (k_phi 30 % high in the diagnosed model) and refitted
    ("slip_sinkage",      "slip_sinkage=0.12",       [], "k_phi", ["soil.k_phi=1987000"]),
    ("bulldozing",        "bulldozing=6e4",          [], "k_phi", ["soil.k_phi=1987000"]),
    ("tread_radius",      "tread_radius=0.02",       [], "n", ["soil.n=1.0"]),
    # missing channels
    ("slip_sinkage",      "slip_sinkage=0.08",       ["--channels", "drawbar_pull,sinkage"], "", []),
    ("tread_radius",      "tread_radius=0.01",       ["--channels", "drawbar_pull,torque"], "", []),
    ("slip_sinkage",      "slip_sinkage=0.15",       ["--channels", "sinkage"], "", []),
    ("stress_peak_shift", "stress_peak_shift=0.05",  ["--missing", "0.3"], "", []),
    # three loads: folds leave one load out
    ("bulldozing",        "bulldozing=6e4",          THREE_LOADS, "", []),
    ("stress_peak_shift", "stress_peak_shift=0.08",  THREE_LOADS, "k_phi", []),
    # no sigma columns: the noise of each channel estimated
    ("slip_sinkage",      "slip_sinkage=0.12",       ["--no-sigma"], "k_phi", []),
    # 6 points at one load, 3 % noise, with and without sigma columns
    ("slip_sinkage",      "slip_sinkage=0.2",        SIX, "k_phi", []),
    ("slip_sinkage",      "slip_sinkage=0.2",        SIX_NS, "k_phi", []),
    ("stress_peak_shift", "stress_peak_shift=0.12",  SIX_NS, "k_phi", []),
    ("bulldozing",        "bulldozing=1.5e5",        SIX_NS, "", []),
    # a base parameter off and NOT refitted (K 2x): the hidden effect must be among those named
    ("slip_sinkage",      "slip_sinkage=0.12",       [], "k_phi", K_OFF),
    ("stress_peak_shift", "stress_peak_shift=0.08",  [], "k_phi", K_OFF),
    ("slip_sinkage",      "slip_sinkage=0.2",        SIX_NS, "k_phi", K_OFF),
    # two effects at once
    ("slip_sinkage+bulldozing", "slip_sinkage=0.08,bulldozing=6e4", [], "k_phi", []),
    # no effect: no effect may be named (a base-parameter refit may)
    ("none", None, [], "", []),
    ("none", None, [], "k_phi", ["soil.k_phi=1987000"]),
    ("none", None, ["--channels", "drawbar_pull,sinkage"], "", []),
    ("none", None, ["--noise", "0.08", "--no-sigma"], "", []),
    ("none", None, THREE_LOADS, "k_phi", []),
    ("none", None, SIX_NS, "k_phi", []),
    ("none", None, SIX, "k_phi", K_OFF),
    # (appended, so that the cases above keep their seeds) the lugs' passive thrust, on a wheel
    # with lugs (synthesised and diagnosed with them), and the same wheel without the effect
    ("lug_thrust",        "lug_thrust=0.15",         LUG_SYNTH, "", LUGS),
    ("lug_thrust",        "lug_thrust=0.15",         THREE_LOADS + LUG_SYNTH, "k_phi", LUGS),
    ("none", None, LUG_SYNTH, "", LUGS),
    # (appended) the braked wheel: the skid-side effects and the rim-soil interface on braked rows,
    # a rig test with replicates and the locked wheel, and the same without an effect
    ("two_sided_sinkage", "two_sided_sinkage=0.12", BRAKED, "", []),
    ("skid_sinkage",      "skid_sinkage=0.1",       BRAKED, "", []),
    ("skid_bulldozing",   "skid_bulldozing=2.5e5",  BRAKED, "", []),
    ("rim_friction",      "rim_friction=0.25",      [], "", []),
    ("rim_friction",      "rim_friction=0.25",      BRAKED, "", []),
    ("skid_sinkage",      "skid_sinkage=0.15",      RIG, "k_phi", []),
    ("two_sided_sinkage", "two_sided_sinkage=0.2", RIG, "k_phi", []),
    ("skid_sinkage",      "skid_sinkage=0.1",       BRAKED, "k_phi", K_OFF),
    ("none", None, BRAKED, "", []),
    ("none", None, BRAKED + ["--no-sigma"], "k_phi", []),
    ("none", None, RIG, "k_phi", []),
    # (appended) the soil the lugs throw at a forward speed (5 m/s: the slip speed 14 m/s at 74 %),
    # and the same lugged wheel at that speed without it
    ("lug_inertia",       "lug_inertia=0.02",       LUG_SYNTH + ["--speed", "5"], "", LUGS),
    ("none", None, LUG_SYNTH + ["--speed", "5"], "", LUGS),
]


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"FAILED ({r.returncode}): {' '.join(cmd)}\n{r.stderr}")
    return r.stdout


FULL_SEEDS = 20   # the study's size; fewer seeds are a sub-sample, judged by a binomial test


def binomial_cdf(k, n, p):
    """P(X <= k) for X ~ Binomial(n, p); 0 for k < 0."""
    return sum(math.comb(n, i) * p ** i * (1.0 - p) ** (n - i) for i in range(k + 1)) if k >= 0 else 0.0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("terra")
    ap.add_argument("--seeds", type=int, default=int(os.environ.get("TERRA_STUDY_SEEDS", "20")))
    ap.add_argument("--report")
    ap.add_argument("--csv")
    ap.add_argument("--power")
    ap.add_argument("--jobs", type=int, default=min(4, os.cpu_count() or 1), help="diagnoses run at once")
    ap.add_argument("--cases", help="comma-separated case numbers to run (default: all)")
    a = ap.parse_args()
    chosen = [int(k) for k in a.cases.split(",")] if a.cases else list(range(len(CASES)))

    def one(tmp, k, seed):
        truth, effect, synth_extra, fit, sets = CASES[k]
        data = os.path.join(tmp, f"c{k}_s{seed}.csv")
        cmd = [a.terra, "synth", "--seed", str(1000 * k + seed), "--out", data]
        for flag, default in (("--load", LOADS), ("--slip", SLIPS), ("--noise", NOISE)):
            if flag not in synth_extra:
                cmd += [flag, default]
        for e in (effect.split(",") if effect else []):
            cmd += ["--effect", e]
        run(cmd + synth_extra)
        dcmd = [a.terra, "diagnose", "--data", data, "--json"]
        if fit:
            dcmd += ["--fit", fit]
        for s in sets:
            dcmd += ["--set", s]
        j = json.loads(run(dcmd))
        return dict(case=k, truth=truth, effect=effect or "none", fit=fit,
                    extra=" ".join(synth_extra + [f"--set {s}" for s in sets]), seed=seed,
                    named=j["effect"], effects=j["effects"], refits=j["refits"],
                    hb=j["holdout_rmse_before"], ha=j["holdout_rmse_after"],
                    rb=j["rmse_before"], ra=j["rmse_after"], seconds=j["seconds"])

    with tempfile.TemporaryDirectory() as tmp:
        with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:  # noqa: the rows below
            rows = list(pool.map(lambda ks: one(tmp, *ks),
                                 [(k, seed) for k in chosen for seed in range(1, a.seeds + 1)]))
    slowest = max(r["seconds"] for r in rows)

    eff = [r for r in rows if r["truth"] != "none"]
    clean = [r for r in rows if r["truth"] == "none"]
    for r in rows:
        r["hit"] = r["truth"] != "none" and set(r["truth"].split("+")) <= set(r["effects"])
    named = sum(r["hit"] for r in eff) / max(len(eff), 1)
    false_alarm = sum(bool(r["effects"]) for r in clean) / max(len(clean), 1)
    shrink = [r["ha"] / r["hb"] for r in eff if r["hit"]]
    worst_shrink = max(shrink) if shrink else float("inf")

    lines = ["| case | hidden effect | --fit | data | named correctly | base refits taken | "
             "mean held-out RMSE before → after |",
             "|---|---|---|---|---|---|---|"]
    for k, (truth, effect, synth_extra, fit, sets) in enumerate(CASES):
        rs = [r for r in rows if r["case"] == k]
        if not rs:
            continue
        ok = sum(r["hit"] if truth != "none" else not r["effects"] for r in rs)
        hb = sum(r["hb"] for r in rs) / len(rs)
        ha = sum(r["ha"] for r in rs) / len(rs)
        wrong = sorted({"+".join(r["effects"]) or "none" for r in rs
                        if (not r["hit"] if truth != "none" else r["effects"])})
        refits = sorted({"+".join(r["refits"]) for r in rs if r["refits"]})
        lines.append(f"| {k} | {effect or 'none'} | {fit or '-'} | {rs[0]['extra'] or 'all channels'} | "
                     f"{ok}/{len(rs)}{' (else ' + ', '.join(wrong) + ')' if wrong else ''} | {', '.join(refits) or '-'} | "
                     f"{hb:.3g} → {ha:.3g} |")
    # 6-point sets without sigma and no effect (at most 1 false alarm in 20), and a K 2x off and not
    # refitted (the hidden effect among those named in at least 90 %)
    six_clean = [r for r in clean if CASES[r["case"]][2] == SIX_NS]
    six_false = sum(bool(r["effects"]) for r in six_clean)
    k_off = [r for r in eff if CASES[r["case"]][4] == K_OFF]
    k_off_hit = sum(r["hit"] for r in k_off)
    summary = (f"effect named correctly: {100 * named:.1f} % of {len(eff)} (goal >= 95 %); "
               f"false alarms: {100 * false_alarm:.1f} % of {len(clean)} (goal <= 2 %); "
               f"worst held-out RMSE after/before where named: {worst_shrink:.3f} (goal <= 0.5); "
               f"slowest diagnosis {slowest:.2f} s; 6-point sets without sigma, no effect: {six_false} false alarm(s) in "
               f"{len(six_clean)} (goal <= 1 in 20); K 2x off, not refitted: the effect named in {k_off_hit} of "
               f"{len(k_off)} (goal >= 90 %)")
    print("\n".join(lines))
    print(summary)
    if a.report:
        with open(a.report, "w") as f:
            f.write(f"Seeds per case: {a.seeds}; loads {LOADS} N; slips {SLIPS}; noise {NOISE} of RMS.\n\n")
            f.write("\n".join(lines) + "\n\n" + summary + "\n")
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            w.writerows(rows)
    failed = []
    if a.seeds >= FULL_SEEDS:
        if named < 0.95:
            failed.append("named < 95 %")
        if false_alarm > 0.02:
            failed.append("false alarms > 2 %")
        if six_false > len(six_clean) / 20:
            failed.append("6-point sets without sigma: more than 1 false alarm in 20")
        if k_off and k_off_hit < 0.9 * len(k_off):
            failed.append("K off: the effect named in < 90 %")
    else:
        # A sub-sample (the sanitizer run's few seeds): a rate fails only where it is significantly
        # worse than its goal, by a one-sided exact binomial test at 5 %.
        hits, misses = round(named * len(eff)), round(false_alarm * len(clean))
        p_named = binomial_cdf(hits, len(eff), 0.95)                 # P(X <= hits | 95 % met)
        p_false = 1.0 - binomial_cdf(misses - 1, len(clean), 0.02)   # P(X >= misses | 2 % met)
        print(f"{a.seeds} seeds (< {FULL_SEEDS}): named {hits}/{len(eff)}, P = {p_named:.3g} under the 95 % goal; "
              f"false alarms {misses}/{len(clean)}, P = {p_false:.3g} under the 2 % goal (each must be >= 0.05)")
        if p_named < 0.05:
            failed.append("named significantly below 95 %")
        if p_false < 0.05:
            failed.append("false alarms significantly above 2 %")
        if 1.0 - binomial_cdf(six_false - 1, len(six_clean), 0.05) < 0.05:
            failed.append("6-point false alarms significantly above 1 in 20")
        if k_off and binomial_cdf(k_off_hit, len(k_off), 0.9) < 0.05:
            failed.append("K off: the effect named significantly below 90 %")
    if worst_shrink > 0.5:
        failed.append("held-out RMSE not halved")
    if a.power:
        power_lines = power_curve(a)
        if a.report:
            with open(a.report, "a") as f:
                f.write("\n" + "\n".join(power_lines) + "\n")
    print("study:", "FAILED " + "; ".join(failed) if failed else "passed")
    return 1 if failed else 0


POWER = [("slip_sinkage", 0.08), ("stress_peak_shift", 0.05), ("exit_rebound", 0.03), ("bulldozing", 6e4),
         ("tread_radius", 0.01), ("slip_shear_modulus", 1.0)]
FRACTIONS = [0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1.0]


def power_curve(a):
    """Rate of naming each effect against its size (a fraction of the study's magnitude)."""
    rates = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, full in POWER:
            for frac in FRACTIONS:
                hits = 0
                for seed in range(1, a.seeds + 1):
                    data = os.path.join(tmp, "p.csv")
                    run([a.terra, "synth", "--load", LOADS, "--slip", SLIPS, "--noise", NOISE, "--seed",
                         str(50000 + seed), "--effect", f"{name}={full * frac:g}", "--out", data])
                    j = json.loads(run([a.terra, "diagnose", "--data", data, "--json"]))
                    hits += j["effect"] == name
                rates[(name, frac)] = hits / a.seeds
    lines = ["Rate of naming the effect against its size (fraction of the magnitude above; "
             f"{a.seeds} seeds each):", "",
             "| effect | " + " | ".join(f"{f:g}" for f in FRACTIONS) + " |",
             "|---|" + "---|" * len(FRACTIONS)]
    for name, full in POWER:
        lines.append(f"| {name} (1 = {full:g}) | " + " | ".join(f"{rates[(name, f)]:.2f}" for f in FRACTIONS) + " |")
    print("\n".join(lines))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for name, full in POWER:
        ax.plot(FRACTIONS, [rates[(name, f)] for f in FRACTIONS], marker="o", label=f"{name} (1 = {full:g})")
    ax.axhline(0.9, color="grey", lw=0.8, ls="--")
    ax.set_xlabel("effect size, fraction of the study's magnitude")
    ax.set_ylabel("rate named correctly")
    ax.set_title(f"diagnose: detection against effect size (noise {NOISE} of RMS, 20 points)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    tmp_png = a.power + ".tmp.png"
    fig.savefig(tmp_png, dpi=110)
    os.replace(tmp_png, a.power)
    return lines


if __name__ == "__main__":
    sys.exit(main())
