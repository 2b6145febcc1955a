#!/usr/bin/env python3
"""The diagnose workflow on data of the kind published single-wheel tests give (issue 14, real data).

Each set: 6 points at one load, slip 0-0.6, no sigma columns, the sinkage growing 3-6x from slip 0
to 0.6 while the model's is flat, and a misfit of the drawbar pull's shape that no candidate is
(a hump added to the pull, or the pull of another shear modulus). Two kinds:
  - made by `terra synth` from a bundled soil with a hidden slip_sinkage, then the pull distorted
    (several soils, loads and seeds; 3 % noise of each channel's RMS);
  - hand-made "digitised" sets shaped like published rigid-wheel tests on sand (Wong & Reece 1967,
    Ding et al. 2011 figures: pull rising and saturating, torque rising, sinkage 3-6x).
For every set, with --fit k_phi and with --fit k_phi,n,shear_modulus, asserts:
  - an effect is named,
  - the updated model's sinkage at 60 % slip is at least twice that at 0 %,
  - its held-out error is at most 0.8x the base model's.
Usage: real_like.py TERRA [--report FILE.md] [--keep DIR]
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
MODELS = os.path.join(HERE, "..", "..", "models")
SLIPS = [0.0, 0.1, 0.2, 0.3, 0.45, 0.6]


def model(soil, wheel="ishigami2007", contact=None):
    m = [os.path.join(MODELS, "soils", soil + ".toml"), os.path.join(MODELS, "wheels", wheel + ".toml")]
    if contact:
        m.append(os.path.join(MODELS, "contact", contact + ".toml"))
    return m


# name, soil model, load, hidden slip_sinkage, pull distortion (hump: fraction of W; or truth K factor),
# channels, seed
SYNTH = [
    ("lete_hump", "lete_sand", 100, 0.5, ("hump", 0.10), "drawbar_pull,torque,sinkage", 1),
    ("lete_hump_nt", "lete_sand", 100, 0.6, ("hump", 0.12), "drawbar_pull,sinkage", 2),
    ("lete_K3", "lete_sand", 80, 0.55, ("K", 3.0), "drawbar_pull,torque,sinkage", 3),
    ("lete_K03", "lete_sand", 120, 0.7, ("K", 0.4), "drawbar_pull,sinkage", 4),
    ("lete_hump_s5", "lete_sand", 100, 0.45, ("hump", -0.08), "drawbar_pull,torque,sinkage", 5),
    ("dry_hump", "dry_sand", 60, 0.6, ("hump", 0.10), "drawbar_pull,torque,sinkage", 6),
    ("loam_K2", "sandy_loam", 100, 0.8, ("K", 2.0), "drawbar_pull,torque,sinkage", 7),
]

# Hand-made "digitised" sets: load, columns per slip (drawbar pull N, torque N m or None, sinkage m), soil model.
HAND = [
    # a small rigid wheel on loose sand (Ding et al. 2011-like): DP/W -0.10..0.33, sinkage 6 -> 24 mm
    ("hand_ding_like", "lete_sand", 100,
     [(-10.0, 1.1, 0.0060), (6.0, 2.2, 0.0085), (15.0, 3.0, 0.0112), (21.0, 3.6, 0.0140), (27.0, 4.3, 0.0185),
      (31.0, 4.8, 0.0240)]),
    # Wong & Reece-like: pull saturating early, sinkage 4 -> 15 mm, no torque
    ("hand_wong_like", "lete_sand", 120,
     [(-8.0, None, 0.0040), (12.0, None, 0.0056), (22.0, None, 0.0075), (27.0, None, 0.0094), (30.0, None, 0.0120),
      (31.0, None, 0.0150)]),
    # Ishigami-like on Toyoura sand (a Reece-law soil: --fit k_phi means its k_phi_prime): sinkage
    # 8 -> 31 mm, the model's level 35 mm (a synth set there cannot grow 3x within n(i) <= 3)
    ("hand_toyoura_like", "toyoura_sand", 60,
     [(-6.0, 0.9, 0.008), (3.0, 1.6, 0.011), (9.0, 2.1, 0.014), (13.0, 2.5, 0.018), (17.0, 2.9, 0.024),
      (19.0, 3.2, 0.031)]),
    # dry sand, a heavier wheel: sinkage 5 -> 25 mm (5x)
    ("hand_dry_like", "dry_sand", 150,
     [(-15.0, 2.0, 0.0050), (10.0, 3.4, 0.0080), (25.0, 4.6, 0.0115), (34.0, 5.5, 0.0150), (41.0, 6.5, 0.0200),
      (44.0, 7.2, 0.0250)]),
]


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"FAILED ({r.returncode}): {' '.join(cmd)}\n{r.stderr}")
    return r.stdout


def read_csv(path):
    rows, head = [], None
    for line in open(path):
        if line.startswith("#") or not line.strip():
            continue
        f = line.strip().split(",")
        if head is None:
            head = f
        else:
            rows.append(dict(zip(head, f)))
    return head, rows


def write_csv(path, head, rows, comment):
    with open(path, "w") as f:
        f.write(f"# {comment}\n")
        f.write(",".join(head) + "\n")
        for r in rows:
            f.write(",".join(r.get(h, "") for h in head) + "\n")


def make_synth(terra, tmp, name, soil, load, n1, distortion, channels, seed):
    slips = ",".join(f"{s:g}" for s in SLIPS)
    clean = os.path.join(tmp, name + "_clean.csv")
    kind, amount = distortion
    truth = model(soil)
    sets = []
    if kind == "K":
        k = float([l for l in open(truth[0]) if l.startswith("shear_modulus")][0].split("=")[1].split("#")[0])
        sets = ["--set", f"soil.shear_modulus={k * amount:g}"]
    # the slip list as START:STOP:STEP does not give 0.45: synth each slip and join
    head, rows = None, []
    for k, s in enumerate(SLIPS):
        out = os.path.join(tmp, f"{name}_{k}.csv")
        run([terra, "synth", "--model", *truth, *sets, "--effect", f"slip_sinkage={n1}", "--load", str(load),
             "--slip", f"{s}:{s}:1", "--noise", "0.03", "--no-sigma", "--seed", str(100 * seed + k), "--channels",
             channels, "--out", out])
        h, r = read_csv(out)
        head = h
        rows += r
    if kind == "hump":
        for r in rows:
            s = float(r["slip"])
            r["drawbar_pull_N"] = f"{float(r['drawbar_pull_N']) + amount * load * 4 * (s / 0.6) * (1 - s / 0.6):.6g}"
    path = os.path.join(tmp, name + ".csv")
    write_csv(path, head, rows, f"made by terra synth: {soil}, slip_sinkage={n1}, pull distortion {kind} {amount}")
    return path, model(soil)


def make_hand(tmp, name, soil, load, pts):
    has_t = pts[0][1] is not None
    head = ["slip", "load_N", "drawbar_pull_N"] + (["torque_Nm"] if has_t else []) + ["sinkage_m"]
    rows = []
    for s, (dp, t, z) in zip(SLIPS, pts):
        r = {"slip": f"{s:g}", "load_N": f"{load:g}", "drawbar_pull_N": f"{dp:g}", "sinkage_m": f"{z:g}"}
        if has_t:
            r["torque_Nm"] = f"{t:g}"
        rows.append(r)
    path = os.path.join(tmp, name + ".csv")
    write_csv(path, head, rows, "hand-made to the shape of published rigid-wheel tests (not measured)")
    return path, model(soil)


def sinkage(terra, mfile, load, slip):
    return json.loads(run([terra, "solve", "--model", mfile, "--load", str(load), "--slip", str(slip), "--json"]))[
        "sinkage_m"]


# Both fits of every set; TERRA_REAL_LIKE_FITS=k_phi runs the first alone (the sanitizer run in .ci/test:
# the same assertions on half the diagnoses; the release run keeps both).
FITS = tuple(os.environ.get("TERRA_REAL_LIKE_FITS", "k_phi;k_phi,n,shear_modulus").split(";"))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("terra")
    ap.add_argument("--report")
    ap.add_argument("--keep")
    a = ap.parse_args()
    results = []
    with tempfile.TemporaryDirectory() as tmp0:
        tmp = a.keep or tmp0
        os.makedirs(tmp, exist_ok=True)
        sets = [(n, load, *make_synth(a.terra, tmp, n, soil, load, n1, d, ch, seed))
                for (n, soil, load, n1, d, ch, seed) in SYNTH]
        sets += [(n, load, *make_hand(tmp, n, soil, load, pts)) for (n, soil, load, pts) in HAND]
        for name, load, data, mdl in sets:
            _, rows = read_csv(data)
            z = [float(r["sinkage_m"]) for r in rows]
            growth = z[-1] / z[0]
            for fit in FITS:
                out = os.path.join(tmp, f"{name}_{fit.replace(',', '_')}.toml")
                j = json.loads(run([a.terra, "diagnose", "--model", *mdl, "--data", data, "--fit", fit, "--json",
                                    "--out-model", out]))
                ratio = sinkage(a.terra, out, load, 0.6) / sinkage(a.terra, out, load, 0.0)
                ho = j["holdout_rmse_after"] / j["holdout_rmse_before"]
                ok = j["effect"] != "none" and ratio >= 2.0 and ho <= 0.8
                results.append(dict(name=name, fit=fit, growth=growth, effects=j["effects"], refits=j["refits"],
                                    held=[h["name"] for h in j["held"]], ratio=ratio, ho=ho, ok=ok,
                                    seconds=j["seconds"]))
    lines = ["| set | measured z(0.6)/z(0) | --fit | held | named | refits | model z(0.6)/z(0) | held-out after/before | ok |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in results:
        lines.append(f"| {r['name']} | {r['growth']:.2f} | {r['fit']} | {', '.join(r['held']) or '-'} | "
                     f"{', '.join(r['effects']) or 'none'} | {', '.join(r['refits']) or '-'} | {r['ratio']:.2f} | "
                     f"{r['ho']:.3f} | {'yes' if r['ok'] else 'NO'} |")
    passed = sum(r["ok"] for r in results)
    summary = f"{passed} of {len(results)} diagnoses pass (an effect named, model z(0.6)/z(0) >= 2, held-out <= 0.8x)"
    print("\n".join(lines))
    print(summary)
    if a.report:
        with open(a.report, "w") as f:
            f.write("\n".join(lines) + "\n\n" + summary + "\n")
    print("real_like:", "passed" if passed == len(results) else "FAILED")
    return 0 if passed == len(results) else 1


if __name__ == "__main__":
    sys.exit(main())
