"""Frames and equations of motion: DCM, Euler kinematics, rocket equation, gravity turn."""
from dataclasses import replace

import casadi as ca
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from lvlib.models.atmosphere import G0
from lvlib.models.backend import CASADI, NUMPY
from lvlib.models.dynamics import (
    attitude_from_acceleration,
    evaluate3,
    forces3,
    guidance_from_acceleration,
    initial_state,
    qalpha_squared_symbolic,
    rhs3,
    rhs3_symbolic,
)
from lvlib.models.frames import body_axis, dcm_body_from_inertial, euler_rates
from lvlib.models.propulsion import ThrottleBucket
from lvlib.models.scenario import Scenario, Vehicle, default_scenario
from lvlib.trajectory.guess import gravity_turn


def _skew(w):
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


@pytest.mark.parametrize("seed", range(5))
def test_dcm_orthonormal_and_body_axis(seed):
    rng = np.random.default_rng(seed)
    phi, th, psi = rng.uniform(-1.2, 1.2, 3)
    C = dcm_body_from_inertial(phi, th, psi)
    np.testing.assert_allclose(C @ C.T, np.eye(3), atol=1e-14)
    assert np.linalg.det(C) == pytest.approx(1.0)
    np.testing.assert_allclose(C[0], body_axis(th, psi), atol=1e-15)


@pytest.mark.parametrize("seed", range(5))
def test_euler_kinematics_consistent_with_dcm(seed):
    """dC/dt = -[omega x] C for C = C_b/I, with the Euler rates of eq. 2.7 (corrected)."""
    rng = np.random.default_rng(seed)
    ang = rng.uniform(-1.0, 1.0, 3)
    w = rng.uniform(-0.5, 0.5, 3)
    rates = euler_rates(*ang, *w)
    h = 1e-6
    dC = (dcm_body_from_inertial(*(ang + h * rates)) - dcm_body_from_inertial(*(ang - h * rates))) / (2 * h)
    np.testing.assert_allclose(dC, -_skew(w) @ dcm_body_from_inertial(*ang), atol=1e-8)


def test_euler_singularity_raises():
    with pytest.raises(ValueError, match=r"theta: Euler kinematics \(eq\. 2\.7\) are singular at \|theta\| ="):
        euler_rates(0.0, np.pi / 2, 0.0, 0.1, 0.1, 0.1)


def test_vacuum_vertical_flight_matches_rocket_equation():
    """No drag, no back pressure, full throttle: v(t) = g0 Isp ln(m0/m) - g t."""
    veh = replace(Vehicle(), exit_area=0.0, s_ref=1e-12, throttle=ThrottleBucket(level=1.0))
    sc = Scenario(vehicle=veh)
    t_end = 60.0
    sol = solve_ivp(lambda t, x: rhs3(sc, t, x, 0.0, 0.0), (0, t_end), np.zeros(6),
                    method="DOP853", rtol=1e-11, atol=1e-9)
    m = veh.m0 - veh.t_vac / (G0 * veh.isp) * t_end
    v_ref = G0 * veh.isp * np.log(veh.m0 / m) - sc.mission.g * t_end
    assert sol.y[3, -1] == pytest.approx(v_ref, rel=1e-9)
    assert np.allclose(sol.y[[1, 2, 4, 5], -1], 0.0)


def test_no_wind_gravity_turn_has_zero_aerodynamic_load():
    sc = default_scenario(1)
    tk = np.linspace(sc.t0, sc.tf, 116)
    r, v, th, ps = gravity_turn(sc, tk, np.deg2rad(2.5), kick_duration=10.0)
    fl = evaluate3(sc, tk, r, v, th, ps)
    after = tk > sc.t0 + 10.0
    assert fl.qalpha[after].max() < 1e-6          # alpha_T = 0 once theta follows the velocity
    assert fl.q.max() > 1e4                        # ... while the dynamic pressure is large


