"""The one result type of every trajectory method, its packaging, guidance interpolation and re-integration.

A trajectory optimizer (VMC, sequential VMC, DIP, PSM, the full-space reference) returns a
:class:`TrajectoryResult`, built by :func:`package_result` from its nodal path and its guidance: the
nodal flight quantities, and the same guidance flown through eq. 3.18 with the real thrust and drag by
:func:`reintegrate` (the check of dissertation Figs. 3.7-3.8).  The re-integrated cost and terminal
errors are the honest figures; nodal ones can be optimistic.  "Meets Table 3.2" means re-integrated
terminal errors below :data:`TERMINAL_POS_TOL` and :data:`TERMINAL_VEL_TOL`
(:attr:`TrajectoryResult.terminal_ok`).
"""
from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Literal

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import PchipInterpolator

from lvlib.models.dynamics import FlightState3, evaluate3, initial_state, rhs3_function
from lvlib.models.scenario import Scenario, check_scenario
from lvlib.trajectory.lgl import barycentric_weights, lagrange_interpolate
from lvlib.util.checks import check_choice, check_real

__all__ = ["Guidance", "Reintegration", "TrajectoryResult", "reintegrate", "rk4_step", "package_result",
           "guidance_kinks", "check_guidance",
           "TERMINAL_POS_TOL", "TERMINAL_VEL_TOL", "MIN_REINTEGRATION_STEPS"]

InterpKind = Literal["linear", "pchip", "lagrange"]

#: re-integrated terminal position error [m] below which a flight meets Table 3.2
TERMINAL_POS_TOL = 100.0
#: re-integrated terminal velocity error [m/s] below which a flight meets Table 3.2
TERMINAL_VEL_TOL = 1.0
#: fewest output samples (and RK4 steps) of :func:`reintegrate` over [t_0, t_f]: ``dt <= (t_f - t_0) / 100``
#: (1.15 s for the book's 115 s turn).  The 0.05 s default and every step the book and the scripts use
#: (0.05-0.4 s) are far finer; at 1.15 s, RK4 ends within a few metres of the adaptive flight (the success
#: rule allows 100 m) and the sampled maximum load within ~1 Pa rad, while at a tenth of the turn (11.5 s)
#: it misses by ~200 m, more than the success rule allows
MIN_REINTEGRATION_STEPS = 100
#: absolute tolerance [s] of :func:`check_guidance` on the coverage of an interval by the guidance's nodes
GUIDANCE_COVERAGE_TOL = 1e-9


@dataclass(frozen=True)
class Guidance:
    """Pitch and yaw commands theta(t), psi(t) [rad] interpolated between nodes.

    Attributes
    ----------
    t_nodes : numpy.ndarray, shape (n,)
        Node times [s], strictly increasing, n >= 2.
    theta, psi : numpy.ndarray, shape (n,)
        Commands at the nodes [rad], finite.
    kind : {'linear', 'pchip', 'lagrange'}
        Interpolation: piecewise linear, monotone cubic, or the global polynomial through all nodes
        (the natural interpolant of LGL-node methods, eq. 3.12; the deterministic barycentric form of
        :func:`lvlib.trajectory.lgl.lagrange_interpolate`).

    Raises
    ------
    TypeError
        ``kind`` not a str.
    ValueError
        Node times not finite or not strictly increasing, shapes that differ, non-finite commands, unknown
        ``kind``.
    """

    t_nodes: np.ndarray
    theta: np.ndarray
    psi: np.ndarray
    kind: InterpKind = "linear"

    def __post_init__(self):
        t = np.asarray(self.t_nodes, float)
        if t.ndim != 1 or len(t) < 2 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
            raise ValueError("Guidance: t_nodes must be a finite, strictly increasing 1-D array of >= 2 times")
        if np.shape(self.theta) != t.shape or np.shape(self.psi) != t.shape:
            raise ValueError("Guidance: theta and psi must have the shape of t_nodes")
        if not (np.all(np.isfinite(self.theta)) and np.all(np.isfinite(self.psi))):
            raise ValueError("Guidance: commands must be finite")
        check_choice(self.kind, "Guidance: kind (the interpolation)", ("linear", "pchip", "lagrange"))

    @cached_property
    def _weights(self) -> np.ndarray:
        return barycentric_weights(np.asarray(self.t_nodes, float))

    def __call__(self, t):
        """(theta, psi) at times ``t`` [s] (held constant outside the node interval)."""
        tn = np.asarray(self.t_nodes, float)
        tt = np.clip(np.asarray(t, float), tn[0], tn[-1])
        if self.kind == "linear":
            return np.interp(tt, tn, self.theta), np.interp(tt, tn, self.psi)
        if self.kind == "pchip":
            return PchipInterpolator(tn, self.theta)(tt), PchipInterpolator(tn, self.psi)(tt)
        out = lagrange_interpolate(tn, np.column_stack([self.theta, self.psi]), tt, weights=self._weights)
        return out[..., 0], out[..., 1]


