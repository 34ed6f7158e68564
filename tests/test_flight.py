"""The 6-DOF closed-loop flight (lvlib.flight) on the book's case-4 simulator.

References: Chapter 4's bending data (K_i, omega_i, zeta_i of :data:`lvlib.control.params.PLANT`)
against the 6-DOF model's Jacobian; one bending mode and one actuator flown through the real step
against scipy's ``solve_ivp``; the flight at half the integration step (convergence); each flight of
a batch against the same flight alone; the terminal miss decomposition's identity and a flight that
holds the command exactly; a flight that cannot be controlled (a failure with reason and time, kept
in the batch); pickling.
"""
from __future__ import annotations

import pickle
from dataclasses import replace

import control
import numpy as np
import pytest
from scipy.integrate import solve_ivp

import lvlib.flight as lf
from lvlib.control import params as cp
from lvlib.experiments import flight_study as fs
from lvlib.models.atmosphere import atmosphere
from lvlib.models.rigid6 import MODAL_REFERENCE, propulsion6, rhs6_batch

SC = fs.scenario()
N = lf.PARAM_NAMES.index


@pytest.fixture(scope="module")
def sim():
    return fs.case4_simulator("hinf")


@pytest.fixture(scope="module")
def nominal(sim):
    return sim.fly()


@pytest.fixture(scope="module")
def short_sim(sim):
    """The same compiled step on a 40 s plan (the turn's start, the largest commands)."""
    plan = lf.command_plan(SC, fs.case4_guidance(), sim.plan.dt, t_end=40.0)
    return lf.FlightSimulator(sim.model, plan, sim.controller)


def _params(**changes) -> np.ndarray:
    p = lf.FlightParams.nominal(SC).vector()
    for k, v in changes.items():
        p[N(k)] = v
    return p


def test_modal_data_reproduce_chapter_4_bending(sim):
    """Jacobian of the flown model: omega_i, zeta_i of Chapter 4, and K_i at the reference thrust."""
    model = sim.model
    st = model.state
    t, alt = 60.0, 12_000.0
    x = np.zeros(st.size)
    x[0], x[3] = alt, 400.0
    ezd = st.eta_z_dot
    f0 = rhs6_batch(model, t, x, np.zeros(2))
    h = 1e-7
    for i in range(model.modes.n_modes):
        xe, xv = x.copy(), x.copy()
        xe[st.eta_z.start + i] = h
        xv[ezd.start + i] = h
        d = (rhs6_batch(model, t, xe, np.zeros(2)) - f0)[ezd.start + i] / h
        dv = (rhs6_batch(model, t, xv, np.zeros(2)) - f0)[ezd.start + i] / h
        assert np.sqrt(-d) == pytest.approx(cp.PLANT.omega[i], rel=1e-6)
        assert -dv / (2 * cp.PLANT.omega[i]) == pytest.approx(cp.PLANT.zeta[i], rel=1e-5)
    # pitch-plane deflection delta = -delta_y: the sensed modal rotation's acceleration is K_i delta,
    # K_i proportional to the thrust and equal to Chapter 4's at the reference thrust
    acc = (rhs6_batch(model, t, x, np.array([-1e-6, 0.0])) - f0)[ezd] / 1e-6
    T = float(propulsion6(model, t, atmosphere(alt).pressure)[0])
    np.testing.assert_allclose(model.modes.psi_pitch * acc * MODAL_REFERENCE["thrust"] / T, cp.PLANT.K, rtol=1e-5)
    # and the yaw plane (delta = +delta_z) the same
    acc_y = (rhs6_batch(model, t, x, np.array([0.0, 1e-6])) - f0)[st.eta_y_dot] / 1e-6
    np.testing.assert_allclose(model.modes.psi_yaw * acc_y * MODAL_REFERENCE["thrust"] / T, cp.PLANT.K, rtol=1e-5)


