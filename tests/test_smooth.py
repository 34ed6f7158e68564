"""Smooth guidance: the twice-differentiable guidance, the metrics, the lexicographic stage, the attitude form.

References: closed-form polynomials (the guidance), hand-computed rate jumps (the metrics), the yardstick's own
solver on the same grid (the transcription), the constraint set of the stage (lexicographic), and the
velocity budget of eq. 3.18's force model (a physical balance).
"""
from __future__ import annotations

import numpy as np
import pytest

from lvlib.models.dynamics import evaluate3
from lvlib.trajectory.guess import gravity_turn
from lvlib.trajectory.problem import TrajectoryProblem
from lvlib.trajectory.reference import ReferenceOptions, reference_grid, solve_reference
from lvlib.trajectory.result import Guidance
from lvlib.trajectory.smooth import (
    VERTICAL_END,
    SmoothGuidance,
    SmoothOptions,
    command_metrics,
    delta_v_budget,
    smooth_nlp,
    solve_lexicographic,
    solve_minmax_attitude,
)

D = np.deg2rad
N = 24          # a coarse grid: fast, and the same for both transcriptions


# ---------------------------------------------------------------------------------------------- the guidance
def test_constant_acceleration_is_the_parabola():
    t = np.linspace(0.0, 10.0, 6)
    g = SmoothGuidance.from_accelerations(t, 0.1, -0.2, 0.01, 0.02, np.full(6, 0.003), np.full(6, -0.001))
    tt = np.linspace(0.0, 10.0, 41)
    th, ps = g(tt)
    np.testing.assert_allclose(th, 0.1 + 0.01 * tt + 0.003 * tt**2 / 2, atol=1e-14)
    np.testing.assert_allclose(ps, -0.2 + 0.02 * tt - 0.001 * tt**2 / 2, atol=1e-14)
    np.testing.assert_allclose(g.derivatives(tt, 1)[0], 0.01 + 0.003 * tt, atol=1e-14)
    np.testing.assert_allclose(g.derivatives(tt, 2)[1], -0.001, atol=1e-15)


def test_guidance_is_twice_continuously_differentiable_at_its_nodes():
    rng = np.random.default_rng(3)
    t = np.cumsum(rng.uniform(0.5, 2.0, 12))
    g = SmoothGuidance.from_accelerations(t, 0.0, 0.0, 0.0, 0.0, rng.normal(0, 0.01, 12), rng.normal(0, 0.01, 12))
    e = 1e-7
    for order in (0, 1, 2):
        left = np.column_stack(g.derivatives(t[1:-1] - e, order))
        right = np.column_stack(g.derivatives(t[1:-1] + e, order))
        assert np.max(np.abs(left - right)) < 1e-8
    # the first derivative is the derivative of the attitude (central differences)
    tt = np.linspace(t[0] + 0.01, t[-1] - 0.01, 200)
    fd = (np.column_stack(g(tt + 1e-5)) - np.column_stack(g(tt - 1e-5))) / 2e-5
    np.testing.assert_allclose(fd, np.column_stack(g.derivatives(tt, 1)), atol=1e-9)


def test_inconsistent_nodal_values_are_rejected_and_records_round_trip():
    t = np.linspace(0.0, 4.0, 5)
    g = SmoothGuidance.from_accelerations(t, 0.0, 0.0, 0.0, 0.0, np.ones(5) * 1e-3, np.zeros(5))
    with pytest.raises(ValueError, match="integrals"):
        bad = g.theta.copy()
        bad[2] += 1e-3
        SmoothGuidance(t, bad, g.psi, "cubic", g.theta_rate, g.psi_rate, g.theta_acc, g.psi_acc)
    back = SmoothGuidance.from_record(g.record())
    np.testing.assert_array_equal(back.theta, g.theta)
    np.testing.assert_array_equal(back.theta_acc, g.theta_acc)


# ---------------------------------------------------------------------------------------------- the metrics
def test_metrics_of_a_piecewise_linear_guidance_by_hand():
    # rate 0 for 2 s, 2 deg/s for 4 s, 0 for 4 s: two rate jumps of 2 deg/s, 4 s of 10 at the 2 deg/s bound
    t = np.array([0.0, 2.0, 6.0, 10.0])
    th = D(np.array([0.0, 0.0, 8.0, 8.0]))
    m = command_metrics(Guidance(t, th, np.zeros(4)), D(2.0), window=1.2)
    assert m.max_rate == pytest.approx(2.0, abs=1e-9)
    assert m.share_at_rate_bound == pytest.approx(0.4, abs=0.002)
    assert m.max_rate_change == pytest.approx(2.0, abs=1e-9)
    assert m.step_attitude == pytest.approx(0.0, abs=1e-12) and m.step_rate == pytest.approx(0.0, abs=1e-12)
    # discrete smoothness: jumps of 2 deg/s at nodes whose mean spacing is 3 s and 4 s
    assert m.smoothness == pytest.approx(4.0 / 3.0 + 4.0 / 4.0, rel=1e-9)


def test_metrics_of_a_ramp_of_acceleration():
    t = np.linspace(0.0, 10.0, 11)
    g = SmoothGuidance.from_accelerations(t, 0.0, 0.0, 0.0, 0.0, D(np.full(11, 0.5)), np.zeros(11))
    m = command_metrics(g, D(10.0), window=1.2)
    assert m.max_acceleration == pytest.approx(0.5, rel=1e-9)
    assert m.max_rate_change == pytest.approx(0.6, rel=1e-6)      # 0.5 deg/s^2 over 1.2 s
    assert m.smoothness == pytest.approx(0.25 * 10.0, rel=1e-9)   # integral of 0.5^2 over 10 s
    assert m.share_at_rate_bound == 0.0


