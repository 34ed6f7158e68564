"""The shaped command (lvlib.flight.shaping) and the criteria of the revisited flights (experiments.shaped_flight).

References: closed forms (a first-order step response settles to 2 % at tau ln 50; the inverse of a
second-order model on a sine), an independent simulation of M (python-control, started at the guidance's
attitude and rate), and the flown guidance's own values at t_0.
"""
from __future__ import annotations

import math

import control
import numpy as np
import pytest

from lvlib.experiments import flight_study as fs
from lvlib.experiments import shaped_flight as sf
from lvlib.flight.shaping import inverse_reference_model, reference_model_parameters, settling_time
from lvlib.models.rigid6 import body_frame6
from lvlib.trajectory.smooth import VERTICAL_END


def test_reference_model_parameters_and_settling_time_against_closed_forms():
    M = control.tf([4.0], [1.0, 3.6, 4.0])
    assert reference_model_parameters(M) == pytest.approx((2.0, 0.9))
    with pytest.raises(ValueError, match="M"):
        reference_model_parameters(control.tf([1.0, 1.0], [1.0, 3.6, 4.0]))
    # first order: |1 - y| = exp(-t / tau) leaves the 2 % band at tau ln 50
    assert settling_time(control.tf([1.0], [2.0, 1.0]), dt=1e-4) == pytest.approx(2.0 * math.log(50.0), abs=2e-4)
    # second order: against scipy's step response of the same model
    from scipy import signal
    t = np.arange(0.0, 20.0, 1e-4)
    _, y = signal.step(([4.0], [1.0, 3.6, 4.0]), T=t)
    last = np.nonzero(np.abs(y - 1.0) > 0.02)[0][-1]
    assert settling_time(M) == pytest.approx(t[last + 1], abs=2e-4)


def test_inverse_reference_model_makes_M_follow_a_sine():
    w, zeta = 2.0, 0.9
    M = control.ss(control.tf([w**2], [1.0, 2 * zeta * w, w**2]))
    t = np.linspace(0.0, 20.0, 20001)
    g, g1, g2 = np.sin(t), np.cos(t), -np.sin(t)
    r = inverse_reference_model(g, g1, g2, w, zeta)
    x0 = np.linalg.solve(np.vstack([M.C, M.C @ M.A]), [g[0], g1[0]])     # M started at (g, g')(0)
    y = np.squeeze(control.forced_response(M, t, r, X0=x0).outputs)
    assert np.max(np.abs(y - g)) < 1e-6


@pytest.fixture(scope="module")
def plan4():
    return sf.plan(4, "flown", "shaped")


def _components(plan, theta, psi):
    C = body_frame6(np.zeros_like(plan.theta_frame), plan.theta_frame, plan.psi_frame)
    xf, yf, zf = (np.stack([np.asarray(C[i][j], float) * np.ones_like(plan.theta_frame) for j in range(3)], axis=1)
                  for i in range(3))
    xa = np.stack([np.cos(theta) * np.cos(psi), np.cos(theta) * np.sin(psi), -np.sin(theta)], axis=1)
    n = np.cross(xf, xa)
    s = np.linalg.norm(n, axis=1)
    n = n * np.where(s > 1e-12, np.arctan2(s, np.sum(xf * xa, axis=1)) / np.maximum(s, 1e-300), 1.0)[:, None]
    return np.stack([np.sum(n * yf, axis=1), np.sum(n * zf, axis=1)])


def test_M_of_the_shaped_command_is_the_guidance(plan4):
    """An independent simulation of M, started at the guidance's attitude and rate at t_0, on the command the
    loop is given (relative to its frame, as the simulator measures it): its output is the guidance."""
    turn = plan4.t >= plan4.t0 - 1e-12
    t = plan4.t[turn] - plan4.t0
    r = _components(plan4, plan4.theta_cmd, plan4.psi_cmd)[:, turn]
    g = _components(plan4, plan4.theta_guid, plan4.psi_guid)[:, turn]
    M = control.ss(fs.reference_model())
    for j in range(2):
        g1 = np.gradient(g[j], t, edge_order=2)
        x0 = np.linalg.solve(np.vstack([M.C, M.C @ M.A]), [g[j, 0], g1[0]])
        y = np.squeeze(control.forced_response(M, t, r[j], X0=x0).outputs)
        assert np.degrees(np.max(np.abs(y - g[j]))) < 2e-3
    # and the command differs from the guidance: it leads it (the shaping does something)
    assert np.degrees(np.max(np.abs(plan4.theta_cmd - plan4.theta_guid))) > 0.5


def test_handover_is_continuous_in_attitude_and_rate(plan4):
    g = plan4.guidance
    t0 = plan4.t0
    np.testing.assert_allclose([*g(t0), *g.derivatives(t0, 1)], VERTICAL_END, atol=1e-12)
    k0 = int(np.argmax(plan4.t >= t0 - 1e-12))
    # the guidance the flight is judged against does not step at t_0 (the vertical phase's 0 before it)
    assert max(abs(plan4.theta_guid[k0] - plan4.theta_guid[k0 - 1]), abs(plan4.psi_guid[k0] - plan4.psi_guid[k0 - 1])) \
        < np.radians(0.01)


def test_settling_window_follows_from_M():
    cr = sf.criteria()
    assert cr.settle_after_turn == settling_time(fs.reference_model())
    w, zeta = reference_model_parameters(fs.reference_model())
    # the classical estimate 4 / (zeta w) of a 2 % settling time brackets it within 25 %
    assert 0.75 < cr.settle_after_turn / (4.0 / (zeta * w)) < 1.25
