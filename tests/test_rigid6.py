"""The 6-DOF right-hand side (lvlib.models.rigid6) against independent references.

The 3-DOF force model (eq. 3.18, :func:`lvlib.models.dynamics.forces3`) for the translation at zero
incidence, the structure of eq. 2.5 for roll, CasADi against NumPy, and the modal data against
Chapter 4's numerators.  The linearization test (the scheduled plant against a numerical Jacobian of
this right-hand side) is in ``tests/test_scheduling_linearization.py``.  The module's bad-input cases
are here (it is not yet listed in ``lvlib.models.__all__``).
"""
from __future__ import annotations

import numpy as np
import pytest
from badinput import Bad, run

from lvlib.control import params as cp
from lvlib.models import rigid6 as r6
from lvlib.models.atmosphere import atmosphere
from lvlib.models.backend import CASADI
from lvlib.models.dynamics import forces3
from lvlib.models.frames import dcm_body_from_inertial
from lvlib.models.mass_properties import default_layout, mass_properties
from lvlib.models.scenario import default_scenario
from lvlib.trajectory.guess import gravity_turn

SC = default_scenario(4)
MODEL = r6.Rigid6Model(SC)


@pytest.fixture(scope="module")
def turn():
    tk = np.linspace(SC.t0, SC.tf, 24)
    r, v, th, ps = gravity_turn(SC, tk, np.deg2rad(2.0))
    return tk, r, v, th, ps


def _random_states(n: int, rng) -> np.ndarray:
    lay = MODEL.state
    x = np.zeros((n, lay.size))
    x[:, 0] = rng.uniform(2_000, 40_000, n)
    x[:, 1:3] = rng.uniform(-2_000, 2_000, (n, 2))
    x[:, 3] = rng.uniform(200, 1_500, n)
    x[:, 4:6] = rng.uniform(-40, 40, (n, 2))
    x[:, 6:9] = rng.uniform(-0.6, 0.6, (n, 3))
    x[:, 9:12] = rng.uniform(-0.2, 0.2, (n, 3))
    x[:, 12:] = rng.uniform(-1e-3, 1e-3, (n, lay.size - 12))
    return x


def test_translation_at_zero_incidence_is_eq_3_18(turn):
    tk, r, v, _, _ = turn
    for i in (3, 10, 18):
        th, ps = r6.air_aligned_attitude(MODEL, r[i], v[i])
        x = r6.state_from_flight(MODEL, r[i], v[i], th, ps)
        xd = r6.rhs6_batch(MODEL, tk[i], x, np.zeros(2))
        f = forces3(SC, tk[i], r[i, 0], tuple(v[i]), th, ps)   # thrust and drag along the body axis, eq. 3.18
        np.testing.assert_allclose(xd[0:3], v[i], rtol=1e-12, atol=1e-9)                 # r_I' = C_I/b v_b
        C = dcm_body_from_inertial(0.0, th, ps)          # the trajectory half's DCM (eq. 2.3)
        acc = C.T @ xd[3:6]                              # omega = 0: v_I' = C_I/b v_b'
        np.testing.assert_allclose(acc, np.array(f.accel), rtol=1e-10, atol=1e-9)
        assert np.all(xd[9:12] == pytest.approx(0.0, abs=1e-12))           # no moment at alpha = beta = delta = 0


def test_roll_rate_stays_constant_for_any_state():
    rng = np.random.default_rng(1)
    x = _random_states(200, rng)
    u = rng.uniform(-0.1, 0.1, (200, 2))
    xd = r6.rhs6_batch(MODEL, rng.uniform(1, 120, 200), x, u)
    assert np.max(np.abs(xd[:, 9])) == 0.0           # p' = 0: no roll moment, I_zz = I_yy (eq. 2.5)


def test_casadi_function_equals_numpy_batch():
    rng = np.random.default_rng(2)
    x = _random_states(20, rng)
    u = rng.uniform(-0.05, 0.05, (20, 2))
    t = rng.uniform(1, 120, 20)
    ref = r6.rhs6_batch(MODEL, t, x, u)
    f = r6.rhs6_function(MODEL)
    got = np.array(f.map(20)(t[None, :], x.T, u.T)).T
    np.testing.assert_allclose(got, ref, rtol=1e-11, atol=1e-11)
    import casadi as ca

    expr = r6.rhs6_batch(MODEL, ca.SX.sym("t"), ca.SX.sym("x", MODEL.state.size), ca.SX.sym("u", 2), CASADI)
    assert expr.shape == (MODEL.state.size, 1)


