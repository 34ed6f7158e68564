"""This book's analysis of a flight's pointing error: the reference model's designed lag and the tracking error.

:func:`reference_tracking` sets the flight's controller inputs against the **model-reference response** of
the 2-DOF H-infinity design: the design of Fig. 4.15 minimizes the weighted ``y - M r`` (``M(s)`` of section
4.3.3), so it promises to follow ``M r``, not ``r``.  The error against the command splits exactly as
``r - y = (r - M r) + (M r - y)``: the lag the reference model is designed to have, and the tracking error of
the controller against what it was designed to follow.  The dissertation has no such analysis; Chapter 4d
uses it to explain the attitude criterion's verdict.
"""
from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import control
import numpy as np

from lvlib.flight.result import Flight6

__all__ = ["TrackingBreakdown", "reference_tracking"]


@dataclass(frozen=True)
class TrackingBreakdown:
    """A flight's pointing error against the command and against the reference model's response.

    Per channel (index 0 pitch, 1 yaw), at every controller sample: ``r`` the controller's command
    input, ``y`` the rigid attitude it measures (the sensed attitude less the modal rotation and the
    bias), both relative to the loop's frame [rad]; ``m`` the response of the reference model to
    ``r`` (Tustin at the sample period, at rest at lift-off).  ``r - y = (r - m) + (m - y)`` exactly.

    Attributes
    ----------
    t : numpy.ndarray
        Sample times [s], shape (n,).
    r, y, m : numpy.ndarray
        Shape (2, n) [rad].
    t_from : float
        Start of the window the summaries take (the criteria's ``t_0 + settle``) [s].

    Raises
    ------
    ValueError
        Arrays whose shapes differ from ``(2, len(t))``.
    """

    t: np.ndarray
    r: np.ndarray
    y: np.ndarray
    m: np.ndarray
    t_from: float

    def __post_init__(self) -> None:
        n = np.shape(self.t)[0] if np.ndim(self.t) == 1 else -1
        for f in ("r", "y", "m"):
            if np.shape(getattr(self, f)) != (2, n):
                raise ValueError(f"TrackingBreakdown: {f} must have shape (2, {n}), got {np.shape(getattr(self, f))}")

    @property
    def error_command(self) -> np.ndarray:
        """``r - y`` [rad], shape (2, n)."""
        return self.r - self.y

    @property
    def error_reference(self) -> np.ndarray:
        """``m - y``: the tracking error against the reference model's response [rad], shape (2, n)."""
        return self.m - self.y

    @property
    def lag(self) -> np.ndarray:
        """``r - m``: the lag the reference model is designed to have [rad], shape (2, n)."""
        return self.r - self.m

    def summary(self) -> dict:
        """Largest values in the window from ``t_from`` (either channel), with their times.

        Returns
        -------
        dict
            ``error_command``, ``error_reference``, ``lag``: ``(value [rad], time [s], channel)``
            of each one's largest magnitude; ``at_worst``: ``(error_command, lag, error_reference)``
            [rad] at the time and channel of the largest ``error_command``.
        """
        w = self.t >= self.t_from - 1e-9
        out = {}
        for name in ("error_command", "error_reference", "lag"):
            a = np.abs(getattr(self, name))[:, w]
            c, k = np.unravel_index(int(np.argmax(a)), a.shape)
            out[name] = (float(a[c, k]), float(self.t[w][k]), ("pitch", "yaw")[c])
        a = np.abs(self.error_command)[:, w]
        c, k = np.unravel_index(int(np.argmax(a)), a.shape)
        j = int(np.nonzero(w)[0][k])
        out["at_worst"] = (float(self.error_command[c, j]), float(self.lag[c, j]), float(self.error_reference[c, j]))
        return out


def reference_tracking(M: control.LTI, flight: Flight6, t_from: float) -> TrackingBreakdown:
    """Split a flight's pointing error into the reference model's designed lag and the tracking error.

    Parameters
    ----------
    M : control.LTI
        The reference model of the 2-DOF design (continuous, one input, one output; section 4.3.3's
        ``M(s) = omega_m^2 / (s^2 + 2 zeta_m omega_m s + omega_m^2)``).
    flight : Flight6
        A flight (its controller inputs ``ref_*``, ``meas_*`` and the modal rotations ``bending_*``).
    t_from : float
        Start of the summaries' window [s] (e.g. ``t_0 + Criteria.settle_after_turn``).

    Returns
    -------
    TrackingBreakdown
        ``r``, ``y`` and ``M r`` per channel.

    Raises
    ------
    TypeError
        ``M`` not a python-control LTI system, a discrete-time ``M``, ``flight`` not a Flight6.
    ValueError
        ``M`` not one input and one output, or ``t_from`` not finite.
    """
    if not isinstance(M, control.LTI):
        raise TypeError(f"M must be a python-control LTI system, got {type(M).__name__}")
    if M.ninputs != 1 or M.noutputs != 1:
        raise ValueError(f"M: the reference model must have one input and one output, got {M.ninputs} and "
                         f"{M.noutputs}")
    if M.isdtime(strict=True):
        raise TypeError("M: give the continuous reference model (it is discretized at the flight's sample period)")
    if not isinstance(flight, Flight6):
        raise TypeError(f"flight must be a lvlib.flight.Flight6, got {type(flight).__name__}")
    if isinstance(t_from, bool) or not isinstance(t_from, numbers.Real) or not math.isfinite(float(t_from)):
        raise ValueError(f"t_from must be a finite time [s], got {t_from!r}")
    t = np.asarray(flight.t, float)
    o = flight.outputs
    bias = flight.params[-2:]
    r = np.stack([o["ref_pitch"], o["ref_yaw"]])
    y = np.stack([o["meas_pitch"] - o["bending_pitch"] - bias[0], o["meas_yaw"] - o["bending_yaw"] - bias[1]])
    dt = float(t[1] - t[0]) if t.size > 1 else 1.0
    Md = control.c2d(control.ss(M), dt, "tustin")
    m = np.stack([np.asarray(control.forced_response(Md, T=np.arange(t.size) * dt, U=r[i]).outputs, float).ravel()
                  for i in range(2)])
    return TrackingBreakdown(t=t, r=r, y=y, m=m, t_from=float(t_from))
