#!/usr/bin/env python3
"""`terra bevameter fit`: synthetic plate sinkage and shear-box CSVs made from a known soil (n, k_c, k_phi, c,
phi, K) are fitted back (exactly without noise; within 4 SE with 2 % noise); the soil file it writes is the
JSON's values and `terra solve --model` reads it (the wheel's answer on it is the one on the true soil); the
PNG is written; bad files and options exit 2 naming the file, the line, the field, its value and the rule.

usage: test_bevameter_fit.py TERRA_BINARY MODELS_DIR      (Python standard library only)
"""
import json
import math
import os
import random
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import check, finish  # noqa: E402

TERRA, MODELS = sys.argv[1], sys.argv[2]
WHEEL = os.path.join(MODELS, "wheels", "205_55_R16_slick.toml")
CONTACT = os.path.join(MODELS, "contact", "seed_paper.toml")

TRUE = {"n": 0.9, "k_c": 1.5e4, "k_phi": 9.0e5, "c": 600.0, "phi_deg": 30.0, "K": 0.012}
WIDTHS = (0.05, 0.1)
SIGMAS = (5e3, 10e3, 20e3)


def run(*args):
    return subprocess.run([TERRA, *args], capture_output=True, text=True, timeout=120)


def tau_max(s):
    return TRUE["c"] + s * math.tan(math.radians(TRUE["phi_deg"]))


def write_csvs(d, noise, rng):
    plates, shear = os.path.join(d, "plates.csv"), os.path.join(d, "shear.csv")
    with open(plates, "w") as f:
        f.write("# synthetic plate sinkage\nplate_width_m,sinkage_m,pressure_Pa\n")
        for b in WIDTHS:
            for k in range(0, 41):  # z = 0 included: not fitted (ln z)
                z = 0.001 * k
                f.write("%r,%r,%r\n" % (b, z, (TRUE["k_c"] / b + TRUE["k_phi"]) * z ** TRUE["n"] * math.exp(noise * rng.gauss(0, 1))))
    with open(shear, "w") as f:
        f.write("normal_stress_Pa,shear_displacement_m,shear_stress_Pa\n")
        for s in SIGMAS:
            for k in range(0, 61):
                j = 0.001 * k
                f.write("%r,%r,%r\n" % (s, j, tau_max(s) * -math.expm1(-j / TRUE["K"]) + noise * tau_max(s) * rng.gauss(0, 1)))
    return plates, shear


def solve(model_files):
    r = run("solve", "--model", *model_files, "--load", "3000", "--slip", "0.2", "--json")
    return json.loads(r.stdout) if r.returncode == 0 else {"error": r.stderr}


tmp = tempfile.mkdtemp(prefix="terra_bevafit_")
rng = random.Random(17)
se_key = {"n": "n_se", "k_c": "k_c_se", "k_phi": "k_phi_se", "c": "c_se", "phi_deg": "phi_se_deg", "K": "K_se"}

# 1. Exact curves: the soil back (Bekker to 1e-8, K, c, phi to 1e-5 relative).
plates, shear = write_csvs(tmp, 0.0, rng)
soil, png = os.path.join(tmp, "soil.toml"), os.path.join(tmp, "fit.png")
r = run("bevameter", "fit", "--plates", plates, "--shear", shear, "--out", soil, "--plot", png, "--json")
check("exit 0", r.returncode == 0, r.stderr)
d = json.loads(r.stdout) if r.returncode == 0 else {}
for k, tol in (("n", 1e-8), ("k_c", 1e-8), ("k_phi", 1e-8), ("c", 1e-5), ("phi_deg", 1e-5), ("K", 1e-5)):
    check("exact " + k, abs(d.get(k, 0) - TRUE[k]) <= tol * abs(TRUE[k]), (d.get(k), TRUE[k]))
    check("key " + se_key[k], se_key[k] in d, sorted(d))
for k in ("bekker", "janosi", "coulomb", "shears", "plates_file", "shear_file", "soil_file", "plot"):
    check("key " + k, k in d, sorted(d))
check("two plates, each its own n", [p["width_m"] for p in d.get("bekker", {}).get("plates", [])] == list(WIDTHS))
check("three shear curves", [s["normal_stress_Pa"] for s in d.get("shears", [])] == list(SIGMAS))
check("soil_file in the JSON", d.get("soil_file") == soil)
check("png written", os.path.exists(png) and os.path.getsize(png) > 1000)

# The soil file: the JSON's values exactly (tomllib), the SE comments; terra solve reads it, and the
# wheel's answer on it is the one on the true soil written by hand.
text = open(soil).read() if os.path.exists(soil) else ""
check("SE comments", "+- " in text and "N/m^(n+1)" in text, text[:600])
try:
    import tomllib
    t = tomllib.loads(text)["soil"]
    for k, tk in (("n", "n"), ("k_c", "k_c"), ("k_phi", "k_phi"), ("c", "cohesion"), ("phi_deg", "friction_angle_deg"),
                  ("K", "shear_modulus")):
        # exact, but for the angle: the file holds degrees, the model radians (a round trip of rounding)
        tol = 1e-13 * abs(d.get(k, 0)) if tk == "friction_angle_deg" else 0.0
        check("toml " + tk, abs(t.get(tk, 1e30) - d.get(k, 0)) <= tol, (t.get(tk), d.get(k)))
    check("toml floats", all(isinstance(v, float) for k, v in t.items() if k not in ("name", "source", "pressure_law")), t)
except ImportError:  # Python < 3.11
    pass
