"""lvlib.scheduling: the plant along a flight, vertex designs, the polytopic controller and its checks.

References are independent of the code under test: python-control (``forced_response``, ``feedback``,
``c2d``), scipy's ``cont2discrete``, closed-form identities (convex combinations at vertices, similarity
transforms), and the models half (the vertical flight of :func:`lvlib.models.dynamics.initial_state`).
The flight is a zero-incidence gravity turn in wind case 4 (not the book's flight).
"""
from __future__ import annotations

import control
import numpy as np
import pytest
from scipy.signal import cont2discrete

import lvlib.scheduling as ls
from lvlib.control import params as cp
from lvlib.control.lti import abcd, closed_loop_2dof
from lvlib.control.margins import loop_gain, loop_margins
from lvlib.control.plant import P_MU_ALPHA, P_MU_C, PlantParams, pitch_plant
from lvlib.control.uncertainty import closed_loop_eigvals, perturbed_params, sample_uniform
from lvlib.control.weights import primary_weight_set
from lvlib.models.dynamics import initial_state
from lvlib.models.scenario import default_scenario
from lvlib.trajectory.guess import gravity_turn
from lvlib.trajectory.result import Guidance, package_result

SC = default_scenario(4)
W = primary_weight_set(1)
OMEGA = np.logspace(-2, 3, 300)


@pytest.fixture(scope="module")
def result():
    tk = np.linspace(SC.t0, SC.tf, 41)
    r, v, th, ps = gravity_turn(SC, tk, np.deg2rad(2.0))
    return package_result(SC, "reference", 41, tk, r, v, th, ps, Guidance(tk, th, ps, "linear"), success=True,
                          message="gravity turn", constraint_violation=0.0, iterations=0, n_fev=0, wall_time=0.0)


@pytest.fixture(scope="module")
def flight(result):
    return ls.ascent_flight(SC, result)


@pytest.fixture(scope="module")
def plant(flight):
    return ls.scheduled_plant(SC, flight)


@pytest.fixture(scope="module")
def vertices(plant):
    return ls.hinf_vertices(plant, W, times=(30.0, 45.0, 60.0))


@pytest.fixture(scope="module")
def schedule(vertices):
    return ls.polytopic_controller([v.controller for v in vertices], [v.t for v in vertices])


# ---------------------------------------------------------------- plant along the flight
def test_ascent_flight_starts_at_rest_and_joins_the_result(flight, result):
    assert flight.t[0] == 0.0 and np.all(np.diff(flight.t) > 0)
    np.testing.assert_allclose(flight.v[0], 0.0, atol=1e-12)
    r0, v0 = initial_state(SC)
    j = int(np.searchsorted(flight.t, SC.t0))
    np.testing.assert_allclose(flight.r[j], r0, rtol=1e-9)
    np.testing.assert_allclose(flight.v[j], v0, rtol=1e-9)
    np.testing.assert_allclose(flight.q[j:], result.reintegration.flight.q)


def test_plant_coefficients_follow_dynamic_pressure_and_thrust(plant):
    v0 = plant.values(0.0)[0]
    assert v0[P_MU_ALPHA] < 1e-3 * plant.mu_alpha.max()            # lift-off: Q ~ 0
    i = int(np.argmax(plant.q))
    j = int(np.argmax(plant.mu_alpha))
    assert abs(plant.t[i] - plant.t[j]) < 10.0                       # the unstable pole peaks near max Q
    # between samples the parameters are linear in time, at samples they are the samples
    np.testing.assert_allclose(plant.values(plant.t[5:9])[:, P_MU_C], plant.mu_c[5:9], rtol=1e-14)
    tm = 0.5 * (plant.t[20] + plant.t[21])
    assert plant.values(tm)[0, P_MU_C] == pytest.approx(0.5 * (plant.mu_c[20] + plant.mu_c[21]))
    np.testing.assert_allclose(plant.K / plant.thrust[:, None],
                               np.broadcast_to(plant.K[0] / plant.thrust[0], plant.K.shape), rtol=1e-12)


def _eq_4_8(s, mu_alpha, mu_c, K, omega, zeta, actuator):
    """theta_m / delta_c of eq. 4.1-4.6 in closed form: actuator x (rigid body + three bending modes)."""
    wa, za = actuator
    act = wa ** 2 / (s ** 2 + 2 * za * wa * s + wa ** 2)
    bend = sum(k / (s ** 2 + 2 * z * w * s + w ** 2) for k, w, z in zip(K, omega, zeta))
    return act * (mu_c / (s ** 2 - mu_alpha) + bend)


