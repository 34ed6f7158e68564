"""Full-space reference optimizer: min max Q alpha_T by direct collocation of eq. 3.18 (CasADi + IPOPT).

This is the bar against which the dissertation's subspace (VMC) and full-space (DIP, PSM) methods are
measured: it solves the :class:`~lvlib.trajectory.problem.TrajectoryProblem` every method solves.
Transcription: Hermite-Simpson collocation on a uniform grid of ``n_intervals`` intervals from t_0 to
t_f; states ``[X, Y, Z, Xdot, Ydot, Zdot]`` and commands ``theta, psi`` at the grid points, commands
linear inside an interval (so that :class:`~lvlib.trajectory.result.Guidance` with ``kind='linear'``
flies exactly the optimized program).  Objective and constraints:

* epigraph form of eq. 3.32: minimize ``s`` subject to ``(Q alpha_T)^2 <= s`` at every grid point and
  midpoint (the square is smooth where alpha_T = 0, alpha_T itself is not; see
  :func:`lvlib.models.dynamics.qalpha_squared_symbolic`), and ``s <= qalpha_max^2`` (Table 3.1);
* boundary conditions eq. 3.38-3.41 (initial state = end of the vertical flight);
* ``|theta(t_0)|, |psi(t_0)| <= 5 deg`` (eq. 3.34-3.35) and ``|theta|, |psi| < 90 deg`` (eq. 3.36-3.37);
* the problem's command-rate bound ``|theta_dot|, |psi_dot| <= rate_max`` (exact: the commands are
  linear between grid points);
* optionally (``command_knots``) commands linear between fewer, equally spaced knots: the command
  space of direct input programming on the same mesh (:mod:`lvlib.trajectory.dip`).

Derivatives are exact (CasADi algorithmic differentiation, exact Hessian in IPOPT).

**Built once, solved many times.**  The NLP is built per *structure* (vehicle, gravity, grid size,
command knots, IPOPT settings; :class:`ReferenceNLP`, cached by :func:`reference_nlp`).  Everything
else is a parameter or a bound of that one NLP: the times t_0 and t_f, the boundary values, the wind
jet's peaks, altitude and width (the wind model's one expression, :func:`lvlib.models.wind.jet_shape`),
the rate bound, the initial-angle bound, the load limit and the yaw mode.  Re-solving another wind case
or another start costs only the IPOPT call.

Start: the down-range gravity turn (:func:`lvlib.trajectory.guess.downrange_gravity_turn`), an explicit
guess on the grid (e.g. a gravity turn with another kick), or a previous result of any method and node
count (``warm``), interpolated onto the grid.
"""
from __future__ import annotations

import time
from collections import OrderedDict
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np

from lvlib.models.dynamics import evaluate3, qalpha_squared_symbolic, rhs3_symbolic
from lvlib.models.scenario import Mission, Scenario, Vehicle
from lvlib.models.wind import jet_shape
from lvlib.trajectory.boundary import check_time_grid
from lvlib.trajectory.guess import downrange_gravity_turn
from lvlib.trajectory.problem import TrajectoryProblem, as_problem
from lvlib.trajectory.result import Guidance, TrajectoryResult, package_result
from lvlib.trajectory.scaling import ANGLE_LIMIT, LOAD_SCALE, STATE_SCALE
from lvlib.util.checks import check_bool, check_choice, check_int, check_real
from lvlib.util.jitter import perturb

__all__ = ["ReferenceOptions", "ReferenceNLP", "reference_nlp", "solve_reference",
           "warm_start_guess", "reference_grid"]

YawMode = Literal["free", "zero"]
#: number of NLP structures kept built (least recently used dropped first)
CACHE_SIZE = 8
_N_PARAM = 19   # t0, tf, r0 (3), v0 (3), rf (3), vf (3), wind peak_y, peak_z, h_peak, width, yaw weight


