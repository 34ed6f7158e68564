"""Upper bounds on the real structured singular value (section 4.3.1, eq. 4.24).

The Fan-Tits-Doyle D-G bound for real scalar blocks: with ``D = T^H T`` and ``G = T^H G^ T``
(``T`` invertible and block diagonal, ``G^`` Hermitian, both commuting with ``Delta``; a full
2x2 block for each repeated ``omega_i I_2``),
``mu <= sqrt(lambda_max(Zh^H Zh + j(G^ Zh - Zh^H G^)))`` with ``Zh = T Z T^-1`` holds for
*every* scaling.  The scalings are optimized by a BFGS vectorized over all frequencies
(analytic gradient of ``lambda_max``) and the value at the final scalings is returned, so the
number is a valid bound however well the optimizer converged; the complex-mu bound is used
where it is smaller.  SLICOT AB13MD (``slycot.ab13md``, ``method="ab13md"``) computes the same
family for independent 1x1 real blocks only (it cannot use the repeated ``omega_i`` structure, so
its bound is larger), one frequency at a time; it is the independent reference of the D-G bound in
the tests, and a failure of it raises instead of being replaced by another bound.
"""
from __future__ import annotations

import control
import numpy as np
import scipy.linalg
import slycot

from lvlib.control.checks import check_lti
from lvlib.control.lti import ss_freqresp
from lvlib.util.checks import check_frequencies, check_int
from lvlib.util.jitter import perturb

__all__ = ["complex_mu_upper", "dg_upper", "dg_scaling_matrices", "mu_upper"]


def _balance(Z: np.ndarray) -> np.ndarray:
    """Diagonal scaling ``d`` that (heuristically) reduces ``sigma_max(D Z D^-1)``."""
    _, (sc, _) = scipy.linalg.matrix_balance(np.abs(Z) + 1e-300, permute=False, separate=True)
    return 1.0 / sc


def _square(Z: np.ndarray) -> np.ndarray:
    Z = np.atleast_2d(np.asarray(Z))
    if Z.ndim != 2 or Z.shape[0] != Z.shape[1] or not np.all(np.isfinite(Z)):
        raise ValueError(f"Z must be a finite square matrix, got shape {Z.shape}")
    return Z


def complex_mu_upper(Z: np.ndarray) -> float:
    """Complex-mu upper bound ``sigma_max(D Z D^-1)`` with an Osborne-balanced diagonal ``D``.

    Valid for real mu too (real perturbations are a subset of complex ones), but much
    larger here (complex perturbations of ``zeta_i`` undamp the modes).

    Parameters
    ----------
    Z : numpy.ndarray
        Square complex matrix (m, m), e.g. ``M(j w)``.

    Returns
    -------
    float
        The bound (-).
    """
    Z = _square(Z)
    d = _balance(Z)
    return float(np.linalg.norm((d[:, None] * Z) / d[None, :], 2))


def _certify(Z: np.ndarray, d: np.ndarray, g: np.ndarray) -> float:
    """Smallest beta with ``Z^H D^2 Z + j(G Z - Z^H G) - beta^2 D^2 <= 0`` for these D, G."""
    d = np.maximum(np.asarray(d, float), 1e-300)
    ZH = Z.conj().T
    G = np.diag(g)
    H = ZH @ (d[:, None] ** 2 * Z) + 1j * (G @ Z - ZH @ G)
    H = 0.5 * (H + H.conj().T)
    Hs = H / d[:, None] / d[None, :]
    lam = float(np.max(np.linalg.eigvalsh(Hs)))
    return float(np.sqrt(max(lam, 0.0)))


def _n_theta(m: int, pairs: tuple[int, ...]) -> int:
    return 2 * m + 4 * len(pairs)


def _check_pairs(pairs: object, m: int) -> tuple[int, ...]:
    """``pairs``: distinct first indices ``j`` of non-overlapping 2x2 blocks ``(j, j+1)`` inside ``m``."""
    try:
        pr = tuple(int(j) for j in pairs)
    except TypeError as exc:
        raise TypeError(f"pairs must be a tuple of integers, got {pairs!r}") from exc
    if any(j < 0 or j + 1 >= m for j in pr):
        raise ValueError(f"pairs must index blocks (j, j+1) inside the {m} x {m} matrix, got {pr}")
    if any(b - a < 2 for a, b in zip(sorted(pr), sorted(pr)[1:])):
        raise ValueError(f"pairs must not overlap, got {pr}")
    return pr


