#!/usr/bin/env python3
"""Compute the braked-wheel reference cases (braked_cases.csv) independently of terra's code.

usage: make_braked_cases.py [--out braked_cases.csv]

The model is written here straight from models/MODEL.md (§1-§7) in plain Python floats, integrated
by QUADPACK (scipy.integrate.quad, relative 1e-12, split at theta_m and at every sign change of the
shear displacement j) and solved for the first crossing of W(theta1) = W by a 400-point scan of
(0, pi/2] and Brent's method (scipy.optimize.brentq, xtol 1e-15). Nothing is shared with the C++
(not the quadrature, not the root finder, not the conversions of the slip). Needs python3-scipy
(Debian); the test that reads the CSV (test_model_cases.py) needs only the standard library.

The cases cover the domain the driven-wheel cases (model_cases.csv, -1 < i < 1) leave out: deep
skid and the locked wheel in the skid convention s = (omega r - v)/max(v, omega r) (-1 <= s < 0),
the same operating points in terra's convention i = 1 - v/(omega r) (i down to -20), the wheel
spinning in place (s = i = 1), both timings of a braked wheel's shear (contact.braked_shear:
"janosi", by the rim's turn, full mobilisation at the lock; "wong", by the travel, finite there)
and the effects of MODEL.md §7 written for the skid side (two_sided_sinkage, skid_sinkage,
skid_bulldozing, slip_excavation), the rim-soil interface (rim_friction) and the soil the lugs
throw (lug_inertia, at a forward speed: the column speed_m_s).
"""
import argparse
import csv
import math
import os

from scipy import integrate, optimize

G = 9.81
HERE = os.path.dirname(os.path.abspath(__file__))

SOILS = {  # Wong's Table 2.3 (Bekker form; K chosen) and Toyoura sand (Reece form), as models/soils/
    "dry_sand": dict(pressure_law="bekker", n=1.1, k_c=990.0, k_phi=1528430.0, cohesion=1040.0, phi=28.0, K=0.025),
    "lete_sand": dict(pressure_law="bekker", n=0.79, k_c=102000.0, k_phi=5301000.0, cohesion=1300.0, phi=31.1, K=0.012),
    "sandy_loam": dict(pressure_law="bekker", n=0.7, k_c=5270.0, k_phi=1515040.0, cohesion=1720.0, phi=29.0, K=0.02),
    "clayey_soil": dict(pressure_law="bekker", n=0.5, k_c=13190.0, k_phi=692150.0, cohesion=4140.0, phi=13.0, K=0.01),
    "lunar_nominal": dict(pressure_law="bekker", n=1.0, k_c=1400.0, k_phi=820000.0, cohesion=170.0, phi=35.0, K=0.018),
    "toyoura_sand": dict(pressure_law="reece", n=1.703, k_c_prime=0.0, k_phi_prime=122.73, density=1490.5,
                         cohesion=0.0, phi=38.0, K=0.02833),
    "cmu_soil": dict(pressure_law="bekker", n=1.4, k_c=0.0, k_phi=8.0e6, cohesion=1000.0, phi=29.0, K=0.01),
}
WHEELS = {  # radius, width, lug height, equivalence coefficient
    "slick": (0.316, 0.205, 0.0, 0.0),
    "treaded": (0.316, 0.205, 0.008, 0.5),
    "ishigami": (0.09, 0.11, 0.0, 0.0),
    "tohoku": (0.102, 0.1, 0.0, 0.0),
    "cmu": (0.0625, 0.06, 0.0, 0.0),
    "lugged_small": (0.09, 0.0731, 0.0047, 0.823),
}

