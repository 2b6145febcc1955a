#!/usr/bin/env python3
"""Issue 30's acceptance on terra's own calibrated DEM sweeps (validation/dem/bin/calibrated): both
tires diagnosed with `--fit k_phi --folds 3 --speed 5` against the virtual bevameter's soil. For each:
an effect is named, every fitted value is plausible (diagnose takes no implausible candidate; the
sand is cohesionless, so no cohesion may be taken), and the held-out error is at most half the
refitted base model's. The slick tire's torque is the rubber's cap; the treaded tire's path opens
with the rim-soil interface (an alternative first step: its path holds out best).

usage: dem_sweeps.py TERRA      (Python standard library only)
"""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import check, finish  # noqa: E402

TERRA = sys.argv[1]
ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
CAL = os.path.join(ROOT, "validation", "dem", "bin", "calibrated")
SOIL = os.path.join(ROOT, "validation", "dem", "bevameter", "default_seed1.toml")
CONTACT = os.path.join(ROOT, "models", "contact", "seed_paper.toml")

for tire in ("slick", "treaded"):
    wheel = os.path.join(ROOT, "models", "wheels", "205_55_R16_%s.toml" % tire)
    p = subprocess.run([TERRA, "diagnose", "--data", os.path.join(CAL, "%s_data.csv" % tire), "--model", SOIL, wheel,
                        CONTACT, "--fit", "k_phi", "--folds", "3", "--speed", "5", "--json"],
                       capture_output=True, text=True, timeout=300)
    check("%s: exit 0" % tire, p.returncode == 0, p.stderr)
    if p.returncode != 0:
        continue
    j = json.loads(p.stdout)
    ratio = j["holdout_rmse_after"] / j["holdout_rmse_before"]
    print("%s: %s, refits %s, held out %.4g -> %.4g (%.3f x), parameters %s" % (
        tire, j["effects"], j["refits"], j["holdout_rmse_before"], j["holdout_rmse_after"], ratio, j["parameters"]))
    check("%s: an effect named" % tire, j["effect"] != "none", j["effect"])
    check("%s: held out at most half the base's" % tire, ratio <= 0.5, ratio)
    check("%s: no cohesion (the sand has none)" % tire, "cohesion" not in j["parameters"], j["parameters"])
    taken = [c for s in j["steps"] for c in s["candidates"] if c["name"] == s.get("chosen")]
    check("%s: every taken candidate plausible" % tire, all(c["plausible"] for c in taken), taken)
    if tire == "treaded":
        check("treaded: the rim-soil interface's path kept", j.get("alternative_taken") == "rim_friction",
              (j.get("alternative_taken"), j.get("alternatives")))
        mu = j["parameters"].get("rim_friction", 0.0)
        check("treaded: the interface friction near the grooves' T/(rW) 0.26-0.27 (0.2-0.35)", 0.2 <= mu <= 0.35, mu)
finish()
