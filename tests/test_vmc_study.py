"""The book's Chapter 3 study (lvlib.experiments.vmc_study) and the data files its scripts wrote."""
import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

from lvlib.experiments.provenance import read_json
from lvlib.experiments.vmc_study import (
    CONFIGURATIONS,
    TABLE_3_3_CASES,
    TABLE_3_3_NODES,
    TO_WITHIN,
    flown_in,
    flown_result,
    flyable_guidance,
    series,
    solve_configuration,
    summary,
    table33_cell,
    yardstick,
    yardstick_guidance,
)
from lvlib.models.scenario import default_scenario
from lvlib.trajectory.problem import TrajectoryProblem
from lvlib.trajectory.result import reintegrate

ROOT = Path(__file__).resolve().parents[1]


def _data(name):
    p = ROOT / "data" / name
    # a missing data file is a failure, not a skip: the chapters read it (regenerate with make data)
    assert p.exists(), f"data/{name} is missing: run its script (scripts/make_data.py lists them)"
    return read_json(p)


def test_configurations_behave_as_their_names_say():
    """'published' stops at the first feasible subspace with the 1 m/s^2 consistency of eq. 3.33;
    'tightened' keeps a ten times smaller residual and only accepts cheaper feasible subspaces."""
    assert all(name == c.name for name, c in CONFIGURATIONS.items())
    sc = default_scenario(1)
    pub, _ = solve_configuration("published", sc, 7)
    hist = pub.info["history"]
    assert pub.success and pub.info["improvements"] == 0
    assert [h["violation"] <= 1e-6 for h in hist if h["accepted"]].count(True) == 1   # stops once feasible
    assert hist[-1]["violation"] <= 1e-6 and all(h["phase"] != "improve" for h in hist)
    assert np.max(np.abs(pub.info["consistency"])) <= 1.0 + 1e-6                      # eq. 3.33 [m/s^2]
    tight, _ = solve_configuration("tightened", sc, 7)
    assert tight.success and np.max(np.abs(tight.info["consistency"])) <= 0.1 + 1e-7
    kept = [h["cost"] for h in tight.info["history"] if h["phase"] == "improve" and h["accepted"]]
    assert all(b < a for a, b in zip(kept, kept[1:]))                                 # each kept step is cheaper
    with pytest.raises(ValueError, match="config"):
        solve_configuration("consistent", sc, 5)


def test_summary_series_and_a_plan_flown_in_another_wind():
    res, build = solve_configuration("published", default_scenario(1), 6)
    s = summary(res)
    assert s["success"] == res.success and s["cost_nodal"] == res.cost_nodal and build > 0
    assert s["pos_error"] == res.terminal_errors[0] and s["terminal_ok"] == res.terminal_ok
    assert s["max_consistency"] <= 1.0 + 1e-6 and s["wall_time"] >= s["solver_time"] > 0
    h = series(res.reintegration.flight, 20)
    fl = res.reintegration.flight
    assert h["t"][0] == pytest.approx(fl.t[0]) and h["t"][-1] == pytest.approx(fl.t[-1])
    assert h["r"][-1][0] == pytest.approx(fl.r[-1, 0] / 1e3, abs=1e-4)            # km, 0.1 m resolution
    assert len(h["r"][0]) == 3 and len(h["t"]) == len(h["qalpha"])
    b = flown_in(default_scenario(4), res)
    assert b["cost_reint"] > 0 and np.isfinite(b["pos_error"])
    again = flown_result(default_scenario(1), res.guidance)
    assert again.cost_reintegrated == pytest.approx(res.cost_reintegrated, rel=1e-9)


def test_yardstick_ignores_failures_and_the_judged_method():
    rows = [dict(name="a", lineage=["gravity turn"], success=True, terminal_ok=True, cost_reint=700.0),
            dict(name="b", lineage=["svmc"], success=True, terminal_ok=True, cost_reint=600.0),
            dict(name="c", lineage=["dip"], success=False, terminal_ok=True, cost_reint=500.0),
            dict(name="d", lineage=["psm"], success=True, terminal_ok=False, cost_reint=400.0)]
    assert yardstick(rows)["name"] == "b"
    assert yardstick(rows, {"svmc"})["name"] == "a"
    assert yardstick(rows, "svmc")["name"] == "a"
    assert yardstick(rows[2:]) is None


