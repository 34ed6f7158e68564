"""Thrust and mass models (dissertation section 2.4-2.5, eq. 2.18).

Thrust is predetermined (the dissertation's "scheduled thrust"): a vacuum thrust ``T_vac`` times a
throttle schedule, less the back-pressure term, ``T = tau(t) T_vac - A_e p(h)``; the mass flow
follows eq. 2.18 with the throttled vacuum thrust, so the mass is a known function of time.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lvlib.models.atmosphere import G0
from lvlib.models.backend import NUMPY, Backend, check_backend
from lvlib.util.checks import check_real

__all__ = ["ThrottleBucket", "thrust", "mass_flow", "mass"]


@dataclass(frozen=True)
class ThrottleBucket:
    """Piecewise-linear max-Q throttle bucket.

    The throttle is 1 before ``t_down``, ramps linearly to ``level`` over ``ramp`` seconds, stays
    there until ``t_up`` and ramps back to 1 over ``ramp`` seconds.  ``level = 1`` is full thrust
    throughout.

    Attributes
    ----------
    level : float
        Throttle in the bucket, 0 < level <= 1 [-].
    t_down, t_up : float
        Start of the down-ramp and of the up-ramp [s], ``t_down + ramp <= t_up``.
    ramp : float
        Ramp duration [s], > 0.

    Raises
    ------
    TypeError
        A field that is not a real number.
    ValueError
        A non-finite field, ``level`` outside (0, 1], ``t_down < 0``, ``ramp <= 0`` or
        ``t_down + ramp > t_up``.
    """

    level: float = 1.0
    t_down: float = 30.0
    t_up: float = 70.0
    ramp: float = 5.0

    def __post_init__(self):
        check_real(self.level, "ThrottleBucket: level", lo=0.0, hi=1.0, lo_open=True)
        check_real(self.t_down, "ThrottleBucket: t_down", lo=0.0, hi_open=True)
        check_real(self.t_up, "ThrottleBucket: t_up")
        check_real(self.ramp, "ThrottleBucket: ramp", lo=0.0, lo_open=True, hi_open=True)
        if not self.t_down + self.ramp <= self.t_up:
            raise ValueError(f"ThrottleBucket: need t_down + ramp <= t_up, got t_down = {self.t_down!r}, "
                             f"ramp = {self.ramp!r}, t_up = {self.t_up!r}")

    def knots(self) -> tuple[float, float, float, float]:
        """The corners of the schedule, where the throttle's slope jumps [s].

        Returns
        -------
        tuple of 4 float
            ``(t_down, t_down + ramp, t_up, t_up + ramp)``.
        """
        return (self.t_down, self.t_down + self.ramp, self.t_up, self.t_up + self.ramp)


    def throttle(self, t, xp: Backend = NUMPY):
        """Throttle tau(t) [-], any back-end.

        Parameters
        ----------
        t : float, array or casadi.SX
            Time [s].
        xp : Backend
            :data:`~lvlib.models.backend.NUMPY` or :data:`~lvlib.models.backend.CASADI`.

        Returns
        -------
        array or casadi.SX
            Throttle in (0, 1].
        """
        t1, t2, t3, t4 = self.knots()
        d = 1.0 - self.level
        down = 1.0 - d * (t - t1) / self.ramp
        up = self.level + d * (t - t3) / self.ramp
        out = xp.where(t < t1, 1.0, xp.where(t < t2, down, xp.where(t < t3, self.level,
                                                                      xp.where(t < t4, up, 1.0))))
        return out

    def integral(self, t, xp: Backend = NUMPY):
        """Integral of tau from 0 to t (closed form), any back-end.

        Parameters
        ----------
        t : float, array or casadi.SX
            Time [s], >= 0.
        xp : Backend
            :data:`~lvlib.models.backend.NUMPY` or :data:`~lvlib.models.backend.CASADI`.

        Returns
        -------
        array or casadi.SX
            The integral [s].
        """
        t1, t2, t3, t4 = self.knots()
        d = 1.0 - self.level
        r = self.ramp
        i1 = t1
        i2 = i1 + r - d * r / 2.0
        i3 = i2 + self.level * (t3 - t2)
        i4 = i3 + r - d * r / 2.0
        f_down = i1 + (t - t1) - d * (t - t1) ** 2 / (2.0 * r)
        f_up = i3 + self.level * (t - t3) + d * (t - t3) ** 2 / (2.0 * r)
        return xp.where(t < t1, t, xp.where(t < t2, f_down, xp.where(
            t < t3, i2 + self.level * (t - t2), xp.where(t < t4, f_up, i4 + (t - t4)))))


def _check_schedule(schedule) -> None:
    if not isinstance(schedule, ThrottleBucket):
        raise TypeError(f"schedule: expected a ThrottleBucket, got {type(schedule).__name__}")


_INF = float("inf")


def _check_constant(value, name: str, positive: bool) -> None:
    """Check an engine constant (``t_vac``, ``isp``, ``exit_area``, ``m0``) that is a number.

    A float in range passes without a NumPy call (the common case, once per time step of the
    simulators); a CasADi expression (e.g. a symbolic dispersion factor times the nominal value) is
    not checked.
    """
    if isinstance(value, float) and (0.0 < value < _INF if positive else 0.0 <= value < _INF):
        return
    if isinstance(value, np.ndarray):
        if not ((value > 0 if positive else value >= 0) & (value < _INF)).all():
            raise ValueError(f"{name} must be finite and {'> 0' if positive else '>= 0'}, got {value!r}")
    elif type(value).__module__.split(".")[0] != "casadi":
        check_real(value, name, lo=0.0, lo_open=positive, hi_open=True)


def _check_nonnegative(x, name: str, what: str) -> None:
    """NumPy back-end: ``x`` (a number or an array) finite and >= 0, with one reduction for an array.

    NaN fails the comparisons; a float is compared without a NumPy call.
    """
    if isinstance(x, float):
        ok = 0.0 <= x < _INF
    else:
        a = x if isinstance(x, np.ndarray) else np.asarray(x)
        if a.dtype.kind not in "iuf":
            raise TypeError(f"{name} must be a number or an array of numbers, got {type(x).__name__}")
        ok = bool(((a >= 0) & (a < _INF)).all())
    if not ok:
        raise ValueError(f"{name} must be finite and >= 0 ({what}), got {x!r}")


def _check_time(t) -> None:
    _check_nonnegative(t, "t", "time since lift-off [s]")


def _burnout_time(m0: float, t_vac: float, isp: float, schedule: ThrottleBucket) -> float:
    """The time [s] at which the mass of :func:`mass` reaches 0 (the integral of tau is increasing)."""
    from scipy.optimize import brentq

    target = m0 * G0 * isp / t_vac                       # integral of tau that burns m0
    return float(brentq(lambda s: float(schedule.integral(s)) - target, 0.0, target / schedule.level + 1.0))


def thrust(t, p_ambient, t_vac: float, exit_area: float, schedule: ThrottleBucket, xp: Backend = NUMPY):
    """Thrust ``T = tau(t) T_vac - A_e p(h)`` (section 2.5, the exit pressure read as ambient).

    Parameters
    ----------
    t : float, array or casadi.SX
        Time since lift-off [s] (NumPy: finite and >= 0).
    p_ambient : float, array or casadi.SX
        Ambient pressure p(h) [Pa] (NumPy: finite and >= 0).
    t_vac : float
        Vacuum thrust at full throttle [N], finite and > 0 (a CasADi expression is not checked).
    exit_area : float
        Nozzle exit area A_e [m^2], finite and >= 0 (a CasADi expression is not checked).
    schedule : ThrottleBucket
        Throttle schedule tau(t).
    xp : Backend
        :data:`~lvlib.models.backend.NUMPY` or :data:`~lvlib.models.backend.CASADI` (symbolic ``t``
        and ``p_ambient``: not checked, they are expression graphs).

    Returns
    -------
    array or casadi.SX
        Thrust [N].

    Raises
    ------
    TypeError
        If ``schedule`` is not a :class:`ThrottleBucket`, ``xp`` not a back-end, or ``t_vac`` /
        ``exit_area`` neither a number nor a CasADi expression.
    ValueError
        ``t_vac`` not finite and > 0, ``exit_area`` not finite and >= 0; with NumPy, a time that is
        negative or not finite, or an ambient pressure that is negative or not finite.
    """
    _check_schedule(schedule)
    check_backend(xp)
    _check_constant(t_vac, "t_vac", positive=True)
    _check_constant(exit_area, "exit_area", positive=False)
    if xp.name == "numpy":
        _check_time(t)
        _check_nonnegative(p_ambient, "p_ambient", "ambient pressure [Pa]")
    return schedule.throttle(t, xp) * t_vac - exit_area * p_ambient


def mass_flow(t, t_vac: float, isp: float, schedule: ThrottleBucket, xp: Backend = NUMPY):
    """Mass flow ``dm/dt = -tau(t) T_vac / (g0 Isp)`` (eq. 2.18).

    Parameters
    ----------
    t : float, array or casadi.SX
        Time since lift-off [s] (NumPy: finite and >= 0).
    t_vac : float
        Vacuum thrust at full throttle [N], finite and > 0 (a CasADi expression is not checked).
    isp : float
        Vacuum specific impulse [s], finite and > 0 (a CasADi expression is not checked).
    schedule : ThrottleBucket
        Throttle schedule tau(t).
    xp : Backend
        :data:`~lvlib.models.backend.NUMPY` or :data:`~lvlib.models.backend.CASADI` (symbolic ``t``:
        not checked).

    Returns
    -------
    array or casadi.SX
        Mass flow [kg/s] (negative).

    Raises
    ------
    TypeError
        If ``schedule`` is not a :class:`ThrottleBucket`, ``xp`` not a back-end, or ``t_vac`` /
        ``isp`` neither a number nor a CasADi expression.
    ValueError
        ``t_vac`` or ``isp`` not finite and > 0; with NumPy, a time that is negative or not finite.
    """
    _check_schedule(schedule)
    check_backend(xp)
    _check_constant(t_vac, "t_vac", positive=True)
    _check_constant(isp, "isp", positive=True)
    if xp.name == "numpy":
        _check_time(t)
    return -schedule.throttle(t, xp) * t_vac / (G0 * isp)


def mass(t, m0: float, t_vac: float, isp: float, schedule: ThrottleBucket, xp: Backend = NUMPY):
    """Vehicle mass m(t), the closed-form integral of eq. 2.18 from lift-off (t = 0).

    Parameters
    ----------
    t : float, array or casadi.SX
        Time since lift-off [s]; NumPy: finite, >= 0 and before the burn-out time at which the
        mass reaches zero (the model has no empty stage).
    m0 : float
        Lift-off mass [kg], finite and > 0 (a CasADi expression is not checked).
    t_vac : float
        Vacuum thrust at full throttle [N], finite and > 0 (a CasADi expression is not checked).
    isp : float
        Vacuum specific impulse [s], finite and > 0 (a CasADi expression is not checked).
    schedule : ThrottleBucket
        Throttle schedule tau(t).
    xp : Backend
        :data:`~lvlib.models.backend.NUMPY` or :data:`~lvlib.models.backend.CASADI` (symbolic ``t``:
        not checked).

    Returns
    -------
    array or casadi.SX
        Mass [kg] (NumPy: > 0).

    Raises
    ------
    TypeError
        If ``schedule`` is not a :class:`ThrottleBucket`, ``xp`` not a back-end, or ``m0`` /
        ``t_vac`` / ``isp`` neither a number nor a CasADi expression.
    ValueError
        ``m0``, ``t_vac`` or ``isp`` not finite and > 0; with NumPy, a time that is negative, not
        finite, or at or after the time at which the mass reaches zero (named in the message).
    """
    _check_schedule(schedule)
    check_backend(xp)
    _check_constant(m0, "m0", positive=True)
    _check_constant(t_vac, "t_vac", positive=True)
    _check_constant(isp, "isp", positive=True)
    numeric = xp.name == "numpy"
    if numeric:
        _check_time(t)
    m = m0 - t_vac / (G0 * isp) * schedule.integral(t, xp)
    if numeric and not (m > 0 if isinstance(m, float) else (m > 0).all()):
        try:
            end = f"{_burnout_time(float(m0), float(t_vac), float(isp), schedule):.6g}"
        except (TypeError, ValueError):      # array-valued constants: no single burn-out time
            end = "t_burnout"
        raise ValueError(f"t must be in [0, {end}) s: the mass of the model reaches 0 then, "
                         f"got t up to {float(np.max(t))!r}")
    return m