# case, soil, wheel, contact (a, b, c), braked_shear, effect, effect_value, load, convention, slip
CASES = [
    (201, "dry_sand", "slick", (0.5, 0.0, 0.0), "janosi", "", 0.0, 1000.0, "skid", -1.0),
    (202, "dry_sand", "slick", (0.5, 0.0, 0.0), "wong", "", 0.0, 1000.0, "skid", -1.0),
    (203, "lete_sand", "treaded", (0.43, 0.0, 0.0), "janosi", "", 0.0, 2500.0, "skid", -0.9),
    (204, "lete_sand", "treaded", (0.43, 0.0, 0.0), "wong", "", 0.0, 2500.0, "skid", -0.9),
    (205, "sandy_loam", "slick", (0.4, 0.0, 0.1), "wong", "", 0.0, 1800.0, "skid", -0.7),
    (206, "clayey_soil", "slick", (0.35, 0.0, 0.2), "wong", "", 0.0, 3000.0, "skid", -1.0),
    (207, "clayey_soil", "slick", (0.35, 0.0, 0.2), "janosi", "", 0.0, 3000.0, "skid", -1.0),
    (208, "toyoura_sand", "tohoku", (0.4, 0.0, 0.0), "janosi", "", 0.0, 80.0, "skid", -0.95),
    (209, "toyoura_sand", "tohoku", (0.4, 0.0, 0.0), "wong", "", 0.0, 80.0, "skid", -1.0),
    (210, "lunar_nominal", "ishigami", (0.4, 0.0, 0.0), "janosi", "two_sided_sinkage", 0.3, 64.68, "skid", -0.8),
    (211, "dry_sand", "slick", (0.5, 0.0, 0.0), "wong", "skid_sinkage", 0.4, 1000.0, "skid", -0.6),
    (212, "lete_sand", "slick", (0.5, 0.0, 0.0), "janosi", "skid_bulldozing", 2.0e5, 2000.0, "skid", -1.0),
    (213, "dry_sand", "slick", (0.5, 0.0, 0.0), "janosi", "rim_friction", 0.2, 1000.0, "skid", 0.5),
    (214, "cmu_soil", "cmu", (0.5, 0.0, 0.0), "janosi", "rim_friction", 0.3, 17.5, "skid", -1.0),
    (215, "cmu_soil", "cmu", (0.5, 0.0, 0.0), "wong", "two_sided_sinkage", 0.4, 17.5, "skid", -0.7),
    (216, "cmu_soil", "cmu", (0.5, 0.0, 0.0), "janosi", "skid_sinkage", 0.3, 15.0, "skid", -1.0),
    (217, "dry_sand", "slick", (0.5, 0.0, 0.0), "janosi", "", 0.0, 1000.0, "skid", 1.0),
    (218, "toyoura_sand", "tohoku", (0.4, 0.15, 0.0), "janosi", "", 0.0, 80.0, "skid", 1.0),
    (219, "sandy_loam", "slick", (0.43, 0.15, 0.0), "wong", "", 0.0, 1500.0, "skid", -0.5),
    (220, "lunar_nominal", "ishigami", (0.4, 0.15, 0.0), "janosi", "two_sided_sinkage", 0.5, 64.68, "skid", 0.9),
    (221, "lete_sand", "lugged_small", (0.5, 0.0, 0.1), "janosi", "exit_rebound", 0.15, 3.0, "skid", -1.0),
    (222, "dry_sand", "slick", (0.45, 0.0, 0.0), "wong", "tread_radius", 0.01, 1200.0, "skid", -1.0),
    (223, "lete_sand", "slick", (0.5, 0.0, 0.0), "wong", "bulldozing", 3.0e5, 2500.0, "skid", -0.85),
    (224, "sandy_loam", "treaded", (0.5, 0.0, 0.0), "wong", "rim_friction", 0.25, 2000.0, "skid", -0.4),
    (225, "cmu_soil", "cmu", (0.5, 0.0, 0.0), "janosi", "slip_excavation", 1.5, 20.0, "skid", -1.0),
    (226, "lete_sand", "treaded", (0.43, 0.0, 0.0), "wong", "slip_excavation", 0.5, 2500.0, "skid", 0.9),
    # the lugs' thrown soil at a forward speed (SPEEDS): drive, deep skid, the lock
    (227, "dry_sand", "treaded", (0.43, 0.32, 0.0), "janosi", "lug_inertia", 0.005, 1000.0, "terra", 0.8),
    (228, "lete_sand", "treaded", (0.43, 0.0, 0.0), "wong", "lug_inertia", 0.02, 2500.0, "skid", -0.6),
    (229, "toyoura_sand", "lugged_small", (0.4, 0.0, 0.0), "janosi", "lug_inertia", 0.1, 80.0, "skid", -1.0),
    # terra's convention: deep skid (i = s / (1 + s)) and the wheel spinning in place
    (231, "dry_sand", "slick", (0.5, 0.0, 0.0), "janosi", "", 0.0, 1000.0, "terra", -1.5),
    (232, "lete_sand", "treaded", (0.43, 0.0, 0.0), "wong", "", 0.0, 2500.0, "terra", -3.0),
    (233, "sandy_loam", "slick", (0.4, 0.0, 0.1), "janosi", "", 0.0, 1800.0, "terra", -9.0),
    (234, "clayey_soil", "slick", (0.35, 0.0, 0.2), "wong", "", 0.0, 3000.0, "terra", -20.0),
    (235, "dry_sand", "slick", (0.5, 0.0, 0.0), "janosi", "", 0.0, 1000.0, "terra", 1.0),
    (236, "lunar_nominal", "ishigami", (0.4, 0.0, 0.0), "wong", "two_sided_sinkage", 0.3, 64.68, "terra", -4.0),
    (237, "cmu_soil", "cmu", (0.5, 0.0, 0.0), "janosi", "rim_friction", 0.3, 17.5, "terra", -2.33),
    (238, "toyoura_sand", "tohoku", (0.4, 0.0, 0.0), "wong", "skid_bulldozing", 1.0e5, 80.0, "terra", -1.2),
    (239, "dry_sand", "slick", (0.43, 0.02, 0.0), "wong", "stress_peak_shift", 0.03, 1000.0, "terra", -5.0),
    (240, "lete_sand", "slick", (0.5, 0.0, 0.0), "janosi", "slip_sinkage", 0.05, 2000.0, "terra", -2.0),
]