class _StartedFrom(lf.FlightSimulator):
    """The simulator flown from a chosen state (``initial_state`` is the public hook ``fly`` starts from)."""

    x0: np.ndarray | None = None

    def initial_state(self) -> np.ndarray:
        return super().initial_state() if self.x0 is None else self.x0.copy()


@pytest.fixture(scope="module")
def open_loop():
    """The real step on the shortest plan (10.5 s) with a constant first-order controller: ``x_c`` held,
    ``u = x_c``; the tests compare its first second (200 samples).

    ``x_c(0) = 0`` leaves the actuator at rest (the modes are then free: no lateral thrust); ``x_c(0) = u0``
    holds a step command from the second sample on (one sample of computation delay)."""
    dt = 1 / 200
    plan = lf.command_plan(SC, fs.case4_guidance(), dt, t_end=10.5)
    hold = control.ss([[0.0]], [[0.0, 0.0]], [[1.0]], [[0.0, 0.0]])
    return _StartedFrom(fs.case4_model(), plan, lf.flight_controller(hold, dt, plan.t_end),
                        lf.FlightOptions(backend="vm"))


K1 = 201                                        # samples of the first second, t = 0 .. 1 s


def _fly_from(sim, x0):
    sim.x0 = x0
    try:
        return sim.fly()
    finally:
        sim.x0 = None


@pytest.fixture(scope="module")
def mode3_release(open_loop):
    """The third pitch mode released from rest at eta_3 = 1e-3, gimbal at zero, through the real step:
    the flight, the mode's state index, omega and zeta."""
    sim = open_loop
    x0 = sim.initial_state()
    i3 = sim.model.state.eta_z.start + 2
    x0[i3] = 1e-3
    return _fly_from(sim, x0), i3, sim.model.modes.omega[2], sim.model.modes.zeta[2]


def test_flown_bending_mode_matches_solve_ivp(open_loop, mode3_release):
    """The third pitch mode released from rest at eta_3 = 1e-3 with the gimbal at zero, through the real
    step: ``eta'' + 2 zeta omega eta' + omega^2 eta = 0`` integrated by scipy (DOP853, rtol 1e-11).  RK4 at
    omega h = 0.41 adds about 0.7 % to the damping and shifts the frequency by about 2e-4 (FlightOptions):
    after 26 cycles the flown mode is within 2 % of the amplitude (0.8 % measured); the
    other modes stay at zero."""
    sim = open_loop
    st = sim.model.state
    f, i3, w, z = mode3_release
    assert not f.failed
    np.testing.assert_array_equal(f.state[:, sim.layout.actuator], 0.0)        # no command, gimbal at rest
    assert (w, z) == (cp.PLANT.omega[2], cp.PLANT.zeta[2])
    ref = solve_ivp(lambda t, y: [y[1], -2 * z * w * y[1] - w * w * y[0]], (0.0, f.t[K1 - 1]), [1e-3, 0.0],
                    method="DOP853", t_eval=f.t[:K1], rtol=1e-11, atol=1e-16)
    assert np.max(np.abs(f.state[:K1, i3] - ref.y[0])) < 0.02 * 1e-3
    assert np.max(np.abs(f.state[:K1, st.eta_z_dot.start + 2] - ref.y[1])) < 0.02 * 1e-3 * w
    others = [j for j in range(st.eta_z.start, st.eta_y_dot.stop) if j not in (i3, st.eta_z_dot.start + 2)]
    np.testing.assert_array_equal(f.state[:, others], 0.0)