def _build_TG(theta: np.ndarray, m: int, pairs: tuple[int, ...]):
    """Scalings from parameters: block-lower-triangular ``T`` and block Hermitian ``G^``."""
    F = theta.shape[0]
    npair = len(pairs)
    x = np.clip(theta[:, :m], -60.0, 60.0)
    o = m
    tr, ti = theta[:, o:o + npair], theta[:, o + npair:o + 2 * npair]
    o += 2 * npair
    gam = theta[:, o:o + m]
    o += m
    gr, gi = theta[:, o:o + npair], theta[:, o + npair:o + 2 * npair]
    T = np.zeros((F, m, m), complex)
    idx = np.arange(m)
    T[:, idx, idx] = np.exp(0.5 * x)
    Gh = np.zeros((F, m, m), complex)
    Gh[:, idx, idx] = gam
    for k, j in enumerate(pairs):
        T[:, j + 1, j] = tr[:, k] + 1j * ti[:, k]
        Gh[:, j, j + 1] = gr[:, k] + 1j * gi[:, k]
        Gh[:, j + 1, j] = gr[:, k] - 1j * gi[:, k]
    return T, Gh


def _dg_fg(theta: np.ndarray, Z: np.ndarray, pairs: tuple[int, ...] = ()
           ) -> tuple[np.ndarray, np.ndarray]:
    """D-G bound ``lambda_max`` and its gradient for a stack ``Z`` (F, m, m).

    With ``D = T^H T`` and ``G = T^H G^ T`` (``T`` invertible, block diagonal: positive
    diagonal for 1x1 real blocks, 2x2 lower triangular for the repeated real scalar
    pairs ``(j, j+1)`` in ``pairs``; ``G^`` real diagonal / 2x2 Hermitian), the
    Fan-Tits-Doyle condition ``Z^H D Z + j(G Z - Z^H G) <= beta^2 D`` becomes
    ``lambda_max(H) <= beta^2`` with ``Zh = T Z T^-1`` and
    ``H = Zh^H Zh + j (G^ Zh - Zh^H G^)``.  So ``mu <= sqrt(lambda_max(H))`` for *every*
    parameter vector ``theta``; the gradient is that of the top eigenvalue.
    """
    F, m, _ = Z.shape
    T, Gh = _build_TG(theta, m, pairs)
    idx = np.arange(m)
    Ti = np.zeros_like(T)  # inverse of the block lower-triangular T, in closed form
    Ti[:, idx, idx] = 1.0 / T[:, idx, idx]
    for j in pairs:
        Ti[:, j + 1, j] = -T[:, j + 1, j] * Ti[:, j, j] * Ti[:, j + 1, j + 1]
    Zh = T @ Z @ Ti
    ZhH = np.conj(np.swapaxes(Zh, 1, 2))
    H = ZhH @ Zh + 1j * (Gh @ Zh - ZhH @ Gh)
    H = 0.5 * (H + np.conj(np.swapaxes(H, 1, 2)))
    lam, V = np.linalg.eigh(H)
    v = V[:, :, -1]
    mv = lambda A, y: np.einsum("fij,fj->fi", A, y)  # noqa: E731
    u = mv(Zh, v)
    r = mv(ZhH, u)
    q = mv(Gh, v)
    sq = mv(ZhH, q)
    a = mv(Ti, u)
    b = mv(Ti, v)
    c1 = u.conj() + 1j * q.conj()
    c2 = r.conj() + 1j * sq.conj()
    Qd = 2.0 * (c1 * a - c2 * b)
    g_x = (Qd * T[:, idx, idx] / 2.0).real
    g_gam = -2.0 * (v.conj() * u).imag
    npair = len(pairs)
    g_tr = np.zeros((F, npair)); g_ti = np.zeros((F, npair))
    g_gr = np.zeros((F, npair)); g_gi = np.zeros((F, npair))
    for k, j in enumerate(pairs):
        Qo = 2.0 * (c1[:, j + 1] * a[:, j] - c2[:, j + 1] * b[:, j])
        g_tr[:, k] = Qo.real
        g_ti[:, k] = -Qo.imag
        t1 = v[:, j].conj() * u[:, j + 1]
        t2 = v[:, j + 1].conj() * u[:, j]
        g_gr[:, k] = -2.0 * (t1 + t2).imag
        g_gi[:, k] = -2.0 * (t1 - t2).real
    grad = np.concatenate([g_x, g_tr, g_ti, g_gam, g_gr, g_gi], axis=1)
    return lam[:, -1], grad