def test_guidance_inversion_round_trip():
    sc = default_scenario(4)
    t = np.array([20.0, 60.0, 100.0])
    r = np.array([[2e3, 10.0, 300.0], [15e3, 100.0, 8e3], [45e3, 50.0, 25e3]])
    v = np.array([[200.0, 1.0, 30.0], [700.0, 5.0, 500.0], [1100.0, 2.0, 1000.0]])
    th, ps = np.deg2rad([-3.0, -30.0, -50.0]), np.deg2rad([1.0, -4.0, 2.0])
    fl = evaluate3(sc, t, r, v, th, ps)
    th2, ps2 = guidance_from_acceleration(fl.accel, fl.f_x, fl.mass, sc.mission.g)
    np.testing.assert_allclose(th2, th, atol=1e-12)
    np.testing.assert_allclose(ps2, ps, atol=1e-12)
    with pytest.raises(ValueError, match=r"accel: X'' \+ g must be positive \(eq\. 3\.23\)"):
        guidance_from_acceleration(np.array([[-20.0, 0.0, 0.0]]), fl.f_x[:1], fl.mass[:1], sc.mission.g)


def test_rhs3_bad_state_raises():
    sc = default_scenario(1)
    with pytest.raises(ValueError, match="altitude"):
        rhs3(sc, 20.0, [-5.0, 0, 0, 100, 0, 0], 0.0, 0.0)
    with pytest.raises(ValueError, match="Mach"):
        rhs3(sc, 20.0, [1000.0, 0, 0, 5000, 0, 0], 0.0, 0.0)


def _states():
    t = np.array([20.0, 60.0, 100.0])
    r = np.array([[2e3, 10.0, 300.0], [15e3, 100.0, 8e3], [45e3, 50.0, 25e3]])
    v = np.array([[200.0, 1.0, 30.0], [700.0, 5.0, 500.0], [1100.0, 2.0, 1000.0]])
    th, ps = np.deg2rad([-3.0, -30.0, -50.0]), np.deg2rad([1.0, -4.0, 2.0])
    return t, r, v, th, ps


@pytest.mark.parametrize("form,clip", [("asin", None), ("asin", 0.99999), ("asin", 1 - 1e-9), ("direction", None)])
def test_one_inversion_on_both_backends_reproduces_eq_3_18(form, clip):
    """attitude_from_acceleration gives the same attitude on NumPy and CasADi, and flying that attitude
    through eq. 3.18 reproduces the path's Z'' (eq. 3.22) and the direction of Y'' vs X'' + g (eq. 3.23)."""
    sc = default_scenario(4)
    g = sc.mission.g
    t, r, v, th, ps = _states()
    fl = evaluate3(sc, t, r, v, th, ps)
    acc = fl.accel
    a_np = attitude_from_acceleration((acc[:, 0], acc[:, 1], acc[:, 2]), fl.f_x, fl.mass, g, form, clip)
    A, FX, M = ca.SX.sym("a", 3), ca.SX.sym("fx"), ca.SX.sym("m")
    a_sx = attitude_from_acceleration((A[0], A[1], A[2]), FX, M, g, form, clip, xp=CASADI)
    F = ca.Function("inv", [A, FX, M], list(a_sx))
    for k in range(len(t)):
        out = [float(x) for x in F(acc[k], fl.f_x[k], fl.mass[k])]
        np.testing.assert_allclose(out, [a_np.theta[k], a_np.psi[k], a_np.s[k], a_np.axg[k]], rtol=1e-13, atol=1e-15)
    # the attitude that produced the acceleration is recovered (a consistent thrust magnitude) ...
    np.testing.assert_allclose(a_np.theta, th, atol=1e-12)
    np.testing.assert_allclose(a_np.psi, ps, atol=1e-12)
    # ... and the Z row of eq. 3.18 with it gives back the path's Z'' (the sign convention of eq. 3.22)
    np.testing.assert_allclose(-fl.f_x * np.sin(a_np.theta) / fl.mass, acc[:, 2], rtol=1e-12)
    np.testing.assert_allclose(np.tan(a_np.psi), acc[:, 1] / (acc[:, 0] + g), rtol=1e-12)