def test_flown_actuator_matches_solve_ivp(open_loop):
    """A held step command of 0.2 deg through the real step (actuator eq. 4.6 below its rate limit):
    ``delta'' = omega_a^2 (delta_c - delta) - 2 zeta_a omega_a delta'`` integrated by scipy from the
    command the flight logged; RK4 at omega_a h = 0.075 agrees to 2e-6 of the step (2e-7 measured)."""
    sim = open_loop
    u0 = np.deg2rad(0.2)
    x0 = sim.initial_state()
    x0[sim.layout.controller_pitch] = u0
    f = _fly_from(sim, x0)
    assert f.t.size > K1                     # open loop the attitude diverges, but seconds later
    dc = f.outputs["delta_cmd_y"][:K1]
    assert dc[0] == 0.0 and np.all(np.abs(dc[1:]) == u0)                        # held from t_1
    p = lf.FlightParams.nominal(SC).vector()
    wa, za, rmax = p[N("act_omega")], p[N("act_zeta")], p[N("rate_max")]
    t = f.t[:K1]

    def rhs(tt, y):
        c = dc[min(int(np.floor(tt / sim.plan.dt + 1e-9)), dc.size - 1)]
        return [y[1], wa * wa * (c - y[0]) - 2 * za * wa * y[1]]

    y, ys = np.zeros(2), [np.zeros(2)]
    for k in range(t.size - 1):                                  # one solve per sample: the command is ZOH
        y = solve_ivp(rhs, (t[k], t[k + 1]), y, method="DOP853", rtol=1e-12, atol=1e-16).y[:, -1]
        ys.append(y)
    ref = np.array(ys)
    a = f.state[:K1, sim.layout.actuator]
    assert np.max(np.abs(wa / (2 * za) * (dc - a[:, 0]))) < rmax                 # below the rate limit
    assert abs(a[-1, 0] - dc[-1]) < 1e-3 * u0                                    # settled on the command
    assert np.max(np.abs(a[:, 0] - ref[:, 0])) < 2e-6 * u0
    assert np.max(np.abs(a[:, 1] - ref[:, 1])) < 2e-6 * u0 * wa
    np.testing.assert_array_equal(a[:, 2:], 0.0)                                  # yaw not commanded


def test_nominal_flight_reaches_t_f_and_meets_the_load_bound(nominal):
    assert not nominal.failed and nominal.t[-1] == pytest.approx(SC.tf)
    assert nominal.verdict.checks["qalpha"][2]
    assert nominal.monitors["qalpha"] == pytest.approx(np.max(nominal.outputs["qalpha"]), rel=1e-12)
    # the vertical phase holds the vertical (theta_cmd = 0): within a tenth of a degree
    pre = nominal.t < SC.t0
    assert np.max(np.abs(nominal.euler[pre, 1:])) < np.deg2rad(0.1)


def test_step_halving_converges(sim, nominal):
    o = sim.options
    half = lf.FlightSimulator(sim.model, sim.plan, sim.controller,
                              lf.FlightOptions(substeps=2 * o.substeps, rigid_steps=2 * o.rigid_steps))
    f2 = half.fly()
    assert np.linalg.norm(f2.r[-1] - nominal.r[-1]) < 0.1                  # m
    assert np.linalg.norm(f2.v[-1] - nominal.v[-1]) < 1e-3                 # m/s
    for k in ("qalpha", "delta_y", "rate_y", "error_settled", "bending_pitch"):
        assert f2.monitors[k] == pytest.approx(nominal.monitors[k], rel=1e-3), k


def test_a_flight_in_a_batch_is_the_flight_alone(short_sim):
    P = np.stack([_params(), _params(cn_alpha_scale=1.2, wind_peak_y=-20.0), _params(thrust_scale=0.97,
                                                                                     delta_max=np.deg2rad(0.2))])
    batch = short_sim.fly_batch(P)
    for i in range(P.shape[0]):
        one = short_sim.fly(P[i])
        np.testing.assert_array_equal(batch.monitors[i], [one.monitors[m] for m in lf.MONITORS])
    sub = short_sim.fly_batch(P[[2, 0]])
    np.testing.assert_array_equal(sub.monitors, batch.monitors[[2, 0]])
    np.testing.assert_array_equal(sub.x_end, batch.x_end[[2, 0]])


