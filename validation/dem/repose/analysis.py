"""What the repose scripts share (floor_lift/offsets.py, profiles/readings.py): the seed's angles,
the comparison of terra's angles with them, and an atomic PNG write."""
import os
import statistics

# The seed's Table 2 levels and its calibrated point (EDEM, 0.5 m/s lift), deg.
SEED = {"1": 9.41, "2": 12.05, "3": 17.45, "4": 23.17, "5": 29.85, "6": 34.1, "calibrated": 31.95}


def slope(x, y):
    """Least-squares slope of y on x."""
    mx, my = statistics.mean(x), statistics.mean(y)
    return sum((a - mx) * (b - my) for a, b in zip(x, y)) / sum((a - mx) ** 2 for a in x)


def against_seed(terra, seed):
    """Offsets terra - seed (mean, sd) and the least-squares line terra = a + b seed with its
    residual sd (dof n - 2)."""
    off = [t - s for t, s in zip(terra, seed)]
    b = slope(seed, terra)
    a = statistics.mean(terra) - b * statistics.mean(seed)
    rms = (sum((t - a - b * s) ** 2 for s, t in zip(seed, terra)) / (len(seed) - 2)) ** 0.5
    return {"offsets": off, "mean": statistics.mean(off), "sd": statistics.stdev(off), "a": a, "b": b, "residual_sd": rms}


def save_png(fig, path):
    """tight_layout, then write to a temporary file and rename (no half-written PNG)."""
    fig.tight_layout()
    fig.savefig(path + ".tmp.png", dpi=110)
    os.replace(path + ".tmp.png", path)
