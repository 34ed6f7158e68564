"""Equations of motion: the 3-DOF translational model (eq. 3.18), its guidance inversion
(eq. 3.22-3.23) and the aerodynamic load Q alpha_T of every trajectory method.  The 6-DOF model
(eq. 2.1-2.22) is :mod:`lvlib.models.rigid6`.

Sign convention (see :mod:`lvlib.models.frames`): the thrust acts along the body axis
``e = [cos(theta) cos(psi), cos(theta) sin(psi), -sin(theta)]``, so eq. 3.18 reads

    X'' = f_x cos(theta) cos(psi) / m - g,   Y'' = f_x cos(theta) sin(psi) / m,
    Z'' = -f_x sin(theta) / m,

with f_x = T - D.  The printed ``+f_x sin(theta)`` of eq. 3.18 contradicts eq. 3.22 and the DCM of
eq. 2.3; we follow the latter two (a down-range turn has theta < 0).

One implementation serves both back-ends (:mod:`lvlib.models.backend`): :func:`forces3` is the force
model of eq. 3.18 behind :func:`rhs3` (NumPy, range-checked), :func:`rhs3_symbolic` (CasADi) and
:func:`evaluate3` (every flight quantity along a trajectory); :func:`attitude_from_acceleration` is
the guidance inversion used by VMC, PSM and :func:`guidance_from_acceleration`;
:func:`qalpha_squared_symbolic` is the smooth load expression in every optimizer's epigraph.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Literal, NamedTuple

import numpy as np
from scipy.integrate import solve_ivp

from lvlib.models.aerodynamics import aero_angles
from lvlib.models.atmosphere import atmosphere, density_sound_speed, temperature_pressure
from lvlib.models.backend import CASADI, NUMPY, Backend, check_backend
from lvlib.models.frames import body_axis
from lvlib.models.propulsion import mass, thrust
from lvlib.models.scenario import Scenario, check_scenario
from lvlib.util.checks import check_real

__all__ = ["FlightState3", "Forces3", "forces3", "body_air_velocity", "evaluate3", "rhs3", "rhs3_symbolic",
           "rhs3_function", "initial_state",
           "Attitude", "attitude_from_acceleration", "guidance_from_acceleration", "qalpha_squared_symbolic"]

InversionForm = Literal["asin", "direction"]

#: how far past the final time t_f [s] :func:`rhs3` accepts ``t`` (the round-off of an integrator's last
#: step; scipy's solve_ivp evaluates within its span)
T_TOLERANCE = 1e-6
_INF = float("inf")


@dataclass(frozen=True)
class FlightState3:
    """Flight quantities along a 3-DOF trajectory (all arrays over time, ``n`` samples).

    Attributes
    ----------
    t : numpy.ndarray, shape (n,)
        Time [s].
    r, v : numpy.ndarray, shape (n, 3)
        Inertial position [m] and velocity [m/s] (X up, Y cross-range, Z down-range).
    theta, psi : numpy.ndarray, shape (n,)
        Pitch and yaw commands [rad].
    mass : numpy.ndarray, shape (n,)
        Vehicle mass [kg] (eq. 2.18 integrated).
    thrust, drag, f_x : numpy.ndarray, shape (n,)
        Thrust, drag and axial force f_x = T - D [N].
    q : numpy.ndarray, shape (n,)
        Dynamic pressure [Pa] (eq. 2.13).
    mach : numpy.ndarray, shape (n,)
        Mach number [-] (eq. 2.12).
    alpha, beta, alpha_t : numpy.ndarray, shape (n,)
        Angle of attack, sideslip and total angle of attack [rad] (eq. 2.10-2.11).
    qalpha : numpy.ndarray, shape (n,)
        Aerodynamic load Q alpha_T [Pa rad] (eq. 3.32).
    accel : numpy.ndarray, shape (n, 3)
        Acceleration r'' [m/s^2], the right-hand side of eq. 3.18.
    """

    t: np.ndarray
    r: np.ndarray
    v: np.ndarray
    theta: np.ndarray
    psi: np.ndarray
    mass: np.ndarray
    thrust: np.ndarray
    drag: np.ndarray
    f_x: np.ndarray
    q: np.ndarray
    mach: np.ndarray
    alpha: np.ndarray
    beta: np.ndarray
    alpha_t: np.ndarray
    qalpha: np.ndarray
    accel: np.ndarray


@dataclass(frozen=True)
class Forces3:
    """The force model of eq. 3.18 at one or many states, on either back-end (:func:`forces3`).

    Attributes
    ----------
    q : array or casadi.SX
        Dynamic pressure [Pa] (eq. 2.13).
    mach : array or casadi.SX
        Mach number [-] (eq. 2.12).
    drag, thrust, f_x : array or casadi.SX
        Drag, thrust and axial force f_x = T - D [N] (eq. 2.14, section 2.5).
    mass : array or casadi.SX
        Mass [kg] (eq. 2.18).
    accel : tuple of 3
        Acceleration (X'', Y'', Z'') [m/s^2] of eq. 3.18.
    v_rel : tuple of 3
        Air-relative velocity in the inertial frame [m/s] (eq. 2.8).
    v_body : tuple of 3
        Air-relative velocity in body axes (u, v, w) [m/s] (eq. 2.9, roll angle 0).
    """

    q: Any
    mach: Any
    drag: Any
    thrust: Any
    f_x: Any
    mass: Any
    accel: tuple
    v_rel: tuple
    v_body: tuple


def body_air_velocity(theta, psi, v_rel, xp: Backend = NUMPY) -> tuple:
    """Body-axis components of the air-relative velocity (eq. 2.9 with roll angle phi = 0).

    Parameters
    ----------
    theta, psi : float, array or casadi.SX
        Pitch and yaw angles [rad].
    v_rel : tuple of 3
        Air-relative velocity in the inertial frame (eq. 2.8) [m/s].
    xp : Backend
        :data:`~lvlib.models.backend.NUMPY` or :data:`~lvlib.models.backend.CASADI`.

    Returns
    -------
    tuple of 3
        ``(u, v, w)`` [m/s]: the rows of C_b/I (eq. 2.3) applied to ``v_rel``.
    """
    if len(v_rel) != 3:
        raise ValueError(f"v_rel: expected 3 components, got {len(v_rel)}")
    return _rotate_to_body(body_axis(theta, psi, xp), theta, psi, v_rel, xp)


def _rotate_to_body(e, theta, psi, v_rel, xp):
    """Rows of C_b/I (phi = 0) applied to ``v_rel``, the first row ``e`` already computed."""
    ux, uy, uz = v_rel
    ex, ey, ez = e
    ub = ex * ux + ey * uy + ez * uz
    vb = -xp.sin(psi) * ux + xp.cos(psi) * uy
    wb = xp.sin(theta) * xp.cos(psi) * ux + xp.sin(theta) * xp.sin(psi) * uy + xp.cos(theta) * uz
    return ub, vb, wb


def forces3(sc: Scenario, t, h, v, theta, psi, xp: Backend = NUMPY, extrapolate: bool = False,
            wind=None) -> Forces3:
    """The 3-DOF force model of eq. 3.18 (no range checks; any back-end).

    Parameters
    ----------
    sc : Scenario
        Vehicle, mission and wind.
    t : float, array or casadi.SX
        Time [s] (thrust and mass are functions of time).
    h : float, array or casadi.SX
        Altitude X [m].
    v : tuple of 3
        Inertial velocity (X', Y', Z') [m/s].
    theta, psi : float, array or casadi.SX
        Pitch and yaw commands [rad].
    xp : Backend
        :data:`~lvlib.models.backend.NUMPY` (the tabulated drag coefficient, which raises outside its
        Mach range unless ``extrapolate``) or :data:`~lvlib.models.backend.CASADI` (its symbolic
        piecewise-cubic form).
    extrapolate : bool
        NumPy only: read the drag table at the Mach number clipped to the table instead of raising.
    wind : object with ``components(h, xp)``, optional
        Replaces ``sc.wind`` (default): e.g. a jet whose peaks are symbolic parameters, so that one
        compiled problem serves every wind case (:mod:`lvlib.trajectory.reference`).

    Returns
    -------
    Forces3
        Dynamic pressure, Mach number, forces, mass, the acceleration of eq. 3.18 and the
        air-relative velocity (inertial and body axes).
    """
    check_scenario(sc)
    check_backend(xp)
    if len(v) != 3:
        raise ValueError(f"v: expected the 3 velocity components, got {len(v)}")
    if wind is not None and not callable(getattr(wind, "components", None)):
        raise TypeError(f"wind: expected an object with a components(h, xp) method, got {type(wind).__name__}")
    veh, mis = sc.vehicle, sc.mission
    T_atm, p = temperature_pressure(h, xp)
    rho, a = density_sound_speed(T_atm, p, xp)
    wx, wy, wz = (sc.wind if wind is None else wind).components(h, xp)
    vx, vy, vz = v
    ux, uy, uz = vx - wx, vy - wy, vz - wz                    # eq. 2.8
    V2 = ux * ux + uy * uy + uz * uz
    Vrel = xp.sqrt(V2 + 1e-12)
    q = 0.5 * rho * V2                                        # eq. 2.13
    M = Vrel / a                                              # eq. 2.12
    aero = veh.aero
    if xp.name == "numpy":
        cd = aero.drag_coefficient(np.clip(M, 0.0, aero.mach_max) if extrapolate else M)
    else:
        cd = aero.symbolic(M, "cd")
    drag = q * veh.s_ref * cd                                 # eq. 2.14
    T = thrust(t, p, veh.t_vac, veh.exit_area, veh.throttle, xp)
    m = mass(t, veh.m0, veh.t_vac, veh.isp, veh.throttle, xp)
    fx = T - drag
    ex, ey, ez = body_axis(theta, psi, xp)
    ax = fx * ex / m - mis.g                                  # eq. 3.18 (sign of Z row: see module doc)
    ay = fx * ey / m
    az = fx * ez / m
    # one body axis for the thrust direction and the body-axis air velocity (one expression graph)
    return Forces3(q=q, mach=M, drag=drag, thrust=T, f_x=fx, mass=m, accel=(ax, ay, az), v_rel=(ux, uy, uz),
                   v_body=_rotate_to_body((ex, ey, ez), theta, psi, (ux, uy, uz), xp))


def rhs3(sc: Scenario, t: float, x, theta: float, psi: float) -> np.ndarray:
    """Right-hand side of eq. 3.18 (NumPy, range-checked).

    Parameters
    ----------
    sc : Scenario
        Vehicle, mission and wind.
    t : float
        Time since lift-off [s], within the flight ``[0, t_f]`` (``t_f + T_TOLERANCE`` accepted).
    x : array_like, shape (6,)
        State ``[X, Y, Z, X', Y', Z']`` [m, m/s].
    theta, psi : float
        Pitch and yaw commands [rad], finite.

    Returns
    -------
    numpy.ndarray, shape (6,)
        ``[X', Y', Z', X'', Y'', Z'']``.

    Raises
    ------
    TypeError
        If ``sc`` is not a Scenario or ``t``, ``theta``, ``psi`` is not a real number.
    ValueError
        If ``t`` is outside the flight ``[0, t_f]``, ``theta`` or ``psi`` is not finite, ``x`` does not
        have 6 components, the altitude leaves [0, 86] km or the Mach number leaves the aerodynamic
        table.
    """
    check_scenario(sc)
    # floats in range pass without a NumPy call (rhs3 runs at every stage of an integrator)
    if not (isinstance(t, float) and 0.0 <= t <= sc.tf + T_TOLERANCE):
        if not 0.0 <= check_real(t, "t") <= sc.tf + T_TOLERANCE:
            raise ValueError(f"t must be in the flight [0, t_f] = [0, {sc.tf:g}] s, got {t!r}")
    for name, a in (("theta", theta), ("psi", psi)):
        if not (isinstance(a, float) and -_INF < a < _INF):
            check_real(a, name)
    x = np.asarray(x, float)
    if x.shape != (6,):
        raise ValueError(f"x: the state [X, Y, Z, X', Y', Z'] has 6 components, got shape {x.shape}")
    atmosphere(x[0])  # validates the altitude
    f = forces3(sc, t, x[0], (x[3], x[4], x[5]), theta, psi)
    return np.array([x[3], x[4], x[5], *f.accel], dtype=float)


@lru_cache(maxsize=128)
def _vertical_flight(sc: Scenario) -> np.ndarray:
    sol = solve_ivp(lambda t, x: rhs3(sc, t, x, 0.0, 0.0), (0.0, sc.t0), np.zeros(6), method="DOP853",
                    rtol=1e-11, atol=1e-9)
    if not sol.success:  # pragma: no cover
        raise RuntimeError(f"vertical flight integration failed: {sol.message}")
    out = sol.y[:, -1].copy()
    out.setflags(write=False)
    return out


def initial_state(sc: Scenario) -> tuple[np.ndarray, np.ndarray]:
    """Position and velocity at t_0, after the vertical flight from rest (theta = psi = 0, eq. 3.18).

    Parameters
    ----------
    sc : Scenario
        Vehicle, mission (t_0 = ``mission.t_vertical``) and wind.

    Returns
    -------
    r0 : numpy.ndarray, shape (3,)
        Position [m].
    v0 : numpy.ndarray, shape (3,)
        Velocity [m/s].

    Notes
    -----
    Integrated once per scenario (DOP853, rtol 1e-11) and cached; the arrays returned are copies.
    """
    x = _vertical_flight(check_scenario(sc))
    return x[:3].copy(), x[3:].copy()


def rhs3_symbolic(sc: Scenario, t, x, theta, psi, wind=None):
    """The right-hand side of eq. 3.18 as a CasADi expression (no range checks).

    Parameters
    ----------
    sc : Scenario
        Vehicle, mission and wind.
    t : casadi.SX or float
        Time [s].
    x : casadi.SX, shape (6, 1)
        State ``[X, Y, Z, X', Y', Z']`` [m, m/s].
    theta, psi : casadi.SX or float
        Pitch and yaw commands [rad].
    wind : object with ``components(h, xp)``, optional
        Replaces ``sc.wind`` (see :func:`forces3`).

    Returns
    -------
    xdot : casadi.SX, shape (6, 1)
        ``[X', Y', Z', X'', Y'', Z'']``.
    forces : Forces3
        The force model's quantities (for the load, :func:`qalpha_squared_symbolic`).
    """
    import casadi as ca

    if x.shape[0] != 6:
        raise ValueError(f"x: the state [X, Y, Z, X', Y', Z'] has 6 components, got shape {x.shape}")
    f = forces3(sc, t, x[0], (x[3], x[4], x[5]), theta, psi, CASADI, wind=wind)
    return ca.vertcat(x[3], x[4], x[5], *f.accel), f


@lru_cache(maxsize=64)
def _rhs3_function(sc: Scenario):
    import casadi as ca

    t, x, th, ps = ca.SX.sym("t"), ca.SX.sym("x", 6), ca.SX.sym("theta"), ca.SX.sym("psi")
    xdot, _ = rhs3_symbolic(sc, t, x, th, ps)
    return ca.Function("rhs3", [t, x, th, ps], [xdot])


def rhs3_function(sc: Scenario):
    """The right-hand side of eq. 3.18 compiled once per scenario (CasADi, no range checks).

    The same model as :func:`rhs3` (:func:`forces3` on the CasADi back-end), about 30 times faster per
    call from Python: what :func:`lvlib.trajectory.result.reintegrate` and the gravity-turn guesses
    integrate.  There is no range check inside (an integrator calls it thousands of times): check the
    flown states afterwards (:func:`evaluate3` raises outside the model's range).

    Parameters
    ----------
    sc : Scenario
        Vehicle, mission and wind.

    Returns
    -------
    casadi.Function
        ``(t [s], x [X, Y, Z, X', Y', Z'], theta [rad], psi [rad]) -> xdot``, cached per scenario.
    """
    return _rhs3_function(check_scenario(sc))


def evaluate3(sc: Scenario, t, r, v, theta, psi, extrapolate: bool = False) -> FlightState3:
    """All flight quantities along a 3-DOF trajectory (vectorized over time).

    Parameters
    ----------
    sc : Scenario
        Vehicle, mission and wind.
    t : array_like, shape (n,)
        Time [s].
    r : array_like, shape (n, 3)
        Inertial position [m].
    v : array_like, shape (n, 3)
        Inertial velocity [m/s].
    theta, psi : array_like, shape (n,) or scalar
        Pitch and yaw commands [rad].
    extrapolate : bool
        Evaluate outside the model's range instead of raising: the atmosphere held at its boundary
        layers (below 0 km: sea level) and the drag table at its end values.  For reporting a path
        that is not a flight (an infeasible optimizer iterate) only.

    Returns
    -------
    FlightState3
        Every quantity at the ``n`` samples.

    Raises
    ------
    ValueError
        Unless ``extrapolate``: an altitude outside [0, 86] km or a Mach number outside the table.
    """
    t = np.atleast_1d(np.asarray(t, float))
    r = np.atleast_2d(np.asarray(r, float))
    v = np.atleast_2d(np.asarray(v, float))
    if t.ndim != 1:
        raise ValueError(f"t: expected a 1-D array of times, got shape {t.shape}")
    for name, a in (("r", r), ("v", v)):
        if a.shape != (len(t), 3):
            raise ValueError(f"{name}: expected shape ({len(t)}, 3) for {len(t)} times, got {a.shape}")
    try:
        theta = np.broadcast_to(np.asarray(theta, float), t.shape)
        psi = np.broadcast_to(np.asarray(psi, float), t.shape)
    except ValueError:
        raise ValueError(f"theta, psi: expected scalars or arrays of shape {t.shape}") from None
    if not extrapolate:
        atmosphere(r[:, 0])
    f = forces3(sc, t, r[:, 0], (v[:, 0], v[:, 1], v[:, 2]), theta, psi, extrapolate=extrapolate)
    alpha, beta, at = aero_angles(f.v_body)
    return FlightState3(t=t, r=r, v=v, theta=np.array(theta), psi=np.array(psi), mass=f.mass,
                        thrust=f.thrust, drag=f.drag, f_x=f.f_x, q=f.q, mach=f.mach,
                        alpha=alpha, beta=beta, alpha_t=at, qalpha=f.q * at,
                        accel=np.stack(f.accel, axis=-1))


class Attitude(NamedTuple):
    """Guidance inversion of eq. 3.22-3.23 (:func:`attitude_from_acceleration`).

    Attributes
    ----------
    theta, psi : array or casadi.SX
        Pitch and yaw commands [rad].
    s : array or casadi.SX
        ``-m Z'' / f_x``, the sine of eq. 3.22 before any clipping [-] (|s| <= 1 is reachable).
    axg : array or casadi.SX
        ``X'' + g`` [m/s^2], the denominator of eq. 3.23 (> 0 means |psi| < 90 deg).
    """

    theta: Any
    psi: Any
    s: Any
    axg: Any


def attitude_from_acceleration(accel, f_x, m, g: float, form: InversionForm = "asin", clip: float | None = None,
                               xp: Backend = NUMPY) -> Attitude:
    """The guidance inversion of eq. 3.22-3.23: pitch and yaw from a path acceleration, any back-end.

    Parameters
    ----------
    accel : tuple of 3
        Path acceleration (X'', Y'', Z'') [m/s^2] (arrays or CasADi expressions).
    f_x : array or casadi.SX
        Axial force T - D [N] (predetermined thrust, drag at the path's state).
    m : array or casadi.SX
        Mass [kg].
    g : float
        Gravity [m/s^2] (along -X).
    form : {'asin', 'direction'}
        ``'asin'``: eq. 3.22, ``theta = asin(-m Z'' / f_x)``.  ``'direction'``: the pitch of the
        required specific force ``r'' + g e_X``, ``theta = atan2(-Z'', sqrt((X'' + g)^2 + Y''^2))``,
        equal to eq. 3.22 wherever the thrust magnitude is consistent (``|r'' + g e_X| = f_x / m``)
        and smooth everywhere.  Both use ``psi = atan2(Y'', X'' + g)`` (eq. 3.23 with ``atan2``).
    clip : float, optional
        ``'asin'`` only: clip the sine to ``[-clip, clip]`` first, 0 < clip <= 1 (strictly inside 1
        keeps the derivative of asin finite for an optimizer: VMC uses 0.99999, PSM 1 - 1e-9).
        ``None``: no clipping (the argument must then lie in [-1, 1]).
    xp : Backend
        :data:`~lvlib.models.backend.NUMPY` or :data:`~lvlib.models.backend.CASADI`.

    Returns
    -------
    Attitude
        ``theta, psi`` [rad], the unclipped sine ``s = -m Z''/f_x`` and ``axg = X'' + g`` [m/s^2].

    Raises
    ------
    ValueError
        Unknown ``form`` or ``clip`` outside (0, 1].
    """
    if len(accel) != 3:
        raise ValueError(f"accel: expected the 3 components (X'', Y'', Z''), got {len(accel)}")
    check_backend(xp)
    ax, ay, az = accel
    s = -m * az / f_x                                                          # eq. 3.22
    axg = ax + g
    if form == "asin":
        if clip is None:
            arg = s
        elif not 0.0 < clip <= 1.0:
            raise ValueError(f"attitude_from_acceleration: clip must lie in (0, 1], got {clip!r}")
        else:
            arg = xp.fmin(xp.fmax(s, -clip), clip)
        theta = xp.arcsin(arg)
    elif form == "direction":
        theta = xp.arctan2(-az, xp.sqrt(axg ** 2 + ay ** 2))
    else:
        raise ValueError(f"attitude_from_acceleration: form must be 'asin' or 'direction', got {form!r}")
    return Attitude(theta=theta, psi=xp.arctan2(ay, axg), s=s, axg=axg)                # eq. 3.23


def guidance_from_acceleration(accel, f_x, m, g: float) -> tuple[np.ndarray, np.ndarray]:
    """Guidance inversion (eq. 3.22-3.23) on NumPy arrays, with its range checked.

    Parameters
    ----------
    accel : array_like, shape (n, 3)
        Acceleration r'' [m/s^2].
    f_x : array_like, shape (n,)
        Axial force T - D [N].
    m : array_like, shape (n,)
        Mass [kg], finite and > 0.
    g : float
        Gravity [m/s^2], finite and > 0.

    Returns
    -------
    theta, psi : numpy.ndarray, shape (n,)
        ``theta = asin(-m Z'' / f_x)`` and ``psi = atan2(Y'', X'' + g)`` [rad]
        (:func:`attitude_from_acceleration` with ``form='asin'``, no clipping).

    Raises
    ------
    TypeError
        If ``g`` is not a real number.
    ValueError
        When ``accel`` is not of shape (n, 3), a mass is not finite and > 0, ``g`` is not finite and
        > 0, ``X'' + g <= 0`` (thrust pointing downwards) or ``|m Z'' / f_x| > 1`` (not reachable).
    """
    accel = np.atleast_2d(np.asarray(accel, float))
    f_x, m = np.asarray(f_x, float), np.asarray(m, float)
    if accel.ndim != 2 or accel.shape[1] != 3:
        raise ValueError(f"accel: expected shape (n, 3), got {accel.shape}")
    if not np.all((m > 0) & (m < np.inf)):
        raise ValueError(f"m: the mass must be finite and > 0 [kg], got min {float(np.min(m))!r}")
    check_real(g, "g", lo=0.0, lo_open=True, hi_open=True)
    if np.any(accel[:, 0] + g <= 0):
        raise ValueError("accel: X'' + g must be positive (eq. 3.23)")
    if np.any(np.abs(-m * accel[:, 2] / f_x) > 1):
        raise ValueError("accel: |m Z''/f_x| > 1, acceleration not reachable (eq. 3.22)")
    att = attitude_from_acceleration((accel[:, 0], accel[:, 1], accel[:, 2]), f_x, m, g)
    return att.theta, att.psi


def qalpha_squared_symbolic(q, v_body):
    """(Q alpha_T)^2 [Pa^2 rad^2] as a smooth CasADi expression, for the epigraph of eq. 3.32.

    ``alpha_T`` itself has a cone point at alpha_T = 0 (like |x|): an epigraph ``Q alpha_T <= s``
    then has unbounded curvature wherever the optimum flies at zero incidence, and the optimizers
    stall.  Its square is smooth: with ``z = (v^2 + w^2) / u^2 = tan^2(alpha_T)`` (body-axis air
    velocity, u > 0), ``alpha_T^2 = atan(sqrt(z))^2``, an analytic function of z.  Below z = 1e-4 its
    Taylor series ``z - 2 z^2/3 + 23 z^3/45 - 44 z^4/105`` is used (error < 1e-20), so that automatic
    differentiation never meets the derivative of sqrt at 0.

    Parameters
    ----------
    q : casadi.SX
        Dynamic pressure [Pa] (:attr:`Forces3.q`).
    v_body : tuple of 3 casadi.SX
        Body-axis air-relative velocity (u, v, w) [m/s] (:attr:`Forces3.v_body`).

    Returns
    -------
    casadi.SX
        ``(Q alpha_T)^2`` [Pa^2 rad^2].
    """
    import casadi as ca

    if len(v_body) != 3:
        raise ValueError(f"v_body: expected the 3 components (u, v, w), got {len(v_body)}")
    ub, vb, wb = v_body
    z = (vb ** 2 + wb ** 2) / ub ** 2
    zs = ca.fmax(z, 1e-4)
    exact = ca.atan(ca.sqrt(zs)) ** 2
    series = z * (1 - z * (2.0 / 3.0 - z * (23.0 / 45.0 - z * 44.0 / 105.0)))
    return q ** 2 * ca.if_else(z < 1e-4, series, exact)