def test_uncontrollable_flight_fails_with_reason_and_time_and_is_kept(short_sim):
    P = np.stack([_params(), _params(delta_max=np.deg2rad(0.05))])
    b = short_sim.fly_batch(P)
    assert b.n_flights == 2 and b.fail_code[0] == 0 and b.fail_code[1] in (1, 3)
    assert SC.t0 < b.fail_time[1] < 40.0
    v = b.verdicts[1]
    assert not v.passed and "at t = " in v.failure and np.isnan(b.pos_miss[1]) and np.isfinite(b.pos_miss[0])
    assert lf.FAILURES[b.fail_code[1]] in v.failure


def test_miss_decomposition_adds_up_and_a_perfect_tracker_has_no_tracking_part(sim, nominal):
    md = lf.miss_decomposition(SC, sim.plan, nominal)
    p = md.parts()
    np.testing.assert_allclose(p["total"][0], p["guidance"][0] + p["tracking"][0] + p["model"][0], atol=1e-6)
    np.testing.assert_allclose(p["total"][1], p["guidance"][1] + p["tracking"][1] + p["model"][1], atol=1e-9)
    # a flight whose body axis is exactly the command: the flown-attitude 3-DOF flight is the plan
    st = nominal.state.copy()
    st[:, 7], st[:, 8] = nominal.theta_cmd, nominal.psi_cmd
    perfect = lf.miss_decomposition(SC, sim.plan, replace(nominal, state=st))
    r, v = perfect.parts()["tracking"]
    assert np.linalg.norm(r) < 1e-6 and np.linalg.norm(v) < 1e-8
    # the guidance part is the plan's own terminal error (Chapter 3's flyable guidance meets Table 3.2)
    assert md.norms()["guidance"][0] < 50.0 and md.norms()["guidance"][1] < 1.0


def test_simulator_pickles_small_and_flies_the_same(short_sim):
    blob = pickle.dumps(short_sim)
    assert len(blob) < 5e6
    again = pickle.loads(blob)
    P = _params(cd_scale=1.1)[None, :]
    np.testing.assert_array_equal(again.fly_batch(P).monitors, short_sim.fly_batch(P).monitors)


def test_bad_input_before_the_flight_starts(short_sim):
    with pytest.raises(ValueError, match="cd_scale"):
        short_sim.fly(_params(cd_scale=np.nan))
    with pytest.raises(ValueError, match="fly_batch"):
        short_sim.fly(np.stack([_params(), _params()]))
    other = lf.flight_controller(fs.case4_controller("lqi").source[0], short_sim.plan.dt, 40.0)
    with pytest.raises(ValueError, match="wrong size"):
        short_sim.fly(controller=other)
    with pytest.raises(ValueError, match="log_every"):
        short_sim.fly_batch(_params(), log_every=0)
    nominal = lf.FlightParams.nominal(SC)
    with pytest.raises(ValueError, match=r"sensor station 1000\.0 m lies beyond the vehicle \(length 47 m\)"):
        short_sim.fly(replace(nominal, sensor=lf.Sensor(station=1000.0)))
    with pytest.raises(ValueError, match=r"sensor station 20\.0 m: the bending modes' slopes are those at 35 m"):
        short_sim.fly(replace(nominal, sensor=lf.Sensor(station=20.0)))


def test_virtual_machine_and_compiled_step_agree(sim):
    """Without a compiler the step runs in CasADi's virtual machine: the same flight (first 12 s)."""
    plan = lf.command_plan(SC, fs.case4_guidance(), sim.plan.dt, t_end=12.0)
    vm = lf.FlightSimulator(sim.model, plan, sim.controller, lf.FlightOptions(backend="vm"))
    c = lf.FlightSimulator(sim.model, plan, sim.controller)
    assert vm.backend == "vm" and c.backend == "c"
    a, b = vm.fly(), c.fly()
    np.testing.assert_allclose(a.state[-1], b.state[-1], rtol=1e-9, atol=1e-9)
    for m in lf.MONITORS:
        assert a.monitors[m] == pytest.approx(b.monitors[m], rel=1e-9, abs=1e-12), m