@dataclass(frozen=True)
class ReferenceOptions:
    """Options of :func:`solve_reference` (the transcription and the solver, not the problem).

    Attributes
    ----------
    n_intervals : int
        Collocation intervals (grid points = n_intervals + 1), >= 4.
    tol : float
        IPOPT tolerance, > 0.
    max_iter : int
        IPOPT iteration limit, >= 1.
    reintegrate : bool
        Fly the solution through eq. 3.18 with an adaptive integrator afterwards.
    yaw : {'free', 'zero'}
        ``'free'`` (default) leaves yaw to the optimizer, as the problem does; ``'zero'`` imposes psi = 0,
        a restriction (in calm air yawing out and back spends surplus energy and lowers the optimum,
        see Chapter 2; from a start with psi = 0 a calm-air solve stays there by symmetry either way).
    yaw_regularization : float
        With free yaw: weight of a penalty on the yaw-command increments, in (kPa rad)^2 per (deg/s)^2
        summed over the grid, >= 0; must be 0 with ``yaw='zero'``.  Default 0: the objective is the
        problem's alone (with the command-rate bound IPOPT converges without it; a weight of 1e-4 moved
        the optimum by a few per cent).
    command_knots : int or None
        Commands linear between this many equally spaced knots from t_0 to t_f (>= 2; ``n_intervals``
        must be a multiple of ``command_knots - 1``): the command space of direct input programming with
        that many nodes.  None: linear between grid points.

    Raises
    ------
    TypeError
        ``n_intervals``, ``max_iter`` or ``command_knots`` not an integer (or None for ``command_knots``),
        ``tol`` or ``yaw_regularization`` not a real number, ``reintegrate`` not a bool, ``yaw`` not a str.
    ValueError
        A value outside its range, ``n_intervals`` not a multiple of ``command_knots - 1``, or a
        ``yaw_regularization`` other than 0 with ``yaw='zero'`` (the yaw is fixed: the weight would mean
        nothing).
    """

    n_intervals: int = 100
    tol: float = 1e-8
    max_iter: int = 500
    reintegrate: bool = True
    yaw: YawMode = "free"
    yaw_regularization: float = 0.0
    command_knots: int | None = None

    def __post_init__(self):
        check_int(self.n_intervals, "ReferenceOptions: n_intervals", lo=4)
        check_real(self.tol, "ReferenceOptions: tol", lo=0.0, lo_open=True)
        check_int(self.max_iter, "ReferenceOptions: max_iter", lo=1)
        check_bool(self.reintegrate, "ReferenceOptions: reintegrate")
        check_choice(self.yaw, "ReferenceOptions: yaw", ("free", "zero"))
        check_real(self.yaw_regularization, "ReferenceOptions: yaw_regularization", lo=0.0)
        if self.yaw == "zero" and self.yaw_regularization != 0:
            raise ValueError(f"ReferenceOptions: yaw_regularization = {self.yaw_regularization!r} with yaw='zero': "
                             "the yaw is fixed at 0, a weight on its increments means nothing (use yaw='free' "
                             "or yaw_regularization=0)")
        k = self.command_knots
        if k is not None:
            check_int(k, "ReferenceOptions: command_knots", lo=2)
            if self.n_intervals % (k - 1):
                raise ValueError(f"ReferenceOptions: n_intervals ({self.n_intervals}) must be a multiple of "
                                 f"command_knots - 1 ({k - 1})")


class _ParametricWind:
    """The wind jet with symbolic peaks, altitude and width (the model's one expression)."""

    def __init__(self, peak_y, peak_z, h_peak, width):
        self.peak_y, self.peak_z, self.h_peak, self.width = peak_y, peak_z, h_peak, width

    def components(self, h, xp):
        s = jet_shape(h, self.h_peak, self.width, xp)
        return 0.0 * s, self.peak_y * s, self.peak_z * s


