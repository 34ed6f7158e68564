"""The Table 4.2 harness (lvlib.experiments.table42): designs by name, sampled worst cases, the search
for the primary design, the plant-variant study and the verdict labels."""
import numpy as np
import pytest
from control_reference import closed_loop_stable, reference_loop, reference_margins

from lvlib.control import montecarlo as mc
from lvlib.control.hinf import design_2dof_hinf
from lvlib.control.plant import PlantParams, pitch_plant
from lvlib.control.weights import WeightParams2, weight_set_2
from lvlib.experiments import table42 as t42

P = PlantParams()
G = pitch_plant(P)


@pytest.fixture(scope="module")
def K():
    return design_2dof_hinf(G, weight_set_2(reading="role")).K


def test_worst_of_samples_equals_exact_margins_of_all(K):
    fast = t42.worst_of_samples(P, K, n=20, seed=7)
    full = mc.sample_margins(P, K, n=20, seed=7)
    assert fast.n_unstable == full.n_unstable
    assert fast.worst_grm_db == pytest.approx(full.worst_grm_db, abs=1e-9)
    assert fast.worst_gm_db == pytest.approx(full.worst_gm_db, abs=1e-9)
    assert fast.worst_pm_deg == pytest.approx(full.worst_pm_deg, abs=1e-9)
    assert fast.n_exact < 20


def test_sampled_worst_matches_stability_map_and_grid(K):
    sw = t42.sampled_worst(P, K, n=200, seed=5)
    st = mc.stability_map(P, K, n=200, seed=5)
    assert sw.n_unstable == int(st.unstable.sum())
    g = mc.grid_margins(P, K, st.delta, ~st.unstable)
    assert sw.worst_grm_db == np.nanmax(g.grm_db)
    assert sw.worst_pm_deg == np.nanmin(g.pm_deg)


@pytest.mark.parametrize("name", t42.DESIGN_NAMES)
def test_every_named_design_stabilizes_the_nominal_plant(name):
    Kn = t42.design_by_name(name)
    assert Kn.ninputs == 2 and Kn.noutputs == 1
    assert closed_loop_stable(G, Kn)                       # control.feedback, not lvlib


def test_comparison_designs_are_the_rows_they_name():
    """Each design, closed with the nominal plant, has python-control's margins (control_reference, no
    lvlib) equal to the nominal margins data/hinf_robustness.json records under its name, in the
    data file's (table) order; an H-infinity design's order is the plant's 10 plus its weights' (W_p 1
    or 2, W_u 3, M 2) and the LQI design has the integrator pole at 0."""
    import json

    from lvlib.experiments.provenance import ROOT

    recorded = json.loads((ROOT / "data" / "hinf_robustness.json").read_text())["designs"]
    designs = t42.comparison_designs(P, alternatives=True)
    assert [d.name for d in designs] == list(recorded)
    for d in designs:
        m = reference_margins(reference_loop(G, d.K))
        grm, gm, pm = recorded[d.name]["nominal"]
        assert (m.grm_db, m.gm_db, m.pm_deg) == pytest.approx((grm, gm, pm), abs=0.02), d.name
        if d.name.startswith("H-inf"):
            assert d.K.nstates == 10 + int(d.name.split()[2]) + 3 + 2, d.name
        if d.name.startswith("LQI"):
            assert np.min(np.abs(d.K.poles())) < 1e-9, d.name


def test_verdict_labels():
    assert t42.verdict(False, calibrated="weights") == "not reproduced"
    assert t42.verdict(True) == "reproduced"
    assert t42.verdict(True, qualitative=True) == "qualitatively"
    assert t42.verdict(True, calibrated="LQG weights") == "reproduced with calibrated inputs (LQG weights)"
    assert all(t42.verdict(h, c, q).split(" (")[0] in t42.VERDICTS
               for h in (True, False) for c in ("", "x") for q in (True, False))


def test_plant_variant_study_against_direct_computation():
    """One variant, two designs, recomputed here: python-control margins of the redesigned loop and a
    direct stability count over the same seeded samples."""
    variants = (("K1 = -30", {"K": (-30.0, -12.0, 7.5)}),)
    rows = t42.plant_variant_study(["LQI PI2", "H-inf set 2"], variants=variants, n=40, seed=3)
    q = P.replace(K=(-30.0, -12.0, 7.5))
    for r in rows:
        Kq = t42.design_by_name(r.design, q)
        ref = reference_margins(reference_loop(pitch_plant(q), Kq))
        assert r.stable == ref.stable
        if r.stable:
            assert (r.grm_db, r.gm_db, r.pm_deg) == pytest.approx((ref.grm_db, ref.gm_db, ref.pm_deg), abs=1e-3)
            assert r.meets_spec == (ref.grm_db <= -6.0 and ref.pm_deg >= 25.0)
            st = mc.stability_map(q, Kq, n=40, seed=3)
            assert r.n_unstable == int(st.unstable.sum()) and r.n == 40


def test_weight_sweep_point_against_direct_design():
    grid = {2: ((25.0,), "M_u", (10.0, 50.0))}
    pts = t42.weight_sweep(2, "role", n=30, seed=1, grid=grid)
    assert [(p.omega_u, p.value) for p in pts] == [(25.0, 10.0), (25.0, 50.0)]
    for p in pts:
        Kp = design_2dof_hinf(G, weight_set_2(WeightParams2(omega_u=25.0, M_u=p.value), "role")).K
        ref = reference_margins(reference_loop(G, Kp))
        assert (p.grm_db, p.pm_deg) == pytest.approx((ref.grm_db, ref.pm_deg), abs=1e-3)
        assert p.meets_spec == (ref.grm_db <= -6.0 and ref.pm_deg >= 25.0)
        assert p.n_unstable == int(mc.stability_map(P, Kp, n=30, seed=1).unstable.sum())
