"""The Python module against the CLI and itself: the stable contract (Model.from_files, solve,
sweep), keyword models, derivatives against finite differences, errors as ValueError with the
CLI's messages, the GIL released by sweep, diagnose and synth."""
import json
import os
import subprocess
import threading

import numpy as np
import math

import pytest

import terra

MODELS = terra.models_dir
DRY = [f"{MODELS}/soils/dry_sand.toml", f"{MODELS}/wheels/205_55_R16_slick.toml", f"{MODELS}/contact/seed_paper.toml"]
CLI = os.environ.get("TERRA_CLI")
KEYS = ["slip", "load_N", "theta1_rad", "theta_m_rad", "theta2_rad", "sinkage_m", "drawbar_pull_N", "torque_Nm",
        "thrust_N", "resistance_N", "dp_over_w", "efficiency"]


def cli_json(*args):
    r = subprocess.run([CLI, *args], capture_output=True, text=True, check=True)
    return json.loads(r.stdout)


@pytest.fixture(scope="module")
def dry():
    return terra.Model.from_files(DRY)


def test_solve_matches_cli(dry):
    for load, slip in [(1000.0, 0.2), (2500.0, -0.3), (600.0, 0.7)]:
        s = dry.solve(load=load, slip=slip)
        c = cli_json("solve", "--model", *DRY, "--load", str(load), "--slip", str(slip), "--json")
        assert list(s)[:12] == KEYS
        for k in KEYS:
            if c[k] is None:
                assert s[k] is None
            else:
                assert s[k] == pytest.approx(c[k], rel=1e-11, abs=1e-12), k


def test_default_is_the_cli_default(dry):
    assert terra.Model.default().solve(load=1000, slip=0.2) == dry.solve(load=1000, slip=0.2)


def test_set_overrides_like_the_cli():
    m = terra.Model.from_files(DRY, set=["soil.n=0.9"])
    c = cli_json("solve", "--model", *DRY, "--set", "soil.n=0.9", "--load", "1000", "--slip", "0.2", "--json")
    assert m.solve(load=1000, slip=0.2)["sinkage_m"] == pytest.approx(c["sinkage_m"], rel=1e-11)


def test_sweep_matches_solve_and_broadcasts(dry):
    slips = np.linspace(-0.5, 0.8, 27)
    loads = np.array([[500.0], [1500.0]])
    out = dry.sweep(load=loads, slip=slips)
    assert set(KEYS) <= set(out) and out["ok"].all()
    assert out["drawbar_pull_N"].shape == (2, 27)
    for i in (0, 1):
        for j in (0, 13, 26):
            s = dry.solve(load=float(loads[i, 0]), slip=float(slips[j]))
            assert out["theta1_rad"][i, j] == pytest.approx(s["theta1_rad"], rel=1e-8)
            assert out["torque_Nm"][i, j] == pytest.approx(s["torque_Nm"], rel=1e-7)
    assert np.isnan(out["efficiency"][0, 0])  # skid: undefined


def test_sweep_marks_buried_points(dry):
    out = dry.sweep(load=np.array([1000.0, 1e7]), slip=0.2)
    assert out["ok"].tolist() == [True, False]
    assert np.isnan(out["drawbar_pull_N"][1]) and out["load_N"][1] == 1e7


