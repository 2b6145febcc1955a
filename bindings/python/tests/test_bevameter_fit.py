"""terra.bevameter_fit: the soil of a bevameter's CSVs (paths or text) — the known soil back from
synthetic curves, the dict of `terra bevameter fit --json` (the same keys and values), the soil file
that terra.Model.from_files reads, and bad input as ValueError naming the field."""
import json
import math
import os
import subprocess

import pytest

import terra

CLI = os.environ.get("TERRA_CLI")
MODELS = terra.models_dir
TRUE = {"n": 1.05, "k_c": 3.0e3, "k_phi": 1.4e6, "c": 1000.0, "phi_deg": 28.0, "K": 0.02}


def csv_texts():
    plates = "plate_width_m,sinkage_m,pressure_Pa\n" + "".join(
        "%r,%r,%r\n" % (b, 0.001 * k, (TRUE["k_c"] / b + TRUE["k_phi"]) * (0.001 * k) ** TRUE["n"])
        for b in (0.1, 0.2) for k in range(1, 31))
    tmax = lambda s: TRUE["c"] + s * math.tan(math.radians(TRUE["phi_deg"]))  # noqa: E731
    shear = "normal_stress_Pa,shear_displacement_m,shear_stress_Pa\n" + "".join(
        "%r,%r,%r\n" % (s, 0.002 * k, tmax(s) * -math.expm1(-0.002 * k / TRUE["K"]))
        for s in (4e3, 8e3, 16e3) for k in range(0, 40))
    return plates, shear


def test_bevameter_fit_recovers_the_soil(tmp_path):
    plates, shear = csv_texts()
    d = terra.bevameter_fit(plates_text=plates, shear_text=shear)
    for k, tol in (("n", 1e-8), ("k_c", 1e-6), ("k_phi", 1e-8), ("c", 1e-5), ("phi_deg", 1e-5), ("K", 1e-5)):
        assert d[k] == pytest.approx(TRUE[k], rel=tol), k
    assert len(d["bekker"]["plates"]) == 2 and len(d["shears"]) == 3
    assert d["soil_file"] is None and d["plot"] is None and d["plates_file"] is None
    # paths, and the soil file read back as a model
    p, s, out = tmp_path / "p.csv", tmp_path / "s.csv", tmp_path / "soil.toml"
    p.write_text(plates)
    s.write_text(shear)
    e = terra.bevameter_fit(plates=str(p), shear=str(s), out=str(out), name="fitted sand", density=1600.0)
    assert e["soil_file"] == str(out) and e["plates_file"] == str(p)
    m = terra.Model.from_files([str(out), f"{MODELS}/wheels/205_55_R16_slick.toml", f"{MODELS}/contact/seed_paper.toml"])
    assert m.params["soil"]["n"] == e["n"] and m.params["soil"]["shear_modulus"] == e["K"]


@pytest.mark.skipif(CLI is None, reason="TERRA_CLI not set (ctest sets it)")
def test_bevameter_fit_is_the_cli(tmp_path):
    plates, shear = csv_texts()
    p, s = tmp_path / "p.csv", tmp_path / "s.csv"
    p.write_text(plates)
    s.write_text(shear)
    cli = json.loads(subprocess.run([CLI, "bevameter", "fit", "--plates", str(p), "--shear", str(s), "--json"],
                                    capture_output=True, text=True, check=True).stdout)
    py = terra.bevameter_fit(plates=str(p), shear=str(s))
    assert py == cli


def test_bevameter_fit_bad_input():
    plates, shear = csv_texts()
    with pytest.raises(ValueError, match=r"<plates_text>:3: field 'sinkage_m' = 'x': must be a finite number"):
        terra.bevameter_fit(plates_text=plates.replace("0.1,0.002,", "0.1,x,", 1), shear_text=shear)
    with pytest.raises(ValueError, match="normal_stress_Pa"):
        terra.bevameter_fit(plates_text=plates, shear_text="normal_stress_Pa,shear_displacement_m\n")
    with pytest.raises(ValueError, match="exactly one of plates"):
        terra.bevameter_fit(shear_text=shear)
    with pytest.raises(ValueError, match="field 'max_sinkage'"):
        terra.bevameter_fit(plates_text=plates, shear_text=shear, min_sinkage=0.02, max_sinkage=0.01)
