"""Lower bounds on real mu: the smallest destabilizing real perturbation (section 4.3.1).

A real perturbation with ``max |delta_p| = t`` that puts a closed-loop pole at ``j w`` makes
``I - M(j w) Delta`` singular, hence ``mu(M(j w)) >= 1/t`` (eq. 4.24).  Found by a vertex and
random-direction screen with vectorized bisection on the box scale, then ``min t`` subject to
"closed-loop eigenvalue at ``j w``" (SLSQP, analytic eigenvalue gradients) at candidate
frequencies, then a local search in ``w``.  Every point is verified by recomputing the
closed-loop eigenvalues (:func:`lvlib.control.uncertainty.closed_loop_eigvals`).
"""
from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np
import scipy.linalg
from scipy.optimize import minimize

from lvlib.control import params as cp
from lvlib.control.lti import closed_loop_2dof_matrices
from lvlib.control.plant import (
    P_K,
    P_MU_ALPHA,
    P_MU_C,
    P_OMEGA,
    P_ZETA,
    X_DELTA,
    X_MODE,
    X_MODE_RATE,
    X_THETA,
    X_THETA_DOT,
    PlantParams,
    param_vector,
)
from lvlib.control.uncertainty import (
    NPARAM,
    batch_plant_matrices,
    closed_loop_eigvals,
    relative_ranges,
    sample_uniform,
    sample_vertices,
)
from lvlib.util.checks import check_int, check_real, check_seed
from lvlib.util.jitter import perturb

__all__ = ["WorstCase", "lower_bound_at", "worst_case"]


@dataclass(frozen=True)
class WorstCase:
    """A destabilizing real perturbation on the stability boundary.

    Attributes
    ----------
    delta : numpy.ndarray
        Normalized parameters (11,); ``max |delta| = scale``.
    scale : float
        Box scale of the perturbation (1 = the Table 4.1 box).
    freq : float
        Frequency of the imaginary-axis closed-loop pole it produces [rad/s].
    mu_lower : float
        ``1 / scale``: a lower bound on ``mu(M(j freq))`` and on ``max_w mu``.
    """

    delta: np.ndarray
    scale: float
    freq: float
    mu_lower: float


def _cl_eigs(nominal, controller, deltas, ranges):
    return closed_loop_eigvals(nominal, deltas, controller, ranges, allow_outside=True)


def _bisect_scale(nominal, controller, dirs, ranges, smax=3.0, iters=30):
    """Per direction (rows, ``max|dir| = 1``): smallest s in (0, smax] with an unstable loop."""
    dirs = np.atleast_2d(dirs)
    hi = np.full(dirs.shape[0], smax)
    lo = np.zeros(dirs.shape[0])
    sa = _cl_eigs(nominal, controller, dirs * smax, ranges).real.max(1)
    ok = sa > 0
    for _ in range(iters):
        mid = 0.5 * (lo + hi)
        sa = _cl_eigs(nominal, controller, dirs * mid[:, None], ranges).real.max(1)
        uns = sa > 0
        hi = np.where(uns, mid, hi)
        lo = np.where(uns, lo, mid)
    return np.where(ok, hi, np.inf)


def _eig_and_grad(nominal, controller, delta, ranges, target=None):
    """One closed-loop eigenvalue (rightmost, or nearest to ``target``) and its gradient
    (complex, w.r.t. the 11 normalized parameters) from left/right eigenvectors."""
    A, B, C = batch_plant_matrices(nominal, delta[None], ranges, allow_outside=True)
    Acl = closed_loop_2dof_matrices(A[0], B[0], C, controller)[0]
    lam, VL, VR = scipy.linalg.eig(Acl, left=True, right=True)
    k = int(np.argmax(lam.real)) if target is None else int(np.argmin(np.abs(lam - target)))
    v, u = VR[:, k], VL[:, k]
    den = u.conj() @ v
    p0 = param_vector(nominal)
    r = relative_ranges(ranges)
    p = p0 * (1 + r * delta)
    grad = np.zeros(NPARAM, complex)

    def dl(i, j, val):  # d lambda for a change val of Acl[i, j]
        return (u.conj()[i] * val * v[j]) / den

    grad[P_MU_ALPHA] = dl(X_THETA_DOT, X_THETA, r[P_MU_ALPHA] * p0[P_MU_ALPHA])
    grad[P_MU_C] = dl(X_THETA_DOT, X_DELTA, r[P_MU_C] * p0[P_MU_C])
    for i in range(3):
        j, jb = X_MODE_RATE[i], X_MODE[i]
        w, z = p[P_OMEGA[i]], p[P_ZETA[i]]
        grad[P_K[i]] = dl(j, X_DELTA, r[P_K[i]] * p0[P_K[i]])
        dw = r[P_OMEGA[i]] * p0[P_OMEGA[i]]
        grad[P_OMEGA[i]] = dl(j, j, -2 * z * dw) + dl(j, jb, -2 * w * dw)
        dz = r[P_ZETA[i]] * p0[P_ZETA[i]]
        grad[P_ZETA[i]] = dl(j, j, -2 * w * dz)
    return complex(lam[k]), grad


