#!/usr/bin/env python3
"""Example bevameter files for `terra bevameter fit` (README): plate sinkage at two widths and a shear box at
three normal stresses, made from Wong's dry sand (LLL; models/soils/dry_sand.toml: n 1.1, k_c 0.99 kN/m^(n+1),
k_phi 1528.43 kN/m^(n+2), c 1.04 kPa, phi 28 deg; K 25 mm) with 2 % noise (seeded). Writes plates.csv, shear.csv.

usage: make_example.py [DIR]      (Python standard library only)
"""
import math
import os
import random
import sys

out = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
n, k_c, k_phi, c, phi, K = 1.1, 0.99e3, 1528.43e3, 1.04e3, 28.0, 0.025
rng = random.Random(2026)
with open(os.path.join(out, "plates.csv"), "w") as f:
    f.write("# example: dry sand (LLL), 2 % noise (make_example.py)\nplate_width_m,sinkage_m,pressure_Pa\n")
    for b in (0.05, 0.10):
        for k in range(1, 26):
            z = 0.002 * k
            f.write("%g,%.3f,%.1f\n" % (b, z, (k_c / b + k_phi) * z ** n * (1 + 0.02 * rng.gauss(0, 1))))
with open(os.path.join(out, "shear.csv"), "w") as f:
    f.write("# example: dry sand (LLL), 2 % noise (make_example.py)\nnormal_stress_Pa,shear_displacement_m,shear_stress_Pa\n")
    for s in (5e3, 10e3, 20e3):
        tmax = c + s * math.tan(math.radians(phi))
        for k in range(0, 41):
            j = 0.0025 * k
            f.write("%g,%.4f,%.1f\n" % (s, j, tmax * -math.expm1(-j / K) + 0.02 * tmax * rng.gauss(0, 1)))