def test_inversion_clip_and_forms_differ_only_where_inconsistent():
    g = G0
    # an acceleration asking for more than the thrust can give: |m Z''/f_x| > 1
    acc = (np.array([5.0]), np.array([0.0]), np.array([-30.0]))
    f_x, m = np.array([2.0e6]), np.array([1.0e5])
    att = attitude_from_acceleration(acc, f_x, m, g, "asin", clip=0.99999)
    assert att.s[0] == pytest.approx(1.5) and att.theta[0] == pytest.approx(np.arcsin(0.99999))
    d = attitude_from_acceleration(acc, f_x, m, g, "direction")
    assert d.theta[0] == pytest.approx(np.arctan2(30.0, 5.0 + g))       # the direction of r'' + g e_X
    with pytest.raises(ValueError, match="clip"):
        attitude_from_acceleration(acc, f_x, m, g, "asin", clip=1.5)
    with pytest.raises(ValueError, match="form"):
        attitude_from_acceleration(acc, f_x, m, g, "atan")


def test_force_model_identical_on_both_backends():
    sc = default_scenario(4)
    t, r, v, th, ps = _states()
    x, tt, a, b = ca.SX.sym("x", 6), ca.SX.sym("t"), ca.SX.sym("a"), ca.SX.sym("b")
    xdot, f = rhs3_symbolic(sc, tt, x, a, b)
    F = ca.Function("f", [tt, x, a, b], [xdot, qalpha_squared_symbolic(f.q, f.v_body)])
    fl = evaluate3(sc, t, r, v, th, ps)
    for k in range(len(t)):
        xd, q2 = F(t[k], np.r_[r[k], v[k]], th[k], ps[k])
        np.testing.assert_allclose(np.asarray(xd).ravel(), rhs3(sc, t[k], np.r_[r[k], v[k]], th[k], ps[k]),
                                   rtol=1e-12, atol=1e-12)
        # the smooth squared load is the model's (Q alpha_T)^2
        assert float(q2) == pytest.approx(fl.qalpha[k] ** 2, rel=1e-10)
    fn = forces3(sc, t, r[:, 0], (v[:, 0], v[:, 1], v[:, 2]), th, ps, NUMPY)
    np.testing.assert_allclose(np.stack(fn.accel, -1), fl.accel, rtol=0, atol=0)


def test_evaluate3_range_check_and_extrapolation():
    sc = default_scenario(1)
    t, r, v = np.array([20.0]), np.array([[-50.0, 0.0, 0.0]]), np.array([[4000.0, 0.0, 0.0]])
    with pytest.raises(ValueError, match="altitude"):
        evaluate3(sc, t, r, v, 0.0, 0.0)
    fl = evaluate3(sc, t, r, v, 0.0, 0.0, extrapolate=True)     # Mach > 10 and below ground: still finite
    assert np.isfinite(fl.q).all() and fl.mach[0] > sc.vehicle.aero.mach_max


def test_initial_state_is_the_vertical_flight():
    sc = default_scenario(3)
    r0, v0 = initial_state(sc)
    assert r0[0] > 0 and v0[0] > 0 and np.allclose(r0[1:], 0) and np.allclose(v0[1:], 0)
    sol = solve_ivp(lambda t, x: rhs3(sc, t, x, 0.0, 0.0), (0, sc.t0), np.zeros(6), method="RK45",
                    rtol=1e-10, atol=1e-8)
    np.testing.assert_allclose(np.r_[r0, v0], sol.y[:, -1], rtol=1e-7, atol=1e-6)
    r0[0] = -1.0                                     # the cached state is not the caller's array
    assert initial_state(sc)[0][0] > 0

