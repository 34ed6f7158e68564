"""Sequential VMC: the constraint-correction QP (dissertation eq. 3.44-3.48) and the step 1-4 loop.

Step 1: initial subspace (reference point on the initial-velocity tangent, cubic prey; eq. 3.30-3.31).
Step 2: VMC optimization in the subspace (:meth:`lvlib.trajectory.vmc.VMCProblem.solve`); stop if feasible.
Step 3: constraint correction: the QP

    min 0.5 d^T d   s.t.   c_i + (dc_i/dX_s) d >= 0  (eq. 3.45, c >= 0 convention),   |d_j| <= Delta_j  (eq. 3.46)

over ``X_s = [v_2 .. v_(N-2), x_r, prey]`` (eq. 3.47, corrected to v_2 .. v_(N-2): the others are
computed), linearized at the current subspace solution; cost ignored; ``X_s <- X_s + d`` (eq. 3.48).
Step 4: VMC optimization in the new subspace from the corrected v; stop if feasible, else step 3.

Choices that the dissertation leaves open, stated here and in the book:

* the QP is written in the scaled variables of the compiled problem (v through ``w``, the reference point
  in 10 km, the prey correction in km), so that ``d^T d`` is not a sum of metres and pure numbers;
* the prey may be corrected through its node values (``VMCOptions(prey='nodes')``, the literal eq. 3.47)
  or through a few smooth modes ``(1 - tau^2)^2 P_k(tau)`` per axis (``prey='smooth'``, the default);
  both keep the 12 boundary conditions exactly;
* move limits: 30 % of the current value (the dissertation's) with floors (``CorrectionOptions``) for
  the reference point and the prey, since the Y prey values start at 0; for the PCP a box of
  ``floor_w`` whitened units (30 % of v ~ 1 would allow steps a thousand times larger than the
  linearization holds for); and a trust-region safeguard: a step that increases the subspace
  violation is rejected and the limits are halved (the dissertation always accepts);
* if the linearized constraints are incompatible within the move limits, one slack with an exact
  penalty relaxes them (the QP then returns the least-infeasible direction).
The QP is solved by cvxpy (Clarabel), built once with parameters and re-solved each iteration.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np

from lvlib.trajectory.problem import TrajectoryProblem
from lvlib.trajectory.result import TrajectoryResult
from lvlib.trajectory.scaling import LOAD_SCALE, VMC_PREY_SCALE, VMC_REFERENCE_POINT_SCALE
from lvlib.trajectory.vmc import Subspace, VMCOptions, VMCProblem, VMCSolution
from lvlib.util.checks import check_int, check_real
from lvlib.util.jitter import perturb

__all__ = ["CorrectionOptions", "CorrectionQP", "solve_svmc", "svmc_from_problem"]

#: the constraint-correction QP's default cvxpy solver (a requirement of cvxpy >= 1.4, always installed with it)
DEFAULT_SOLVER = "CLARABEL"


@dataclass(frozen=True)
class CorrectionOptions:
    """Settings of the constraint-correction loop.

    Attributes
    ----------
    max_iter : int
        Largest number of correction steps (QP + VMC re-solve).
    move_fraction : float
        Move limit as a fraction of the current value (eq. 3.46; the dissertation: 0.3).
    floor_w : float
        Move-limit floor of the scaled PCP variables w (one unit ~ one constraint tolerance).
    floor_xr : float
        Move-limit floor of the reference point [m].
    floor_c : float
        Move-limit floor of the prey-correction variables [m].
    shrink, grow : float
        Trust-region factors after a rejected / accepted step.
    penalty : float
        Weight of the QP's elastic slack.
    solver : str
        cvxpy solver name (any case, as cvxpy takes it), one of ``cvxpy.installed_solvers()``.
    improve_steps : int
        Cost-improvement steps after feasibility (0 = the dissertation's algorithm, which stops at the
        first feasible subspace); each linearizes the load and the constraints at the current feasible
        solution and moves the subspace to lower the load (an SLP step with the same move limits, in
        the spirit of the cost-improving second step of {cite}`xu2012sequential`), then re-solves the
        VMC; a step is kept only if the new subspace solution is feasible and cheaper.
    improve_rtol : float
        Stop improving when a kept step lowers the cost by less than this fraction.
    regularization : float
        Weight of 0.5 |d|^2 in the improvement QP.
    restore_steps : int
        Correction steps allowed after an improvement step to regain feasibility.

    Raises
    ------
    TypeError
        A count that is not an integer, a number that is not a real, ``solver`` not a str.
    ValueError
        ``max_iter``, ``improve_steps`` or ``restore_steps`` < 0; ``move_fraction`` outside (0, 1]; a
        floor, ``penalty`` or ``improve_rtol`` not finite and > 0; ``regularization`` not finite and >= 0;
        not ``0 < shrink < 1 < grow`` (finite); ``solver`` not installed (not in
        ``cvxpy.installed_solvers()``; cvxpy, and with it the check, is imported only for a solver other
        than the default CLARABEL, which cvxpy requires and so is always installed with it).
    """

    max_iter: int = 30
    move_fraction: float = 0.3
    floor_w: float = 3.0
    floor_xr: float = 1000.0
    floor_c: float = 500.0
    shrink: float = 0.5
    grow: float = 1.5
    penalty: float = 1e3
    solver: str = DEFAULT_SOLVER
    improve_steps: int = 0
    improve_rtol: float = 1e-3
    regularization: float = 0.1
    restore_steps: int = 3

    def __post_init__(self):
        check_int(self.max_iter, "CorrectionOptions: max_iter", lo=0)
        check_real(self.move_fraction, "CorrectionOptions: move_fraction", lo=0.0, hi=1.0, lo_open=True)
        for name in ("floor_w", "floor_xr", "floor_c"):
            check_real(getattr(self, name), f"CorrectionOptions: {name}", lo=0.0, lo_open=True)
        check_real(self.shrink, "CorrectionOptions: shrink", lo=0.0, hi=1.0, lo_open=True, hi_open=True)
        check_real(self.grow, "CorrectionOptions: grow", lo=1.0, lo_open=True)
        check_real(self.penalty, "CorrectionOptions: penalty", lo=0.0, lo_open=True)
        if not isinstance(self.solver, str):
            raise TypeError(f"CorrectionOptions: solver must be a cvxpy solver name (str), "
                            f"got {type(self.solver).__name__}")
        if self.solver.upper() != DEFAULT_SOLVER:
            # cvxpy (1.2 s to import) only for another solver: the default is one of cvxpy's own requirements,
            # and the default options are built when lvlib is imported
            import cvxpy as cp

            installed = cp.installed_solvers()
            if self.solver.upper() not in installed:       # cvxpy's solve() upper-cases the name too
                raise ValueError(f"CorrectionOptions: solver {self.solver!r} is not an installed cvxpy solver; "
                                 f"installed: {', '.join(installed)}")
        check_int(self.improve_steps, "CorrectionOptions: improve_steps", lo=0)
        check_real(self.improve_rtol, "CorrectionOptions: improve_rtol", lo=0.0, lo_open=True)
        check_real(self.regularization, "CorrectionOptions: regularization", lo=0.0)
        check_int(self.restore_steps, "CorrectionOptions: restore_steps", lo=0)


class CorrectionQP:
    """The QP of eq. 3.44-3.46 for one compiled VMC problem, built once (cvxpy parameters).

    Parameters
    ----------
    prob : VMCProblem
        The compiled subspace problem.
    options : CorrectionOptions
        Move limits, penalty, solver.
    """

    def __init__(self, prob: VMCProblem, options: CorrectionOptions = CorrectionOptions()):
        import cvxpy as cp

        if not isinstance(prob, VMCProblem):
            raise TypeError(f"prob: expected a VMCProblem, got {type(prob).__name__}")
        if not isinstance(options, CorrectionOptions):
            raise TypeError(f"options: expected CorrectionOptions, got {type(options).__name__}")
        self.prob, self.options = prob, options
        n = prob.nu + 3 + 3 * prob.n_c
        m = prob.n_cons
        self.n, self.m = n, m
        self.d = cp.Variable(n)
        self.sig = cp.Variable(nonneg=True)
        self.J = cp.Parameter((m, n))
        self.c = cp.Parameter(m)
        self.lim = cp.Parameter(n, nonneg=True)
        cons = [self.c + self.J @ self.d + self.sig >= 0, cp.abs(self.d) <= self.lim]
        self.qp = cp.Problem(cp.Minimize(0.5 * cp.sum_squares(self.d) + options.penalty * self.sig), cons)
        # cost-improvement QP: min S' + mu/2 |d|^2 s.t. linearized loads <= S', constraints, move limits
        self.Jq = cp.Parameter((prob.n_nodes, n))
        self.q = cp.Parameter(prob.n_nodes)
        self.Snew = cp.Variable()
        cons_i = [self.c + self.J @ self.d + self.sig >= 0, cp.abs(self.d) <= self.lim,
                  self.q + self.Jq @ self.d <= self.Snew]
        self.qp_improve = cp.Problem(cp.Minimize(self.Snew + 0.5 * options.regularization * cp.sum_squares(self.d)
                                                 + options.penalty * self.sig), cons_i)

    def limits(self, u, sub: Subspace, scale: float = 1.0) -> np.ndarray:
        """Move limits (eq. 3.46) in the QP's scaled variables.

        Parameters
        ----------
        u : array_like, shape (nu,)
            Free PCP values (their limit is the floor ``floor_w`` in whitened units).
        sub : Subspace
            The current subspace (30 % of its scaled values, with floors).
        scale : float
            Trust-region factor applied to every limit.

        Returns
        -------
        numpy.ndarray, shape (nu + 3 + 3 n_c,)
            Limits on ``|d|``.
        """
        o, p = self.options, self.prob
        lw = np.full(p.nu, o.floor_w)
        pv = sub.vector()
        lxr = np.maximum(o.move_fraction * np.abs(pv[:3]), o.floor_xr / VMC_REFERENCE_POINT_SCALE)
        lc = np.maximum(o.move_fraction * np.abs(pv[3:]), o.floor_c / VMC_PREY_SCALE)
        return scale * np.concatenate([lw, lxr, lc])

    def step(self, u, sub: Subspace, scale: float = 1.0, improve: bool = False):
        """Solve the correction QP (or, with ``improve``, the cost-improvement QP), linearized at a point.

        Parameters
        ----------
        u : array_like, shape (nu,)
            Free PCP values.
        sub : Subspace
            The current subspace.
        scale : float
            Trust-region factor on the move limits.
        improve : bool
            Minimize the linearized load instead of ``|d|^2`` (cost-improvement step).

        Returns
        -------
        u_new : numpy.ndarray
            Corrected PCP values.
        sub_new : Subspace
            Corrected subspace (eq. 3.48).
        info : dict
            QP status, slack, step norm, QP time and predicted violation.

        Raises
        ------
        RuntimeError
            If the QP solver returns no solution or gives up (cvxpy's ``SolverError``).
        """
        p = self.prob
        c, Jup = p.constraints(u, sub)                 # Jacobian w.r.t. [u, p]
        A = p.precondition(u, sub)                     # whitened v-steps: dv = A dw
        Jw = Jup.copy()
        Jw[:, :p.nu] = Jup[:, :p.nu] @ A
        self.J.value = perturb(Jw, "qp", zeros=False)       # perturb: the identity unless a harness asks for it
        self.c.value = perturb(c, "qp", zeros=False)
        self.lim.value = self.limits(u, sub, scale)
        qp = self.qp
        if improve:
            q, Jq = p.load(u, sub)
            Jqw = Jq.copy()
            Jqw[:, :p.nu] = Jq[:, :p.nu] @ A
            self.q.value, self.Jq.value = q, Jqw
            qp = self.qp_improve
        from cvxpy.error import SolverError

        tic = time.perf_counter()
        try:
            qp.solve(solver=self.options.solver)
        except SolverError as exc:        # the solver gave up: reported like a QP without solution
            raise RuntimeError(f"constraint-correction QP failed: {self.options.solver} gave up ({exc})") from exc
        wall = time.perf_counter() - tic
        if self.d.value is None:
            raise RuntimeError(f"constraint-correction QP failed: {qp.status}")
        d = np.asarray(self.d.value, float)
        u_new = np.asarray(u) + A @ d[:p.nu]
        sub_new = Subspace.from_vector(sub.vector() + d[p.nu:])
        info = dict(status=qp.status, slack=float(self.sig.value), step_norm=float(np.linalg.norm(d)),
                    qp_time=wall, predicted_violation=float(max(0.0, np.max(-(c + Jw @ d)))))
        return u_new, sub_new, info


def svmc_from_problem(prob: VMCProblem, qp: CorrectionQP | None = None,
                      options: CorrectionOptions = CorrectionOptions(), subspace: Subspace | None = None,
                      u0=None) -> TrajectoryResult:
    """Run the sequential VMC (steps 1-4) on a compiled problem (see :func:`solve_svmc`).

    Parameters
    ----------
    prob : VMCProblem
        The compiled subspace problem (reused across calls).
    qp : CorrectionQP, optional
        The correction QP; default one cached on ``prob`` per ``options``.
    options : CorrectionOptions
        Correction-loop settings.
    subspace : Subspace, optional
        Initial subspace; default ``prob.initial_subspace()``.
    u0 : array_like, optional
        Initial free PCP values; default 1.

    Returns
    -------
    TrajectoryResult
        ``method='svmc'``; ``success`` = the final subspace solution meets eq. 3.43;
        ``info['history']`` lists every step, ``info['corrections']`` and ``info['improvements']``
        count them; ``wall_time`` and ``solver_time`` cover the loop (SLSQP solves and correction QPs; the
        compilation of ``prob`` excluded, and the first call's build of the correction QP included).
    """
    if not isinstance(prob, VMCProblem):
        raise TypeError(f"prob: expected a VMCProblem, got {type(prob).__name__}")
    if not isinstance(options, CorrectionOptions):
        raise TypeError(f"options: expected CorrectionOptions, got {type(options).__name__}")
    if qp is not None and not (isinstance(qp, CorrectionQP) and qp.prob is prob):
        raise ValueError("qp: must be a CorrectionQP built for this prob")
    tic = time.perf_counter()
    if qp is None:                      # one QP per (problem, options), reused across calls
        cache = prob.qp_cache
        qp = cache.get(options)
        if qp is None:
            qp = cache[options] = CorrectionQP(prob, options)
    sub = prob.initial_subspace() if subspace is None else subspace
    sol: VMCSolution = prob.solve(sub, u0)                                   # steps 1-2
    hist = [dict(iter=0, phase="vmc", violation=sol.violation, cost=float(np.sqrt(sol.S)) * LOAD_SCALE, accepted=True,
                 sqp_iterations=sol.iterations, scale=1.0)]
    n_it, n_fev, scale = sol.iterations, sol.n_fev, 1.0
    errors: list[str] = []              # QP failures end a loop; they are reported in the message
    k = 0
    while not sol.success and k < options.max_iter:                         # steps 3-4
        k += 1
        try:
            u_new, sub_new, qinfo = qp.step(sol.u, sol.subspace, scale)
        except (RuntimeError, ValueError) as exc:
            hist.append(dict(iter=k, phase="correct", violation=sol.violation, cost=float("nan"), accepted=False,
                             sqp_iterations=0, scale=scale, error=str(exc)))
            errors.append(f"correction step {k}: {exc}")
            break
        new = prob.solve(sub_new, u_new)
        n_it += new.iterations
        n_fev += new.n_fev
        accepted = bool(new.success or new.violation < sol.violation)
        hist.append(dict(iter=k, phase="correct", violation=new.violation, cost=float(np.sqrt(new.S)) * LOAD_SCALE,
                         accepted=accepted,
                         sqp_iterations=new.iterations, scale=scale, **qinfo))
        if accepted:
            sol = new
            scale = min(scale * options.grow, 1.0)
        else:
            scale *= options.shrink
    n_corr = k
    # optional cost improvement (not in the dissertation): SLP steps between feasible subspaces
    scale, kept = 1.0, 0
    j = 0
    while sol.success and j < options.improve_steps and scale > 1e-3:
        j += 1
        try:
            u_new, sub_new, qinfo = qp.step(sol.u, sol.subspace, scale, improve=True)
        except (RuntimeError, ValueError) as exc:
            hist.append(dict(iter=k + j, phase="improve", violation=sol.violation, cost=float("nan"),
                             accepted=False, sqp_iterations=0, scale=scale, error=str(exc)))
            errors.append(f"improvement step {j}: {exc}")
            break
        new = prob.solve(sub_new, u_new)
        n_it += new.iterations
        n_fev += new.n_fev
        r = 0
        while not new.success and r < options.restore_steps and new.violation < 10.0:
            # feasibility restoration: correction steps (cost ignored) from the improved subspace
            r += 1
            try:
                u_r, sub_r, _ = qp.step(new.u, new.subspace, 1.0)
            except (RuntimeError, ValueError) as exc:
                errors.append(f"restoration after improvement step {j}: {exc}")
                break
            cand = prob.solve(sub_r, u_r)
            n_it += cand.iterations
            n_fev += cand.n_fev
            if cand.violation < new.violation:
                new = cand
            else:
                break
        qinfo["restorations"] = r
        accepted = bool(new.success and new.S < sol.S)
        hist.append(dict(iter=k + j, phase="improve", violation=new.violation, cost=float(np.sqrt(new.S)) * LOAD_SCALE,
                         accepted=accepted, sqp_iterations=new.iterations, scale=scale, **qinfo))
        if accepted:
            gain = 1.0 - np.sqrt(new.S / sol.S)
            sol, kept = new, kept + 1
            scale = min(scale * options.grow, 1.0)
            if gain < options.improve_rtol:
                break
        else:
            scale *= options.shrink
    wall = time.perf_counter() - tic
    msg = (f"feasible subspace found after {n_corr} correction step(s)" if sol.success else
           f"no feasible subspace after {n_corr} correction step(s): {sol.message}")
    if kept:
        msg += f"; {kept} cost-improvement step(s) kept"
    if errors:
        msg += "; QP failures: " + "; ".join(errors)
    return prob.result(sol, method="svmc", wall_time=wall, solver_time=wall, iterations=n_it, n_fev=n_fev,
                       info={"history": hist, "corrections": n_corr, "improvements": kept, "qp_errors": errors},
                       message=msg)


def solve_svmc(problem: TrajectoryProblem, n_nodes: int = 20, options: VMCOptions = VMCOptions(),
               correction: CorrectionOptions = CorrectionOptions(), k: float | None = None,
               subspace: Subspace | None = None) -> TrajectoryResult:
    """Sequential VMC (section 3.2.4, steps 1-4) for a scenario.

    Parameters
    ----------
    problem : TrajectoryProblem or Scenario
        The problem (a Scenario means ``TrajectoryProblem(sc)``).
    n_nodes : int
        Number of LGL nodes (>= 5; LGL order ``n_nodes - 1``).
    options : VMCOptions
        Subspace-problem options.
    correction : CorrectionOptions
        Correction-loop settings.
    k : float, optional
        Scale factor of the initial reference point (eq. 3.30) [s]; default ``options.k_ref``.
    subspace : Subspace, optional
        Initial subspace (overrides ``k``).

    Returns
    -------
    TrajectoryResult
        ``method='svmc'``; ``info['history']`` lists every correction step (violation, cost,
        accepted, SQP iterations, QP status); ``wall_time`` is the whole call until the nodal
        solution (compiling the subspace problem, ``info['build_time']``, and the loop),
        ``solver_time`` the loop alone.
    """
    tic = time.perf_counter()
    prob = VMCProblem(problem, n_nodes, options)
    build = time.perf_counter() - tic
    sub = subspace if subspace is not None else (prob.initial_subspace(k) if k is not None else None)
    res = svmc_from_problem(prob, None, correction, sub)
    res.info["build_time"] = build
    return replace(res, wall_time=build + res.wall_time)
