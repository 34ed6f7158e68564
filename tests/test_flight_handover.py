"""The ramped hand-over (lvlib.flight.handover) and the book's tracking analysis (lvlib.experiments.tracking),
without compiling a step.

References: the ramped hand-over against join times worked by hand for a constant and a ramping
guidance; the reference-model response against the closed-form step response of
``omega^2 / (s^2 + 2 zeta omega s + omega^2)`` and its steady ramp lag ``2 zeta / omega``.
"""
from __future__ import annotations

from dataclasses import replace

import control
import numpy as np
import pytest

import lvlib.flight as lf
from lvlib.experiments.tracking import reference_tracking
from lvlib.experiments.vmc_study import flyable_guidance
from lvlib.models.scenario import default_scenario

SC = default_scenario(4)
DEG = np.pi / 180
RATE = 2 * DEG


@pytest.fixture(scope="module")
def plan():
    return lf.command_plan(SC, flyable_guidance(4), 0.01, t_end=30.0)


def test_ramp_joins_where_worked_by_hand(plan):
    t, t0 = plan.t, plan.t0
    tau = np.where(t >= t0 - 1e-12, t - t0, 0.0)
    theta = np.where(t >= t0 - 1e-12, 5 * DEG, 0.0)                   # a constant 5 deg: join at t0 + 2.5 s
    psi = np.where(t >= t0 - 1e-12, (4 - tau) * DEG, 0.0)              # 4 deg falling at 1 deg/s: 2 tau = 4 - tau
    p = lf.ramped_handover(replace(plan, theta_cmd=theta, psi_cmd=psi), RATE)
    j_th, j_ps = lf.handover_join_times(replace(plan, theta_cmd=theta, psi_cmd=psi), RATE)
    assert j_th == pytest.approx(t0 + 2.5, abs=plan.dt)
    assert j_ps == pytest.approx(t0 + 4 / 3, abs=plan.dt)
    for c, g, j in ((p.theta_cmd, theta, j_th), (p.psi_cmd, psi, j_ps)):
        assert np.all(np.abs(np.diff(c)) <= RATE * plan.dt * (1 + 1e-9))     # the ramp never beats the rate
        assert np.array_equal(c[t < t0 - 1e-9], g[t < t0 - 1e-9])            # vertical phase untouched
        assert np.array_equal(c[t >= j - 1e-9], g[t >= j - 1e-9])            # the guidance itself after the join
    assert np.array_equal(p.theta_frame, plan.theta_frame)


def test_ramp_on_the_flyable_guidance_removes_the_step(plan):
    p = lf.ramped_handover(plan)
    k0 = int(np.searchsorted(plan.t, plan.t0 - 1e-9))
    assert abs(plan.theta_cmd[k0] - plan.theta_cmd[k0 - 1]) > 4 * DEG        # the step of the book's plan
    for c in (p.theta_cmd, p.psi_cmd):
        assert np.max(np.abs(np.diff(c))) <= RATE * plan.dt * (1 + 1e-6)
    assert np.all(np.isfinite(lf.handover_join_times(plan)))


def _flight(t, ref_pitch, meas_pitch):
    m = t.size
    out = {k: np.zeros(m) for k in lf.OUTPUTS}
    out["t"], out["ref_pitch"], out["meas_pitch"] = t, ref_pitch, meas_pitch
    mon = {k: 0.0 for k in lf.MONITORS}
    v = lf.verdict(mon, 0.1, 0.3)
    return lf.Flight6("K", t, np.zeros((m, 40)), out, mon, v, lf.FlightParams.nominal(SC).vector(), np.zeros(m),
                      np.zeros(m), 0.0, "c", 2)


def test_reference_response_is_the_closed_form_step_and_ramp_lag():
    zeta, w = 0.9, 2.0
    M = control.tf([w * w], [1.0, 2 * zeta * w, w * w])
    t = np.arange(0, 20.0 + 1e-9, 0.005)
    step = (t >= 1.0).astype(float)
    tb = reference_tracking(M, _flight(t, step, np.zeros_like(t)), 1.0)
    s = np.clip(t - 1.0, 0, None)
    wd = w * np.sqrt(1 - zeta ** 2)
    exact = np.where(t >= 1.0, 1 - np.exp(-zeta * w * s) * (np.cos(wd * s) + zeta / np.sqrt(1 - zeta ** 2)
                                                              * np.sin(wd * s)), 0.0)
    assert np.max(np.abs(tb.m[0] - exact)) < 5e-3                  # Tustin at 5 ms and the step's half sample
    assert np.allclose(tb.error_command, tb.lag + tb.error_reference, atol=1e-15)
    ramp = 0.5 * s
    tr = reference_tracking(M, _flight(t, ramp, ramp), 1.0)
    assert tr.lag[0, -1] == pytest.approx(0.5 * 2 * zeta / w, rel=1e-3)   # steady lag of a ramp
    assert np.max(np.abs(tr.error_command)) < 1e-15                      # y = r: no error against the command
    sm = tr.summary()
    assert sm["lag"][0] == pytest.approx(np.max(np.abs(tr.lag)), rel=1e-12)
    assert sm["at_worst"][0] == pytest.approx(sm["at_worst"][1] + sm["at_worst"][2])
