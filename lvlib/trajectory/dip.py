"""Direct input programming (DIP), dissertation section 3.2.5, eq. 3.49-3.51.

The decision vector is the guidance itself, ``U_DIP = [theta(t_1..t_N), psi(t_1..t_N)]`` (eq. 3.49),
at ``N`` equally spaced nodes from t_0 to t_f, with the commands linear between nodes.  The state
follows from single shooting: eq. 3.18 is integrated from the state at the end of the vertical flight
by fixed-step RK4 (steps of at most ``options.step`` seconds, node times on the step grid), so the
initial conditions of eq. 3.51 hold by construction and the dynamics are exact up to the
integration error.  The nonlinear program is

* minimize ``s`` (epigraph of eq. 3.50 in squared form, ``(Q alpha_T)^2 <= s`` at every RK4 grid
  point; the square is smooth where alpha_T = 0, see
  :func:`lvlib.models.dynamics.qalpha_squared_symbolic`);
* subject to the terminal equalities of eq. 3.51 (``r(t_f) = r_f``, ``v(t_f) = v_f``),
  ``|theta|, |psi| < pi/2`` (bounds), and the rest of the one problem every method solves
  (:class:`~lvlib.trajectory.problem.TrajectoryProblem`; eq. 3.51 omits them):
  ``|theta(t_0)|, |psi(t_0)| <= 5 deg`` (eq. 3.34-3.35), the load limit of Table 3.1 at every grid
  point and the command-rate bound, exact here (``|theta_(j+1) - theta_j| <= rate_max (t_(j+1) - t_j)``:
  the commands are linear between nodes).

Start: pitch linear in time from 0 to the final flight-path angle, no yaw
(:func:`lvlib.trajectory.guess.linear_guidance`).

It is solved by the project's shared SQP solver (:mod:`lvlib.trajectory.sqp`) with CasADi exact first
derivatives, the same solver, tolerances and derivative strategy as VMC and PSM.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from lvlib.models.dynamics import evaluate3, initial_state, qalpha_squared_symbolic, rhs3_symbolic
from lvlib.trajectory.boundary import check_n_nodes
from lvlib.trajectory.guess import linear_guidance
from lvlib.trajectory.problem import TrajectoryProblem, as_problem
from lvlib.trajectory.result import Guidance, TrajectoryResult, package_result
from lvlib.trajectory.scaling import ANGLE_LIMIT, LOAD_SCALE, STATE_SCALE
from lvlib.trajectory.sqp import NLP, SQPOptions
from lvlib.util.checks import check_bool, check_real

__all__ = ["DIPOptions", "solve_dip", "build_dip_nlp"]

_EXPAND = False   # expanding the MX graph to SX costs 4-7 s of build time for a small evaluation gain


@dataclass(frozen=True)
class DIPOptions:
    """Options of :func:`solve_dip`.

    Attributes
    ----------
    step : float
        Largest RK4 step [s]; each node interval is split into ``ceil(dt_node / step)`` steps.
    reintegrate : bool
        Fly the solution through eq. 3.18 with the adaptive integrator afterwards.
    sqp : SQPOptions
        The shared SLSQP settings (as for VMC and PSM).

    Raises
    ------
    TypeError
        ``step`` not a real number, ``reintegrate`` not a bool or ``sqp`` not an SQPOptions.
    ValueError
        A non-positive or non-finite ``step``.
    """

    step: float = 1.0
    reintegrate: bool = True
    sqp: SQPOptions = field(default_factory=SQPOptions)

    def __post_init__(self):
        check_real(self.step, "DIPOptions: step", lo=0.0, lo_open=True)
        check_bool(self.reintegrate, "DIPOptions: reintegrate")
        if not isinstance(self.sqp, SQPOptions):
            raise TypeError(f"DIPOptions: sqp must be an SQPOptions, got {type(self.sqp).__name__}")


def _grid(sc, n_nodes: int, step: float):
    """Node times and the RK4 grid (node times included)."""
    t_nodes = np.linspace(sc.t0, sc.tf, n_nodes)
    m = max(1, math.ceil((t_nodes[1] - t_nodes[0]) / step - 1e-9))
    tg = np.concatenate([np.linspace(t_nodes[k], t_nodes[k + 1], m + 1)[:-1] for k in range(n_nodes - 1)]
                        + [t_nodes[-1:]])
    return t_nodes, tg, m


def build_dip_nlp(problem: TrajectoryProblem, n_nodes: int, options: DIPOptions = DIPOptions()) -> dict:
    """The DIP nonlinear program (eq. 3.49-3.51) as CasADi expressions.

    Parameters
    ----------
    problem : TrajectoryProblem or Scenario
        The problem (a Scenario means ``TrajectoryProblem(sc)``).
    n_nodes : int
        Number of command nodes (>= 4).
    options : DIPOptions
        Problem options.

    Returns
    -------
    dict
        ``z`` (decision vector ``[theta (n), psi (n), s]``, s in (kPa rad)^2), ``f``, ``c_ineq``
        (``>= 0``), ``c_eq`` (``= 0``), bounds ``lbz``, ``ubz``, ``states`` (the RK4 states on the
        grid, (6, n_grid), physical units), ``t_nodes``, ``t_grid``, ``substeps``.

    Raises
    ------
    ValueError
        If ``n_nodes`` is not an integer >= 4.
    """
    import casadi as ca

    problem = as_problem(problem)
    sc = problem.scenario
    N = check_n_nodes(n_nodes)
    if not isinstance(options, DIPOptions):
        raise TypeError(f"options: expected DIPOptions, got {type(options).__name__}")
    t_nodes, tg, m = _grid(sc, N, options.step)

    xs = ca.SX.sym("x", 6)
    th, ps, tt = ca.SX.sym("th"), ca.SX.sym("ps"), ca.SX.sym("t")
    xdot, forces = rhs3_symbolic(sc, tt, xs, th, ps)
    frhs = ca.Function("rhs", [tt, xs, th, ps], [xdot])
    fqa = ca.Function("qa2", [tt, xs, th, ps], [qalpha_squared_symbolic(forces.q, forces.v_body) / LOAD_SCALE**2])
    # one RK4 step with the command linear from (tha, psa) at t to (thb, psb) at t + h
    h = ca.SX.sym("h")
    tha, thb, psa, psb = (ca.SX.sym(n) for n in ("tha", "thb", "psa", "psb"))
    thm, psm = 0.5 * (tha + thb), 0.5 * (psa + psb)
    k1 = frhs(tt, xs, tha, psa)
    k2 = frhs(tt + h / 2, xs + h / 2 * k1, thm, psm)
    k3 = frhs(tt + h / 2, xs + h / 2 * k2, thm, psm)
    k4 = frhs(tt + h, xs + h * k3, thb, psb)
    frk4 = ca.Function("rk4", [tt, h, xs, tha, thb, psa, psb], [xs + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)])

    TH = ca.MX.sym("theta", N)
    PS = ca.MX.sym("psi", N)
    S = ca.MX.sym("s")
    # commands on the grid: linear between nodes (node j sits at grid index j*m)
    thg, psg = [], []
    for j in range(N - 1):
        for i in range(m):
            a = i / m
            thg.append((1 - a) * TH[j] + a * TH[j + 1])
            psg.append((1 - a) * PS[j] + a * PS[j + 1])
    thg.append(TH[N - 1])
    psg.append(PS[N - 1])
    x = ca.DM(np.concatenate(initial_state(sc)))
    X = [x]
    for k in range(len(tg) - 1):
        x = frk4(tg[k], tg[k + 1] - tg[k], x, thg[k], thg[k + 1], psg[k], psg[k + 1])
        X.append(x)
    Xg = ca.horzcat(*X)
    qa = ca.vertcat(*[fqa(tg[k], X[k], thg[k], psg[k]) for k in range(len(tg))])
    xf = ca.DM(np.concatenate([sc.r_f, sc.v_f]))
    c_eq = (X[-1] - xf) / ca.DM(STATE_SCALE)          # eq. 3.51, terminal conditions
    c_ineq = S - qa                                   # epigraph of eq. 3.50: (Q alpha_T)^2 <= s
    if problem.qalpha_limit:                          # Table 3.1, one row per point (as lvlib.trajectory.vmc)
        c_ineq = ca.vertcat(c_ineq, 1.0 - qa / (problem.qalpha_max / LOAD_SCALE) ** 2)
    if problem.rate_max is not None:                  # the book's command-rate bound, exact (linear commands)
        dmax = ca.DM(problem.rate_max * np.diff(t_nodes))
        dth, dps = TH[1:] - TH[:-1], PS[1:] - PS[:-1]
        c_ineq = ca.vertcat(c_ineq, (dmax - dth) / dmax, (dmax + dth) / dmax, (dmax - dps) / dmax,
                            (dmax + dps) / dmax)
    w = ca.vertcat(TH, PS, S)
    lbx = np.concatenate([np.full(2 * N, -ANGLE_LIMIT), [0.0]])   # eq. 3.51: |theta|, |psi| < pi/2
    ubx = np.concatenate([np.full(2 * N, ANGLE_LIMIT), [np.inf]])
    b0 = problem.theta0_max                           # eq. 3.34-3.35
    for i in (0, N):
        lbx[i], ubx[i] = -b0, b0
    return dict(z=w, f=S, c_ineq=c_ineq, c_eq=c_eq, lbz=lbx, ubz=ubx, states=Xg, t_nodes=t_nodes,
                t_grid=tg, substeps=m)


def solve_dip(problem: TrajectoryProblem, n_nodes: int = 20, options: DIPOptions = DIPOptions(),
              guess=None) -> TrajectoryResult:
    """Solve the DIP load-relief problem (eq. 3.49-3.51) of a :class:`~lvlib.trajectory.problem.TrajectoryProblem`.

    Parameters
    ----------
    problem : TrajectoryProblem or Scenario
        The problem (a Scenario means ``TrajectoryProblem(sc)``).
    n_nodes : int
        Number of command nodes (>= 4), equally spaced from t_0 to t_f; 2 n_nodes + 1 decision
        variables.
    options : DIPOptions
        Problem and SLSQP options.
    guess : tuple of two arrays, optional
        ``(theta, psi)`` at the nodes [rad]; default :func:`lvlib.trajectory.guess.linear_guidance`.

    Returns
    -------
    TrajectoryResult
        ``method='dip'``.  ``nodal`` holds the flight quantities on the RK4 grid (the points where
        the objective is evaluated), ``cost_nodal`` their max Q alpha_T; ``wall_time`` covers
        building, compiling and solving (not the re-integration), ``solver_time`` the SLSQP call
        alone; ``info['cost_at_nodes']`` is the max over the command nodes only.  ``success`` =
        solver converged and the nodal constraints hold; :attr:`TrajectoryResult.terminal_ok` says
        whether the re-integrated flight meets Table 3.2.

    Raises
    ------
    ValueError
        If ``n_nodes`` is not an integer >= 4 or ``guess`` has the wrong shape.
    """
    import casadi as ca

    N = check_n_nodes(n_nodes)
    tic = time.perf_counter()
    problem = as_problem(problem)
    sc = problem.scenario
    nlp = build_dip_nlp(problem, N, options)
    t_nodes = nlp["t_nodes"]
    if guess is None:
        th0, ps0 = linear_guidance(sc, t_nodes)
    else:
        th0, ps0 = (np.asarray(a, float).ravel() for a in guess)
        if th0.shape != (N,) or ps0.shape != (N,):
            raise ValueError(f"guess must be two arrays of length {N}")
    th0 = np.clip(th0, nlp["lbz"][:N], nlp["ubz"][:N])
    ps0 = np.clip(ps0, nlp["lbz"][N:2 * N], nlp["ubz"][N:2 * N])
    fstates = ca.Function("states", [nlp["z"]], [nlp["states"]])
    try:
        Xg0 = np.asarray(fstates(np.concatenate([th0, ps0, [0.0]]))).T
        tg = nlp["t_grid"]
        thg0, psg0 = Guidance(t_nodes, th0, ps0, kind="linear")(tg)
        s0 = float(np.max(evaluate3(sc, tg, Xg0[:, :3], Xg0[:, 3:], thg0, psg0).qalpha) / LOAD_SCALE) ** 2
    except ValueError:    # the start leaves the model's range: start the epigraph variable at 1
        s0 = 1.0
    w0 = np.concatenate([th0, ps0, [s0]])
    problem = NLP(nlp["z"], nlp["f"], c_ineq=nlp["c_ineq"], c_eq=nlp["c_eq"], name=f"dip{N}", expand=_EXPAND)
    sol = problem.solve(w0, nlp["lbz"], nlp["ubz"], options=options.sqp)
    wall = time.perf_counter() - tic

    w = np.asarray(sol.z, float)
    th, ps = w[:N], w[N:2 * N]
    tg = nlp["t_grid"]
    guid = Guidance(t_nodes, th, ps, kind="linear")
    Xg = np.asarray(fstates(w)).T
    thg, psg = guid(tg)
    k_nodes = np.searchsorted(tg, t_nodes - 1e-9)
    info = {"t_grid": tg, "solver_time": float(sol.wall_time), "status": int(sol.status),
            "n_jev": int(sol.n_jev), "substeps": nlp["substeps"],
            "epigraph_cost": float(np.sqrt(max(w[-1], 0.0)) * LOAD_SCALE),
            "nodal_pos_error": float(np.linalg.norm(Xg[-1, :3] - sc.r_f)),
            "nodal_vel_error": float(np.linalg.norm(Xg[-1, 3:] - sc.v_f))}
    res = package_result(sc, "dip", N, tg, Xg[:, :3], Xg[:, 3:], thg, psg, guid, success=sol.success,
                         message=sol.message, constraint_violation=sol.violation, iterations=sol.iterations,
                         n_fev=sol.n_fev, wall_time=wall, reintegrate_flight=options.reintegrate, info=info,
                         solver_time=float(sol.wall_time))
    res.info["cost_at_nodes"] = float(np.max(res.nodal.qalpha[k_nodes]))
    return res