def dg_scaling_matrices(theta: np.ndarray, m: int, pairs: tuple[int, ...] = ()
                        ) -> tuple[np.ndarray, np.ndarray]:
    """The D-G scalings ``D = T^H T`` and ``G = T^H G^ T`` of a parameter vector of :func:`dg_upper`.

    With them ``Z^H D Z + j (G Z - Z^H G) - beta^2 D <= 0`` certifies ``mu(Z) <= beta``.

    Parameters
    ----------
    theta : numpy.ndarray
        Scaling parameters, shape (2 m + 4 len(pairs),) as returned by :func:`dg_upper`.
    m : int
        Size of ``Z``.
    pairs : tuple of int
        First indices of the repeated 2x2 real scalar blocks.

    Returns
    -------
    D : numpy.ndarray
        Hermitian positive definite (m, m), commuting with ``Delta``.
    G : numpy.ndarray
        Hermitian (m, m), commuting with ``Delta``.

    Raises
    ------
    ValueError
        If ``m < 1``, ``pairs`` does not index non-overlapping blocks inside ``m``, or ``theta``
        has the wrong length.
    """
    m = check_int(m, "m", lo=1)
    pairs = _check_pairs(pairs, m)
    th = np.asarray(theta, float).reshape(1, -1)
    if th.shape[1] != _n_theta(m, pairs):
        raise ValueError(f"theta must have {_n_theta(m, pairs)} entries, got {th.shape[1]}")
    T, Gh = _build_TG(th, m, pairs)
    TH = T[0].conj().T
    return TH @ T[0], TH @ Gh[0] @ T[0]


def _theta_start(Z: np.ndarray, pairs: tuple[int, ...]) -> np.ndarray:
    """Start: Osborne-balanced diagonal scaling, no G (the complex-mu scaling)."""
    F, m, _ = Z.shape
    th = np.zeros((F, _n_theta(m, pairs)))
    th[:, :m] = 2.0 * np.log(np.array([_balance(Zk) for Zk in Z]))
    return th


def dg_upper(Z: np.ndarray, pairs: tuple[int, ...] = (), theta0: np.ndarray | None = None,
             iters: int = 150) -> tuple[float, np.ndarray]:
    """Real-mu upper bound of one matrix by minimizing the D-G bound over the scalings.

    Parameters
    ----------
    Z : numpy.ndarray
        Square complex matrix (m, m).
    pairs : tuple of int
        First indices ``j`` of repeated real scalar 2x2 blocks ``delta I_2`` on
        ``(j, j+1)``; every other diagonal entry is a 1x1 real block.  ``pairs=()``
        treats all entries as independent (a valid, larger bound for a repeated
        structure).
    theta0 : numpy.ndarray, optional
        Warm start (used if better than the Osborne-balanced start).
    iters : int
        BFGS iterations.

    Returns
    -------
    bound : float
        ``sqrt(lambda_max)`` at the final scalings: a valid upper bound whatever the
        optimizer did.
    theta : numpy.ndarray
        Final scalings (see :func:`dg_scaling_matrices`).

    Raises
    ------
    ValueError
        If ``Z`` is not a finite square matrix, ``pairs`` does not index non-overlapping blocks,
        ``iters < 0`` or ``theta0`` has the wrong length.
    """
    Z = np.ascontiguousarray(_square(Z), dtype=complex)[None]
    m = Z.shape[1]
    pairs = _check_pairs(pairs, m)
    iters = check_int(iters, "iters", lo=0)
    th = _theta_start(Z, pairs)
    if theta0 is not None:
        t0 = np.asarray(theta0, float).reshape(1, -1)
        if t0.shape[1] != _n_theta(m, pairs) or not np.all(np.isfinite(t0)):
            raise ValueError(f"theta0 must hold {_n_theta(m, pairs)} finite scaling parameters, "
                             f"got shape {np.shape(theta0)}")
        if _dg_fg(t0, Z, pairs)[0][0] < _dg_fg(th, Z, pairs)[0][0]:
            th = t0
    ub, th = _batch_bfgs(Z, th, iters, pairs)
    return float(ub[0]), th[0]