class ReferenceNLP:
    """The collocation NLP of one structure, built once and solved for any problem of that structure.

    Parameters
    ----------
    vehicle : Vehicle
        Vehicle data (thrust, mass, aerodynamics are compiled in).
    g : float
        Gravity [m/s^2].
    options : ReferenceOptions
        Grid size, command knots and IPOPT settings (``reintegrate``, ``yaw`` and
        ``yaw_regularization`` are per solve, not part of the structure).

    Attributes
    ----------
    n_intervals : int
        Collocation intervals.
    build_time : float
        Time spent building the expression graph and the IPOPT solver [s].
    n_variables : int
        Size of the decision vector.
    solves : int
        Number of solves so far.

    Raises
    ------
    TypeError
        If ``vehicle`` or ``options`` has the wrong type, or ``g`` is not a real number.
    ValueError
        If ``g`` is not finite and > 0.
    """

    def __init__(self, vehicle: Vehicle, g: float, options: ReferenceOptions):
        import casadi as ca

        if not isinstance(vehicle, Vehicle):
            raise TypeError(f"vehicle: expected a Vehicle, got {type(vehicle).__name__}")
        if not isinstance(options, ReferenceOptions):
            raise TypeError(f"options: expected ReferenceOptions, got {type(options).__name__}")
        check_real(g, "g", lo=0.0, lo_open=True)
        tic = time.perf_counter()
        N = options.n_intervals
        self.n_intervals, self.options, self.solves = N, options, 0
        sc = Scenario(vehicle=vehicle, mission=replace(Mission(), g=float(g)))   # only vehicle and g are used
        # one node: the model of eq. 3.18 with the wind jet as parameters
        xs, pw = ca.SX.sym("x", 6), ca.SX.sym("pw", 4)
        th, ps, tt = ca.SX.sym("th"), ca.SX.sym("ps"), ca.SX.sym("t")
        xdot, forces = rhs3_symbolic(sc, tt, xs * STATE_SCALE, th, ps, wind=_ParametricWind(*(pw[i] for i in range(4))))
        qa2 = qalpha_squared_symbolic(forces.q, forces.v_body)
        fnode = ca.Function("f", [tt, xs, th, ps, pw], [xdot / STATE_SCALE, qa2 / LOAD_SCALE**2])
        fmap, fmid = fnode.map(N + 1), fnode.map(N)

        P = ca.MX.sym("p", _N_PARAM)
        t0, tf = P[0], P[1]
        frac = np.linspace(0.0, 1.0, N + 1)
        tk = t0 + (tf - t0) * ca.DM(frac).T
        tm = t0 + (tf - t0) * ca.DM(0.5 * (frac[:-1] + frac[1:])).T
        hstep = (tf - t0) / N
        W = P[14:18]
        X = ca.MX.sym("X", 6, N + 1)
        TH = ca.MX.sym("TH", 1, N + 1)
        PS = ca.MX.sym("PS", 1, N + 1)
        S = ca.MX.sym("S")
        F, QA = fmap(tk, X, TH, PS, ca.repmat(W, 1, N + 1))
        Xm = 0.5 * (X[:, :-1] + X[:, 1:]) + hstep / 8 * (F[:, :-1] - F[:, 1:])
        Fm, QAm = fmid(tm, Xm, 0.5 * (TH[:, :-1] + TH[:, 1:]), 0.5 * (PS[:, :-1] + PS[:, 1:]), ca.repmat(W, 1, N))
        defects = X[:, 1:] - X[:, :-1] - hstep / 6 * (F[:, :-1] + 4 * Fm + F[:, 1:])
        sc6 = ca.DM(STATE_SCALE)
        g_list = [ca.vec(defects), X[:, 0] - ca.vertcat(P[2:5], P[5:8]) / sc6,
                  X[:, -1] - ca.vertcat(P[8:11], P[11:14]) / sc6,
                  ca.vec(QA) - S, ca.vec(QAm) - S,                                   # epigraph of eq. 3.32
                  ca.vec(TH[:, 1:] - TH[:, :-1]) / hstep, ca.vec(PS[:, 1:] - PS[:, :-1]) / hstep]   # rates [rad/s]
        self._rows = {"equality": (0, 6 * N + 12), "epigraph": (6 * N + 12, 8 * N + 13),
                      "rate": (8 * N + 13, 10 * N + 13)}
        n_g = 10 * N + 13
        k = options.command_knots
        if k is not None:   # commands linear between the knots: zero second differences elsewhere
            step = N // (k - 1)
            cols = [j - 1 for j in range(1, N) if j % step]        # interior points that are not knots
            for U in (TH, PS):                                      # second difference at points 1..N-1
                g_list.append(ca.vec((U[:, :-2] - 2 * U[:, 1:-1] + U[:, 2:])[:, cols]))
            self._rows["knots_theta"] = (n_g, n_g + len(cols))
            self._rows["knots_psi"] = (n_g + len(cols), n_g + 2 * len(cols))
            n_g += 2 * len(cols)
        self.n_g = n_g
        reg = P[18] * ca.sumsqr(PS[:, 1:] - PS[:, :-1]) / (hstep * np.deg2rad(1.0)) ** 2
        w = ca.vertcat(ca.vec(X), ca.vec(TH), ca.vec(PS), S)
        self.n_variables = int(w.shape[0])
        nlp = {"x": w, "p": P, "f": S + reg, "g": ca.vertcat(*g_list)}
        opts = {"ipopt.tol": options.tol, "ipopt.max_iter": int(options.max_iter), "ipopt.print_level": 0,
                "print_time": False, "ipopt.sb": "yes", "expand": True}
        self._solver = ca.nlpsol("reference", "ipopt", nlp, opts)
        self.build_time = time.perf_counter() - tic

    def grid(self, problem: TrajectoryProblem) -> np.ndarray:
        """The grid times of a problem [s], ``n_intervals + 1`` points from t_0 to t_f.

        Parameters
        ----------
        problem : TrajectoryProblem
            The problem.

        Returns
        -------
        numpy.ndarray
            Grid times [s].
        """
        sc = as_problem(problem).scenario
        return np.linspace(sc.t0, sc.tf, self.n_intervals + 1)

    def solve(self, problem: TrajectoryProblem, r, v, theta, psi, yaw_free: bool, yaw_regularization: float):
        """One IPOPT solve from a start on the grid.

        Parameters
        ----------
        problem : TrajectoryProblem
            The problem (boundary values, wind, bounds).
        r, v : numpy.ndarray, shape (n_intervals + 1, 3)
            Start positions [m] and velocities [m/s] at the grid points.
        theta, psi : numpy.ndarray, shape (n_intervals + 1,)
            Start commands [rad].
        yaw_free : bool
            Leave yaw to the optimizer (else psi = 0).
        yaw_regularization : float
            Weight of the yaw-increment penalty (used with free yaw).

        Returns
        -------
        dict
            ``X`` (n, 6) states [m, m/s], ``theta``, ``psi`` [rad], ``S`` epigraph value [(kPa rad)^2],
            ``stats`` (IPOPT's), ``violation`` (largest constraint violation, scaled rows),
            ``solver_time`` [s].

        Raises
        ------
        ValueError
            If the start has the wrong shape or is not finite.
        RuntimeError
            If IPOPT returns a non-finite point.
        """
        problem = as_problem(problem)
        N = self.n_intervals
        sc = problem.scenario
        r, v = np.asarray(r, float), np.asarray(v, float)
        theta, psi = np.asarray(theta, float), np.asarray(psi, float)
        if r.shape != (N + 1, 3) or v.shape != (N + 1, 3) or theta.shape != (N + 1,) or psi.shape != (N + 1,):
            raise ValueError(f"start: expected r, v of shape ({N + 1}, 3) and theta, psi of shape ({N + 1},)")
        if not all(np.all(np.isfinite(a)) for a in (r, v, theta, psi)):
            raise ValueError("start: must be finite")
        bc = problem.boundary
        wind = sc.wind
        weight = yaw_regularization if yaw_free else 0.0
        p = np.concatenate([[bc.t0, bc.tf], bc.r0, bc.v0, bc.rf, bc.vf,
                            [wind.peak_y, wind.peak_z, wind.h_peak, wind.width, weight]])
        nX = 6 * (N + 1)
        big = np.inf
        lbw = np.full(self.n_variables, -big)
        ubw = np.full(self.n_variables, big)
        lbw[:nX:6] = 0.0                                          # altitude >= 0
        lbw[nX:nX + 2 * (N + 1)] = -ANGLE_LIMIT                   # eq. 3.36-3.37
        ubw[nX:nX + 2 * (N + 1)] = ANGLE_LIMIT
        b0 = problem.theta0_max
        for off in (nX, nX + N + 1):                              # eq. 3.34-3.35
            lbw[off], ubw[off] = -b0, b0
        if not yaw_free:
            lbw[nX + N + 1:nX + 2 * (N + 1)] = 0.0
            ubw[nX + N + 1:nX + 2 * (N + 1)] = 0.0
        lbw[-1] = 0.0
        if problem.qalpha_limit:                                  # Table 3.1: s <= qalpha_max^2
            ubw[-1] = (problem.qalpha_max / LOAD_SCALE) ** 2
        lbg = np.zeros(self.n_g)
        ubg = np.zeros(self.n_g)
        a, b = self._rows["epigraph"]
        lbg[a:b] = -big
        a, b = self._rows["rate"]
        rmax = big if problem.rate_max is None else problem.rate_max
        lbg[a:b], ubg[a:b] = -rmax, rmax
        if not yaw_free and "knots_psi" in self._rows:      # psi = 0 by its bounds: those rows are void
            a, b = self._rows["knots_psi"]
            lbg[a:b], ubg[a:b] = -big, big
        th0 = np.clip(theta, lbw[nX:nX + N + 1], ubw[nX:nX + N + 1])
        ps0 = np.clip(psi, lbw[nX + N + 1:nX + 2 * (N + 1)], ubw[nX + N + 1:nX + 2 * (N + 1)])
        tk = self.grid(problem)
        s_guess = (float(np.max(evaluate3(sc, tk, r, v, th0, ps0, extrapolate=True).qalpha)) / LOAD_SCALE) ** 2
        s_guess = min(s_guess, ubw[-1])
        w0 = np.concatenate([(np.hstack([r, v]) / STATE_SCALE).ravel(), th0, ps0, [s_guess]])
        # the identity unless a harness asks for perturbed starts: the start, and the problem data by the same
        # tiny relative amount (data perturbed are felt at every iteration, as another machine's rounding is)
        w0, p = perturb(w0, "ipopt"), perturb(p, "ipopt", zeros=False)
        tic = time.perf_counter()
        sol = self._solver(x0=w0, p=p, lbx=lbw, ubx=ubw, lbg=lbg, ubg=ubg)
        solver_time = time.perf_counter() - tic
        self.solves += 1
        stats = self._solver.stats()
        wopt = np.asarray(sol["x"]).ravel()
        if not np.all(np.isfinite(wopt)):   # nothing can be packaged from it: say so, never return the start
            raise RuntimeError(f"solve_reference: IPOPT returned a non-finite point ({stats['return_status']})")
        gval = np.asarray(sol["g"]).ravel()
        viol = float(max(0.0, np.max(gval - ubg), np.max(lbg - gval)))
        return dict(X=wopt[:nX].reshape(N + 1, 6) * STATE_SCALE, theta=wopt[nX:nX + N + 1],
                    psi=wopt[nX + N + 1:nX + 2 * (N + 1)], S=float(wopt[-1]), stats=stats, violation=viol,
                    solver_time=solver_time)