def test_plant_system_is_eq_4_8_of_the_flight_samples(plant):
    """The plant at a sample and between two samples against the closed-form transfer function of
    eq. 4.1-4.6 built from the flight's sampled coefficients (linear in time between samples), with
    ``mu_c = T l_c / I_yy`` from the sampled thrust, lever arm and inertia; poles +-sqrt(mu_alpha)."""
    s = 1j * np.logspace(-1, 3, 200)
    for k in (int(np.searchsorted(plant.t, 20.0)), int(np.argmax(plant.mu_alpha)),
              int(np.searchsorted(plant.t, 90.0))):
        for w in (0.0, 0.3):                                  # at sample k, and 30 % of the way to sample k + 1
            t = (1 - w) * plant.t[k] + w * plant.t[k + 1]
            mu_a, mu_c, K = ((1 - w) * a[k] + w * a[k + 1]
                             for a in (plant.mu_alpha, plant.thrust * plant.l_c / plant.i_yy, plant.K))
            ref = _eq_4_8(s, mu_a, mu_c, K, plant.omega, plant.zeta, plant.actuator)
            G = plant.system(t)
            got = np.array([G(x) for x in s]).ravel()
            np.testing.assert_allclose(got, ref, rtol=1e-9, err_msg=f"t = {t:.2f} s")
            p = np.sort(np.linalg.eigvals(abcd(G)[0]).real)
            assert p[-1] == pytest.approx(np.sqrt(mu_a), rel=1e-9)


# ---------------------------------------------------------------- vertices and the polytopic controller
def test_interpolation_reproduces_the_vertex_controllers_at_vertex_times(schedule, vertices):
    for v in vertices:
        K = schedule.at(v.t)
        for M, R in zip(abcd(K), abcd(v.controller)):
            np.testing.assert_array_equal(M, R)
    W_ = schedule.weights(np.linspace(0, 125, 500))
    assert np.all(W_ >= 0) and np.allclose(W_.sum(axis=1), 1.0)
    np.testing.assert_array_equal(schedule.weights([0.0, 125.0]), [[1, 0, 0], [0, 0, 1]])   # clamped


def test_scheduled_matrices_are_the_hat_function_interpolation(schedule, vertices):
    """Eq. 4.38 at 271 times from before the first vertex to after the last: each vertex's weight is its
    hat function (``np.interp`` of its indicator over the vertex times, clamped outside), and every matrix
    of the schedule is that convex combination of the vertex controllers' matrices."""
    times = np.array([v.t for v in vertices])
    ts = np.linspace(times[0] - 5.0, times[-1] + 70.0, 271)
    hats = np.stack([np.interp(ts, times, np.eye(len(times))[i]) for i in range(len(times))], axis=1)
    for got, mats in zip(schedule.matrices(ts), zip(*(abcd(v.controller) for v in vertices))):
        ref = np.einsum("tq,qij->tij", hats, np.stack(mats))
        np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())
    K = schedule.at(40.0)                                          # two thirds of the way from 30 s to 45 s
    for M, R0, R1 in zip(abcd(K), abcd(vertices[0].controller), abcd(vertices[1].controller)):
        np.testing.assert_allclose(M, R0 / 3 + 2 * R1 / 3, rtol=1e-12, atol=1e-12 * np.abs(R1).max())


def test_raw_realizations_share_coordinates_balanced_ones_need_not(plant, vertices):
    a = vertices[0].controller
    b = ls.hinf_vertices(plant, W, times=(30.5,))[0].controller
    # designs 0.5 s apart: the raw matrices differ no more than the transfer functions (shared coordinates)
    tf = np.max(ls.controller_distance(a, b, OMEGA))
    assert tf < 0.1
    assert ls.realization_distance(a, b) < 2.0 * tf
    # a similarity transform changes the realization, not the controller
    T = np.diag(np.where(np.arange(a.nstates) % 2, -1.0, 1.0))
    A, B, C, D = abcd(b)
    bt = control.ss(T @ A @ T, T @ B, C @ T, D)
    assert np.max(ls.controller_distance(b, bt, OMEGA)) < 1e-9
    assert ls.realization_distance(a, bt) > 0.5


def test_balanced_realization_is_the_same_controller_with_equal_diagonal_gramians(vertices):
    K = vertices[2].controller
    Kb, hsv = ls.balanced_realization(K)
    assert np.max(ls.controller_distance(K, Kb, OMEGA)) < 1e-8
    Wc = control.gram(Kb, "c")
    Wo = control.gram(Kb, "o")
    np.testing.assert_allclose(np.diag(Wc), hsv, rtol=1e-6)
    np.testing.assert_allclose(np.diag(Wo), hsv, rtol=1e-6)
    assert np.all(np.diff(hsv) <= 0)


