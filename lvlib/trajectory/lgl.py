"""Legendre-Gauss-Lobatto (LGL) tools: nodes, quadrature weights, differentiation matrix, interpolation.

The VMC and pseudospectral methods (dissertation eq. 3.12-3.15, 3.52) discretize on the ``N + 1``
LGL nodes ``tau_0 = -1 < tau_1 < ... < tau_N = 1``: the end points and the zeros of the derivative
of the Legendre polynomial ``L_N`` {cite}`elnagar1995pseudospectral,canuto2006spectral`.  Here
``N`` (the argument ``order``) is the polynomial order; the trajectory methods count nodes,
``n_nodes = order + 1``.

Conventions (ascending order, unlike many published routines that return descending nodes):

* :func:`lgl_nodes` returns ascending nodes, ``tau[0] = -1``, ``tau[N] = +1``;
* :func:`lgl_weights` ``w_k = 2 / (N (N + 1) L_N(tau_k)^2)`` (quadrature exact to degree 2N - 1);
* :func:`lgl_diff_matrix` ``D_ij = L_N(tau_i) / (L_N(tau_j) (tau_i - tau_j))`` for i != j,
  ``D_00 = -N (N + 1) / 4``, ``D_NN = +N (N + 1) / 4``, 0 otherwise on the diagonal (computed as
  minus the off-diagonal row sums, the same values to rounding), so that
  ``D @ f(tau)`` is exact for polynomials of degree <= N; in time ``d^k/dt^k = (2 / (t_f - t_0))^k D^k``
  (eq. 3.14);
* :func:`barycentric_weights` and :func:`lagrange_interpolate`: the Lagrange interpolant of eq. 3.12
  in the numerically stable barycentric form.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

__all__ = ["legendre", "lgl_nodes", "lgl_weights", "lgl_diff_matrix", "lgl", "barycentric_weights",
           "lagrange_interpolate", "lagrange_matrix", "time_nodes", "tau_of_t"]


def _check_order(N) -> int:
    if isinstance(N, bool) or not isinstance(N, (int, np.integer)):
        raise ValueError(f"order: the LGL order must be an integer, got {N!r}")
    if N < 1:
        raise ValueError(f"order: the LGL order must be >= 1, got {N}")
    return int(N)


def legendre(N: int, x):
    """Legendre polynomial ``L_N(x)`` and its derivative, by the three-term recurrence.

    Parameters
    ----------
    N : int
        Degree, >= 0.
    x : array_like
        Points in [-1, 1].

    Returns
    -------
    L, dL : numpy.ndarray
        ``L_N(x)`` and ``L_N'(x)``, of the shape of ``x``.
    """
    if isinstance(N, bool) or not isinstance(N, (int, np.integer)) or N < 0:
        raise ValueError(f"N: the degree must be a non-negative integer, got {N!r}")
    x = np.asarray(x, float)
    p0, p1 = np.ones_like(x), x.copy()
    if N == 0:
        return p0, np.zeros_like(x)
    for n in range(1, N):
        p0, p1 = p1, ((2 * n + 1) * x * p1 - n * p0) / (n + 1)
    # derivative: (1 - x^2) L_N' = N (L_{N-1} - x L_N); at x = +-1: L_N'(+-1) = (+-1)^(N+1) N (N+1) / 2
    with np.errstate(divide="ignore", invalid="ignore"):
        dp = N * (p0 - x * p1) / (1.0 - x * x)
    end = np.isclose(np.abs(x), 1.0, rtol=0.0, atol=1e-15)
    dp = np.where(end, np.sign(x) ** (N + 1) * N * (N + 1) / 2.0, dp)
    return p1, dp


@lru_cache(maxsize=64)
def _lgl_cached(N: int):
    if N == 1:
        x = np.array([-1.0, 1.0])
    else:
        # interior nodes: zeros of L_N' = eigenvalues of the Jacobi matrix of P^(1,1)_(N-1) (Golub-Welsch)
        k = np.arange(1, N - 1, dtype=float)
        off = np.sqrt(k * (k + 2) / ((2 * k + 1) * (2 * k + 3)))
        J = np.diag(off, 1) + np.diag(off, -1)
        xi = np.linalg.eigvalsh(J) if N > 2 else np.zeros(1)
        # Newton polish on L_N'(x) = 0 using (1 - x^2) L_N'' = 2 x L_N' - N (N + 1) L_N
        for _ in range(3):
            L, dL = legendre(N, xi)
            d2L = (2 * xi * dL - N * (N + 1) * L) / (1 - xi * xi)
            xi = xi - dL / d2L
        x = np.concatenate([[-1.0], np.sort(xi), [1.0]])
    L, _ = legendre(N, x)
    w = 2.0 / (N * (N + 1) * L * L)
    diff = x[:, None] - x[None, :]
    np.fill_diagonal(diff, 1.0)
    D = (L[:, None] / L[None, :]) / diff
    np.fill_diagonal(D, 0.0)
    # diagonal by the negative-sum identity (rows annihilate constants to rounding); it equals the
    # closed form 0 inside, -N (N + 1) / 4 at tau = -1 and +N (N + 1) / 4 at tau = +1
    np.fill_diagonal(D, -D.sum(axis=1))
    for a in (x, w, D):
        a.setflags(write=False)
    return x, w, D


def lgl(order: int):
    """Nodes, weights and differentiation matrix of LGL order N (read-only, cached).

    Parameters
    ----------
    order : int
        Polynomial order N >= 1 (N + 1 nodes).

    Returns
    -------
    tau : numpy.ndarray, shape (N + 1,)
        Ascending nodes.
    w : numpy.ndarray, shape (N + 1,)
        Quadrature weights.
    D : numpy.ndarray, shape (N + 1, N + 1)
        Differentiation matrix.

    Raises
    ------
    ValueError
        If ``order`` is not an integer >= 1.
    """
    return _lgl_cached(_check_order(order))


def lgl_nodes(order: int) -> np.ndarray:
    """The LGL nodes on [-1, 1], ascending (``tau[0] = -1``, ``tau[-1] = 1``).

    Parameters
    ----------
    order : int
        Polynomial order N >= 1.

    Returns
    -------
    numpy.ndarray, shape (N + 1,)
        The nodes (a copy).
    """
    return lgl(order)[0].copy()


def lgl_weights(order: int) -> np.ndarray:
    """LGL quadrature weights ``w_k = 2 / (N (N+1) L_N(tau_k)^2)``; sum = 2, exact to degree 2N - 1.

    Parameters
    ----------
    order : int
        Polynomial order N >= 1.

    Returns
    -------
    numpy.ndarray, shape (N + 1,)
        The weights (a copy).
    """
    return lgl(order)[1].copy()


def lgl_diff_matrix(order: int) -> np.ndarray:
    """The LGL differentiation matrix for ascending nodes (see module docstring).

    Parameters
    ----------
    order : int
        Polynomial order N >= 1.

    Returns
    -------
    numpy.ndarray, shape (N + 1, N + 1)
        ``D`` (a copy): ``D @ f(tau)`` is exact for polynomials of degree <= N.
    """
    return lgl(order)[2].copy()


def time_nodes(order: int, t0: float, tf: float) -> np.ndarray:
    """LGL node times ``t_k = ((t_f - t_0) tau_k + t_f + t_0) / 2`` (eq. 3.13 inverted).

    Parameters
    ----------
    order : int
        Polynomial order N >= 1 (N + 1 nodes).
    t0, tf : float
        Interval [s], finite, ``t0 < tf``.

    Returns
    -------
    numpy.ndarray, shape (N + 1,)
        Node times [s], ``t[0] = t0``, ``t[-1] = tf``.

    Raises
    ------
    ValueError
        If the interval is empty or not finite.
    """
    if not (np.isfinite(t0) and np.isfinite(tf)) or tf <= t0:
        raise ValueError(f"t0, tf: need finite t0 < tf, got t0={t0!r}, tf={tf!r}")
    return 0.5 * ((tf - t0) * lgl(order)[0] + tf + t0)


def tau_of_t(t, t0: float, tf: float):
    """Scaled time ``tau = (2 t - t_f - t_0) / (t_f - t_0)`` (eq. 3.13).

    The map is affine and defined for every time: a time outside ``[t0, tf]`` gives the ``tau`` outside
    ``[-1, 1]`` of the same line (e.g. ``tau = 3`` at ``t = tf + (tf - t0)``), not an error and not a
    clipped value.  Whether such a ``tau`` means anything (an extrapolation of a polynomial on the LGL
    nodes) is the caller's business.

    Parameters
    ----------
    t : array_like
        Times [s], finite (any value: see above).
    t0, tf : float
        Interval [s], finite, ``t0 < tf``.

    Returns
    -------
    numpy.ndarray
        tau, in [-1, 1] for t in [t0, tf], outside it for t outside.

    Raises
    ------
    ValueError
        If the interval is empty or not finite, or ``t`` is not finite.
    """
    if not (np.isfinite(t0) and np.isfinite(tf)) or tf <= t0:
        raise ValueError(f"t0, tf: need finite t0 < tf, got t0={t0!r}, tf={tf!r}")
    tt = np.asarray(t, float)
    if not np.all(np.isfinite(tt)):
        raise ValueError("t: the times must be finite")
    return (2.0 * tt - tf - t0) / (tf - t0)


def barycentric_weights(x) -> np.ndarray:
    """Barycentric weights ``lambda_j = 1 / prod_(k != j) (x_j - x_k)``, scaled to max |lambda| = 1.

    Parameters
    ----------
    x : array_like, shape (n,)
        Distinct nodes.

    Returns
    -------
    numpy.ndarray, shape (n,)
        The weights.

    Raises
    ------
    ValueError
        Empty, not 1-D, not finite, or repeated nodes.
    """
    x = np.asarray(x, float)
    if x.ndim != 1 or len(x) < 1:
        raise ValueError("x: the nodes must be a non-empty 1-D array")
    if not np.all(np.isfinite(x)):
        raise ValueError("x: the nodes must be finite")
    diff = x[:, None] - x[None, :]
    np.fill_diagonal(diff, 1.0)
    if np.any(diff == 0.0):
        raise ValueError("x: the nodes must be distinct")
    # product in log form to avoid overflow for large N
    sign = np.prod(np.sign(diff), axis=1)
    logs = -np.sum(np.log(np.abs(diff)), axis=1)
    lam = sign * np.exp(logs - logs.max())
    return lam


def lagrange_matrix(x_nodes, x, weights=None) -> np.ndarray:
    """The Lagrange basis of eq. 3.12 evaluated at points: ``B[i, j] = beta_j(x_i)``.

    Parameters
    ----------
    x_nodes : array_like, shape (n,)
        Distinct, finite nodes.
    x : array_like, shape (m,)
        Evaluation points, finite (outside the nodes' interval the polynomial is extrapolated).
    weights : array_like, shape (n,), optional
        :func:`barycentric_weights` of ``x_nodes``, if already computed.

    Returns
    -------
    numpy.ndarray, shape (m, n)
        ``B``; ``B @ f_nodes`` interpolates, exactly at the nodes (rows of the identity there).

    Raises
    ------
    ValueError
        If ``x_nodes`` or ``x`` is not finite, or ``weights`` does not have one entry per node.
    """
    xn = np.asarray(x_nodes, float)
    xx = np.atleast_1d(np.asarray(x, float))
    # one reduction each (this runs at every evaluation of a Lagrange guidance)
    if not np.all(np.isfinite(xn)):
        raise ValueError("x_nodes: the nodes must be finite")
    if not np.all(np.isfinite(xx)):
        raise ValueError("x: the evaluation points must be finite")
    lam = barycentric_weights(xn) if weights is None else np.asarray(weights, float)
    if lam.shape != xn.shape:
        raise ValueError(f"weights: expected one weight per node, shape {xn.shape}, got {lam.shape}")
    diff = xx[:, None] - xn[None, :]
    exact = diff == 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        terms = lam[None, :] / diff
        B = terms / terms.sum(axis=1, keepdims=True)
    rows = exact.any(axis=1)
    B[rows] = exact[rows].astype(float)
    return B


def lagrange_interpolate(x_nodes, f_nodes, x, weights=None):
    """Evaluate the polynomial through ``(x_nodes, f_nodes)`` (barycentric formula, 2nd form).

    Parameters
    ----------
    x_nodes : array_like, shape (n,)
        Distinct, finite nodes.
    f_nodes : array_like, shape (n,) or (n, k)
        Values at the nodes (trailing dimensions allowed).
    x : array_like
        Evaluation points, finite (outside the nodes' interval the polynomial is extrapolated).
    weights : array_like, shape (n,), optional
        :func:`barycentric_weights` of ``x_nodes``, if already computed.

    Returns
    -------
    numpy.ndarray
        Shape ``x.shape + f_nodes.shape[1:]``.

    Raises
    ------
    ValueError
        If ``f_nodes`` does not have one row per node, ``x_nodes`` or ``x`` is not finite, or ``weights``
        does not have one entry per node.
    """
    f = np.asarray(f_nodes, float)
    xn = np.asarray(x_nodes, float)
    if f.shape[0] != xn.shape[0]:
        raise ValueError("f_nodes: must have one row per node of x_nodes")
    out = lagrange_matrix(xn, x, weights) @ f.reshape(len(xn), -1)
    shape = np.shape(x) + f.shape[1:]
    return out.reshape(shape)