_CACHE: OrderedDict = OrderedDict()


def _structure_key(problem: TrajectoryProblem, options: ReferenceOptions) -> tuple:
    return (problem.scenario.vehicle, float(problem.scenario.mission.g), options.n_intervals, options.command_knots,
            float(options.tol), int(options.max_iter))


def reference_nlp(problem: TrajectoryProblem, options: ReferenceOptions = ReferenceOptions(),
                  rebuild: bool = False) -> tuple[ReferenceNLP, bool]:
    """The built NLP for a problem's structure, from the cache or built now.

    Parameters
    ----------
    problem : TrajectoryProblem or Scenario
        The problem (its vehicle and gravity are the structure; everything else is a parameter).
    options : ReferenceOptions
        Grid size, command knots, IPOPT settings.
    rebuild : bool
        Build it again even if it is cached (to measure the construction time).

    Returns
    -------
    nlp : ReferenceNLP
        The NLP.
    built : bool
        True if it was built by this call (``nlp.build_time`` then counts in this call's wait).
    """
    problem = as_problem(problem)
    if not isinstance(options, ReferenceOptions):
        raise TypeError(f"options: expected ReferenceOptions, got {type(options).__name__}")
    if not isinstance(rebuild, (bool, np.bool_)):
        raise TypeError(f"rebuild: expected a bool, got {type(rebuild).__name__}")
    key = _structure_key(problem, options)
    nlp = None if rebuild else _CACHE.get(key)
    if nlp is not None:
        _CACHE.move_to_end(key)
        return nlp, False
    nlp = ReferenceNLP(problem.scenario.vehicle, problem.scenario.mission.g, options)
    _CACHE[key] = nlp
    while len(_CACHE) > CACHE_SIZE:
        _CACHE.popitem(last=False)
    return nlp, True