EFFECTS = ("slip_sinkage", "stress_peak_shift", "exit_rebound", "bulldozing", "tread_radius", "slip_shear_modulus",
           "two_sided_sinkage", "skid_sinkage", "skid_bulldozing", "rim_friction", "slip_excavation", "lug_inertia")
SPEEDS = {227: 5.0, 228: 3.0, 229: 0.5}  # v, m/s, of the cases whose effect reads it (the others: none)
BEKKER_DENSITY = 1600.0  # the density test_model_cases.py writes for a Bekker soil (lug_inertia reads it)


def slips(convention, x):
    """(terra's i, the skid convention's s) of a slip x given in `convention`."""
    if convention == "skid":
        s = x
        i = s if s >= 0 else (-math.inf if s == -1 else s / (1 + s))
    else:
        i = x
        s = i if i >= 0 else i / (1 - i)
    return i, s


class Point:
    """The model of MODEL.md at one slip and entry angle."""

    def __init__(self, soil, wheel, contact, braked, effect, value, i, s, theta1, speed=0.0):
        e = {k: 0.0 for k in EFFECTS}
        if effect:
            e[effect] = value
        self.locked = s == -1
        i_rules = 0.0 if self.locked else i  # the rules in i keep only their constant at the lock
        i_s = -s if s < 0 else 0.0
        r0, b, bl, k = WHEELS[wheel]
        self.r = r0 + k * bl + e["tread_radius"]
        self.b = b
        self.n = soil["n"] + e["slip_sinkage"] * i_rules + e["two_sided_sinkage"] * abs(s) + e["skid_sinkage"] * i_s
        if soil["pressure_law"] == "bekker":
            self.kp = soil["k_c"] / b + soil["k_phi"]
        else:
            self.kp = (soil["cohesion"] * soil["k_c_prime"] + soil["density"] * G * b * soil["k_phi_prime"]) / b ** self.n
        self.c = soil["cohesion"]
        self.tan_phi = math.tan(math.radians(soil["phi"]))
        mu = e["rim_friction"]
        if 0 < mu < self.tan_phi:
            self.c *= mu / self.tan_phi
            self.tan_phi = mu
        self.K = soil["K"] * (1 + e["slip_shear_modulus"] * i_rules)
        a, bb, cc = contact
        self.t1 = theta1
        self.tm = (a + (bb + e["stress_peak_shift"]) * i_rules) * theta1
        self.t2 = -(cc + e["exit_rebound"]) * theta1
        self.kb = (e["bulldozing"] + e["skid_bulldozing"] * i_s) * b
        self.excavation = e["slip_excavation"] * abs(s)
        # MODEL.md §7 lug_inertia: the slip speed v_s = omega r - v of the rim, from the skid convention
        # (braking v_s = v s; driving omega r = v / (1 - s)); H_a = k_a b L rho v_s |v_s|
        v_s = 0.0 if speed == 0.0 else (speed * s if s < 0 else speed * s / (1 - s))
        rho = soil["density"] if soil["pressure_law"] == "reece" else BEKKER_DENSITY
        self.inertia = e["lug_inertia"] * b * rho * v_s * abs(v_s) * self.r * (theta1 - self.t2)
        self.s = s
        self.braked = braked

    def p(self, z):
        return self.kp * z ** self.n if z > 0 else 0.0

    def sigma(self, t):
        if t >= self.tm:
            return self.p(self.r * (math.cos(t) - math.cos(self.t1)))
        arg = self.t1 - (t - self.t2) * (self.t1 - self.tm) / (self.tm - self.t2)
        return self.p(self.r * (math.cos(arg) - math.cos(self.t1)))

    def j(self, t):
        """Shear displacement (MODEL.md §3); None at the lock timed by the rim's turn (infinite)."""
        travel = math.sin(self.t1) - math.sin(t)
        if self.s >= 0:
            return self.r * ((self.t1 - t) - (1 - self.s) * travel)
        if self.braked == "wong":
            return self.r * ((1 + self.s) * (self.t1 - t) - travel)
        if self.locked:
            return None
        return self.r * ((self.t1 - t) - travel / (1 + self.s))

    def tau(self, t):
        strength = self.c + self.sigma(t) * self.tan_phi
        j = self.j(t)
        if j is None:
            return -strength if t < self.t1 else 0.0
        m = strength * (1 - math.exp(-abs(j) / self.K))
        return -m if j < 0 else m

    def breaks(self):
        """theta_m and the sign changes of j inside (theta2, theta1)."""
        pts = [self.tm] if self.t2 < self.tm < self.t1 else []
        if self.j(0.5 * (self.t1 + self.t2)) is None:
            return pts
        n = 4000
        grid = [self.t2 + (self.t1 - self.t2) * k / n for k in range(n + 1)]
        vals = [self.j(t) for t in grid]
        for k in range(n - 1):  # the last interval ends at theta1, where j = 0
            if vals[k] == 0.0 and 0 < k:
                pts.append(grid[k])
            elif vals[k] * vals[k + 1] < 0:
                pts.append(optimize.brentq(self.j, grid[k], grid[k + 1], xtol=1e-16, rtol=9e-16))
        return sorted(set(pts))

    def integrals(self):
        f = {
            "W": lambda t: self.sigma(t) * math.cos(t) + self.tau(t) * math.sin(t),
            "H": lambda t: self.tau(t) * math.cos(t),
            "R": lambda t: self.sigma(t) * math.sin(t),
            "T": lambda t: self.tau(t),
        }
        edges = [self.t2] + self.breaks() + [self.t1]
        out = {}
        for key, g in f.items():
            total = 0.0
            for lo, hi in zip(edges[:-1], edges[1:]):
                if hi > lo:
                    v, _ = integrate.quad(g, lo, hi, epsabs=0.0, epsrel=1e-12, limit=400)
                    total += v
            out[key] = total
        rb = self.r * self.b
        return {"W": rb * out["W"], "H": rb * out["H"], "R": rb * out["R"], "T": rb * self.r * out["T"]}