def _batch_bfgs(Z: np.ndarray, theta0: np.ndarray, iters: int = 60,
                pairs: tuple[int, ...] = ()) -> tuple[np.ndarray, np.ndarray]:
    """BFGS with Armijo backtracking on every frequency at once (independent problems).

    Returns the certified bounds ``sqrt(lambda_max)`` at the final scalings and the scalings.
    """
    F, p = Z.shape[0], theta0.shape[1]
    th = np.array(perturb(theta0, "mu-upper"), dtype=float)   # the identity unless a harness asks for it
    f, g = _dg_fg(th, Z, pairs)
    Hi = np.broadcast_to(np.eye(p), (F, p, p)).copy()
    for _ in range(iters):
        d = -np.einsum("fij,fj->fi", Hi, g)
        gd = np.einsum("fi,fi->f", g, d)
        bad = gd >= 0
        if bad.any():
            Hi[bad] = np.eye(p)
            d[bad] = -g[bad]
            gd[bad] = -np.einsum("fi,fi->f", g[bad], g[bad])
        alpha = np.ones(F)
        fn, gn = _dg_fg(th + d, Z, pairs)
        todo = fn > f + 1e-4 * alpha * gd
        for _ in range(30):
            if not todo.any():
                break
            alpha[todo] *= 0.3
            idx = np.nonzero(todo)[0]
            f2, g2 = _dg_fg(th[idx] + alpha[idx, None] * d[idx], Z[idx], pairs)
            fn[idx] = f2
            gn[idx] = g2
            todo[idx] = f2 > f[idx] + 1e-4 * alpha[idx] * gd[idx]
        acc = ~todo
        s = alpha[:, None] * d
        y = gn - g
        sy = np.einsum("fi,fi->f", s, y)
        th = np.where(acc[:, None], th + s, th)
        f = np.where(acc, fn, f); g = np.where(acc[:, None], gn, g)
        upd = acc & (sy > 1e-12)
        if upd.any():  # BFGS inverse-Hessian update, O(p^2) per problem
            allu = bool(upd.all())
            rho = 1.0 / sy[upd]
            S, Y = (s, y) if allu else (s[upd], y[upd])
            Hu = Hi if allu else Hi[upd]
            Hy = np.einsum("fij,fj->fi", Hu, Y)
            yHy = np.einsum("fi,fi->f", Y, Hy)
            new = Hu - rho[:, None, None] * (S[:, :, None] * Hy[:, None, :]
                                            + Hy[:, :, None] * S[:, None, :])
            new += (rho * rho * yHy + rho)[:, None, None] * S[:, :, None] * S[:, None, :]
            if allu:
                Hi = new
            else:
                Hi[upd] = new
        reset = acc & ~(sy > 1e-12)
        Hi[reset] = np.eye(p)
    f = _dg_fg(th, Z, pairs)[0]  # re-evaluate at the returned scalings
    return np.sqrt(np.maximum(f, 0)), th