def reference_grid(problem: TrajectoryProblem, n_intervals: int = 100) -> np.ndarray:
    """The collocation grid of :func:`solve_reference` for a problem [s].

    Parameters
    ----------
    problem : TrajectoryProblem or Scenario
        The problem.
    n_intervals : int
        Collocation intervals (>= 4).

    Returns
    -------
    numpy.ndarray, shape (n_intervals + 1,)
        Grid times from t_0 to t_f [s].

    Raises
    ------
    TypeError
        If ``problem`` is neither a TrajectoryProblem nor a Scenario, or ``n_intervals`` is not an integer.
    ValueError
        If ``n_intervals < 4``.
    """
    sc = as_problem(problem).scenario
    ReferenceOptions(n_intervals=n_intervals)      # validates
    return np.linspace(sc.t0, sc.tf, n_intervals + 1)


def warm_start_guess(warm: TrajectoryResult, tk) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A previous result of any method and node count, interpolated onto a time grid.

    The flight is the re-integrated one if the result has it (a flight of eq. 3.18), else the nodal
    path; positions and velocities are interpolated linearly, the commands are the result's own
    guidance (its interpolant) evaluated on the grid.

    Parameters
    ----------
    warm : TrajectoryResult
        The result to start from.
    tk : array_like, shape (n,)
        The grid [s], increasing.

    Returns
    -------
    r : numpy.ndarray, shape (n, 3)
        Position [m].
    v : numpy.ndarray, shape (n, 3)
        Velocity [m/s].
    theta, psi : numpy.ndarray, shape (n,)
        Commands [rad].

    Raises
    ------
    ValueError
        If ``warm`` is not a :class:`TrajectoryResult`, holds non-finite values, or its flight or
        guidance does not cover the grid's time span.
    """
    if not isinstance(warm, TrajectoryResult):
        raise ValueError(f"warm must be a TrajectoryResult (of any method), got {type(warm).__name__}")
    tk = check_time_grid(tk, "tk")
    fl = warm.reintegration.flight if warm.reintegration is not None else warm.nodal
    which = "re-integrated flight" if warm.reintegration is not None else "nodal path"
    t = np.asarray(fl.t, float)
    r, v = np.asarray(fl.r, float), np.asarray(fl.v, float)
    if t.ndim != 1 or len(t) < 2 or r.shape != (len(t), 3) or v.shape != (len(t), 3):
        raise ValueError(f"warm: its {which} has inconsistent shapes")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(r)) and np.all(np.isfinite(v))):
        raise ValueError(f"warm: its {which} holds non-finite values")
    if np.any(np.diff(t) <= 0):
        raise ValueError(f"warm: the times of its {which} are not increasing")
    eps = 1e-9 * (tk[-1] - tk[0])
    tn = np.asarray(warm.guidance.t_nodes, float)
    for name, lo, hi in ((which, t[0], t[-1]), ("guidance", tn[0], tn[-1])):
        if lo > tk[0] + eps or hi < tk[-1] - eps:
            raise ValueError(f"warm: its {name} spans [{lo:g}, {hi:g}] s, which does not cover "
                             f"[{tk[0]:g}, {tk[-1]:g}] s")
    ri = np.column_stack([np.interp(tk, t, r[:, j]) for j in range(3)])
    vi = np.column_stack([np.interp(tk, t, v[:, j]) for j in range(3)])
    theta, psi = (np.asarray(a, float) for a in warm.guidance(tk))
    if not (np.all(np.isfinite(theta)) and np.all(np.isfinite(psi))):
        raise ValueError("warm: its guidance gives non-finite commands on the grid")
    return ri, vi, theta, psi


def solve_reference(problem: TrajectoryProblem, options: ReferenceOptions = ReferenceOptions(),
                    warm: TrajectoryResult | None = None, guess=None, label: str | None = None) -> TrajectoryResult:
    """Solve the full-space min-max aerodynamic-load problem (eq. 3.32-3.41) by collocation and IPOPT.

    Parameters
    ----------
    problem : TrajectoryProblem or Scenario
        The problem (a Scenario means ``TrajectoryProblem(sc)``: 2 deg/s rate bound, load limit on).
    options : ReferenceOptions
        Grid, command knots, yaw mode and IPOPT settings.
    warm : TrajectoryResult, optional
        A previous result of any method and node count to start from (e.g. the no-wind optimum, a
        VMC or DIP solution), interpolated onto the grid by :func:`warm_start_guess`.
    guess : tuple of 4 arrays, optional
        An explicit start on the grid (:func:`reference_grid`): ``(r, v, theta, psi)`` of shapes
        ``(n + 1, 3), (n + 1, 3), (n + 1,), (n + 1,)``.  Default (neither ``warm`` nor ``guess``): the
        down-range gravity turn.
    label : str, optional
        Name of the start recorded in ``info['start']`` (default: a description of it).

    Returns
    -------
    TrajectoryResult
        ``method='reference'``; ``success`` requires IPOPT success and, if re-integrated, terminal
        errors below :data:`~lvlib.trajectory.result.TERMINAL_POS_TOL` and
        :data:`~lvlib.trajectory.result.TERMINAL_VEL_TOL`.  ``wall_time``: building the NLP if this
        structure was not built before (``info['build_time']``, ``info['built']``), the start and the
        IPOPT call; ``solver_time``: the IPOPT call.  ``info`` also holds the time grid, the epigraph
        cost, the yaw mode and the start used.

    Raises
    ------
    TypeError
        If ``problem`` or ``options`` has the wrong type.
    ValueError
        If ``warm`` is unusable (see :func:`warm_start_guess`), both ``warm`` and ``guess`` are given,
        or ``guess`` has the wrong shape.
    RuntimeError
        If IPOPT returns a non-finite point.
    """
    tic = time.perf_counter()
    problem = as_problem(problem)
    if not isinstance(options, ReferenceOptions):
        raise TypeError(f"options: expected ReferenceOptions, got {type(options).__name__}")
    if warm is not None and guess is not None:
        raise ValueError("warm, guess: give at most one start")
    sc = problem.scenario
    N = options.n_intervals
    tk = np.linspace(sc.t0, sc.tf, N + 1)
    if warm is not None:
        r, v, theta, psi = warm_start_guess(warm, tk)     # validated before anything is built
        start = f"warm: {warm.method} result with {warm.n_nodes} nodes"
    elif guess is not None:
        try:
            r, v, theta, psi = (np.asarray(a, float) for a in guess)
        except (TypeError, ValueError):
            raise ValueError("guess: expected a tuple (r, v, theta, psi) of arrays") from None
        if r.shape != (N + 1, 3) or v.shape != (N + 1, 3) or theta.shape != (N + 1,) or psi.shape != (N + 1,):
            raise ValueError(f"guess: expected (r, v, theta, psi) of shapes ({N + 1}, 3), ({N + 1}, 3), ({N + 1},), "
                             f"({N + 1},) on the grid of {N} intervals")
        start = "explicit guess"
    else:
        r, v, theta, psi = downrange_gravity_turn(sc, tk)
        start = "cold: down-range gravity turn"
    nlp, built = reference_nlp(problem, options)
    yaw_free = options.yaw == "free"
    out = nlp.solve(problem, r, v, theta, psi, yaw_free, options.yaw_regularization)
    stats = out["stats"]
    X, THo, PSo = out["X"], out["theta"], out["psi"]
    wall = time.perf_counter() - tic
    guid = Guidance(tk, THo, PSo, kind="linear")
    info = {"t_grid": tk, "epigraph_cost": float(np.sqrt(max(out["S"], 0.0))) * LOAD_SCALE,
            "rate_max": problem.rate_max, "start": label or start, "yaw": "free" if yaw_free else "zero",
            "built": built, "build_time": nlp.build_time if built else 0.0, "n_variables": nlp.n_variables,
            "n_intervals": N, "command_knots": options.command_knots, "return_status": str(stats["return_status"])}
    return package_result(sc, "reference", N + 1, tk, X[:, :3], X[:, 3:], THo, PSo, guid,
                          success=bool(stats["success"]), message=str(stats["return_status"]),
                          constraint_violation=out["violation"], iterations=int(stats["iter_count"]),
                          n_fev=int(stats.get("n_call_nlp_f", 0) or 0), wall_time=wall,
                          reintegrate_flight=options.reintegrate, require_terminal=True, info=info,
                          solver_time=out["solver_time"])