def test_flown_bending_mode_is_the_generic_rk4_step(open_loop, mode3_release):
    """The flight's multirate fold, on a case it shares with the generic step: with the gimbal at rest a
    bending mode is a free oscillator, and the fold's ``substeps`` steps of ``dt / substeps`` per sample are
    then :func:`lvlib.trajectory.rk4_step` on ``eta'' + 2 zeta omega eta' + omega^2 eta = 0`` (agreement to
    rounding, not to RK4's truncation error: a wrong stage would show at 1e-4 of the amplitude)."""
    from lvlib.trajectory import rk4_step

    sim = open_loop
    st = sim.model.state
    f, i3, w, z = mode3_release
    n = sim.options.substeps
    h = sim.plan.dt / n
    y, ys = np.array([1e-3, 0.0]), [np.array([1e-3, 0.0])]
    for _ in range(K1 - 1):
        for _ in range(n):
            y = rk4_step(lambda t, q: np.array([q[1], -2 * z * w * q[1] - w * w * q[0]]), 0.0, y, h)
        ys.append(y)
    ref = np.array(ys)
    np.testing.assert_allclose(f.state[:K1, i3], ref[:, 0], rtol=0, atol=1e-12 * 1e-3)
    np.testing.assert_allclose(f.state[:K1, st.eta_z_dot.start + 2], ref[:, 1], rtol=0, atol=1e-12 * 1e-3 * w)


def test_flight_simulator_assembles_the_same_flight(sim, nominal):
    """``lvlib.flight_simulator`` from the scenario, the guidance and the sampled schedule builds the book's
    case-4 simulator piece by piece: the same flight, sample for sample."""
    import lvlib

    sim2 = lvlib.flight_simulator(SC, fs.case4_guidance(), sim.controller.schedule, dt=sim.plan.dt)
    f = sim2.fly()
    np.testing.assert_array_equal(f.t, nominal.t)
    np.testing.assert_array_equal(f.state, nominal.state)


def _assert_same_flight(a, b):
    """Two flights equal bit for bit: times, states, every output, monitor and the verdict."""
    np.testing.assert_array_equal(a.t, b.t)
    np.testing.assert_array_equal(a.state, b.state)
    assert a.outputs.keys() == b.outputs.keys()
    for k in a.outputs:
        np.testing.assert_array_equal(a.outputs[k], b.outputs[k], err_msg=k)
    assert a.monitors.keys() == b.monitors.keys()
    np.testing.assert_array_equal([a.monitors[m] for m in lf.MONITORS], [b.monitors[m] for m in lf.MONITORS])
    assert (a.verdict.passed, a.verdict.failure) == (b.verdict.passed, b.verdict.failure)
    assert a.verdict.checks.keys() == b.verdict.checks.keys()
    for k in a.verdict.checks:
        np.testing.assert_array_equal(np.array(a.verdict.checks[k], dtype=float),
                                      np.array(b.verdict.checks[k], dtype=float), err_msg=k)


def _assert_batch_holds_the_flight(batch, i, f):
    """Flight ``i`` of a batch with histories at every sample is the flight ``f`` of ``fly``."""
    np.testing.assert_array_equal(batch.t_log, f.t)
    for j, name in enumerate(lf.OUTPUTS):
        np.testing.assert_array_equal(batch.logs[i, j], f.outputs[name], err_msg=name)
    np.testing.assert_array_equal(batch.monitors[i], [f.monitors[m] for m in lf.MONITORS])
    np.testing.assert_array_equal(batch.x_end[i], f.state[-1])