def test_vertex_margins_equal_frozen_margins_at_the_vertex(plant, vertices, schedule):
    fm = ls.frozen_margins(plant, schedule, [v.t for v in vertices])
    for v, g, p in zip(vertices, fm.grm_db, fm.pm_deg):
        assert g == pytest.approx(v.margins.grm_db, abs=1e-6) and p == pytest.approx(v.margins.pm_deg, abs=1e-6)
    assert np.all(fm.meets())


def test_sampled_stability_counts_like_an_independent_eigenvalue_loop(plant, schedule):
    t = 52.5
    s = ls.sampled_stability(plant, schedule, [t], n=40, seed=7)
    delta = sample_uniform(40, 7)
    K = schedule.at(t)
    A, B, C, D = abcd(K)
    K_y = control.ss(A, B[:, 1:2], C, D[:, 1:2])          # u = K_r r + K_y y: positive feedback through K_y
    ref = 0
    for d in delta:
        cl = control.feedback(pitch_plant(perturbed_params(plant.params(t), d)), K_y, sign=1)
        ref += int(np.max(np.linalg.eigvals(np.asarray(cl.A)).real) >= 0)
    assert s.n_unstable[0] == ref
    ev = closed_loop_eigvals(plant.params(t), delta, K)
    assert s.worst_abscissa[0] == pytest.approx(float(ev.real.max()))


def test_plant_interpolation_error_vanishes_at_vertices(plant):
    e = ls.plant_interpolation_error(plant, (15.0, 30.0, 60.0), (15.0, 30.0, 45.0, 60.0))
    np.testing.assert_allclose(e.mu_alpha_rel[[0, 1, 3]], 0.0, atol=1e-14)
    assert e.mu_alpha_rel[2] > 0


def test_smoothness_of_a_constant_schedule_is_zero(vertices):
    K = ls.polytopic_controller([vertices[0].controller] * 2, [0.0, 100.0])
    s = ls.smoothness(K, np.linspace(0, 100, 11), OMEGA)
    assert s.max_step_db == pytest.approx(0.0, abs=1e-9)


# ---------------------------------------------------------------- LTV simulation
def test_ltv_simulation_of_a_frozen_plant_is_the_lti_response(vertices):
    """A ScheduledPlant whose parameters are constant: the LTV simulation must equal python-control's."""
    from dataclasses import replace

    p = vertices[2].params
    t = np.linspace(0.0, 10.0, 3)
    base = ls.scheduled_plant(SC, _flat_flight())
    flat = replace(base, t=t, mu_alpha=np.full(3, p.mu_alpha), mu_c=np.full(3, p.mu_c), K=np.tile(p.K, (3, 1)),
                   **{k: getattr(base, k)[:3] for k in ("q", "mach", "thrust", "mass", "l_alpha", "l_c", "i_yy")})
    K = vertices[2].controller
    r = lambda tt: np.where(np.asarray(tt) >= 0.0, np.deg2rad(1.0), 0.0)  # noqa: E731
    sim = ls.simulate_ltv(flat, K, r, dt=1e-3, t_end=5.0)
    ref = control.forced_response(closed_loop_2dof(pitch_plant(p), K)[0, 0], T=sim.t, U=sim.r).outputs
    assert np.max(np.abs(sim.y)) > 0.5 * np.deg2rad(1.0)
    np.testing.assert_allclose(sim.y, ref, atol=1e-6 * np.deg2rad(1.0))


def _flat_flight():
    tk = np.linspace(SC.t0, SC.tf, 5)
    r, v, th, ps = gravity_turn(SC, tk, np.deg2rad(2.0))
    from lvlib.models.dynamics import evaluate3

    return evaluate3(SC, tk, r, v, th, ps)


# ---------------------------------------------------------------- discrete time
def test_tustin_and_zoh_match_scipy(vertices):
    A, B, C, D = abcd(vertices[0].controller)
    dt = 1 / 200
    ref = cont2discrete((A, B, C, D), dt, method="bilinear")
    for M, R in zip(ls.tustin(A, B, C, D, dt), ref[:4]):
        np.testing.assert_allclose(M, R, rtol=1e-10, atol=1e-12)
    Ap, Bp, Cp, Dp = abcd(pitch_plant(PlantParams()))
    ref = cont2discrete((Ap, Bp, Cp, Dp), dt, method="zoh")
    for M, R in zip(ls.zoh(Ap, Bp, dt), ref[:2]):
        np.testing.assert_allclose(M, R, rtol=1e-10, atol=1e-12)