def test_sweep_releases_the_gil(dry):
    # two threads sweeping at once finish, and give the same answers as one
    slips = np.linspace(0, 0.6, 2000)
    results = [None, None]

    def work(k):
        results[k] = dry.sweep(load=1000.0, slip=slips)["drawbar_pull_N"]

    threads = [threading.Thread(target=work, args=(k,)) for k in (0, 1)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert np.array_equal(results[0], results[1])


def test_keyword_model_equals_files(dry):
    p = dry.params
    m = terra.Model(soil={k: v for k, v in p["soil"].items() if k not in ("k_c_prime", "k_phi_prime")},
                    wheel={"radius": p["wheel"]["radius"], "width": p["wheel"]["width"]},
                    contact=p["contact"])
    assert m.solve(load=1000, slip=0.3)["drawbar_pull_N"] == pytest.approx(
        dry.solve(load=1000, slip=0.3)["drawbar_pull_N"], rel=1e-12)
    assert "[soil]" in m.to_toml() and repr(m).startswith("<terra.Model")



def test_params_hold_every_field_and_make_the_same_model():
    """params keys are the model file's keys (degrees for the angle): the tables as keyword arguments
    make the same model, every field and effect included, for either pressure law."""
    for soil in ("dry_sand", "toyoura_sand"):
        files = [f"{MODELS}/soils/{soil}.toml", f"{MODELS}/wheels/205_55_R16_slick.toml"]
        m = terra.Model.from_files(files, set=["wheel.tread.lug_height=0.01", "wheel.tread.equivalence_coefficient=0.4",
                                               "contact.b=0.3", "contact.c=0.1", "effects.slip_sinkage=0.2",
                                               "effects.stress_peak_shift=0.05", "effects.exit_rebound=0.02",
                                               "effects.bulldozing=1e5", "effects.tread_radius=0.003",
                                               "effects.slip_shear_modulus=0.5", "effects.rate=0.1",
                                               "effects.lug_thrust=0.2", "effects.two_sided_sinkage=0.1",
                                               "effects.skid_sinkage=0.05", "effects.skid_bulldozing=2e4",
                                               "effects.rim_friction=0.3", "effects.slip_excavation=0.2",
                                               "effects.lug_inertia=0.005"])
        p = m.params
        assert list(p) == ["soil", "wheel", "contact", "effects"]
        assert list(p["effects"]) == ["slip_sinkage", "stress_peak_shift", "exit_rebound", "bulldozing",
                                      "tread_radius", "slip_shear_modulus", "rate", "lug_thrust", "two_sided_sinkage",
                                      "skid_sinkage", "skid_bulldozing", "rim_friction", "slip_excavation",
                                      "lug_inertia"]
        assert all(v != 0 for v in p["effects"].values())
        other = ("k_c", "k_phi") if p["soil"]["pressure_law"] == "reece" else ("k_c_prime", "k_phi_prime")
        assert all(p["soil"][k] == 0 for k in other)
        tread = ("lug_height", "equivalence_coefficient")
        k = terra.Model(soil={k: v for k, v in p["soil"].items() if k not in other},
                        wheel={k: v for k, v in p["wheel"].items() if k not in tread},
                        tread={k: p["wheel"][k] for k in tread}, contact=p["contact"], effects=p["effects"])
        q = k.params
        for table in p:
            assert list(q[table]) == list(p[table])
            for key, v in p[table].items():
                assert q[table][key] == (v if key != "friction_angle_deg" else pytest.approx(v, rel=1e-15)), key
        assert k.solve(load=1000, slip=0.3) == m.solve(load=1000, slip=0.3)

def test_derivatives_match_finite_differences(dry):
    load, slip = 1200.0, 0.25
    d = dry.derivatives(load=load, slip=slip, wrt=["slip", "load", "soil.k_phi", "soil.friction_angle_deg"])
    h = 1e-5
    for var, lo, hi in [("slip", dry.solve(load=load, slip=slip - h), dry.solve(load=load, slip=slip + h))]:
        assert d["drawbar_pull_N"][var] == pytest.approx((hi["drawbar_pull_N"] - lo["drawbar_pull_N"]) / (2 * h), rel=1e-5)
    dl = 1e-3
    lo, hi = dry.solve(load=load - dl, slip=slip), dry.solve(load=load + dl, slip=slip)
    assert d["sinkage_m"]["load"] == pytest.approx((hi["sinkage_m"] - lo["sinkage_m"]) / (2 * dl), rel=1e-5)
    k = dry.params["soil"]["k_phi"]
    lo = terra.Model.from_files(DRY, set=[f"soil.k_phi={k * (1 - 1e-6)!r}"]).solve(load=load, slip=slip)
    hi = terra.Model.from_files(DRY, set=[f"soil.k_phi={k * (1 + 1e-6)!r}"]).solve(load=load, slip=slip)
    assert d["torque_Nm"]["soil.k_phi"] == pytest.approx((hi["torque_Nm"] - lo["torque_Nm"]) / (2e-6 * k), rel=1e-4)
    lo = terra.Model.from_files(DRY, set=["soil.friction_angle_deg=27.999"]).solve(load=load, slip=slip)
    hi = terra.Model.from_files(DRY, set=["soil.friction_angle_deg=28.001"]).solve(load=load, slip=slip)
    assert d["drawbar_pull_N"]["soil.friction_angle_deg"] == pytest.approx(
        (hi["drawbar_pull_N"] - lo["drawbar_pull_N"]) / 0.002, rel=1e-4)


def test_errors_are_value_errors_with_cli_messages(dry):
    with pytest.raises(ValueError, match=r"slip.*1\.2.*slip <= 1"):
        dry.solve(load=1000, slip=1.2)
    with pytest.raises(ValueError, match=r"slip.*-1\.5.*-1 <= slip <= 1"):
        dry.solve(load=1000, slip=-1.5, slip_convention="skid")
    with pytest.raises(ValueError, match=r"slip_convention.*wong"):
        dry.solve(load=1000, slip=0.2, slip_convention="wong")
    with pytest.raises(ValueError, match="wheel buried"):
        dry.solve(load=1e7, slip=0.2)
    with pytest.raises(ValueError, match=r"load_N.*> 0"):
        dry.sweep(load=np.array([1000.0, -1.0]), slip=0.1)
    with pytest.raises(ValueError, match="/nonexistent.toml"):
        terra.Model.from_files(["/nonexistent.toml"])
    with pytest.raises(ValueError, match=r"soil\.n.*0 < n <= 3"):
        terra.Model.from_files(DRY, set=["soil.n=-1"])
    with pytest.raises(ValueError, match="widht"):
        terra.Model(soil=dry.params["soil"], wheel={"radius": 0.3, "widht": 0.2})
    with pytest.raises(ValueError, match="wrt"):
        dry.derivatives(load=1000, slip=0.2, wrt=["nonsense"])
    r = subprocess.run([CLI, "solve", "--model", *DRY, "--load", "1000", "--slip", "1.2"], capture_output=True,
                       text=True)
    with pytest.raises(ValueError) as e:
        dry.solve(load=1000, slip=1.2)
    assert str(e.value) in r.stderr


def test_synth_and_diagnose(dry, tmp_path):
    truth = terra.Model.from_files(DRY, set=["effects.bulldozing=80000"])
    text = terra.synth(truth, loads=[3000, 5000], slips=list(np.arange(0.02, 0.75, 0.08)), noise=0.03, seed=4)
    j = terra.diagnose(dry, data_text=text, fit=["k_phi"])
    assert j["effect"] == "bulldozing"
    assert {"parameters", "rmse_before", "rmse_after", "holdout_rmse_before", "holdout_rmse_after",
            "candidates"} <= set(j)
    assert j["holdout_rmse_after"] <= 0.5 * j["holdout_rmse_before"]
    path = tmp_path / "meas.csv"
    path.write_text(text)
    c = cli_json("diagnose", "--model", *DRY, "--data", str(path), "--fit", "k_phi", "--json")
    assert c["effect"] == j["effect"] and c["parameters"] == pytest.approx(j["parameters"], rel=1e-9)
    with pytest.raises(ValueError, match="exactly one"):
        terra.diagnose(dry)


def test_diagnose_options(dry, tmp_path):
    """The CLI's --sigma, --min-gain, --max-steps and --folds; the noise model, steps and sets in the dict."""
    truth = terra.Model.from_files(DRY, set=["effects.slip_sinkage=0.2"])
    text = terra.synth(truth, loads=[3000], slips=[0.0, 0.12, 0.24, 0.36, 0.48, 0.6], noise=0.03, seed=5,
                       write_sigma=False)
    j = terra.diagnose(dry, data_text=text, fit=["k_phi"])
    assert j["effect"] == "slip_sinkage" and j["effects"][0] == "slip_sinkage"
    # six slips, no replicates: each channel's noise by differences over slip, with its degrees of freedom
    assert all(v["source"] == "differences" and v["dof"] > 0 for v in j["noise"].values())
    assert j["steps"][0]["chosen"] == "slip_sinkage" and j["steps"][0]["gain"] >= 0.10
    assert {"refits", "suggested_fit", "held", "chi2"} <= set(j)
    s = terra.diagnose(dry, data_text=text, fit=["k_phi"], sigma={"sinkage_m": 0.001}, max_steps=1, folds=3)
    assert s["noise"]["sinkage_m"] == {"source": "stated", "sigma": 0.001, "dof": None} and len(s["steps"]) == 1
    assert s["fold_count"] == 3
    assert terra.diagnose(dry, data_text=text, fit=["k_phi"], min_gain=0.999)["effect"] == "none"
    path = tmp_path / "six.csv"
    path.write_text(text)
    c = cli_json("diagnose", "--model", *DRY, "--data", str(path), "--fit", "k_phi", "--sigma", "sinkage_m=0.001",
                 "--max-steps", "1", "--folds", "3", "--json")
    assert c["effects"] == s["effects"] and c["parameters"] == pytest.approx(s["parameters"], rel=1e-9)
    with pytest.raises(ValueError, match="sigma"):
        terra.diagnose(dry, data_text=text, sigma={"pull": 1.0})
    with pytest.raises(ValueError, match="min_gain"):
        terra.diagnose(dry, data_text=text, min_gain=2.0)
    # the rate effect's speed: skipped without one, evaluated with speed=...; synth writes speed_m_s
    assert any(x.startswith("rate:") for x in j["skipped"])
    v = terra.diagnose(dry, data_text=text, fit=["k_phi"], max_steps=1, speed=2.0)
    assert not any(x.startswith("rate:") for x in v["skipped"]) and any(c["name"] == "rate" for c in v["candidates"])
    with pytest.raises(ValueError, match="speed"):
        terra.diagnose(dry, data_text=text, speed=-1.0)
    fast = terra.synth(truth, loads=[3000], slips=[0.1, 0.3], speeds=[0.5, 2.0], noise=0.0)
    lines = [x for x in fast.splitlines() if not x.startswith("#")]
    assert lines[0].split(",")[2] == "speed_m_s" and [x.split(",")[2] for x in lines[1:]] == ["0.5"] * 2 + ["2"] * 2


def test_diagnose_batch(dry, tmp_path):
    """diagnose_batch is `terra diagnose --batch`: the same rows, the same directory (a Python rerun
    of a CLI batch resumes every file), and another batch's directory refused."""
    files = []
    for k, effect in enumerate(["effects.bulldozing=80000", "effects.slip_sinkage=0.2"]):
        truth = terra.Model.from_files(DRY, set=[effect])
        p = tmp_path / f"m{k}.csv"
        p.write_text(terra.synth(truth, loads=[3000, 5000], slips=list(np.arange(0.02, 0.75, 0.08)), noise=0.03,
                                 seed=4 + k))
        files.append(str(p))
    py_dir, cli_dir = tmp_path / "py", tmp_path / "cli"
    b = terra.diagnose_batch(dry, files, str(py_dir), fit=["k_phi"])
    assert b["resumed"] == 0 and len(b["rows"]) == 2 and b["columns"].startswith("file,rows,cells,effect")
    assert [r.split(",")[3] for r in b["rows"]] == ["bulldozing", "slip_sinkage"]
    assert all(os.path.exists(p) for p in b["results"]) and os.path.exists(b["summary"])
    subprocess.run([CLI, "diagnose", "--model", *DRY, "--data", *files, "--fit", "k_phi", "--batch", str(cli_dir)],
                   check=True, capture_output=True)
    with open(cli_dir / "summary.csv") as f:
        cli_rows = f.read().splitlines()[1:]
    assert [r.split(",")[:5] for r in cli_rows] == [r.split(",")[:5] for r in b["rows"]]
    again = terra.diagnose_batch(dry, files, str(cli_dir), fit=["k_phi"])
    assert again["resumed"] == 2 and again["rows"] == cli_rows
    with pytest.raises(ValueError, match="alpha"):
        terra.diagnose_batch(dry, files, str(py_dir), fit=["k_phi"], alpha=0.05)


def test_compare_is_the_cli_compare(dry, tmp_path):
    """Model.compare is `terra compare` for one tire: the DEM columns are the file's, the model's
    equal the CLI's (printed to 8 digits) and a cold solve at each slip; a buried point is NaN
    and named; a bad file raises naming it."""
    p = tmp_path / "sweep.csv"
    p.write_text("slip,seeds,drawbar_pull_N,drawbar_pull_N_sd,vertical_force_N,vertical_force_N_sd,torque_Nm,"
                 "torque_Nm_sd,sinkage_m,sinkage_m_sd\n0,2,-40,5,1000,20,4,1,0.015,0.001\n"
                 "0.3,2,80,6,1000,20,60,3,0.018,0.002\n")
    c = dry.compare(str(p), load=1000.0)
    assert c["load_N"] == 1000.0 and c["failed"] == [] and len(c["points"]) == 2
    first = c["points"][1]
    assert (first["slip"], first["dem_drawbar_pull_N"], first["dem_drawbar_pull_N_sd"], first["dem_sinkage_m_sd"]) == (
        0.3, 80.0, 6.0, 0.002)
    for q in c["points"]:
        s = dry.solve(load=1000.0, slip=q["slip"])
        for k in ("drawbar_pull_N", "torque_Nm", "sinkage_m"):
            assert q["model_" + k] == s[k], k
    cli = cli_json("compare", "--dem", f"slick={p}", "--soil", DRY[0], "--load", "1000", "--no-plot", "--json")
    for q, r in zip(c["points"], cli["tires"][0]["points"]):
        assert set(r) == set(q)
        for k in r:
            assert q[k] == pytest.approx(r[k], rel=1e-7), k
    assert cli["tires"][0]["model"] == c["model"]
    buried = terra.Model.from_files(DRY, set=["soil.k_phi=2e4", "soil.k_c=0"]).compare(str(p), load=1000.0)
    assert len(buried["failed"]) == 2 and all(np.isnan(q["model_drawbar_pull_N"]) for q in buried["points"])
    p.write_text("slip,drawbar_pull_N\n0.1,3\n")
    with pytest.raises(ValueError, match="sweep.csv"):
        dry.compare(str(p))


def test_slip_conventions_and_the_locked_wheel(dry):
    # the same operating point in both conventions; the lock and spinning in place
    a = dry.solve(load=1000, slip=-0.7, slip_convention="skid")
    b = dry.solve(load=1000, slip=terra.terra_from_skid(-0.7))
    assert a["slip"] == -0.7 and a["slip_convention"] == "skid" and b["slip_convention"] == "terra"
    assert a["theta1_rad"] == pytest.approx(b["theta1_rad"], rel=1e-9)
    assert terra.skid_from_terra(terra.terra_from_skid(-0.7)) == pytest.approx(-0.7, rel=1e-15)
    assert terra.terra_from_skid(-1.0) == -math.inf and terra.skid_from_terra(-math.inf) == -1.0
    lock = dry.solve(load=1000, slip=-1, slip_convention="skid")
    assert lock["slip"] == -1 and lock["sinkage_m"] > dry.solve(load=1000, slip=0)["sinkage_m"]
    assert lock["efficiency"] is None and lock["drawbar_pull_N"] < 0 and lock["torque_Nm"] < 0
    spin = dry.solve(load=1000, slip=1, slip_convention="skid")
    assert spin["efficiency"] == 0.0
    s = dry.sweep(load=1000, slip=np.linspace(-1, 0.9, 39), slip_convention="skid")
    assert s["ok"].all() and s["slip"][0] == -1 and s["slip_convention"] == "skid"
    assert s["sinkage_m"][0] == pytest.approx(lock["sinkage_m"], rel=1e-9)
    # d/ds = d/di di/ds, checked by differences in s; none at the lock
    d = dry.derivatives(load=1000, slip=-0.6, wrt=["slip"], slip_convention="skid")["drawbar_pull_N"]["slip"]
    hi = dry.solve(load=1000, slip=-0.599, slip_convention="skid")["drawbar_pull_N"]
    lo = dry.solve(load=1000, slip=-0.601, slip_convention="skid")["drawbar_pull_N"]
    assert d == pytest.approx((hi - lo) / 0.002, rel=1e-4)
    with pytest.raises(ValueError, match="locked wheel"):
        dry.derivatives(load=1000, slip=-1, wrt=["slip"], slip_convention="skid")
    wong = terra.Model.default(set=["contact.braked_shear=wong"])
    assert wong.params["contact"]["braked_shear"] == "wong"
    assert wong.solve(load=1000, slip=-1, slip_convention="skid")["sinkage_m"] != lock["sinkage_m"]


def test_launch_cases_speed_up_and_the_controller_holds_its_slip():
    lete = terra.Model.from_files([os.path.join(terra.models_dir, "soils", "lete_sand.toml"),
                                   os.path.join(terra.models_dir, "wheels", "205_55_R16_slick.toml")])
    runs = {c: terra.launch(lete, case=c, duration=2.0, dt_out=0.01) for c in ("step", "ramp", "controller")}
    for c, r in runs.items():
        s = r["samples"]
        assert len(s["time_s"]) == 201 and s["speed_mps"][-1] > s["speed_mps"][0] and r["slip_convention"] == "terra", c
        assert r["distance_m"] == pytest.approx(s["distance_m"][-1]) and r["distance_m"] > 0.0, c
    # the controller holds its target over the second half (the CLI's |i - target| column)
    s = runs["controller"]["samples"]
    late = s["slip"][s["time_s"] >= 1.0]
    assert abs(float(late.mean()) - 0.3) < 1e-3
    assert runs["ramp"]["ramp_from_Nm"] > 0.0  # the creep torque
    skid = terra.launch(lete, case="step", duration=0.5, slip_convention="skid")
    assert skid["slip_convention"] == "skid" and max(skid["samples"]["slip"]) <= 1.0
    with pytest.raises(ValueError, match="mass"):
        terra.launch(lete, mass=-1.0)
    with pytest.raises(ValueError, match="case"):
        terra.launch(lete, case="coast")


def test_brake_cases_stop_and_the_lock_stops_soonest():
    lete = terra.Model.from_files([os.path.join(terra.models_dir, "soils", "lete_sand.toml"),
                                   os.path.join(terra.models_dir, "wheels", "205_55_R16_slick.toml")])
    runs = {c: terra.brake(lete, case=c, v0=8.0) for c in ("step", "ramp", "abs")}
    for c, r in runs.items():
        assert r["stopped"] and r["samples"]["speed_mps"][-1] == 0.0 and r["slip_convention"] == "skid", c
        assert r["stopping_distance_m"] == pytest.approx(r["samples"]["distance_m"][-1])
    assert runs["step"]["stopping_distance_m"] < runs["ramp"]["stopping_distance_m"] < runs["abs"]["stopping_distance_m"]
    assert runs["step"]["lock_time_s"] < 0.05
    with pytest.raises(ValueError, match="target_skid"):
        terra.brake(lete, case="abs", target_skid=0.2)
    with pytest.raises(ValueError, match="case"):
        terra.brake(lete, case="coast")


def test_named_bundled_models():
    names = terra.bundled()
    assert {"dry_sand", "lete_sand"} <= set(names["soils"]) and "205_55_R16_treaded" in names["wheels"]
    assert terra.Model.named().solve(load=1000, slip=0.2) == terra.Model.default().solve(load=1000, slip=0.2)
    m = terra.Model.named(soil="lete_sand", wheel="205_55_R16_treaded", set=["soil.n=0.8"])
    f = terra.Model.from_files([os.path.join(terra.models_dir, p) for p in
                                ("soils/lete_sand.toml", "wheels/205_55_R16_treaded.toml", "contact/seed_paper.toml")],
                               set=["soil.n=0.8"])
    assert m.solve(load=3000, slip=0.3) == f.solve(load=3000, slip=0.3)
    with pytest.raises(ValueError, match=r"field 'soil' = 'mud': must be a bundled soils file, one of .*lete_sand"):
        terra.Model.named(soil="mud")