def test_fly_on_buffers_is_the_reference_path_nominal(sim, nominal):
    """``fly`` (the chunk evaluated on preallocated buffers) against the former path (CasADi's Python call
    per chunk, kept as ``_fly_reference``) and against ``fly_batch`` with histories at every sample: the
    whole case-4 flight bit for bit."""
    assert not nominal.failed
    _assert_same_flight(nominal, sim._fly_reference())
    _assert_batch_holds_the_flight(sim.fly_batch(lf.FlightParams.nominal(SC).vector()[None], log_every=1), 0, nominal)


def test_fly_on_buffers_is_the_reference_path_failed_and_decimated(short_sim):
    """A flight that fails (too little deflection: it stops at the end of the chunk where it failed)
    and the nominal one, alone, in a batch of one and in a batch of two (the mapped reference path),
    with histories at every sample and decimated."""
    P = np.stack([_params(delta_max=np.deg2rad(0.05)), _params()])
    fail, ok = short_sim.fly(P[0]), short_sim.fly(P[1])
    assert fail.failed and fail.t.size < short_sim.plan.n_steps + 1 and not ok.failed
    _assert_same_flight(fail, short_sim._fly_reference(P[0]))
    _assert_same_flight(ok, short_sim._fly_reference(P[1]))
    _assert_batch_holds_the_flight(short_sim.fly_batch(P[:1], log_every=1), 0, fail)
    pair = short_sim.fly_batch(P, log_every=7)
    for i in range(2):
        one = short_sim.fly_batch(P[i:i + 1], log_every=7)
        n = one.t_log.size - 1                  # in the pair a failed flight's log goes on past its end
        np.testing.assert_array_equal(one.logs[0, :, :n], pair.logs[i, :, :n])
        np.testing.assert_array_equal(one.t_log[:n], pair.t_log[:n])
        if i == 1:
            np.testing.assert_array_equal(one.logs[0], pair.logs[i])
        np.testing.assert_array_equal(one.monitors[0], pair.monitors[i])
        np.testing.assert_array_equal(one.x_end[0], pair.x_end[i])
        assert one.t_log[-1] == (fail, ok)[i].t[-1]
        np.testing.assert_array_equal(one.t_log[:-1], (fail, ok)[i].t[:-1:7])


def test_fly_on_buffers_is_the_reference_path_remainder_and_early_failure(open_loop):
    """The virtual machine and a plan that is not a whole number of chunks (10.5 s: 100 samples stepped
    one at a time), from rest, diverging open loop, failing at the first sample (a pointing error beyond
    the divergence bound) and already failed at lift-off (its state frozen)."""
    sim = open_loop
    assert sim.plan.n_steps % sim.options.chunk and sim.backend == "vm"
    lay = sim.layout
    x_held = sim.initial_state()
    x_held[lay.controller_pitch] = np.deg2rad(2.0)
    x_tilt = sim.initial_state()
    x_tilt[7] = np.deg2rad(30.0)                                        # theta: 30 deg off the vertical
    x_failed = sim.initial_state()
    x_failed[lay.monitors.start + lf.MONITORS.index("fail_code")] = 1.0
    x_failed[lay.monitors.start + lf.MONITORS.index("fail_time")] = 0.0
    x_failed[7] = np.deg2rad(1.0)
    flights = []
    for x0 in (None, x_held, x_tilt, x_failed):
        sim.x0 = x0
        try:
            a, b = sim.fly(), sim._fly_reference()
        finally:
            sim.x0 = None
        _assert_same_flight(a, b)
        flights.append(a)
    assert not flights[0].failed and flights[0].t.size == sim.plan.n_steps + 1
    assert flights[1].failed and flights[1].t.size < sim.plan.n_steps + 1
    assert flights[2].failed and flights[2].monitors["fail_time"] == 0.0 and flights[2].t.size == sim.options.chunk + 1
    assert flights[3].failed and flights[3].t.size == sim.options.chunk + 1