def test_table33_data_feasible_and_recomputable():
    t = _data("methods_timing.json")["table33"]
    assert set(t) == set(CONFIGURATIONS)
    assert sum(t["tightened"][str(c)][str(n)]["success"] for c in TABLE_3_3_CASES for n in TABLE_3_3_NODES) >= 12
    for name in CONFIGURATIONS:
        for c in TABLE_3_3_CASES:
            for n in TABLE_3_3_NODES:
                cell = t[name][str(c)][str(n)]
                # as published the correction always reaches a feasible subspace; a tightened cell may run
                # out of correction steps, and then says so
                assert cell["success"] or (name == "tightened" and "no feasible subspace" in cell["message"]), \
                    (name, c, n)
                assert cell["wall"] >= cell["solver"] > 0
    # a cheap cell recomputed: published configuration, case 1, 5 nodes
    s, _ = table33_cell("published", 1, 5)
    ref = t["published"]["1"]["5"]
    assert s["success"]
    assert s["cost_nodal"] == pytest.approx(ref["cost_nodal"], rel=0.02)
    assert s["cost_reint"] == pytest.approx(ref["cost_reint"], rel=0.05)


def test_multistart_yardstick_is_the_best_flight_of_its_starts():
    ms = _data("reference_multistart.json")["cases"]
    for c in TABLE_3_3_CASES:
        rows = ms[str(c)]["rows"]
        ok = [r for r in rows if r["success"] and r["terminal_ok"]]
        y = ms[str(c)]["yardstick"]
        assert y["all"]["cost"] == pytest.approx(min(r["cost_reint"] for r in ok))
        for m in ("svmc", "dip", "psm"):
            own = [r for r in ok if m not in r["lineage"]]
            assert y[f"without {m}"]["cost"] == pytest.approx(min(r["cost_reint"] for r in own))
            assert y[f"without {m}"]["cost"] >= y["all"]["cost"]
        for r in rows:       # "time to the same answer" is finite exactly when the start got within 2 %
            if math.isfinite(r["time_to_best_of_all"]):
                assert r["cost_reint"] <= (1 + TO_WITHIN) * y["all"]["cost"] and r["terminal_ok"]


@pytest.mark.parametrize("case", TABLE_3_3_CASES)
def test_stored_flyable_and_yardstick_guidance_fly_as_recorded(case):
    """The guidance later chapters fly meets Table 3.2 in its wind, with the cost the benchmark recorded."""
    rec = _data("flyable_guidance.json")["cases"][str(case)]
    p = TrajectoryProblem.from_case(case)
    fly = reintegrate(p.scenario, flyable_guidance(case))
    assert fly.pos_error < 100.0 and fly.vel_error < 1.0
    assert fly.cost == pytest.approx(rec["cost_reint"], rel=1e-6)
    assert fly.cost <= p.qalpha_max
    best = reintegrate(p.scenario, yardstick_guidance(case))
    assert best.cost == pytest.approx(rec["yardstick_all"], rel=1e-6) and best.cost <= fly.cost * (1 + 1e-9)


def test_perturbation_data_recomputable():
    d = _data("vmc_perturbation_published.json")
    assert len(d["rows"]) >= 100
    spec = importlib.util.spec_from_file_location("vmc_perturbation", ROOT / "scripts" / "vmc_perturbation.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    again = mod.run(configuration=d["configuration"], case=d["case"], n_nodes=d["n_nodes"], seeds=[0])["rows"][0]
    row = d["rows"][0]
    assert again["seed"] == row["seed"] and again["success"] == row["success"]
    if row["success"]:
        assert again["cost_nodal"] == pytest.approx(row["cost_nodal"], rel=0.02)


def test_second_pipeline_ensemble_is_judged_against_the_benchmark_it_names():
    """data/pipeline_jitter.json re-runs the benchmark's pipeline rows on other perturbed starts: its 'first'
    columns must be the benchmark file's rows as they stand (a re-run of bench_methods without this script
    shows here), its yardsticks the benchmark's, and its counts a consistent reading of its members."""
    pj, tim = _data("pipeline_jitter.json"), _data("methods_timing.json")
    assert pj["provenance"]["seeds"]["LVLIB_JITTER"] is not None
    for c, case in pj["cases"].items():
        rows = {r["row"]: r for r in tim["pipeline"][c]["rows"]}
        assert case["yardstick_without_svmc"] == tim["pipeline"][c]["yardstick_without_svmc"]
        assert case["target_met"]["first"] == tim["pipeline"][c]["target_met"]
        for name, r in case["rows"].items():
            for k in ("reached", "members", "time_to_same_answer"):
                assert r["first"][k] == rows[name][k], (c, name, k)
            sec = r["second"]
            assert 0 <= sec["reached"] <= sec["converged"] <= sec["members"]
            # 'to 2 %' is the median over the members: finite exactly when more than half reach the yardstick
            assert math.isfinite(sec["time_to_same_answer"]) == (sec["reached"] > sec["members"] / 2), (c, name)