def lower_bound_at(nominal: PlantParams, controller: control.StateSpace, omega: float,
                   x0: np.ndarray | None = None, smax: float = 3.0,
                   ranges: cp.UncertaintyRanges = cp.UNCERTAINTY) -> WorstCase | None:
    """Smallest real perturbation (found locally) that puts a closed-loop pole at ``j omega``.

    Solves ``min t`` s.t. ``|delta_i| <= t`` and ``lambda(delta) = j omega`` (SLSQP,
    analytic eigenvalue gradients) for the closed-loop eigenvalue nearest to
    ``j omega``.  Because ``det(I - M(j omega) Delta) = 0`` exactly when the perturbed
    closed loop has that pole, ``1 / t`` is a lower bound on ``mu(M(j omega))``.  The
    result is accepted only if the eigenvalue is verified within ``1e-6 omega``.

    Parameters
    ----------
    nominal : PlantParams
        Nominal plant.
    controller : control.StateSpace
        2-DOF (or feedback-only) controller.
    omega : float
        Target frequency [rad/s].
    x0 : numpy.ndarray, optional
        Starting normalized perturbation (11,).
    smax : float
        Largest box scale allowed.
    ranges : lvlib.control.params.UncertaintyRanges
        Relative half-widths.

    Returns
    -------
    WorstCase or None
        ``None`` if no feasible point was found.

    Raises
    ------
    TypeError
        If ``nominal`` is not a ``PlantParams``.
    ValueError
        If ``omega`` or ``smax`` is not finite and positive, or ``x0`` is not of shape (11,).
    """
    omega = check_real(omega, "omega", lo=0.0, lo_open=True)
    smax = check_real(smax, "smax", lo=0.0, lo_open=True)
    if not isinstance(nominal, PlantParams):
        raise TypeError(f"nominal must be a PlantParams, got {type(nominal).__name__}")
    if x0 is not None:
        x0 = np.asarray(x0, dtype=float)
        if x0.shape != (NPARAM,) or not np.all(np.isfinite(x0)):
            raise ValueError(f"x0 must be a finite normalized perturbation of shape (11,), got {x0.shape}")
    tgt = 1j * float(omega)
    cache: dict = {}

    def eg(x):
        key = x[:NPARAM].tobytes()
        if key not in cache:
            cache.clear()
            cache[key] = _eig_and_grad(nominal, controller, x[:NPARAM], ranges, tgt)
        return cache[key]

    def ceq(x):
        lam, _ = eg(x)
        return np.array([lam.real, (lam.imag - omega) / max(omega, 1.0)])

    def ceq_jac(x):
        _, g = eg(x)
        return np.hstack([np.vstack([g.real, g.imag / max(omega, 1.0)]), np.zeros((2, 1))])

    E = np.eye(NPARAM)
    Jin = np.vstack([np.hstack([-E, np.ones((NPARAM, 1))]), np.hstack([E, np.ones((NPARAM, 1))])])
    cons = [{"type": "eq", "fun": ceq, "jac": ceq_jac},
            {"type": "ineq", "fun": lambda x: np.concatenate([x[-1] - x[:NPARAM], x[-1] + x[:NPARAM]]),
             "jac": lambda x: Jin}]
    if x0 is None:
        x0 = np.zeros(NPARAM)
    x0 = np.concatenate([np.asarray(x0, float), [max(np.abs(x0).max(), 0.3)]])
    bounds = [(-smax, smax)] * NPARAM + [(0.0, smax)]
    try:
        res = minimize(lambda x: x[-1], perturb(x0, "mu-lower"), jac=lambda x: np.r_[np.zeros(NPARAM), 1.0],
                       constraints=cons, bounds=bounds, method="SLSQP",
                       options={"maxiter": 100, "ftol": 1e-10})
    except (ValueError, np.linalg.LinAlgError):
        return None
    d = res.x[:NPARAM]
    sc = float(np.abs(d).max())
    if sc <= 0:
        return None
    lam = _cl_eigs(nominal, controller, d[None], ranges)[0]
    err = np.min(np.abs(lam - tgt))
    if err > 1e-6 * max(omega, 1.0):
        return None
    return WorstCase(d, sc, float(omega), 1.0 / sc)


