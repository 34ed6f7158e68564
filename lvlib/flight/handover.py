"""The ramped hand-over at t_0: a variant of the command, this book's (the dissertation has none).

:func:`ramped_handover` -- the **ramped hand-over**: at ``t_0`` the command leaves the vertical phase's value (0)
for the guidance along a ramp at a stated rate instead of a step (each axis rate-limited until it meets the
guidance, the guidance itself from then on).  The default rate is the book's command-rate bound of Chapter 3
(:data:`lvlib.trajectory.problem.RATE_MAX`, 2 deg/s), the rate the guidance itself may move at: with it the
whole command, hand-over included, moves no faster than the guidance is allowed to.

The analysis of why a flight misses its attitude bound (the error against the reference model's response)
is the book's, in :mod:`lvlib.experiments.tracking`.
"""
from __future__ import annotations

import math
import numbers
from dataclasses import replace

import numpy as np

from lvlib.flight.plan import CommandPlan
from lvlib.trajectory.problem import RATE_MAX

__all__ = ["ramped_handover", "handover_join_times"]


def _rate(rate: object) -> float:
    if isinstance(rate, bool) or not isinstance(rate, numbers.Real):
        raise TypeError(f"rate must be a real number [rad/s], got {type(rate).__name__}")
    r = float(rate)
    if not (math.isfinite(r) and r > 0):
        raise ValueError(f"rate must be finite and > 0 [rad/s], got {rate!r}")
    return r


def _ramp(t: np.ndarray, cmd: np.ndarray, t0: float, rate: float) -> tuple[np.ndarray, float]:
    """Rate-limit ``cmd`` from its value before ``t0`` until it meets ``cmd``; the join time (nan: never)."""
    out = cmd.copy()
    k0 = int(np.searchsorted(t, t0 - 1e-9))
    c = cmd[k0 - 1] if k0 > 0 else 0.0
    for k in range(k0, t.size):
        step = rate * (t[k] - t[k - 1]) if k > 0 else 0.0
        d = cmd[k] - c
        if abs(d) <= step * (1.0 + 1e-9):
            return out, float(t[k])                      # joined: the guidance itself from here on
        c = c + math.copysign(step, d)
        out[k] = c
    return out, float("nan")


def ramped_handover(plan: CommandPlan, rate: float = RATE_MAX) -> CommandPlan:
    """The plan with the hand-over at ``t_0`` ramped at ``rate`` instead of stepped (this book's variant).

    Each axis of the command (``theta_cmd``, ``psi_cmd``) leaves its vertical-phase value at ``t_0``
    and moves towards the guidance at ``rate`` (a rate limiter on the samples) until it meets it; from
    the first sample where the guidance is within one sample's ramp, the command is the guidance
    itself.  Before ``t_0`` and after the join nothing changes; the loop's frame is unchanged.

    Parameters
    ----------
    plan : CommandPlan
        The plan with the stepped hand-over (:func:`lvlib.flight.command_plan`).
    rate : float
        Ramp rate per axis [rad/s], > 0; default the command-rate bound of Chapter 3
        (:data:`lvlib.trajectory.problem.RATE_MAX`, 2 deg/s).

    Returns
    -------
    CommandPlan
        A copy with the ramped command.

    Raises
    ------
    TypeError
        ``plan`` not a CommandPlan, ``rate`` not a number.
    ValueError
        ``rate`` not finite and > 0, or a ramp that does not meet the guidance before the end of the
        plan.
    """
    if not isinstance(plan, CommandPlan):
        raise TypeError(f"plan must be a lvlib.flight.CommandPlan, got {type(plan).__name__}")
    r = _rate(rate)
    t = np.asarray(plan.t, float)
    th, t_th = _ramp(t, np.asarray(plan.theta_cmd, float), plan.t0, r)
    ps, t_ps = _ramp(t, np.asarray(plan.psi_cmd, float), plan.t0, r)
    if not (math.isfinite(t_th) and math.isfinite(t_ps)):
        raise ValueError(f"rate: a ramp at {r!r} rad/s does not meet the guidance before the end of the plan "
                         f"({plan.t_end:g} s)")
    return replace(plan, theta_cmd=th, psi_cmd=ps)


def handover_join_times(plan: CommandPlan, rate: float = RATE_MAX) -> tuple[float, float]:
    """When the ramped hand-over of :func:`ramped_handover` meets the guidance, per axis.

    Parameters
    ----------
    plan : CommandPlan
        The plan with the stepped hand-over.
    rate : float
        Ramp rate per axis [rad/s], > 0.

    Returns
    -------
    tuple of float
        Join times of pitch and yaw [s] (nan: the ramp never meets the guidance).

    Raises
    ------
    TypeError
        ``plan`` not a CommandPlan, ``rate`` not a number.
    ValueError
        ``rate`` not finite and > 0.
    """
    if not isinstance(plan, CommandPlan):
        raise TypeError(f"plan must be a lvlib.flight.CommandPlan, got {type(plan).__name__}")
    r = _rate(rate)
    t = np.asarray(plan.t, float)
    return (_ramp(t, np.asarray(plan.theta_cmd, float), plan.t0, r)[1],
            _ramp(t, np.asarray(plan.psi_cmd, float), plan.t0, r)[1])