true_soil = os.path.join(tmp, "true.toml")
with open(true_soil, "w") as f:
    f.write('[soil]\nname = "true"\npressure_law = "bekker"\nn = %r\nk_c = %r\nk_phi = %r\ncohesion = %r\n'
            "friction_angle_deg = %r\nshear_modulus = %r\n" % (TRUE["n"], TRUE["k_c"], TRUE["k_phi"], TRUE["c"],
                                                               TRUE["phi_deg"], TRUE["K"]))
fitted, true = solve([soil, WHEEL, CONTACT]), solve([true_soil, WHEEL, CONTACT])
check("solve reads the soil file", "error" not in fitted, fitted)
for k in ("drawbar_pull_N", "torque_Nm", "sinkage_m"):
    check("solve " + k, k in fitted and k in true and abs(fitted[k] - true[k]) <= 1e-5 * abs(true[k]), (fitted.get(k), true.get(k)))

# The text output names each parameter with its SE.
r = run("bevameter", "fit", "--plates", plates, "--shear", shear)
check("text exit 0", r.returncode == 0, r.stderr)
for k in ("n     =", "k_c   =", "k_phi =", "c     =", "phi   =", "K     ="):
    check("text " + k, k in r.stdout and "+-" in r.stdout, r.stdout)

# 2. With 2 % noise: every parameter within 4 SE of the truth.
noisy = os.path.join(tmp, "noisy")
os.mkdir(noisy)
plates_n, shear_n = write_csvs(noisy, 0.02, rng)
r = run("bevameter", "fit", "--plates", plates_n, "--shear", shear_n, "--json", "--min-sinkage", "0.002")
check("noisy exit 0", r.returncode == 0, r.stderr)
d = json.loads(r.stdout) if r.returncode == 0 else {}
for k in TRUE:
    se = d.get(se_key[k]) or 0.0
    check("noisy %s within 4 SE" % k, se > 0 and abs(d.get(k, 1e30) - TRUE[k]) < 4 * se, (d.get(k), se, TRUE[k]))
check("min_sinkage in the JSON", d.get("bekker", {}).get("min_sinkage_m") == 0.002)


# 3. Bad input: exit 2, the message names the file (and line), the field, the value and the rule.
def bad(name, plates_text, shear_text, *words, extra=()):
    p, s = os.path.join(tmp, "bad_p.csv"), os.path.join(tmp, "bad_s.csv")
    with open(p, "w") as f:
        f.write(plates_text if plates_text is not None else open(plates).read())
    with open(s, "w") as f:
        f.write(shear_text if shear_text is not None else open(shear).read())
    r = run("bevameter", "fit", "--plates", p, "--shear", s, *extra)
    check(name + ": exit 2", r.returncode == 2, (r.returncode, r.stderr))
    for w in words:
        check(name + ": names " + w, w.replace("FILE_P", p).replace("FILE_S", s) in r.stderr, r.stderr)
    check(name + ": no traceback or NaN", "nan" not in r.stderr.lower().replace("'nan'", ""), r.stderr)


good_p = open(plates).read()
bad("missing column", "plate_width_m,sinkage_m\n0.05,0.01\n", None, "FILE_P:1", "field 'header'", "pressure_Pa")
bad("not a number", good_p + "0.05,0.02,lots\n", None, "FILE_P:%d" % (len(good_p.splitlines()) + 1),
    "field 'pressure_Pa' = 'lots'", "must be a finite number")
bad("negative width", good_p.replace("\n0.05,", "\n-0.05,", 1), None, "FILE_P:3", "field 'plate_width_m' = '-0.05'",
    "must be > 0 (m)")
bad("one width", "plate_width_m,sinkage_m,pressure_Pa\n0.05,0.01,10\n0.05,0.02,20\n0.05,0.03,30\n", None, "FILE_P",
    "field 'plate_width_m' = 1 distinct value", "at least two distinct plate widths")
bad("short row", good_p + "0.05,0.02\n", None, "FILE_P", "field 'line", "2 cells", "must have 3")
bad("shear stress not finite", None, "normal_stress_Pa,shear_displacement_m,shear_stress_Pa\n5000,0.01,inf\n", "FILE_S:2",
    "field 'shear_stress_Pa' = 'inf'", "must be a finite number")
bad("negative displacement", None, "normal_stress_Pa,shear_displacement_m,shear_stress_Pa\n5000,-0.01,100\n", "FILE_S:2",
    "field 'shear_displacement_m' = '-0.01'", "must be >= 0 (m)")
bad("one normal stress", None, "normal_stress_Pa,shear_displacement_m,shear_stress_Pa\n5000,0.01,1\n5000,0.02,2\n5000,0.03,3\n",
    "FILE_S", "field 'normal_stress_Pa' = 1 distinct value", "at least two distinct normal stresses")
bad("empty range", None, None, "field 'max_sinkage' = 0.001", "must be > min_sinkage", extra=("--min-sinkage", "0.01",
                                                                                               "--max-sinkage", "0.001"))
bad("bad density", None, None, "field '--density' = -1", "must be a finite number >= 0", extra=("--density", "-1"))
r = run("bevameter", "fit", "--plates", os.path.join(tmp, "none.csv"), "--shear", shear)
check("missing file: exit 2", r.returncode == 2 and "none.csv: cannot open the plate sinkage CSV" in r.stderr, r.stderr)
r = run("bevameter", "fit", "--plates", plates, "--shear", shear, "--out", os.path.join(tmp, "no_dir", "s.toml"))
check("--out in a missing directory: exit 2", r.returncode == 2 and "field '--out'" in r.stderr, r.stderr)
r = run("bevameter", "fit", "--shear", shear)
check("--plates required: exit 2", r.returncode == 2 and "--plates" in r.stderr, r.stderr)

finish()