def test_parts_are_the_right_hand_side_bit_for_bit():
    """rigid + modal of rhs6_parts is rhs6_batch; modal_rhs6 under the parts' lateral thrust is the modal part."""
    import casadi as ca

    rng = np.random.default_rng(5)
    x = _random_states(30, rng)
    u = rng.uniform(-0.05, 0.05, (30, 2))
    t = rng.uniform(1, 120, 30)
    ref = r6.rhs6_batch(MODEL, t, x, u)
    parts = r6.rhs6_parts(MODEL, t, x, u)
    np.testing.assert_array_equal(np.concatenate([parts.rigid, parts.modal], axis=-1), ref)
    np.testing.assert_array_equal(r6.modal_rhs6(MODEL, x[:, 12:], parts.lateral_thrust), parts.modal)
    # the lateral thrust is (-T delta_z, -T delta_y) with the thrust the parts report
    np.testing.assert_array_equal(parts.lateral_thrust[0], -parts.thrust * u[:, 1])
    np.testing.assert_array_equal(parts.lateral_thrust[1], -parts.thrust * u[:, 0])
    # the same in CasADi, and the modes change nothing in the rigid part
    ts, xs, us = ca.SX.sym("t"), ca.SX.sym("x", MODEL.state.size), ca.SX.sym("u", 2)
    ps = r6.rhs6_parts(MODEL, ts, xs, us, CASADI)
    f = ca.Function("f", [ts, xs, us], [ca.vertcat(ps.rigid, r6.modal_rhs6(MODEL, xs[12:], ps.lateral_thrust, CASADI))])
    got = np.array(f.map(30)(t[None, :], x.T, u.T)).T
    np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-12)
    assert not ca.depends_on(ps.rigid, xs[12:])


def test_batch_equals_single_calls():
    rng = np.random.default_rng(3)
    x = _random_states(5, rng)
    u = rng.uniform(-0.05, 0.05, (5, 2))
    t = rng.uniform(1, 120, 5)
    batch = r6.rhs6_batch(MODEL, t, x, u)
    for k in range(5):
        np.testing.assert_array_equal(batch[k], r6.rhs6_batch(MODEL, t[k], x[k], u[k]))


def test_gimbal_moment_is_thrust_times_arm_to_the_moving_cg():
    # at rest in calm air the only moment is the thrust's: T l_c delta about the cg of the moment
    model = r6.Rigid6Model(default_scenario(1))
    veh = model.scenario.vehicle
    x = np.zeros(model.state.size)
    x[0] = 10.0
    for t in (0.5, 5.0, 100.0):
        xd = r6.rhs6_batch(model, t, x, np.array([0.01, -0.02]))
        p = mass_properties(model.layout, veh, t)
        T = veh.t_vac * veh.throttle.throttle(t) - veh.exit_area * float(atmosphere(10.0).pressure)
        assert xd[10] == pytest.approx(-T * p.l_c * 0.01 / p.i_yy, rel=1e-12)
        assert xd[11] == pytest.approx(T * p.l_c * -0.02 / p.i_yy, rel=1e-12)
        assert 10.0 < float(p.l_c) < 25.0


def test_default_modes_give_chapter_4_numerators_at_the_reference_thrust():
    m = r6.default_modes()
    np.testing.assert_allclose(m.gains(r6.MODAL_REFERENCE["thrust"]), cp.PLANT.K, rtol=1e-12)
    np.testing.assert_allclose(m.omega, cp.PLANT.omega)
    np.testing.assert_allclose(m.zeta, cp.PLANT.zeta)
    np.testing.assert_allclose(m.gains(2.0 * r6.MODAL_REFERENCE["thrust"]), 2.0 * np.array(cp.PLANT.K), rtol=1e-12)