def test_w_plane_inverts_tustin(vertices):
    K = vertices[1].controller
    dt = 1 / 100
    Kd = control.ss(*ls.tustin(*abcd(K), dt), dt)
    Kw = ls.w_plane(Kd)
    assert np.max(ls.controller_distance(K, Kw, OMEGA)) < 1e-8


def test_discrete_margins_converge_to_continuous_as_the_rate_grows(vertices):
    v = vertices[2]
    G = pitch_plant(v.params)
    cont = loop_margins(loop_gain(G, v.controller))
    gaps = []
    for fs in (100.0, 400.0, 1600.0):
        m = ls.discrete_margins(G, v.controller, 1.0 / fs)
        gaps.append((abs(m.pm_deg - cont.pm_deg), abs(m.gm_db - cont.gm_db)))
    assert gaps[0][0] > gaps[1][0] > gaps[2][0] and gaps[2][0] < 0.3 and gaps[2][1] < 0.05
    # hold plus one sample of delay cost phase: 1.5 w dt at the crossover, to first order
    m = ls.discrete_margins(G, v.controller, 1.0 / 100.0)
    assert cont.pm_deg - m.pm_deg == pytest.approx(np.degrees(1.5 * cont.pm_freq / 100.0), rel=0.25)


def test_discrete_gain_margin_is_where_the_sampled_loop_loses_stability(vertices):
    v = vertices[2]
    G = pitch_plant(v.params)
    dt = 1 / 200
    m = ls.discrete_margins(G, v.controller, dt)
    L = ls.discrete_loop(G, v.controller, dt)
    for k, stable in ((10 ** (m.gm_db / 20) * 0.99, True), (10 ** (m.gm_db / 20) * 1.01, False),
                      (10 ** (m.grm_db / 20) * 1.01, True), (10 ** (m.grm_db / 20) * 0.99, False)):
        cl = control.feedback(k * L, 1, sign=-1)
        assert (np.max(np.abs(np.linalg.eigvals(np.asarray(cl.A)))) < 1.0) == stable


def test_discrete_sampled_stability_counts_like_python_control(plant):
    # the LQI is not robust to the bending modes: some of these samples are unstable
    t, dt, n = 60.0, 1 / 200, 30
    K = ls.lqi_vertices(plant, times=(t,))[0].controller
    got = ls.discrete_sampled_stability(plant, K, [t], dt, n=n, seed=5)[0]
    A, B, C, D = abcd(K)
    Kyd = control.ss(*ls.tustin(A, B[:, 1:2], C, D[:, 1:2], dt), dt)
    z1 = control.ss([[0.0]], [[1.0]], [[1.0]], [[0.0]], dt)
    ref = 0
    for d in sample_uniform(n, 5):
        G = control.sample_system(pitch_plant(perturbed_params(plant.params(t), d)), dt, method="zoh")
        cl = control.feedback(G * z1, Kyd, sign=1)
        ref += int(np.max(np.abs(np.linalg.eigvals(np.asarray(cl.A)))) >= 1.0)
    assert 0 < ref < n and got == ref


def test_stepper_equals_python_control_for_a_fixed_controller(vertices):
    K = vertices[0].controller
    dt = 1 / 200
    one = ls.polytopic_controller([K], [0.0])
    D = ls.discretize_schedule(one, dt, 0.0, 2.0)
    n = D.n_steps
    rng = np.random.default_rng(0)
    r, y = rng.normal(size=n), rng.normal(size=n)
    w = D.initial_state()
    u = np.array([D.step(k, w, r[k], y[k]) for k in range(n)])
    Kd = control.ss(*ls.tustin(*abcd(K), dt), dt)
    ref = np.asarray(control.forced_response(Kd, T=dt * np.arange(n), U=np.vstack([r, y])).outputs).ravel()
    np.testing.assert_allclose(u, ref, rtol=1e-9, atol=1e-12)
    Wb = D.initial_state(3)
    ub = np.array([D.step_batch(k, Wb, np.full(3, r[k]), np.full(3, y[k])) for k in range(n)])
    np.testing.assert_allclose(ub, np.repeat(u[:, None], 3, axis=1), rtol=1e-12, atol=1e-14)


