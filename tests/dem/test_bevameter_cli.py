#!/usr/bin/env python3
"""`terra dem bevameter --scale smoke`: the JSON keys (n, k_c, k_phi, c, phi_deg, K and their SEs), the soil file
(the layout of models/soils/*.toml with its provenance comments; `terra solve` reads it), the PNGs, and bad options
(exit 2, the message names the option, its value and the rule).

usage: test_bevameter_cli.py TERRA_BINARY MODELS_DIR      (Python standard library only)
"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import check, finish  # noqa: E402

TERRA = sys.argv[1]
MODELS = sys.argv[2]


def run(*args, timeout=900):
    return subprocess.run([TERRA, *args], capture_output=True, text=True, timeout=timeout)


tmp = tempfile.mkdtemp(prefix="terra_bevameter_")
soil = os.path.join(tmp, "dem_sand.toml")
png = os.path.join(tmp, "bev.png")
r = run("dem", "bevameter", "--scale", "smoke", "--seed", "3", "--threads", "2", "--json", "--out", soil, "--plot", png,
        "--work", os.path.join(tmp, "beds"))
check("exit 0", r.returncode == 0, r.stderr[-2000:])
d = json.loads(r.stdout) if r.returncode == 0 else {}
for key in ("n", "k_c", "k_phi", "c", "phi_deg", "K"):
    check("key " + key, isinstance(d.get(key), (int, float)), d.get(key))
    check("key %s_se" % key if key != "phi_deg" else "key phi_se_deg",
          (key + "_se" if key != "phi_deg" else "phi_se_deg") in d, sorted(d))
for key in ("bekker", "janosi", "janosi_free", "coulomb", "coulomb_asymptote", "plates", "shears", "bed", "density_kg_m3"):
    check("key " + key, key in d, sorted(d))
check("two plates, three normal stresses", len(d.get("plates", [])) == 2 and len(d.get("shears", [])) == 3)
check("soil file valid", d.get("soil_file_valid") is True, d.get("soil_file_error"))
check("0 < n < 2", 0.0 < d.get("n", -1) < 2.0, d.get("n"))
check("K > 0", d.get("K", 0) > 0.0, d.get("K"))
check("bed in the work directory", os.path.exists(os.path.join(tmp, "beds", "bed_smoke_seed3.ckpt")))
check("png written", os.path.exists(png) and os.path.getsize(png) > 1000 and not os.path.exists(png + ".tmp"))
mc = os.path.join(tmp, "bev-coulomb.png")
check("coulomb png written", os.path.exists(mc) and os.path.getsize(mc) > 1000)

# The soil file: [soil] in the layout of models/soils/*.toml, provenance comments, the JSON's values.
text = open(soil).read() if os.path.exists(soil) else ""
check("provenance: command", "terra dem bevameter --scale smoke --seed 3" in text, text[:400])
check("provenance: fit quality", "RMS" in text and "R^2" in text, text[:800])
lines = [l for l in text.splitlines() if l and not l.startswith("#")]
check("one [soil] table", lines[:1] == ["[soil]"], lines[:2])
keys = [l.split("=")[0].strip() for l in lines[1:]]
check("soil keys", keys == ["name", "source", "pressure_law", "n", "k_c", "k_phi", "cohesion", "friction_angle_deg",
                            "shear_modulus", "density"], keys)
try:
    import tomllib
    t = tomllib.loads(text)["soil"]
    check("toml n", abs(t["n"] - d["n"]) <= 1e-5 * abs(d["n"]), (t["n"], d["n"]))
    check("toml phi", abs(t["friction_angle_deg"] - d["phi_deg"]) <= 1e-5 * abs(d["phi_deg"]))
    check("toml K", abs(t["shear_modulus"] - d["K"]) <= 1e-5 * d["K"])
    check("toml floats", all(isinstance(t[k], float) for k in ("n", "k_c", "k_phi", "cohesion", "friction_angle_deg",
                                                                "shear_modulus", "density")), t)
except ImportError:  # Python < 3.11
    pass

# terra solve reads it.
r = run("solve", "--model", soil, os.path.join(MODELS, "wheels", "205_55_R16_slick.toml"),
        os.path.join(MODELS, "contact", "wong_reece.toml"), "--load", "1000", "--slip", "0.3", "--json")
check("solve exit 0", r.returncode == 0, r.stderr)
if r.returncode == 0:
    s = json.loads(r.stdout)
    check("solve: sinkage > 0", s.get("sinkage_m", 0) > 0.0, s)
    check("solve: load carried", abs(s.get("load_check_N", 0) - 1000.0) < 1e-3, s)
    print("solve on the DEM sand: sinkage %.4f m, DP %.1f N, torque %.1f N m" %
          (s["sinkage_m"], s["drawbar_pull_N"], s["torque_Nm"]))

print("smoke bevameter: n %.3f +- %.3f, k_c %.4g +- %.2g, k_phi %.4g +- %.2g, c %.4g Pa, phi %.2f +- %.2f deg, "
      "K %.4g +- %.2g m (%.0f s)" % (d.get("n", 0), d.get("n_se", 0), d.get("k_c", 0), d.get("k_c_se", 0),
                                      d.get("k_phi", 0), d.get("k_phi_se", 0), d.get("c", 0), d.get("phi_deg", 0),
                                      d.get("phi_se_deg", 0), d.get("K", 0), d.get("K_se", 0), d.get("seconds", 0)))

# --plates-only on the same bed: at the test's own speed the plate runs come from the run store (the
# same key) and give the same fit; at 2 m/s (the smoke tire's speed) the sand is stiffer (the rate
# effect: the inertial number rises 40-fold); no soil file either time.
only = os.path.join(tmp, "plates_only.toml")
common = ("dem", "bevameter", "--scale", "smoke", "--seed", "3", "--plates-only", "--json", "--out", only,
          "--work", os.path.join(tmp, "beds"))
r = run(*common)
check("plates only exit 0", r.returncode == 0, r.stderr[-2000:])
q = json.loads(r.stdout) if r.returncode == 0 else {}
check("plates only: the runs from the store", q.get("runs", 0) >= 1 and q.get("runs_from_store") == q.get("runs"),
      (q.get("runs"), q.get("runs_from_store")))
check("plates only: the same fit", q.get("n") == d.get("n") and q.get("k_phi") == d.get("k_phi"), (q.get("n"), d.get("n")))
check("plates only: no shear keys", "c" not in q and "shears" not in q, sorted(q))
r = run(*common, "--sinkage-speed", "2", "--plot", os.path.join(tmp, "fast.png"))
check("fast plates exit 0", r.returncode == 0, r.stderr[-2000:])
f = json.loads(r.stdout) if r.returncode == 0 else {}
check("fast plates: the speed", f.get("sinkage_speed_m_s") == 2, f.get("sinkage_speed_m_s"))
check("fast plates: ran (not stored)", f.get("runs_from_store") == 0, f.get("runs_from_store"))
check("fast plates: inertial number up > 10x", f.get("max_inertial_number", 0) > 10 * q.get("max_inertial_number", 1),
      (f.get("max_inertial_number"), q.get("max_inertial_number")))
k_at = lambda x, b: x["k_c"] / b + x["k_phi"]
check("fast plates: stiffer at a tire's width (k_c/b + k_phi, b 0.2 m)", f and q and k_at(f, 0.2) > 2 * k_at(q, 0.2),
      (f.get("k_c"), f.get("k_phi"), q.get("k_c"), q.get("k_phi")))
check("fast plates: png", os.path.exists(os.path.join(tmp, "fast.png")))
check("plates only: no soil file", not os.path.exists(only))
print("plates at 2 m/s: n %.3f, k_c %.4g, k_phi %.4g (quasi-static: n %.3f, k_c %.4g, k_phi %.4g)" %
      (f.get("n", 0), f.get("k_c", 0), f.get("k_phi", 0), q.get("n", 0), q.get("k_c", 0), q.get("k_phi", 0)))

# Bad options: exit 2, naming the option, its value and the rule.
for args, option, value in ((["--scale", "huge"], "--scale", "huge"), (["--threads", "0"], "--threads", "0"),
                            (["--sinkage-speed", "-1"], "--sinkage-speed", "-1"),
                            (["--sinkage-speed", "50"], "--sinkage-speed", "50"),
                            (["--seed", "-1"], "--seed", "-1"),
                            (["--out", os.path.join(tmp, "missing", "x.toml")], "--out", "missing"),
                            (["--plot", os.path.join(tmp, "missing", "x.png")], "--plot", "missing")):
    base = {"--scale": "smoke", "--out": os.path.join(tmp, "bad.toml")}
    base[args[0]] = args[1]
    r = run("dem", "bevameter", *[x for kv in base.items() for x in kv])
    check("bad %s exit 2" % option, r.returncode == 2, (r.returncode, r.stderr))
    check("bad %s message" % option, option in r.stderr and value in r.stderr and "must" in r.stderr, r.stderr)
check("bad options write nothing", not os.path.exists(os.path.join(tmp, "bad.toml")))

finish()