def mu_upper(M: control.StateSpace, omega: np.ndarray, pairs: tuple[int, ...] = (),
             iters: int = 60, method: str = "dg", theta0: np.ndarray | None = None,
             return_scalings: bool = False) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
    """Real-mu upper bound of ``M(j w)`` (real scalar blocks), per frequency (eq. 4.24).

    Parameters
    ----------
    M : control.StateSpace
        Square closed-loop ``M(s)`` from :func:`lvlib.control.mu.closed_loop_lft`.
    omega : numpy.ndarray
        Frequencies [rad/s].
    pairs : tuple of int
        Repeated real scalar 2x2 blocks (first indices), e.g. ``LFT.pairs``; ``()``
        treats every entry as an independent real scalar (still a valid bound).
    iters : int
        BFGS iterations (``method="dg"``), >= 0: all frequencies are optimized at once
        (vectorized eigenvalue decompositions), each from the better of its
        Osborne-balanced complex-mu scaling and ``theta0``.  ``iters=0`` optimizes nothing and
        returns the D-G bound at that starting scaling: still a valid (looser) upper bound.
    method : {"dg", "ab13md"}
        ``"dg"`` (default) or ``"ab13md"``: SLICOT AB13MD via slycot (the same bound family
        for independent 1x1 real blocks only, so ``pairs`` must be empty; one frequency at a
        time; its scalings are re-certified by the D-G inequality).
    theta0 : numpy.ndarray, optional
        Warm-start scalings, shape (len(omega), 28 + 4 len(pairs)).
    return_scalings : bool
        Also return the final scalings.

    Returns
    -------
    numpy.ndarray or tuple of numpy.ndarray
        Upper bound per frequency: the smaller of the certified D-G bound and the
        complex-mu bound (both valid), in the order of ``omega``; with
        ``return_scalings``, also the scalings (F, p).

    Raises
    ------
    TypeError
        If ``M`` is not a ``StateSpace``.
    ValueError
        ``M`` not square, an unknown ``method``, ``"ab13md"`` with repeated blocks, a frequency
        that is not finite and >= 0, ``iters < 0``, ``pairs`` outside ``M`` or ``theta0`` of the
        wrong shape.
    RuntimeError
        If SLICOT AB13MD reports a failure (``method="ab13md"``): the frequency and AB13MD's
        ``info`` are in the message; no bound is substituted.
    """
    check_lti(M, "M", statespace=True)
    if M.ninputs != M.noutputs:
        raise ValueError(f"M must be square (w -> z of the M-Delta loop), got {M.noutputs}x{M.ninputs}")
    if method not in ("dg", "ab13md"):
        raise ValueError(f"method must be 'dg' or 'ab13md', got {method!r}")
    w = check_frequencies(omega)
    iters = check_int(iters, "iters", lo=0)
    pairs = _check_pairs(pairs, M.ninputs)
    Mw = np.ascontiguousarray(ss_freqresp(M.A, M.B, M.C, M.D, w))
    F, m, _ = Mw.shape
    if theta0 is not None and np.shape(theta0) != (F, _n_theta(m, pairs)):
        raise ValueError(f"theta0 must have shape ({F}, {_n_theta(m, pairs)}), got {np.shape(theta0)}")
    if F == 0:
        return (np.zeros(0), np.zeros((0, _n_theta(m, pairs)))) if return_scalings else np.zeros(0)
    dbal = np.array([_balance(Z) for Z in Mw])
    cub = np.array([float(np.linalg.norm((d[:, None] * Z) / d[None, :], 2))
                    for d, Z in zip(dbal, Mw)])
    if method == "dg":
        th = np.zeros((F, _n_theta(m, pairs)))
        th[:, :m] = 2.0 * np.log(dbal)
        if theta0 is not None:
            t0 = np.asarray(theta0, float)
            better = _dg_fg(t0, Mw, pairs)[0] < _dg_fg(th, Mw, pairs)[0]
            th[better] = t0[better]
        ub, th = _batch_bfgs(Mw, th, iters, pairs)
    elif method == "ab13md":
        if pairs:
            raise ValueError("AB13MD has no repeated real blocks: use pairs=()")
        ub = np.empty(F)
        th = np.zeros((F, 2 * m))
        for k in range(F):
            try:
                _, d, g, _ = slycot.ab13md(Mw[k], np.ones(m, dtype=np.int64),
                                           np.ones(m, dtype=np.int64))
            except slycot.exceptions.SlycotError as exc:
                raise RuntimeError(f"SLICOT AB13MD failed at omega = {w[k]:.6g} rad/s "
                                   f"(info = {getattr(exc, 'info', '?')}): {exc}") from exc
            ub[k] = _certify(Mw[k], d, g)
            # AB13MD's scalings are D = diag(d)^2, G = diag(g); in the parametrization of
            # dg_scaling_matrices (D = T^H T with T = diag(exp(x/2)), G = T^H diag(gamma) T):
            d2 = np.maximum(np.asarray(d, float), 1e-150) ** 2
            th[k, :m] = np.log(d2)
            th[k, m:] = np.asarray(g, float) / d2
    out = np.minimum(ub, cub)
    return (out, th) if return_scalings else out