def test_measurement_adds_bending_rotation_with_beam_signs():
    x = np.zeros(MODEL.state.size)
    lay = MODEL.state
    x[lay.eta_z] = [1e-3, 0, 0]
    x[lay.eta_y] = [1e-3, 0, 0]
    phi, theta, psi = r6.measurements6(MODEL, x)
    s = MODEL.modes.sensor_slope[0]
    assert theta == pytest.approx(-s * 1e-3) and psi == pytest.approx(s * 1e-3) and phi == 0.0


R = "lvlib.models.rigid6."
X0 = np.zeros(MODEL.state.size)
X0[0] = 1_000.0
X0[3] = 100.0
CASES = [
    Bad(R + "ModalData", lambda: r6.ModalData((30.0,), (0.01,), (1.0,), (0.1,), (-1.0,)), "modal_mass"),
    Bad(R + "ModalData", lambda: r6.ModalData((30.0, 80.0), (0.01,), (1.0,), (0.1,), (1.0,)), "zeta", label="len"),
    Bad(R + "State6", lambda: r6.State6(-1), "n_modes"),
    Bad(R + "Rigid6Model", lambda: r6.Rigid6Model("scenario"), "scenario", TypeError),
    Bad(R + "Rigid6Model", lambda: r6.Rigid6Model(SC, default_layout().replace(propellant=1e5)), "m0",
        label="mass"),
    Bad(R + "Rigid6Model", lambda: r6.Rigid6Model(SC, modes="none"), "modes", TypeError, label="modes"),
    Bad(R + "rhs6_batch", lambda: r6.rhs6_batch(MODEL, 1.0, X0[:10], np.zeros(2)), "x"),
    Bad(R + "rhs6_batch", lambda: r6.rhs6_batch(MODEL, -1.0, X0, np.zeros(2)), "t", label="t"),
    Bad(R + "rhs6_batch", lambda: r6.rhs6_batch(MODEL, 1.0, X0, np.zeros(3)), "u", label="u"),
    Bad(R + "rhs6_batch", lambda: r6.rhs6_batch("model", 1.0, X0, np.zeros(2)), "model", TypeError, label="model"),
    Bad(R + "rhs6_function", lambda: r6.rhs6_function(MODEL, name=3), "name", TypeError),
    Bad(R + "measurements6", lambda: r6.measurements6(MODEL, np.zeros(5)), "x"),
    Bad(R + "air_data6", lambda: r6.air_data6(MODEL, np.full(MODEL.state.size, np.nan)), "finite"),
    Bad(R + "air_aligned_attitude", lambda: r6.air_aligned_attitude(MODEL, np.zeros(3), np.zeros(2)), "r and v"),
    Bad(R + "air_aligned_attitude", lambda: r6.air_aligned_attitude(r6.Rigid6Model(default_scenario(1)), np.zeros(3),
                                                                   np.zeros(3)), "zero", label="zero"),
    Bad(R + "state_from_flight", lambda: r6.state_from_flight(MODEL, np.zeros(3), np.zeros(3), np.zeros(2), 0.0),
        "theta"),
    Bad(R + "ModalData", lambda: r6.default_modes().gains(np.nan), "thrust_n", label="gains"),
    Bad(R + "rhs6_parts", lambda: r6.rhs6_parts(MODEL, 1.0, X0[:10], np.zeros(2)), "x"),
    Bad(R + "rhs6_parts", lambda: r6.rhs6_parts(MODEL, 1.0, X0, np.zeros(2), perturbation="p"), "perturbation",
        TypeError, label="perturbation"),
    Bad(R + "modal_rhs6", lambda: r6.modal_rhs6(MODEL, np.zeros(5), (0.0, 0.0)), "eta"),
    Bad(R + "modal_rhs6", lambda: r6.modal_rhs6(MODEL, np.zeros(12), 0.0), "lateral_thrust", label="pair"),
    Bad(R + "modal_rhs6", lambda: r6.modal_rhs6(MODEL, np.zeros(12), (np.nan, 0.0)), "finite", label="nan"),
    Bad(R + "modal_rhs6", lambda: r6.modal_rhs6(r6.Rigid6Model(SC, modes=None), np.zeros(12), (0.0, 0.0)),
        "bending modes", label="rigid"),
]


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_bad_input(case):
    run(case)