# ---------------------------------------------------------------------------------------------- the solves
@pytest.fixture(scope="module")
def problem():
    return TrajectoryProblem.from_case(4)


@pytest.fixture(scope="module")
def base(problem):
    sc = problem.scenario
    tk = reference_grid(problem, N)
    res = solve_reference(problem, ReferenceOptions(n_intervals=N), guess=gravity_turn(sc, tk, D(2.5)))
    assert res.success
    return res


def test_commands_form_first_stage_is_the_yardstick_transcription(problem, base):
    nlp, _ = smooth_nlp(problem, SmoothOptions(n_intervals=N))
    start = dict(X=np.hstack([base.nodal.r, base.nodal.v]), theta=np.asarray(base.nodal.theta),
                 psi=np.asarray(base.nodal.psi))
    out = nlp.solve(problem, start, None, "minmax")
    assert out["stats"]["success"]
    assert np.sqrt(out["S"]) * 1e3 == pytest.approx(base.info["epigraph_cost"], rel=1e-6)
    np.testing.assert_allclose(out["theta"], base.nodal.theta, atol=1e-5)


def test_lexicographic_stage_keeps_the_load_bound_and_is_smoother(problem, base):
    eps = 0.01
    r = solve_lexicographic(problem, base, eps, SmoothOptions(n_intervals=N))
    assert r.success
    J1 = base.info["epigraph_cost"]
    # the load at every grid point (an independent evaluation of eq. 3.18's load) within the bound, bound active
    fl = evaluate3(problem.scenario, r.nodal.t, r.nodal.r, r.nodal.v, r.nodal.theta, r.nodal.psi)
    assert fl.qalpha.max() <= (1 + eps) * J1 * (1 + 1e-6)
    assert r.info["epigraph_cost"] == pytest.approx((1 + eps) * J1, rel=1e-4)
    assert r.info["smoothness"] < r.info["smoothness_base"]
    # the smoothness the NLP reports is the metric's discrete measure of the same guidance
    m = command_metrics(r.guidance, problem.rate_max)
    assert m.smoothness == pytest.approx(r.info["smoothness"], rel=1e-6)
    assert m.max_rate <= 2.0 * (1 + 1e-5)
    # the yardstick's problem is kept: |theta(t_0)|, |psi(t_0)| <= 5 deg
    assert max(abs(r.nodal.theta[0]), abs(r.nodal.psi[0])) <= problem.theta0_max + 1e-7   # IPOPT's bound relaxation


def test_attitude_form_starts_at_the_vertical_flight_and_respects_its_bounds(problem, base):
    opts = SmoothOptions(form="attitude", n_intervals=N)
    acc = D(1.0)
    a = solve_minmax_attitude(problem, base, opts, acc_max=acc)
    assert a.success
    s = solve_lexicographic(problem, a, 0.01, opts)
    assert s.success and isinstance(s.guidance, SmoothGuidance)
    g = s.guidance
    t0 = problem.scenario.t0
    np.testing.assert_allclose([*g(t0), *g.derivatives(t0, 1)], VERTICAL_END, atol=1e-12)
    m = command_metrics(g, problem.rate_max)
    assert m.step_attitude < 1e-9 and m.step_rate < 1e-9
    assert m.max_acceleration <= 1.0 * (1 + 1e-6)
    # the rate bound holds at grid points and midpoints; in between the rate is quadratic, so it can exceed the
    # bound by at most the Lebesgue constant of three equally spaced points (5/4)
    tk = np.asarray(g.t_nodes)
    tm = np.sort(np.concatenate([tk, 0.5 * (tk[:-1] + tk[1:])]))
    assert np.max(np.abs(np.column_stack(g.derivatives(tm, 1)))) <= problem.rate_max * (1 + 1e-6)
    assert m.max_rate <= 2.0 * 1.25
    # the flight of the guidance (eq. 3.18, adaptive) is the optimized path: Table 3.2 met when flown
    assert s.terminal_ok
    assert s.reintegration.cost == pytest.approx(s.info["epigraph_cost"], rel=0.02)
    # the price of continuity at t_0 is not negative: the same form with the start left free costs no more
    free = solve_minmax_attitude(problem, base, opts, attitude0=None, acc_max=acc)
    assert free.info["epigraph_cost"] <= a.info["epigraph_cost"] * (1 + 1e-6)


def test_velocity_budget_closes_on_the_force_model():
    """In calm air: ideal = gain + gravity + drag + steering + the normal force's share, small at small incidence."""
    calm = TrajectoryProblem.from_case(1)
    tk = reference_grid(calm, N)
    res = solve_reference(calm, ReferenceOptions(n_intervals=N), guess=gravity_turn(calm.scenario, tk, D(2.5)))
    fl = res.reintegration.flight
    b = delta_v_budget(fl, calm.scenario.mission.g)
    # independent: the speed gain from the flight's own acceleration (r'' of eq. 3.18) along the velocity
    v = np.asarray(fl.v)
    sp = np.linalg.norm(v, axis=1)
    gain = np.trapezoid(np.sum(np.asarray(fl.accel) * v, axis=1) / sp, fl.t)
    assert b.speed_gain == pytest.approx(gain, abs=0.5)
    assert abs(b.residual) < 0.01 * b.steering_loss + 0.5
    assert b.ideal > b.speed_gain + b.gravity_loss
