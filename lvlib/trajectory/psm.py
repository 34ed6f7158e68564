"""Legendre pseudospectral method (PSM), dissertation section 3.2.5, eq. 3.52-3.54.

The decision vector is the position at the ``N`` Legendre-Gauss-Lobatto nodes,
``U_PSM = [(X_1, Y_1, Z_1), ..., (X_N, Y_N, Z_N)]`` (eq. 3.52, 3N variables)
{cite}`elnagar1995pseudospectral`.  The trajectory is the degree N-1 polynomial through them;
velocity and acceleration at the nodes follow from the LGL differentiation matrix ``D`` (eq. 3.14,
:mod:`lvlib.trajectory.lgl`), and the guidance from the inversion of eq. 3.18 (eq. 3.22-3.23,
:func:`lvlib.models.dynamics.attitude_from_acceleration`):

    theta = atan2(-Z'', sqrt((X'' + g)^2 + Y''^2)),   psi = atan2(Y'', X'' + g),

the attitude of the required specific force ``r'' + g e_X``.  It equals eq. 3.22,
``asin(-m Z''/f_x)``, wherever the thrust magnitude is consistent (``|r'' + g e_X| = f_x/m``) and,
unlike it, is smooth everywhere; the printed form is available as ``PSMOptions(inversion='asin')``.

Positions alone do not make a flyable trajectory: with a predetermined thrust the magnitude of
``r'' + g e_X`` must equal ``f_x / m``.  Eq. 3.54 lists only the boundary conditions and the angle
ranges; for the comparison to be of the same problem as VMC we impose VMC's constraint set
(eq. 3.33-3.41), i.e. additionally ``|Vdot - Vdot^d| <= 1 m/s^2`` (eq. 3.33, with Vdot = v.a/|v|
and Vdot^d = f_x (e_b . v)/(m |v|) - g Xdot/|v|, the exact eq. 3.24 for the model of eq. 3.18), and the
rest of the one problem every method solves (:class:`~lvlib.trajectory.problem.TrajectoryProblem`):
``|theta(t_0)|, |psi(t_0)| <= 5 deg`` (eq. 3.34-3.35), the load limit of Table 3.1 at every node and
the command-rate bound at the nodes (the derivative of the nodal commands' LGL polynomial, eq. 3.14).
Like VMC, the method is therefore
dynamically consistent only to that tolerance, and only at the nodes: always look at the
re-integrated cost and terminal errors.

Objective: epigraph of eq. 3.53 in squared form, minimize ``S`` s.t. ``(Q alpha_T)^2 <= S`` at the
nodes [(kPa rad)^2].  Start: VMC's cubic prey (eq. 3.31, :func:`lvlib.trajectory.boundary.hermite_prey`)
at the nodes.  Solved by the shared SQP solver (:mod:`lvlib.trajectory.sqp`, CasADi exact first
derivatives + SLSQP), the same solver, tolerances and derivative strategy as VMC and DIP.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from lvlib.models.backend import CASADI
from lvlib.models.dynamics import attitude_from_acceleration, body_air_velocity, forces3, qalpha_squared_symbolic
from lvlib.models.frames import body_axis
from lvlib.trajectory.boundary import check_n_nodes, hermite_prey
from lvlib.trajectory.lgl import lgl, time_nodes
from lvlib.trajectory.problem import TrajectoryProblem, as_problem
from lvlib.trajectory.result import Guidance, TrajectoryResult, package_result
from lvlib.trajectory.scaling import ANGLE_LIMIT, LOAD_SCALE, PSM_ACCEL_SCALE, PSM_POSITION_SCALE, PSM_VELOCITY_SCALE
from lvlib.trajectory.sqp import NLP, SQPOptions
from lvlib.util.checks import check_bool, check_choice, check_real

__all__ = ["PSMOptions", "solve_psm", "node_derivatives", "build_psm_nlp"]


@dataclass(frozen=True)
class PSMOptions:
    """Options of :func:`solve_psm`.

    Attributes
    ----------
    vdot_tol : float
        Bound on |Vdot - Vdot^d| at the nodes [m/s^2] (eq. 3.33: 1).
    inversion : {'direction', 'asin'}
        'direction' (default): theta = atan2(-Z'', sqrt((X'' + g)^2 + Y''^2)), the pitch of the
        required specific force r'' + g e_X, equal to eq. 3.22 wherever the thrust magnitude is
        consistent (|r'' + g e_X| = f_x/m) and smooth everywhere; 'asin': eq. 3.22 as printed,
        asin(-m Z''/f_x), which has no derivative where |m Z''/f_x| >= 1 (where SLSQP's first
        iterates from the prey land).
    asin_clip : float
        With ``inversion='asin'``, the sine is clipped to ``[-asin_clip, asin_clip]`` (strictly
        inside 1, so that the derivative stays finite: asin'(1) * 0 would be NaN).
    interpolation : {'lagrange', 'pchip', 'linear'}
        Guidance between nodes: the LGL polynomial (default), monotone cubic or linear (see
        :class:`lvlib.trajectory.result.Guidance`).
    reintegrate : bool
        Fly the solution through eq. 3.18 with the adaptive integrator afterwards.
    sqp : SQPOptions
        The shared SLSQP settings (as for VMC and DIP).

    Raises
    ------
    TypeError
        A number that is not a real, a choice that is not a str, ``reintegrate`` not a bool or ``sqp`` not
        an SQPOptions.
    ValueError
        Values outside their ranges: ``vdot_tol`` not finite and > 0, ``asin_clip`` outside (0, 1) (with
        either inversion), ``inversion`` or ``interpolation`` not one of their choices.
    """

    vdot_tol: float = 1.0
    inversion: str = "direction"
    asin_clip: float = 1.0 - 1e-9
    interpolation: str = "lagrange"
    reintegrate: bool = True
    sqp: SQPOptions = field(default_factory=SQPOptions)

    def __post_init__(self):
        check_real(self.vdot_tol, "PSMOptions: vdot_tol", lo=0.0, lo_open=True)
        check_choice(self.inversion, "PSMOptions: inversion", ("direction", "asin"))
        check_real(self.asin_clip, "PSMOptions: asin_clip", lo=0.0, hi=1.0, lo_open=True, hi_open=True)
        check_choice(self.interpolation, "PSMOptions: interpolation", ("lagrange", "pchip", "linear"))
        check_bool(self.reintegrate, "PSMOptions: reintegrate")
        if not isinstance(self.sqp, SQPOptions):
            raise TypeError(f"PSMOptions: sqp must be an SQPOptions, got {type(self.sqp).__name__}")


def node_derivatives(R, t0: float, tf: float):
    """Velocity and acceleration at the LGL nodes of the polynomial through the node values (eq. 3.14).

    Parameters
    ----------
    R : numpy.ndarray or casadi matrix, shape (n, k)
        Values at the n ascending LGL nodes of [t0, tf], any number of columns.
    t0, tf : float
        Time interval [s].

    Returns
    -------
    Rdot, Rddot
        ``(2/(tf-t0)) D R`` and ``(2/(tf-t0))^2 D^2 R``, of ``R``'s type and shape.

    Raises
    ------
    ValueError
        With fewer than 2 nodes.
    """
    n = R.shape[0]
    if n < 2:
        raise ValueError(f"R: need values at >= 2 nodes, got {n}")
    if not (np.isfinite(t0) and np.isfinite(tf)) or tf <= t0:
        raise ValueError(f"t0, tf: need finite t0 < tf, got t0={t0!r}, tf={tf!r}")
    _, _, D = lgl(n - 1)
    c = 2.0 / (tf - t0)
    if isinstance(R, np.ndarray):
        Rd = c * (D @ R)
        return Rd, c * (D @ Rd)
    import casadi as ca

    Dm = ca.DM(D)
    Rd = c * ca.mtimes(Dm, R)
    return Rd, c * ca.mtimes(Dm, Rd)


def build_psm_nlp(problem: TrajectoryProblem, n_nodes: int, options: PSMOptions = PSMOptions()) -> dict:
    """The PSM nonlinear program (eq. 3.52-3.54 with VMC's constraints) as CasADi expressions.

    Parameters
    ----------
    problem : TrajectoryProblem or Scenario
        The problem (a Scenario means ``TrajectoryProblem(sc)``).
    n_nodes : int
        Number of LGL nodes (>= 4), end points included.
    options : PSMOptions
        Problem options.

    Returns
    -------
    dict
        ``u`` (``[X_1, Y_1, Z_1, ..., X_n, Y_n, Z_n]`` in units of ``PSM_POSITION_SCALE``), ``S``
        (epigraph variable, (kPa rad)^2), ``f``, ``c_ineq`` (``>= 0``; the first ``n_epi`` rows are the
        epigraph), ``c_eq`` (``= 0``), the position box ``lbu``, ``ubu``, ``t_nodes``, and ``out``
        (expressions of r, v, theta, psi, (Q alpha_T)^2 at the nodes, physical units).

    Raises
    ------
    ValueError
        If ``n_nodes`` is not an integer >= 4.
    """
    import casadi as ca

    problem = as_problem(problem)
    sc = problem.scenario
    N = check_n_nodes(n_nodes)
    if not isinstance(options, PSMOptions):
        raise TypeError(f"options: expected PSMOptions, got {type(options).__name__}")
    bc = problem.boundary
    t0, tf = bc.t0, bc.tf
    tk = time_nodes(N - 1, t0, tf)
    g0 = sc.mission.g

    Z = ca.MX.sym("r", 3 * N)
    S = ca.MX.sym("s")
    R = PSM_POSITION_SCALE * ca.reshape(Z, 3, N).T   # (N, 3) [m]
    V, A = node_derivatives(R, t0, tf)               # (N, 3) [m/s], [m/s^2]

    # one node: guidance inversion (eq. 3.22-3.23), load and Vdot residual
    ts, rs, vs, acc = ca.SX.sym("t"), ca.SX.sym("r", 3), ca.SX.sym("v", 3), ca.SX.sym("a", 3)
    f0 = forces3(sc, ts, rs[0], (vs[0], vs[1], vs[2]), 0.0, 0.0, CASADI)   # f_x, m, Q: attitude-free
    fx, m = f0.f_x, f0.mass
    att = attitude_from_acceleration((acc[0], acc[1], acc[2]), fx, m, g0, form=options.inversion,
                                     clip=options.asin_clip if options.inversion == "asin" else None, xp=CASADI)
    th, ps = att.theta, att.psi
    qa2 = qalpha_squared_symbolic(f0.q, body_air_velocity(th, ps, f0.v_rel, CASADI)) / LOAD_SCALE**2
    Vn = ca.sqrt(ca.sumsqr(vs))
    ex, ey, ez = body_axis(th, ps, CASADI)
    vdot = ca.dot(vs, acc) / Vn                                          # eq. 3.27
    vdot_d = fx * (ex * vs[0] + ey * vs[1] + ez * vs[2]) / (m * Vn) - g0 * vs[0] / Vn   # eq. 3.24
    fnode = ca.Function("node", [ts, rs, vs, acc], [th, ps, qa2, vdot - vdot_d, att.s, att.axg])
    fmap = fnode.map(N)
    TH, PS, QA, DV, STH, AXG = fmap(ca.DM(tk).T, R.T, V.T, A.T)

    c_eq = ca.vertcat((R[0, :].T - ca.DM(bc.r0)) / PSM_POSITION_SCALE,          # eq. 3.38
                      (R[N - 1, :].T - ca.DM(bc.rf)) / PSM_POSITION_SCALE,      # eq. 3.40
                      (V[0, :].T - ca.DM(bc.v0)) / PSM_VELOCITY_SCALE,          # eq. 3.39
                      (V[N - 1, :].T - ca.DM(bc.vf)) / PSM_VELOCITY_SCALE)      # eq. 3.41
    tol = options.vdot_tol
    half = np.sin(ANGLE_LIMIT)
    c_ineq = [S - QA.T,                                      # epigraph of eq. 3.53: (Q alpha_T)^2 <= S
              (tol - DV.T) / PSM_ACCEL_SCALE, (tol + DV.T) / PSM_ACCEL_SCALE,   # eq. 3.33
              half - STH.T, half + STH.T,                    # eq. 3.36: |theta| < pi/2
              AXG.T / PSM_ACCEL_SCALE]                       # eq. 3.37: X'' + g > 0 <=> |psi| < pi/2
    b0 = problem.theta0_max
    c_ineq += [b0 - TH[0], b0 + TH[0], b0 - PS[0], b0 + PS[0]]            # eq. 3.34-3.35
    if problem.qalpha_limit:                                 # Table 3.1, one row per node (as VMC)
        c_ineq.append(1.0 - QA.T / (problem.qalpha_max / LOAD_SCALE) ** 2)
    if problem.rate_max is not None:                         # the book's rate bound, at the nodes (eq. 3.14)
        rm = problem.rate_max
        _, _, Dn = lgl(N - 1)
        D1 = ca.DM(2.0 / (tf - t0) * Dn)
        dth, dps = D1 @ TH.T, D1 @ PS.T
        c_ineq += [(rm - dth) / rm, (rm + dth) / rm, (rm - dps) / rm, (rm + dps) / rm]
    lbu = np.full(3 * N, -np.inf)
    ubu = np.full(3 * N, np.inf)
    # a box that keeps SLSQP's iterates inside the model's range (not active at the solutions)
    lbu[0::3], ubu[0::3] = 0.0, 80e3 / PSM_POSITION_SCALE                   # altitude 0-80 km
    lbu[1::3], ubu[1::3] = -20e3 / PSM_POSITION_SCALE, 20e3 / PSM_POSITION_SCALE   # cross-range +-20 km
    lbu[2::3], ubu[2::3] = -20e3 / PSM_POSITION_SCALE, 60e3 / PSM_POSITION_SCALE   # down-range -20 to 60 km
    return dict(u=Z, S=S, f=S, c_ineq=ca.vertcat(*c_ineq), c_eq=c_eq, lbu=lbu, ubu=ubu, t_nodes=tk,
                n_epi=N, out=(R, V, TH.T, PS.T, QA.T))


def solve_psm(problem: TrajectoryProblem, n_nodes: int = 20, options: PSMOptions = PSMOptions(),
              guess=None) -> TrajectoryResult:
    """Solve the PSM load-relief problem (eq. 3.52-3.54 with VMC's constraints) on LGL nodes.

    Parameters
    ----------
    problem : TrajectoryProblem or Scenario
        The problem (a Scenario means ``TrajectoryProblem(sc)``).
    n_nodes : int
        Number of LGL nodes (>= 4), both end points included; 3 n_nodes + 1 variables.
    options : PSMOptions
        Problem and SLSQP options.
    guess : array_like, shape (n_nodes, 3), optional
        Positions [m] at the LGL node times; default the cubic prey
        (:func:`lvlib.trajectory.boundary.hermite_prey`).

    Returns
    -------
    TrajectoryResult
        ``method='psm'``; ``nodal`` at the LGL nodes, ``cost_nodal`` their max Q alpha_T.
        ``wall_time`` covers building, compiling and solving (not the re-integration),
        ``solver_time`` the SLSQP call alone.  ``success`` = solver converged and the nodal
        constraints hold; :attr:`TrajectoryResult.terminal_ok` whether the re-integrated flight meets
        Table 3.2.

    Raises
    ------
    ValueError
        If ``n_nodes`` is not an integer >= 4 or ``guess`` is not a finite (n_nodes, 3) array.
    """
    import casadi as ca

    N = check_n_nodes(n_nodes)
    tic = time.perf_counter()
    problem = as_problem(problem)
    sc = problem.scenario
    nlp = build_psm_nlp(problem, N, options)
    tk = nlp["t_nodes"]
    R0 = hermite_prey(problem.boundary, tk)[0] if guess is None else np.asarray(guess, float)
    if R0.shape != (N, 3) or not np.all(np.isfinite(R0)):
        raise ValueError(f"guess must be a finite ({N}, 3) array of positions")
    U, S = nlp["u"], nlp["S"]
    nu = 3 * N
    fout = ca.Function("out", [U], list(nlp["out"]))
    u0 = np.clip((R0 / PSM_POSITION_SCALE).ravel(), nlp["lbu"], nlp["ubu"])
    qa0 = np.asarray(fout(u0)[4]).ravel()
    S0 = float(np.max(qa0)) if np.all(np.isfinite(qa0)) else 1.0
    lbz = np.concatenate([nlp["lbu"], [0.0]])
    ubz = np.concatenate([nlp["ubu"], [np.inf]])
    problem = NLP(ca.vertcat(U, S), S, c_ineq=nlp["c_ineq"], c_eq=nlp["c_eq"], name=f"psm{N}", expand=True)
    sol = problem.solve(np.concatenate([u0, [S0]]), lbz, ubz, options=options.sqp)
    u_opt = sol.z[:nu]
    wall = time.perf_counter() - tic

    R, V, TH, PS, _ = (np.asarray(a, float) for a in fout(u_opt))
    th, ps = TH.ravel(), PS.ravel()
    guid = Guidance(tk, th, ps, kind=options.interpolation)
    info = {"solver_time": float(sol.wall_time), "status": int(sol.status), "n_jev": int(sol.n_jev),
            "epigraph_cost": float(np.sqrt(max(sol.z[-1], 0.0)) * LOAD_SCALE)}
    return package_result(sc, "psm", N, tk, R, V, th, ps, guid, success=sol.success, message=sol.message,
                          constraint_violation=sol.violation, iterations=sol.iterations, n_fev=sol.n_fev,
                          wall_time=wall, reintegrate_flight=options.reintegrate, info=info,
                          solver_time=float(sol.wall_time))
