"""The one result type and its packaging: guarded re-integration, terminal tolerances, the API every method shares."""
import inspect

import numpy as np
import pytest

from lvlib.models.scenario import default_scenario
from lvlib.trajectory.guess import downrange_gravity_turn
from lvlib.trajectory.result import (
    TERMINAL_POS_TOL,
    Guidance,
    TrajectoryResult,
    package_result,
    reintegrate,
)


@pytest.fixture(scope="module")
def turn():
    sc = default_scenario(1)
    tk = np.linspace(sc.t0, sc.tf, 24)
    return sc, tk, downrange_gravity_turn(sc, tk)


def _package(sc, tk, r, v, th, ps, guidance, **kw):
    args = dict(success=True, message="ok", constraint_violation=0.0, iterations=1, n_fev=1, wall_time=0.0)
    args.update(kw)
    return package_result(sc, "test", len(tk), tk, r, v, th, ps, guidance, **args)


def test_packaging_flies_the_guidance(turn):
    sc, tk, (r, v, th, ps) = turn
    g = Guidance(tk, th, ps, kind="linear")
    res = _package(sc, tk, r, v, th, ps, g)
    assert isinstance(res, TrajectoryResult) and res.success and res.reintegration_error == ""
    assert res.cost_nodal == pytest.approx(float(np.max(res.nodal.qalpha)))
    rei = reintegrate(sc, g)
    assert res.cost_reintegrated == pytest.approx(rei.cost) and res.terminal_errors == (rei.pos_error, rei.vel_error)
    # the gravity turn meets the down-range distance only: flown, it ends more than a kilometre from the
    # Table 3.2 target (Chapter 2's energy check), far outside the tolerances, so the flight fails
    assert rei.pos_error > 10 * TERMINAL_POS_TOL and not res.terminal_ok
    assert abs(rei.flight.r[-1, 2] - sc.r_f[2]) < 0.2 * rei.pos_error     # ... the miss is mostly in altitude
    strict = _package(sc, tk, r, v, th, ps, g, require_terminal=True)
    assert not strict.success


def test_guidance_leaving_the_model_range_gives_no_reintegration_and_a_reason(turn):
    sc, tk, (r, v, th, ps) = turn
    # pitched 80 deg down-range from t_0: the vehicle does not climb and falls below the ground
    bad = Guidance(tk, np.full(len(tk), -np.deg2rad(80.0)), np.zeros(len(tk)))
    with pytest.raises(ValueError, match="altitude"):
        reintegrate(sc, bad)
    res = _package(sc, tk, r, v, th, ps, bad)
    assert res.reintegration is None
    assert "re-integration stopped" in res.reintegration_error and "altitude" in res.reintegration_error
    assert np.isnan(res.cost_reintegrated) and not res.terminal_ok
    assert res.success                       # the method's verdict is not the re-integration's
    assert not _package(sc, tk, r, v, th, ps, bad, require_terminal=True).success
    off = _package(sc, tk, r, v, th, ps, bad, reintegrate_flight=False)
    assert off.reintegration is None and off.reintegration_error == "not requested"


def test_nodal_path_outside_the_model_range_is_reported_not_raised(turn):
    sc, tk, (r, v, th, ps) = turn
    r_bad = r.copy()
    r_bad[3, 0] = -200.0                     # below ground at one node
    res = _package(sc, tk, r_bad, v, th, ps, Guidance(tk, th, ps), reintegrate_flight=False)
    assert not res.success
    assert "altitude" in res.info["nodal_out_of_range"] and "outside the model's range" in res.message
    assert np.all(np.isfinite(res.nodal.qalpha))


def test_every_method_takes_the_number_of_nodes():
    import lvlib.trajectory as tr

    for fn in (tr.solve_vmc, tr.solve_svmc, tr.solve_dip, tr.solve_psm):
        params = list(inspect.signature(fn).parameters.values())
        assert [p.name for p in params[:3]] == ["problem", "n_nodes", "options"], fn.__name__
        assert params[1].default == 20, fn.__name__
    assert list(inspect.signature(tr.solve_reference).parameters)[:2] == ["problem", "options"]
    for name in ("TrajectoryProblem", "solve_vmc", "solve_svmc", "solve_reference", "solve_dip", "solve_psm",
                 "reintegrate", "Guidance",
                 "TrajectoryResult", "VMCOptions", "CorrectionOptions", "ReferenceOptions", "DIPOptions",
                 "PSMOptions", "SQPOptions"):
        assert name in tr.__all__ and hasattr(tr, name), name
    import lvlib.models as md

    for name in ("default_scenario", "Scenario", "Vehicle", "Mission", "WindProfile", "wind_case", "atmosphere"):
        assert name in md.__all__ and hasattr(md, name), name
    assert callable(md.atmosphere)


def test_rk4_reintegration_agrees_with_the_adaptive_integrator(turn):
    """Two independent integrators of eq. 3.18 (fixed-step RK4, adaptive DOP853) fly the same guidance to
    the same end state; RK4 converges towards it as the step shrinks."""
    sc, tk, (r, v, th, ps) = turn
    # a smooth guidance with a yaw manoeuvre, so that all three axes are exercised; its 12 nodes span the
    # turn [t_0, t_f] (a guidance is flown only over the interval it covers: lvlib.trajectory.check_guidance)
    t12 = np.linspace(sc.t0, sc.tf, 12)
    th12 = np.interp(t12, tk, th)
    g = Guidance(t12, th12, 0.02 * np.sin((t12 - sc.t0) / 20.0), kind="lagrange")
    ad = reintegrate(sc, g, method="adaptive")
    err = {}
    for dt in (0.4, 0.05):
        rk = reintegrate(sc, g, method="rk4", dt=dt)
        assert rk.method == "rk4" and rk.flight.t[-1] == pytest.approx(sc.tf)
        err[dt] = float(np.max(np.abs(rk.flight.r[-1] - ad.flight.r[-1])))
        assert np.max(np.abs(rk.flight.v[-1] - ad.flight.v[-1])) < 1e-3        # [m/s]
        assert rk.cost == pytest.approx(ad.cost, abs=0.5)                     # [Pa rad]
    assert err[0.4] < 0.1 and err[0.05] < 0.01                                # [m] after 115 s and ~57 km
    # the flights differ from a different guidance by far more: the agreement is not trivial
    other = reintegrate(sc, Guidance(t12, th12 * 1.01, np.zeros(len(t12)), kind="lagrange"))
    assert np.max(np.abs(other.flight.r[-1] - ad.flight.r[-1])) > 100.0