def guidance_kinks(guidance: Guidance) -> np.ndarray:
    """Times where the commands' derivative may jump: the interior nodes of a piecewise interpolant.

    Parameters
    ----------
    guidance : Guidance
        The commands.

    Returns
    -------
    numpy.ndarray
        Interior node times [s] for ``kind`` 'linear' and 'pchip'; empty for 'lagrange' (one polynomial).
    """
    if not isinstance(guidance, Guidance):
        raise TypeError(f"guidance: expected a Guidance, got {type(guidance).__name__}")
    if guidance.kind == "lagrange":
        return np.empty(0)
    return np.asarray(guidance.t_nodes, float)[1:-1].copy()


def check_guidance(guidance: object, t0: float, t_end: float, name: str = "guidance") -> Guidance:
    """Return a guidance after checking that it is finite and covers the interval ``[t0, t_end]``.

    The one rule for flying a guidance, in 3-DOF (:func:`reintegrate`, over ``[t_0, t_f]``) and in the
    closed-loop flight (:func:`lvlib.flight.command_plan`, over ``[t_0, t_end]``): outside its nodes a
    guidance is held constant, which no method's solution is meant to be flown with.

    Parameters
    ----------
    guidance : object
        Candidate :class:`Guidance`.
    t0, t_end : float
        Start and end of the interval flown [s] (the turn: ``t_0`` and ``t_f`` or the flight's end), finite.
    name : str
        Argument name for the messages.

    Returns
    -------
    Guidance
        ``guidance`` itself.

    Raises
    ------
    TypeError
        If ``guidance`` is missing (None) or not a Guidance, or ``t0`` or ``t_end`` is not a real number.
    ValueError
        Non-finite node times or commands (a Guidance's arrays can be changed in place), nodes that
        do not cover ``[t0, t_end]`` within :data:`GUIDANCE_COVERAGE_TOL` (1e-9 s), or a non-finite
        ``t0`` or ``t_end``.
    """
    check_real(t0, "t0")
    check_real(t_end, "t_end")
    if guidance is None:
        raise TypeError(f"{name} is missing: give the lvlib.trajectory.Guidance to fly")
    if not isinstance(guidance, Guidance):
        raise TypeError(f"{name} must be a lvlib.trajectory.Guidance, got {type(guidance).__name__}")
    tn = np.asarray(guidance.t_nodes, dtype=float)
    for k, a in (("t_nodes", tn), ("theta", guidance.theta), ("psi", guidance.psi)):
        if not np.all(np.isfinite(np.asarray(a, dtype=float))):
            raise ValueError(f"{name}: {k} must be finite")
    if tn[0] > t0 + GUIDANCE_COVERAGE_TOL or tn[-1] < t_end - GUIDANCE_COVERAGE_TOL:
        raise ValueError(f"{name}: nodes span [{tn[0]:g}, {tn[-1]:g}] s, which does not cover the turn "
                         f"[{t0:g}, {t_end:g}] s")
    return guidance


def rk4_step(f: Callable, t: float, x: np.ndarray, h: float) -> np.ndarray:
    """One classical fourth-order Runge-Kutta step of ``x' = f(t, x)``.

    Parameters
    ----------
    f : callable
        Right-hand side ``f(t, x) -> x'``, an array of the shape of ``x``.
    t : float
        Start time.
    x : numpy.ndarray
        State at ``t``.
    h : float
        Step, finite (negative steps integrate backwards).

    Returns
    -------
    numpy.ndarray
        State at ``t + h``.

    Raises
    ------
    TypeError
        If ``f`` is not callable or ``h`` is not a real number.
    ValueError
        If ``h`` is not finite, or ``f(t, x)`` does not have the shape of ``x`` (checked on the first
        stage only: the check stays O(1) per step).
    """
    if not callable(f):
        raise TypeError(f"f: expected a callable f(t, x), got {type(f).__name__}")
    try:
        finite = math.isfinite(h)
    except TypeError:
        raise TypeError(f"h: expected a real step, got {type(h).__name__}") from None
    if not finite:
        raise ValueError(f"h: the step must be finite, got {h!r}")
    k1 = f(t, x)
    if np.shape(k1) != np.shape(x):
        raise ValueError(f"f: f(t, x) must return an array of the shape of x {np.shape(x)}, got {np.shape(k1)}")
    k2 = f(t + h / 2, x + h / 2 * k1)
    k3 = f(t + h / 2, x + h / 2 * k2)
    k4 = f(t + h, x + h * k3)
    return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