def solve(row):
    case, soil_name, wheel, contact, braked, effect, value, load, conv, x = row
    soil = SOILS[soil_name]
    i, s = slips(conv, x)

    speed = SPEEDS.get(case, 0.0)

    def W(t1):
        return Point(soil, wheel, contact, braked, effect, value, i, s, t1, speed).integrals()["W"] - load

    top = math.pi / 2
    n = 400
    lo = 1e-9
    hi = None
    for k in range(1, n + 1):
        t = top * k / n
        if W(t) >= 0:
            hi = t
            break
        lo = t
    if hi is None:
        raise SystemExit("case %d: buried" % case)
    t1 = optimize.brentq(W, lo, hi, xtol=1e-15, rtol=9e-16, maxiter=200)
    pt = Point(soil, wheel, contact, braked, effect, value, i, s, t1, speed)
    res = pt.integrals()
    # the thrown soil: tangential at the rim, H_a to the thrust and r H_a to the torque (W unchanged)
    res["H"] += pt.inertia
    res["T"] += pt.r * pt.inertia
    zc = pt.r * (1 - math.cos(t1))  # where the rim meets the soil
    R = res["R"] + pt.kb * zc * zc
    return t1, pt, res, zc * (1 + pt.excavation), R


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=os.path.join(HERE, "braked_cases.csv"))
    a = ap.parse_args()
    cols = ["case", "soil", "pressure_law", "n", "k_c", "k_phi", "k_c_prime", "k_phi_prime", "density", "cohesion",
            "friction_angle_deg", "shear_modulus", "radius", "width", "lug_height", "equivalence_coefficient", "a", "b",
            "c", "braked_shear", "effect", "effect_value", "load_N", "slip_convention", "slip", "theta1_rad",
            "theta_m_rad", "theta2_rad", "sinkage_m", "drawbar_pull_N", "torque_Nm", "thrust_N", "resistance_N", "speed_m_s"]
    rows = []
    for row in CASES:
        case, soil_name, wheel, contact, braked, effect, value, load, conv, x = row
        t1, pt, res, z0, R = solve(row)
        soil = SOILS[soil_name]
        r0, b, bl, k = WHEELS[wheel]
        bekker = soil["pressure_law"] == "bekker"
        rows.append([case, soil_name, soil["pressure_law"], repr(soil["n"]),
                     repr(soil["k_c"]) if bekker else "", repr(soil["k_phi"]) if bekker else "",
                     "" if bekker else repr(soil["k_c_prime"]), "" if bekker else repr(soil["k_phi_prime"]),
                     "" if bekker else repr(soil["density"]), repr(soil["cohesion"]), repr(soil["phi"]),
                     repr(soil["K"]), repr(r0), repr(b), repr(bl), repr(k), repr(contact[0]), repr(contact[1]),
                     repr(contact[2]), braked, effect, repr(value) if effect else "", repr(load), conv, repr(x),
                     "%.12g" % t1, "%.12g" % pt.tm, "%.12g" % (pt.t2 + 0.0), "%.12g" % z0,
                     "%.12g" % (res["H"] - R), "%.12g" % res["T"], "%.12g" % res["H"], "%.12g" % R,
                     repr(SPEEDS[case]) if case in SPEEDS else ""])
        print("case %d: theta1 %.9f, z0 %.3f mm, DP %.4g N, T %.4g N m" % (case, t1, 1e3 * z0, res["H"] - R, res["T"]))
    tmp = a.out + ".tmp"
    with open(tmp, "w", newline="") as f:
        f.write("# Braked-wheel reference cases for models/MODEL.md, computed by tests/reference/make_braked_cases.py:\n")
        f.write("# the model written from MODEL.md in Python, scipy.integrate.quad (rel 1e-12) and brentq on the first\n")
        f.write("# crossing (400-point scan). 'slip' is in 'slip_convention'; 'effect'/'effect_value' name one effect of §7.\n")
        w = csv.writer(f, lineterminator="\n")
        w.writerow(cols)
        w.writerows(rows)
    os.replace(tmp, a.out)
    print("wrote %s (%d cases)" % (a.out, len(rows)))


if __name__ == "__main__":
    main()