def worst_case(nominal: PlantParams, controller: control.StateSpace, seed: int = 0,
               candidate_freqs: tuple[float, ...] = (), n_random: int = 512,
               smax: float = 3.0, ranges: cp.UncertaintyRanges = cp.UNCERTAINTY,
               return_points: bool = False) -> WorstCase | tuple[WorstCase, tuple[WorstCase, ...]]:
    """Smallest destabilizing real perturbation found by search: a mu lower bound.

    Stages: (1) all 2048 vertices and ``n_random`` seeded random directions, the most
    destabilizing 64 (largest spectral abscissa at scale 1) bisected on the box scale
    (vectorized eigenvalues), then every other direction still unstable at the best scale found
    bisected as well; (2) at the
    crossing frequency of the best of them and at each ``candidate_freqs`` (e.g. peaks
    of the upper bound), :func:`lower_bound_at` from several starts; (3) a local
    search over the frequency around the best point.

    Parameters
    ----------
    nominal : PlantParams
        Nominal plant.
    controller : control.StateSpace
        2-DOF (or feedback-only) controller.
    seed : int
        Seed of the random directions.
    candidate_freqs : tuple of float
        Extra frequencies [rad/s] to try.
    n_random : int
        Number of random directions besides the 2048 vertices.
    smax : float
        Largest box scale searched; must keep frequencies and damping positive.
    ranges : lvlib.control.params.UncertaintyRanges
        Relative half-widths.
    return_points : bool
        Also return every verified boundary point (for plotting).

    Returns
    -------
    WorstCase or tuple
        The best point (``scale = inf``, ``mu_lower = 0`` if nothing destabilizes up to
        ``smax``); with ``return_points``, ``(best, points)`` with every verified point.

    Raises
    ------
    TypeError
        If ``nominal`` is not a ``PlantParams``, or ``seed`` or ``n_random`` not an integer
        (``seed=None``, an unseeded search, is refused).
    ValueError
        Unstable nominal closed loop, ``smax`` not positive or so large that a frequency or damping
        ratio becomes non-positive, ``n_random < 0``, or a candidate frequency not finite and > 0.
    """
    if not isinstance(nominal, PlantParams):
        raise TypeError(f"nominal must be a PlantParams, got {type(nominal).__name__}")
    seed = check_seed(seed)
    n_random = check_int(n_random, "n_random", lo=0)
    smax = check_real(smax, "smax", lo=0.0, lo_open=True)
    cf = np.asarray(candidate_freqs, dtype=float).ravel()
    if not np.all(np.isfinite(cf)) or np.any(cf <= 0):
        raise ValueError(f"candidate_freqs must be finite and > 0 (rad/s), got {candidate_freqs!r}")
    r = relative_ranges(ranges)
    if smax * r[list(P_OMEGA + P_ZETA)].max() >= 1.0:
        raise ValueError(f"smax = {smax} makes a frequency or damping ratio non-positive")
    if _cl_eigs(nominal, controller, np.zeros((1, NPARAM)), ranges).real.max() >= 0:
        raise ValueError("controller: the nominal closed loop is unstable; a mu lower bound is meaningless")
    dirs = np.vstack([sample_vertices(), sample_uniform(n_random, seed)])
    dirs = dirs / np.abs(dirs).max(1, keepdims=True)
    sa = _cl_eigs(nominal, controller, dirs * min(1.0, smax), ranges).real.max(1)
    order = np.argsort(-sa)[:64]
    scales = _bisect_scale(nominal, controller, dirs[order], ranges, smax, iters=25)
    best_dir, best_scale = (dirs[order][int(np.argmin(scales))], float(np.min(scales))) \
        if np.isfinite(scales).any() else (None, smax)
    # (1b) every other direction that is unstable at the best scale so far: the ranking at scale 1
    # misses a direction whose destabilizing pole is not the rightmost one at scale 1 (a bending
    # mode that crosses only at a larger scale)
    sa_best = _cl_eigs(nominal, controller, dirs * best_scale, ranges).real.max(1)
    more = np.setdiff1d(np.nonzero(sa_best > 0)[0], order)
    if more.size:
        sc_more = _bisect_scale(nominal, controller, dirs[more], ranges, best_scale, iters=25)
        if np.min(sc_more) < best_scale:
            best_dir, best_scale = dirs[more][int(np.argmin(sc_more))], float(np.min(sc_more))
    points: list[WorstCase] = []
    starts: list[np.ndarray] = [np.zeros(NPARAM)]
    freqs = [float(f) for f in cf]
    if best_dir is not None:
        dv = best_dir * best_scale
        lam = _cl_eigs(nominal, controller, dv[None] * (1 + 1e-6), ranges)[0]
        fv = float(abs(lam[np.argmax(lam.real)].imag))
        points.append(WorstCase(dv, best_scale, fv, float(1 / best_scale)))
        starts.append(dv)
        freqs.append(fv)
    for f in freqs:
        if not (f > 0):
            continue
        for x0 in list(starts) + [p.delta for p in points]:
            wc = lower_bound_at(nominal, controller, f, x0, smax, ranges)
            if wc is not None:
                points.append(wc)
    if not points:
        out = WorstCase(np.zeros(NPARAM), np.inf, np.nan, 0.0)
        return (out, ()) if return_points else out
    # (3) local search in frequency around the best point (warm-started)
    best = min(points, key=lambda p: p.scale)
    h = 0.01 * best.freq
    for _ in range(8):
        improved = False
        for f in (best.freq - h, best.freq + h):
            wc = lower_bound_at(nominal, controller, f, best.delta, smax, ranges)
            if wc is not None:
                points.append(wc)
                if wc.scale < best.scale:
                    best, improved = wc, True
        if not improved:
            h *= 0.4
    return (best, tuple(points)) if return_points else best