def test_both_orders_agree_at_vertex_times_and_differ_little_between(schedule):
    dt = 1 / 200
    a = ls.discretize_schedule(schedule, dt, 0.0, 125.0)
    b = ls.discretize_schedule(schedule, dt, 0.0, 125.0, order="discretize-then-interpolate")
    for t in (30.0, 45.0, 60.0):
        k = a.index(t)
        np.testing.assert_allclose(a.M[k], b.M[k], rtol=1e-12, atol=1e-12)
    rel = np.linalg.norm(a.M - b.M, axis=(1, 2)) / np.linalg.norm(a.M, axis=(1, 2))
    assert 0 < rel.max() < 0.05


def test_hold_reuses_matrices(schedule):
    a = ls.discretize_schedule(schedule, 1 / 200, 0.0, 10.0, hold=10)
    b = ls.discretize_schedule(schedule, 1 / 200, 0.0, 10.0)
    np.testing.assert_allclose(a.M[3], b.M[30])
    assert a.M.shape[0] == int(np.ceil(b.n_steps / 10))


# ---------------------------------------------------------------- LQI and channels
def test_lqi_vertices_share_plant_coordinates(plant):
    L = ls.lqi_vertices(plant, cp.LQI_PI2_WEIGHTS, times=(30.0, 60.0))
    assert all(v.controller.nstates == 11 for v in L)
    K = ls.polytopic_controller([v.controller for v in L], [v.t for v in L])
    assert ls.frozen_margins(plant, K, [45.0]).stable[0]


def test_gimbal_signs_round_trip():
    dy, dz = ls.gimbal_deflections([0.1, -0.2], 0.3)
    np.testing.assert_allclose(dy, [-0.1, 0.2])
    np.testing.assert_allclose(dz, [0.3, 0.3])
    up, uy = ls.channel_commands(dy, dz)
    np.testing.assert_allclose(up, [0.1, -0.2])
    np.testing.assert_allclose(uy, [0.3, 0.3])


def test_ltv_simulation_is_the_generic_rk4_step_on_the_time_varying_loop(plant, schedule):
    """The specialised LTV stepper (matrices precomputed per block at step and half-step times) against
    :func:`lvlib.trajectory.rk4_step` on the same closed loop written out from its definition: plant eq. 4.8
    and the scheduled controller eq. 4.38 evaluated at every stage time, ``y = theta_m``,
    ``u = C_k x_k + D_r r + D_y y``.  Both are classical RK4 with the same stages: they agree to rounding
    (1e-15 of the amplitude measured; the third stage taken from the first instead of the second shows at
    4e-7 of it)."""
    from lvlib.trajectory import rk4_step

    dt, t0, t1 = 1e-3, 40.0, 42.0
    r = lambda tt: np.deg2rad(1.0) * np.sin(2.0 * (np.asarray(tt) - t0))  # noqa: E731
    sim = ls.simulate_ltv(plant, schedule, r, t_start=t0, t_end=t1, dt=dt)

    def f(t, x):
        Ap, Bp, Cp, _ = (M[0] if M.ndim == 3 else M for M in plant.matrices(t))
        Ak, Bk, Ck, Dk = (M[0] for M in schedule.matrices(t))
        xp, xk = x[:10], x[10:]
        y = Cp @ xp
        w = np.concatenate([[r(t)], y])
        u = Ck @ xk + Dk @ w
        return np.concatenate([Ap @ xp + Bp @ u, Ak @ xk + Bk @ w])

    x = np.zeros(10 + schedule.n_states)
    ys = []
    for k in range(sim.t.size):
        ys.append(float((plant.matrices(sim.t[k])[2] @ x[:10])[0]))
        if k + 1 < sim.t.size:
            x = rk4_step(f, sim.t[k], x, dt)
    assert np.max(np.abs(sim.y)) > 0.2 * np.deg2rad(1.0)
    np.testing.assert_allclose(sim.y, ys, rtol=0, atol=1e-12 * np.deg2rad(1.0))


def test_tustin_equals_python_controls_c2d(vertices):
    """The two bilinear discretizations the book uses (``lvlib.scheduling.tustin`` for the controllers,
    python-control's ``c2d(..., 'tustin')`` for the reference model of the flight's analysis) are one map:
    the same frequency response at every frequency below Nyquist."""
    K = vertices[1].controller
    dt = 1 / 200
    mine = control.ss(*ls.tustin(*abcd(K), dt), dt)
    theirs = control.c2d(K, dt, "tustin")
    w = np.logspace(-2, np.log10(0.9 * np.pi / dt), 200)
    np.testing.assert_allclose(mine.frequency_response(w).frdata, theirs.frequency_response(w).frdata,
                               rtol=1e-8, atol=1e-12)