@dataclass(frozen=True)
class Reintegration:
    """A guidance flown through eq. 3.18 from the scenario's initial state.

    Attributes
    ----------
    flight : FlightState3
        Dense flight quantities.
    cost : float
        max Q alpha_T over the dense grid [Pa rad].
    pos_error, vel_error : float
        |r(t_f) - r_f| [m] and |v(t_f) - v_f| [m/s].
    method : str
        'adaptive' (DOP853, rtol 1e-9) or 'rk4' (fixed step).
    """

    flight: FlightState3
    cost: float
    pos_error: float
    vel_error: float
    method: str


def reintegrate(sc: Scenario, guidance: Guidance, method: Literal["adaptive", "rk4"] = "adaptive",
                dt: float = 0.05) -> Reintegration:
    """Fly ``guidance`` from the scenario's state at t_0 to t_f through eq. 3.18.

    Parameters
    ----------
    sc : Scenario
        Vehicle, mission and wind.
    guidance : Guidance
        The commands to fly.
    method : {'adaptive', 'rk4'}
        DOP853 with dense output (rtol 1e-9, atol 1e-6), or classical RK4 with step ``dt``.
    dt : float
        Output grid spacing [s] (and the RK4 step), in ``(0, (t_f - t_0) / MIN_REINTEGRATION_STEPS]``: at least
        :data:`MIN_REINTEGRATION_STEPS` (100) samples, so that the grid and the RK4 step resolve the flight.

    Returns
    -------
    Reintegration
        The flight, its cost and terminal errors.

    Raises
    ------
    TypeError
        If ``guidance`` is not a Guidance or ``dt`` not a real number.
    ValueError
        If the flight leaves the model's range (altitude outside [0, 86] km, Mach number outside the
        aerodynamic table), ``method`` is unknown, ``dt`` is not finite, not > 0 or coarser than
        ``(t_f - t_0) / MIN_REINTEGRATION_STEPS``, or ``guidance`` is not finite or does not cover
        ``[t_0, t_f]`` (:func:`check_guidance`; it would be held constant outside its nodes).
    RuntimeError
        If the adaptive integrator fails.
    """
    check_scenario(sc)
    t0, tf = sc.t0, sc.tf
    check_guidance(guidance, t0, tf)
    check_real(dt, "dt", lo=0.0, lo_open=True)
    dt_max = (tf - t0) / MIN_REINTEGRATION_STEPS
    if dt > dt_max * (1 + 1e-12):
        raise ValueError(f"dt: must be <= (t_f - t_0) / {MIN_REINTEGRATION_STEPS} = {dt_max:g} s so that the "
                         f"flight is resolved, got {dt!r}")
    if method not in ("adaptive", "rk4"):
        raise ValueError(f"reintegrate: unknown method {method!r}, expected 'adaptive' or 'rk4'")
    n = max(int(round((tf - t0) / dt)), 2)
    tg = np.linspace(t0, tf, n + 1)
    x0 = np.concatenate(initial_state(sc))
    F = rhs3_function(sc)        # eq. 3.18 compiled once per scenario; the flown states are range-checked below

    def f(t, x):
        th, ps = guidance(t)
        return np.asarray(F(t, x, float(th), float(ps))).ravel()

    if method == "adaptive":
        # integrate piecewise between the kinks of the right-hand side (guidance nodes of a piecewise
        # interpolant, throttle-bucket corners), where an adaptive step control would otherwise crawl
        knots = set(guidance_kinks(guidance)) | set(sc.vehicle.throttle.knots())
        cuts = np.array(sorted(k for k in knots if t0 < k < tf))
        edges = np.concatenate([[t0], cuts, [tf]])
        X = np.empty((n + 1, 6))
        x = x0
        for a, b in zip(edges[:-1], edges[1:]):
            sel = np.nonzero((tg >= a) & ((tg <= b) if b == tf else (tg < b)))[0]
            te = np.unique(np.concatenate([tg[sel], [b]]))           # the segment's samples and its end
            sol = solve_ivp(f, (a, b), x, method="DOP853", t_eval=te, rtol=1e-9, atol=1e-6)
            if not sol.success:
                raise RuntimeError(f"reintegrate: integration failed on [{a:g}, {b:g}] s: {sol.message}")
            if not np.all(np.isfinite(sol.y)):
                raise ValueError("reintegrate: the flight left the model's range (non-finite state)")
            X[sel] = sol.y[:, np.searchsorted(te, tg[sel])].T
            x = sol.y[:, -1]
    else:
        X = np.empty((n + 1, 6))
        X[0] = x0
        h = tg[1] - tg[0]
        for k in range(n):
            X[k + 1] = rk4_step(f, tg[k], X[k], h)
        if not np.all(np.isfinite(X)):
            raise ValueError("reintegrate: the flight left the model's range (non-finite state)")
    th, ps = guidance(tg)
    fl = evaluate3(sc, tg, X[:, :3], X[:, 3:], th, ps)
    return Reintegration(flight=fl, cost=float(np.max(fl.qalpha)),
                         pos_error=float(np.linalg.norm(X[-1, :3] - sc.r_f)),
                         vel_error=float(np.linalg.norm(X[-1, 3:] - sc.v_f)), method=method)


