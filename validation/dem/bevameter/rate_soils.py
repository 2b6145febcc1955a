#!/usr/bin/env python3
"""Soil files of the plate-rate study: default_seed1.toml with n, k_c and k_phi taken from the plates
pushed at speed V (plates_Vm_s.json, `terra dem bevameter --plates-only --sinkage-speed V`), and c,
phi, K from the quasi-static direct shear as there. Writes default_seed1_platesV.toml for each.

usage: python3 rate_soils.py V [V ...]        (run in validation/dem/bevameter)
"""
import json
import re
import sys


def field(name, value, se, unit):
    kv = "%s = %.6g" % (name, value)
    return "%-31s# %s+- %.3g" % (kv, unit, se)


base = open("default_seed1.toml").read()
for v in sys.argv[1:]:
    d = json.load(open("plates_%sm_s.json" % v))
    t = base
    t = re.sub(r"^n = .*$", field("n", d["n"], d["n_se"], ""), t, flags=re.M)
    t = re.sub(r"^k_c = .*$", field("k_c", d["k_c"], d["k_c_se"], "N/m^(n+1)   "), t, flags=re.M)
    t = re.sub(r"^k_phi = .*$", field("k_phi", d["k_phi"], d["k_phi_se"], "N/m^(n+2)   "), t, flags=re.M)
    t = t.replace("seed 1)\"", "seed 1; plates at %s m/s)\"" % v, 1)
    t = t.replace('source = "terra dem bevameter --scale default --seed 1"',
                  'source = "terra dem bevameter --scale default --seed 1 (shear); --plates-only --sinkage-speed %s (plates)"' % v)
    head = ("# default_seed1.toml with n, k_c and k_phi from the plates pushed at %s m/s (plates_%sm_s.json: max inertial\n"
            "# number %.2g); c, phi and K from the quasi-static direct shear. The rate effect on the pressure-sinkage law.\n"
            % (v, v, d["max_inertial_number"]))
    open("default_seed1_plates%s.toml" % v, "w").write(head + t)
