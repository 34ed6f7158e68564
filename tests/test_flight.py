"""The 6-DOF closed-loop flight (lvlib.flight) on the book's case-4 simulator.

References: Chapter 4's bending data (K_i, omega_i, zeta_i of :data:`lvlib.control.params.PLANT`)
against the 6-DOF model's Jacobian and the RK4 step's own modal response; the flight at half the
integration step (convergence); each flight of a batch against the same flight alone; the terminal
miss decomposition's identity and a flight that holds the command exactly; a flight that cannot be
controlled (a failure with reason and time, kept in the batch); pickling.
"""
from __future__ import annotations

import pickle
from dataclasses import replace

import numpy as np
import pytest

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


def test_rk4_step_resolves_the_third_bending_mode(sim):
    """The RK4 amplification of the third mode at the flight's step: frequency and damping kept."""
    h = sim.plan.dt / sim.options.substeps
    w, z = cp.PLANT.omega[2], cp.PLANT.zeta[2]
    lam = complex(-z * w, w * np.sqrt(1 - z * z))
    q = lam * h
    R = 1 + q + q ** 2 / 2 + q ** 3 / 6 + q ** 4 / 24
    lam_h = np.log(R) / h
    assert abs(abs(lam_h) / w - 1) < 1e-3
    assert abs(-lam_h.real / abs(lam_h) / z - 1) < 0.05


def test_rigid_step_resolves_the_actuator(sim):
    """The RK4 amplification of the actuator's poles (the fastest rigid-body input) at the rigid step."""
    h = sim.plan.dt / sim.options.rigid_steps
    p = lf.FlightParams.nominal(SC).vector()
    w, z = p[N("act_omega")], p[N("act_zeta")]
    lam = complex(-z * w, w * np.sqrt(1 - z * z))
    q = lam * h
    R = 1 + q + q ** 2 / 2 + q ** 3 / 6 + q ** 4 / 24
    assert abs(np.log(R) / h / lam - 1) < 1e-4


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