@dataclass(frozen=True)
class TrajectoryResult:
    """Outcome of one trajectory optimization (any method), built by :func:`package_result`.

    Attributes
    ----------
    method : str
        'reference', 'vmc', 'svmc', 'dip' or 'psm'.
    n_nodes : int
        Number of nodes (grid points for the reference).
    nodal : FlightState3
        Flight quantities where the optimizer evaluates its objective (t, r, v, theta, psi, alpha,
        beta, q, qalpha ...).
    cost_nodal : float
        max nodal Q alpha_T [Pa rad].
    reintegration : Reintegration or None
        The guidance flown through eq. 3.18 (adaptive integrator); None if not requested or if the
        flight left the model's range (see ``reintegration_error``).
    constraint_violation : float
        Largest violation of the method's constraints (0 if met), in the method's scaled units.
    success : bool
        The method's verdict (see each ``solve_*``).
    message : str
        Solver message.
    iterations, n_fev : int
        Solver iterations and function (or NLP) evaluations.
    wall_time : float
        What the call took until the nodal solution [s]: building the method's problem (unless it was
        built before and cached, see each method) and solving it; the re-integration is not included
        (``info['reintegration_time']``).
    guidance : Guidance
        The interpolated commands.
    info : dict
        Method-specific extras (iteration history, multipliers...).
    reintegration_error : str
        Why ``reintegration`` is None: ``"not requested"``, or what stopped the flight; ``""`` if
        re-integrated.
    solver_time : float
        The solver alone [s] (SLSQP and QP calls, or IPOPT), problem construction excluded.
    """

    method: str
    n_nodes: int
    nodal: FlightState3
    cost_nodal: float
    reintegration: Reintegration | None
    constraint_violation: float
    success: bool
    message: str
    iterations: int
    n_fev: int
    wall_time: float
    guidance: Guidance
    info: dict = field(default_factory=dict, compare=False)
    reintegration_error: str = ""
    solver_time: float = float("nan")

    @property
    def cost_reintegrated(self) -> float:
        """max Q alpha_T of the re-integrated trajectory [Pa rad] (nan if not re-integrated)."""
        return float("nan") if self.reintegration is None else self.reintegration.cost

    @property
    def terminal_errors(self) -> tuple[float, float]:
        """Re-integrated terminal position [m] and velocity [m/s] errors (nan if not re-integrated)."""
        if self.reintegration is None:
            return float("nan"), float("nan")
        return self.reintegration.pos_error, self.reintegration.vel_error

    @property
    def command_rate_max(self) -> float:
        """Largest |theta_dot|, |psi_dot| of the flown commands [rad/s] (nan if not re-integrated).

        Finite differences of the guidance on the re-integration grid (0.05 s): the rate of what is
        flown, between nodes included.
        """
        if self.reintegration is None:
            return float("nan")
        fl = self.reintegration.flight
        dt = np.diff(fl.t)
        return float(max(np.max(np.abs(np.diff(fl.theta) / dt)), np.max(np.abs(np.diff(fl.psi) / dt))))

    @property
    def terminal_ok(self) -> bool:
        """Whether the re-integrated flight meets Table 3.2 within the terminal tolerances."""
        pos, vel = self.terminal_errors
        return bool(pos < TERMINAL_POS_TOL and vel < TERMINAL_VEL_TOL)


