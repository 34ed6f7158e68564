"""Stability of the sampled scheduled loop beyond frozen time: plant and controller both varying.

The loop the 6-DOF flight steps (:mod:`lvlib.scheduling.discrete`): at ``t_k = t_0 + k dt`` the
attitude is measured, the controller ``K(t_k)`` of eq. 4.38 (interpolated, then Tustin-discretized)
computes ``u_k``, and ``u_k`` is held from ``t_k+1`` to ``t_k+2`` (zero-order hold, one sample of
delay).  With the plant of eq. 4.8 frozen over each sample (its ZOH discretization at ``t_k``) and the
reference at zero, the closed-loop state ``xi_k = [x_plant; x_K; u_held]`` obeys

    xi_k+1 = Phi_k xi_k,    Phi_k = [[P_k, 0, G_k], [Gam_y,k C, F_k, 0], [J_y,k C, H_k, 0]]

(``P_k, G_k``: ZOH plant; ``F_k, Gam_k, H_k, J_k``: the Tustin controller).  Frozen-time checks ask
whether each ``Phi_k`` has spectral radius < 1; that does not make the product stable.  Two tests that
do speak to the product:

* :func:`common_lyapunov` -- a common quadratic Lyapunov function, ``P > 0`` with
  ``Phi_k^T P Phi_k - P < 0`` at every grid step (an LMI, solved with CVXPY and a solver it ships),
  which if feasible at *every* step of the flight proves stability for the sequence of matrices the
  sampled loop uses, whatever the order or rate of variation;
* :func:`transition_growth` -- the transition matrix ``Phi(k, i) = Phi_k-1 ... Phi_i`` computed
  directly: its norm from lift-off to burnout and its largest norm over sub-intervals.

Both depend on state coordinates (a norm, a conditioning bound on ``P``): :func:`closed_loop_steps`
returns the matrices in coordinates scaled by a constant, stated transform (see
:class:`ClosedLoopSteps`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import solve_discrete_lyapunov

from lvlib.scheduling.discrete import check_dt, tustin, zoh
from lvlib.scheduling.plant import ScheduledPlant, check_times
from lvlib.scheduling.polytopic import PolytopicController
from lvlib.scheduling.vertices import check_plant
from lvlib.util.checks import check_choice, check_int, check_real

__all__ = ["ClosedLoopSteps", "closed_loop_steps", "LyapunovResult", "common_lyapunov", "lyapunov_decrease",
           "TransitionGrowth", "transition_growth"]

#: solvers :func:`common_lyapunov` accepts (both ship with CVXPY)
LMI_SOLVERS: tuple[str, ...] = ("CLARABEL", "SCS")


@dataclass(frozen=True)
class ClosedLoopSteps:
    """Per-step closed-loop matrices of the sampled scheduled loop, in scaled coordinates.

    Attributes
    ----------
    t : numpy.ndarray
        Step times ``t_k`` [s], shape (N,).
    dt : float
        Sample period [s].
    Phi : numpy.ndarray
        ``T Phi_k T^-1`` [-], shape (N, m, m), read-only (``m = n_plant + n_K + 1``).
    T : numpy.ndarray
        The constant coordinate change ``z = T xi``, shape (m, m).
    scaling : str
        How ``T`` was chosen: ``"none"`` (identity) or ``"lyapunov"`` (``T = L^T`` with
        ``L L^T = P_ref``, the discrete Lyapunov solution ``Phi_ref^T P_ref Phi_ref - P_ref = -I`` of
        the step nearest ``t_ref``, normalized to ``lambda_min(P_ref) = 1``).
    t_ref : float
        Reference time of the scaling [s] (``nan`` for ``"none"``).
    n_plant, n_controller : int
        Orders of the plant and controller blocks.
    """

    t: np.ndarray
    dt: float
    Phi: np.ndarray
    T: np.ndarray
    scaling: str
    t_ref: float
    n_plant: int
    n_controller: int

    def __post_init__(self) -> None:
        check_dt(self.dt)
        check_choice(self.scaling, "scaling", ("none", "lyapunov"))
        tt = np.asarray(self.t, float)
        P = np.asarray(self.Phi, float)
        if tt.ndim != 1 or P.ndim != 3 or P.shape[0] != tt.size or P.shape[1] != P.shape[2]:
            raise ValueError(f"Phi must have shape (N, m, m) with N = len(t), got {P.shape} and {tt.shape}")
        if not np.all(np.isfinite(P)):
            raise ValueError("Phi must be finite")
        if np.shape(self.T) != P.shape[1:]:
            raise ValueError(f"T must have shape {P.shape[1:]}, got {np.shape(self.T)}")
        m = check_int(self.n_plant, "n_plant", lo=1) + check_int(self.n_controller, "n_controller", lo=1) + 1
        if m != P.shape[1]:
            raise ValueError(f"n_plant + n_controller + 1 must equal the order {P.shape[1]}, got {m}")
        for name, M in (("t", tt), ("Phi", P), ("T", np.asarray(self.T, float))):
            M = M.copy()
            M.setflags(write=False)
            object.__setattr__(self, name, M)

    @property
    def order(self) -> int:
        """Closed-loop order m."""
        return int(self.Phi.shape[1])

    def spectral_radius(self) -> np.ndarray:
        """Frozen-time spectral radius of each ``Phi_k`` [-] (coordinate-free), shape (N,)."""
        return np.max(np.abs(np.linalg.eigvals(self.Phi)), axis=1)

    def select(self, every: int) -> ClosedLoopSteps:
        """Every ``every``-th step (a coarser grid of the same matrices).

        Parameters
        ----------
        every : int
            Stride, >= 1.

        Returns
        -------
        ClosedLoopSteps
            Steps ``0, every, 2 every, ...`` and always the last.
        """
        every = check_int(every, "every", lo=1)
        idx = np.unique(np.r_[np.arange(0, self.t.size, every), self.t.size - 1])
        return ClosedLoopSteps(self.t[idx], self.dt, self.Phi[idx], self.T, self.scaling, self.t_ref, self.n_plant,
                               self.n_controller)


def closed_loop_steps(plant: ScheduledPlant, controller: PolytopicController, dt: float, t_start: float = 0.0,
                      t_end: float | None = None, scaling: str = "lyapunov",
                      t_ref: float | None = None) -> ClosedLoopSteps:
    """The nominal sampled closed loop at every step from ``t_start`` to ``t_end`` (one sample of delay).

    Parameters
    ----------
    plant : ScheduledPlant
        The plant along the flight (eq. 4.8 at each ``t_k``, ZOH over the sample).
    controller : PolytopicController
        The schedule (eq. 4.38), interpolated at ``t_k`` then Tustin-discretized (as the flight).
    dt : float
        Sample period [s].
    t_start : float
        First step [s].
    t_end : float, optional
        Last step [s] (default: the end of the flight).
    scaling : {"lyapunov", "none"}
        Constant coordinate change (:class:`ClosedLoopSteps`).
    t_ref : float, optional
        Reference time of the ``"lyapunov"`` scaling [s]; default the largest unstable pole ``t*``.

    Returns
    -------
    ClosedLoopSteps
        ``N = floor((t_end - t_start) / dt) + 1`` steps.

    Raises
    ------
    TypeError
        If ``plant`` or ``controller`` has the wrong type.
    ValueError
        Bad ``dt``, a span outside the flight, an unknown scaling, or a reference step that is not
        stable (no Lyapunov solution).
    """
    check_plant(plant)
    if not isinstance(controller, PolytopicController):
        raise TypeError(f"controller must be a PolytopicController, got {type(controller).__name__}")
    dt = check_dt(dt)
    scaling = check_choice(scaling, "scaling", ("none", "lyapunov"))
    lo, hi = plant.t_range
    t_end = hi if t_end is None else t_end
    t0, t1 = check_times([t_start, t_end], lo, hi, name="t_start, t_end")
    if not t1 > t0:
        raise ValueError(f"t_start, t_end: need t_start < t_end, got {t_start!r}, {t_end!r}")
    tk = t0 + dt * np.arange(int(np.floor((t1 - t0) / dt + 1e-9)) + 1)
    Ap, Bp, Cp, _ = plant.matrices(tk)
    Pp, Gp = zoh(Ap, Bp, dt)
    F, Gam, H, J = tustin(*controller.matrices(tk), dt)
    npl, nk = Ap.shape[1], F.shape[1]
    Phi = _closed_loop(Pp, Gp, F, Gam, H, J, Cp)
    m = Phi.shape[1]
    T = np.eye(m)
    tr = float("nan")
    if scaling == "lyapunov":
        tr = plant.t_star if t_ref is None else check_real(t_ref, "t_ref", lo, hi)
        k = int(np.argmin(np.abs(tk - tr)))
        tr = float(tk[k])
        if np.max(np.abs(np.linalg.eigvals(Phi[k]))) >= 1.0:
            raise ValueError(f"t_ref: the closed loop at {tr:g} s is not stable, no Lyapunov scaling")
        Pr = solve_discrete_lyapunov(Phi[k].T, np.eye(m))
        Pr = 0.5 * (Pr + Pr.T)
        Pr /= np.linalg.eigvalsh(Pr).min()
        T = np.linalg.cholesky(Pr).T
        Phi = T[None] @ np.linalg.solve(T.T[None], np.swapaxes(Phi, 1, 2)).swapaxes(1, 2)
    return ClosedLoopSteps(tk, dt, Phi, T, scaling, tr, npl, nk)


def _closed_loop(Pp: np.ndarray, Gp: np.ndarray, F: np.ndarray, Gam: np.ndarray, H: np.ndarray, J: np.ndarray,
                 Cp: np.ndarray) -> np.ndarray:
    """Stack ``Phi_k`` from the ZOH plant and the Tustin controller (state ``[x_plant; x_K; u_held]``)."""
    N, npl, nk = Pp.shape[0], Pp.shape[1], F.shape[1]
    m = npl + nk + 1
    Phi = np.zeros((N, m, m))
    Phi[:, :npl, :npl] = Pp
    Phi[:, :npl, m - 1] = Gp[:, :, 0]                       # plant driven by the held command
    Phi[:, npl:npl + nk, :npl] = Gam[:, :, 1:2] @ Cp         # controller reads y_k = C x_plant
    Phi[:, npl:npl + nk, npl:npl + nk] = F
    Phi[:, m - 1, :npl] = J[:, 0, 1:2] * Cp                  # the new command u_k, held next sample
    Phi[:, m - 1, npl:npl + nk] = H[:, 0, :]
    return Phi


@dataclass(frozen=True)
class LyapunovResult:
    """A common quadratic Lyapunov function searched over a grid of steps (:func:`common_lyapunov`).

    The LMI, in the scaled coordinates of the steps: find a symmetric ``P`` with ``I <= P <= cond_max I``
    and ``Phi_k^T P Phi_k <= (1 - 2 a dt) P`` at every grid step, ``a`` the required decay rate of
    ``V(z) = z^T P z`` [1/s].  Feasible means ``V`` decreases at every grid step by at least that rate,
    whatever the order in which the steps follow one another.

    Attributes
    ----------
    t : numpy.ndarray
        Grid times [s].
    decay : float
        Required decay rate ``a`` [1/s].
    feasible : bool
        Whether the solver found such a ``P`` (status ``optimal``).
    P : numpy.ndarray
        The solution (``nan`` if none), shape (m, m).
    cond_max : float
        Bound on the condition number of ``P`` [-].
    solver : str
        CVXPY solver.
    status : str
        Solver status (``optimal``, ``infeasible``, ``optimal_inaccurate``, ``error: ...``).
    solve_s : float
        Wall-clock time of the solve [s].
    """

    t: np.ndarray
    decay: float
    feasible: bool
    P: np.ndarray
    cond_max: float
    solver: str
    status: str
    solve_s: float


def common_lyapunov(steps: ClosedLoopSteps, decay: float = 0.01, cond_max: float = 1e4,
                    solver: str = "CLARABEL") -> LyapunovResult:
    """Search a common quadratic Lyapunov function for the grid of steps given (a feasibility LMI, CVXPY).

    Parameters
    ----------
    steps : ClosedLoopSteps
        The grid (e.g. :meth:`ClosedLoopSteps.select` of the flight's steps).
    decay : float
        Required decay rate ``a`` of ``V`` [1/s], >= 0 and < ``1 / (2 dt)``.
    cond_max : float
        Upper bound on ``P`` (its lower bound is ``I``): the largest condition number allowed, > 1.
    solver : {"CLARABEL", "SCS"}
        CVXPY solver (both ship with CVXPY).

    Returns
    -------
    LyapunovResult
        ``feasible`` only for an ``optimal`` status (an inaccurate solution is not a certificate; check any
        ``P`` with :func:`lyapunov_decrease`).

    Raises
    ------
    TypeError
        If ``steps`` is not a :class:`ClosedLoopSteps`.
    ValueError
        Bad ``decay``, ``cond_max`` or ``solver``.
    """
    import time

    import cvxpy as cp

    if not isinstance(steps, ClosedLoopSteps):
        raise TypeError(f"steps must be a ClosedLoopSteps, got {type(steps).__name__}")
    decay = check_real(decay, "decay", lo=0.0, hi=0.5 / steps.dt, hi_open=True)
    cond_max = check_real(cond_max, "cond_max", lo=1.0, lo_open=True)
    solver = check_choice(solver, "solver", LMI_SOLVERS)
    m = steps.order
    eye = np.eye(m)
    iu = np.triu_indices(m)
    nv = iu[0].size
    E = np.zeros((m * m, nv))                  # vec(P) = E p, p the upper triangle of P
    E[iu[0] * m + iu[1], np.arange(nv)] = 1.0
    E[iu[1] * m + iu[0], np.arange(nv)] = 1.0
    p = cp.Variable(nv)
    P = cp.reshape(E @ p, (m, m), order="C")
    cons = [P >> eye, P << cond_max * eye]
    shrink = (1.0 - 2.0 * decay * steps.dt) * np.eye(m * m)
    for Ph in steps.Phi:
        # vec(Phi^T P Phi - (1 - 2 a dt) P) = (Phi^T kron Phi^T - (1 - 2 a dt) I) vec(P): one constant matrix
        M = cp.reshape(((np.kron(Ph.T, Ph.T) - shrink) @ E) @ p, (m, m), order="C")
        cons.append(0.5 * (M + M.T) << 0)
    prob = cp.Problem(cp.Minimize(0), cons)
    tic = time.perf_counter()
    try:
        prob.solve(solver=solver)
    except cp.error.SolverError as exc:
        return LyapunovResult(steps.t, decay, False, np.full((m, m), np.nan), cond_max, solver, f"error: {exc}",
                              time.perf_counter() - tic)
    sec = time.perf_counter() - tic
    has = prob.status in ("optimal", "optimal_inaccurate") and p.value is not None
    return LyapunovResult(steps.t, decay, prob.status == "optimal",
                          (E @ p.value).reshape(m, m) if has else np.full((m, m), np.nan), cond_max, solver,
                          str(prob.status), sec)


def lyapunov_decrease(steps: ClosedLoopSteps, P: np.ndarray) -> np.ndarray:
    """Growth rate of ``V(z) = z^T P z`` at every step, ``log(lambda_max(P^-1 Phi_k^T P Phi_k)) / (2 dt)`` [1/s].

    The check of a ``P`` off its grid: all negative means ``sqrt(V)`` shrinks at every step, and the
    largest value bounds the decay rate everywhere (a certificate computed without the solver).

    Parameters
    ----------
    steps : ClosedLoopSteps
        Steps (in the coordinates ``P`` was computed in).
    P : numpy.ndarray
        Symmetric positive definite, shape (m, m).

    Returns
    -------
    numpy.ndarray
        Shape (N,) [1/s].

    Raises
    ------
    TypeError
        If ``steps`` is not a :class:`ClosedLoopSteps`.
    ValueError
        If ``P`` has the wrong shape, is not finite or not positive definite.
    """
    if not isinstance(steps, ClosedLoopSteps):
        raise TypeError(f"steps must be a ClosedLoopSteps, got {type(steps).__name__}")
    P = np.asarray(P, float)
    if P.shape != (steps.order, steps.order) or not np.all(np.isfinite(P)):
        raise ValueError(f"P must be finite with shape {(steps.order, steps.order)}, got {P.shape}")
    P = 0.5 * (P + P.T)
    if np.linalg.eigvalsh(P).min() <= 0:
        raise ValueError("P must be positive definite")
    L = np.linalg.cholesky(P)                  # P = L L^T; ||L^T Phi L^-T||_2^2 = lambda_max(P^-1 Phi^T P Phi)
    out = np.empty(steps.t.size)
    for a in range(0, steps.t.size, 2000):
        Q = L.T[None] @ steps.Phi[a:a + 2000]
        Q = np.linalg.solve(L[None], np.swapaxes(Q, 1, 2)).swapaxes(1, 2)
        out[a:a + 2000] = np.log(np.linalg.norm(Q, 2, axis=(1, 2))) / steps.dt
    return out


@dataclass(frozen=True)
class TransitionGrowth:
    """Norms of the loop's transition matrix ``Phi(k, i) = Phi_k-1 ... Phi_i`` (:func:`transition_growth`).

    Attributes
    ----------
    t_start : numpy.ndarray
        Start times ``t_i`` of the sub-intervals [s], shape (S,).
    max_norm : numpy.ndarray
        ``max_k ||Phi(k, i)||_2`` over every checked end ``k >= i`` (to the end of the flight) [-], shape (S,).
    max_at : numpy.ndarray
        The end time where the maximum is reached [s], shape (S,).
    end_norm : numpy.ndarray
        ``||Phi(N, i)||_2``, to the last step [-], shape (S,).
    stride : int
        Ends checked every ``stride`` steps (and the last).
    dt : float
        Sample period [s].
    """

    t_start: np.ndarray
    max_norm: np.ndarray
    max_at: np.ndarray
    end_norm: np.ndarray
    stride: int
    dt: float

    @property
    def worst(self) -> float:
        """The largest norm over every checked sub-interval [-]."""
        return float(np.max(self.max_norm))

    @property
    def full(self) -> float:
        """``||Phi(t_f, t_0)||_2``, lift-off to the end, if the first start is the first step [-]."""
        return float(self.end_norm[0])


def transition_growth(steps: ClosedLoopSteps, start_every: int = 200, stride: int = 10) -> TransitionGrowth:
    """The transition matrix of the time-varying sampled loop, computed by direct products.

    Parameters
    ----------
    steps : ClosedLoopSteps
        Every step of the flight (consecutive samples).
    start_every : int
        Sub-intervals start every ``start_every`` steps (and at step 0), >= 1.
    stride : int
        Their ends are checked every ``stride`` steps, >= 1.

    Returns
    -------
    TransitionGrowth
        Norms in the steps' (scaled) coordinates.

    Raises
    ------
    TypeError
        If ``steps`` is not a :class:`ClosedLoopSteps`.
    ValueError
        Bad ``start_every`` or ``stride``.
    """
    if not isinstance(steps, ClosedLoopSteps):
        raise TypeError(f"steps must be a ClosedLoopSteps, got {type(steps).__name__}")
    start_every = check_int(start_every, "start_every", lo=1)
    stride = check_int(stride, "stride", lo=1)
    N, m = steps.t.size, steps.order
    starts = np.arange(0, N - 1, start_every)
    S = starts.size
    X = np.zeros((S, m, m))
    best = np.ones(S)
    best_at = steps.t[starts].copy()
    n_on = 0
    for k in range(N - 1):
        while n_on < S and starts[n_on] == k:
            X[n_on] = np.eye(m)
            n_on += 1
        X[:n_on] = steps.Phi[k] @ X[:n_on]
        if (k + 1) % stride == 0 or k == N - 2:
            nrm = np.linalg.norm(X[:n_on], 2, axis=(1, 2))
            up = nrm > best[:n_on]
            best[:n_on][up] = nrm[up]
            best_at[:n_on][up] = steps.t[k + 1]
            if not np.all(np.isfinite(nrm)) or nrm.max() > 1e150:
                best[:n_on] = np.where(np.isfinite(nrm), np.maximum(best[:n_on], nrm), np.inf)
                break
    end = np.linalg.norm(X, 2, axis=(1, 2))
    return TransitionGrowth(steps.t[starts], best, best_at, end, stride, steps.dt)