def package_result(sc: Scenario, method: str, n_nodes: int, t, r, v, theta, psi, guidance: Guidance, *,
                   success: bool, message: str, constraint_violation: float, iterations: int, n_fev: int,
                   wall_time: float, reintegrate_flight: bool = True, require_terminal: bool = False,
                   info: dict | None = None, solver_time: float = float("nan")) -> TrajectoryResult:
    """Turn a solved nodal path and its guidance into a :class:`TrajectoryResult` (every method).

    The nodal flight quantities are evaluated by :func:`lvlib.models.dynamics.evaluate3`; the
    guidance is flown by :func:`reintegrate`.  Neither can crash the packaging: a nodal path outside
    the model's range (an infeasible iterate) is evaluated with the model extrapolated and the result
    marked failed, with the reason in ``info['nodal_out_of_range']`` and the message; a guidance
    whose flight leaves the model's range gives ``reintegration=None`` with the reason in
    ``reintegration_error``.

    Parameters
    ----------
    sc : Scenario
        Vehicle, mission and wind.
    method : str
        Name of the method ('vmc', 'svmc', 'dip', 'psm', 'reference').
    n_nodes : int
        Number of nodes the method reports.
    t : array_like, shape (n,)
        Times of the nodal path [s].
    r, v : array_like, shape (n, 3)
        Nodal position [m] and velocity [m/s].
    theta, psi : array_like, shape (n,)
        Commands at the nodal path's times [rad].
    guidance : Guidance
        The commands between nodes (what is flown).
    success : bool
        The method's verdict before packaging.
    message : str
        Solver message.
    constraint_violation : float
        Largest constraint violation (method's units).
    iterations : int
        Solver iterations.
    n_fev : int
        Function evaluations.
    wall_time : float
        Solve time [s].
    reintegrate_flight : bool
        Fly the guidance (adaptive integrator).
    require_terminal : bool
        Success also requires the re-integrated flight to meet Table 3.2 (:attr:`TrajectoryResult.terminal_ok`).
    info : dict, optional
        Method-specific extras.
    solver_time : float
        The solver alone [s].

    Returns
    -------
    TrajectoryResult
        With ``cost_nodal = max(nodal.qalpha)``; ``info['reintegration_time']`` [s].
    """
    check_scenario(sc)
    if not isinstance(guidance, Guidance):
        raise TypeError(f"guidance: expected a Guidance, got {type(guidance).__name__}")
    if isinstance(n_nodes, bool) or not isinstance(n_nodes, (int, np.integer)) or n_nodes < 2:
        raise ValueError(f"n_nodes: must be an integer >= 2, got {n_nodes!r}")
    info = dict(info or {})
    try:
        nodal = evaluate3(sc, t, r, v, theta, psi)
    except ValueError as exc:   # only an infeasible path leaves the range: report it, do not hide it
        nodal = evaluate3(sc, t, r, v, theta, psi, extrapolate=True)
        info["nodal_out_of_range"] = str(exc)
        success = False
        message = f"{message}; nodal path outside the model's range (evaluated extrapolated): {exc}"
    rei, why = None, "not requested"
    if reintegrate_flight:
        tic = time.perf_counter()
        try:
            rei, why = reintegrate(sc, guidance), ""
        except (ValueError, RuntimeError) as exc:   # the flight leaves the model's range
            why = f"re-integration stopped: {exc}"
        info["reintegration_time"] = time.perf_counter() - tic
    result = TrajectoryResult(
        method=method, n_nodes=int(n_nodes), nodal=nodal, cost_nodal=float(np.max(nodal.qalpha)),
        reintegration=rei, constraint_violation=float(constraint_violation), success=bool(success),
        message=str(message), iterations=int(iterations), n_fev=int(n_fev), wall_time=float(wall_time),
        guidance=guidance, info=info, reintegration_error=why, solver_time=float(solver_time))
    if require_terminal and reintegrate_flight and not result.terminal_ok:
        result = replace(result, success=False)
    return result
