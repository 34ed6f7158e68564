"""LTI helpers shared by every Chapter-4 module: realizations, frequency responses, the 2-DOF
controller split and closed loop, crossing finders and weighted outputs.

Controller convention (every Chapter-4 module)
----------------------------------------------
A controller is a python-control ``StateSpace`` with inputs ``[r, y]`` (or only ``[y]``) and
output ``u = delta_c``, in the *positive* 2-DOF convention ``u = K_r r + K_y y`` of eq. (4.25):
the sensitivity is ``S = 1/(1 - G K_y)`` and the loop gain for margins is ``L = -G K_y``.

One implementation per concern
------------------------------
* :func:`abcd`: float matrices of any SISO/MIMO LTI system (transfer functions are realized with
  :func:`control.tf2ss`).
* :func:`ss_freqresp`, :func:`siso_freqresp`: ``C (j w I - A)^-1 B + D`` for many frequencies.
* :func:`controller_matrices` splits a controller into its ``r`` and ``y`` columns;
  :func:`split_2dof` returns them as systems.
* :func:`closed_loop_2dof_matrices` closes ``y = G u + d``, ``u = K_r r + K_y y`` for one plant
  or a stack of plants (Monte Carlo); :func:`closed_loop_2dof` is its ``StateSpace`` wrapper.
* Crossings of a sampled real function: :func:`sign_change_brackets` (vectorized bracket
  detection), :func:`refine_crossing` (Brent's method) and :func:`find_crossings` (both), and the
  linear-interpolation variant for vectorized grids, :func:`interpolated_crossings`.
* :func:`append_output_weights` series-connects SISO weights onto signals of a system (the
  weighted outputs of the H-infinity generalized plants).
"""
from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import control
import numpy as np
from scipy.optimize import brentq

from lvlib.control.checks import check_lti
from lvlib.util.checks import check_frequencies, check_real

__all__ = [
    "abcd",
    "ss_freqresp",
    "siso_freqresp",
    "ControllerMatrices",
    "controller_matrices",
    "split_2dof",
    "closed_loop_2dof_matrices",
    "closed_loop_2dof",
    "sign_change_brackets",
    "refine_crossing",
    "find_crossings",
    "interpolated_crossings",
    "append_output_weights",
]


def abcd(sys: control.LTI) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Float state-space matrices of an LTI system, with consistent 2-D shapes.

    Parameters
    ----------
    sys : control.LTI
        A ``StateSpace`` or ``TransferFunction`` (realized by :func:`control.tf2ss`).

    Returns
    -------
    A : numpy.ndarray
        (n, n), also for ``n = 0``.
    B : numpy.ndarray
        (n, m).
    C : numpy.ndarray
        (p, n).
    D : numpy.ndarray
        (p, m).

    Raises
    ------
    TypeError
        If ``sys`` is not a python-control LTI system.
    """
    if isinstance(sys, control.StateSpace):
        s = sys
    elif isinstance(sys, control.TransferFunction):
        s = control.tf2ss(sys)
    else:
        raise TypeError(f"sys must be a control.StateSpace or TransferFunction, got {type(sys).__name__}")
    n = s.nstates
    A = np.asarray(s.A, float).reshape(n, n)
    B = np.asarray(s.B, float).reshape(n, s.ninputs)
    C = np.asarray(s.C, float).reshape(s.noutputs, n)
    D = np.asarray(s.D, float).reshape(s.noutputs, s.ninputs)
    return A, B, C, D


def ss_freqresp(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray,
                omega: np.ndarray) -> np.ndarray:
    """Frequency response ``C (j w I - A)^-1 B + D`` for many frequencies.

    Uses the modal form when the eigenvector matrix is well conditioned (``cond < 1e8``),
    otherwise batched linear solves.

    Parameters
    ----------
    A, B, C, D : numpy.ndarray
        State-space matrices, shapes (n, n), (n, m), (p, n), (p, m).
    omega : numpy.ndarray
        Frequencies [rad/s] (flattened).

    Returns
    -------
    numpy.ndarray
        Complex, shape ``(len(omega), p, m)``.

    Raises
    ------
    ValueError
        If the shapes are inconsistent or a frequency is not finite and >= 0.
    """
    A, B, C, D = (np.atleast_2d(np.asarray(M, dtype=float)) for M in (A, B, C, D))
    w = check_frequencies(omega)
    n = A.shape[0]
    if A.shape != (n, n) or B.shape[0] != n or C.shape[1] != n or D.shape != (C.shape[0], B.shape[1]):
        raise ValueError(f"A, B, C, D have inconsistent shapes {A.shape}, {B.shape}, {C.shape}, {D.shape}")
    if n == 0:
        return np.broadcast_to(D.astype(complex), (w.size,) + D.shape).copy()
    lam, V = np.linalg.eig(A)
    if np.linalg.cond(V) < 1e8:
        CV = C @ V
        VB = np.linalg.solve(V, B)
        inv = 1.0 / (1j * w[:, None] - lam[None, :])  # (nw, n)
        return np.einsum("pn,wn,nm->wpm", CV, inv, VB) + D[None]
    s = 1j * w[:, None, None]
    X = np.linalg.solve(s * np.eye(n)[None] - A[None], np.broadcast_to(B, (w.size,) + B.shape))
    return C[None] @ X + D[None]


def siso_freqresp(sys: control.LTI, omega: np.ndarray) -> np.ndarray:
    """``sys(j omega)`` of a SISO system for many frequencies, vectorized.

    Uses :func:`ss_freqresp` on a state-space realization; much faster than
    ``sys(1j * omega)`` for thousands of frequencies.

    Parameters
    ----------
    sys : control.LTI
        SISO system.
    omega : numpy.ndarray
        Frequencies [rad/s] (flattened).

    Returns
    -------
    numpy.ndarray
        Complex, shape ``(len(omega),)``.

    Raises
    ------
    ValueError
        If ``sys`` is not SISO.
    """
    A, B, C, D = abcd(sys)
    if B.shape[1] != 1 or C.shape[0] != 1:
        raise ValueError(f"sys must be SISO, got {C.shape[0]}x{B.shape[1]}")
    return ss_freqresp(A, B, C, D, np.asarray(omega, float).ravel())[:, 0, 0]


@dataclass(frozen=True)
class ControllerMatrices:
    """A controller ``u = K_r r + K_y y`` split into its columns (shared states).

    Attributes
    ----------
    A : numpy.ndarray
        Controller state matrix (nk, nk).
    B_r, B_y : numpy.ndarray
        Input columns (nk, 1) for ``r`` and ``y`` (``B_r = 0`` for a feedback-only controller).
    C : numpy.ndarray
        Output row (1, nk).
    D_r, D_y : float
        Feedthrough from ``r`` and from ``y`` [rad/rad].

    Raises
    ------
    ValueError
        On inconsistent shapes or non-finite entries.
    """

    A: np.ndarray
    B_r: np.ndarray
    B_y: np.ndarray
    C: np.ndarray
    D_r: float
    D_y: float

    def __post_init__(self) -> None:
        nk = np.shape(self.A)[0] if np.ndim(self.A) == 2 else -1
        want = {"A": (nk, nk), "B_r": (nk, 1), "B_y": (nk, 1), "C": (1, nk)}
        for name, shape in want.items():
            M = np.asarray(getattr(self, name))
            if nk < 0 or M.shape != shape or not np.all(np.isfinite(M)):
                raise ValueError(f"{name} must be finite with shape {shape} (A is nk x nk), got {M.shape}")
        for name in ("D_r", "D_y"):
            if not np.isfinite(getattr(self, name)):
                raise ValueError(f"{name} must be finite")


def controller_matrices(controller: control.LTI | ControllerMatrices) -> ControllerMatrices:
    """Split a 2-DOF controller (inputs ``[r, y]``) or a feedback controller (``[y]``) into columns.

    Parameters
    ----------
    controller : control.LTI or ControllerMatrices
        One output ``u`` [rad]; inputs ``[r, y]`` or ``[y]`` in the positive convention
        ``u = K_r r + K_y y`` (eq. 4.25).  A :class:`ControllerMatrices` is returned unchanged.

    Returns
    -------
    ControllerMatrices
        The matrices of the ``r`` and ``y`` columns (``B_r = 0``, ``D_r = 0`` without ``r``).

    Raises
    ------
    TypeError
        If ``controller`` is not an LTI system or :class:`ControllerMatrices`.
    ValueError
        If the controller does not have one output and one or two inputs.
    """
    if isinstance(controller, ControllerMatrices):
        return controller
    check_lti(controller, "controller")
    Ak, Bk, Ck, Dk = abcd(controller)
    if Ck.shape[0] != 1:
        raise ValueError("controller must have one output (u = delta_c)")
    m = Bk.shape[1]
    if m not in (1, 2):
        raise ValueError(f"controller must have inputs [r, y] or [y], got {m} inputs")
    nk = Ak.shape[0]
    B_r = Bk[:, 0:1].reshape(nk, 1) if m == 2 else np.zeros((nk, 1))
    D_r = float(Dk[0, 0]) if m == 2 else 0.0
    return ControllerMatrices(Ak, B_r, Bk[:, m - 1:m].reshape(nk, 1), Ck.reshape(1, nk), D_r,
                              float(Dk[0, m - 1]))


def split_2dof(K: control.LTI) -> tuple[control.StateSpace, control.StateSpace]:
    """The columns ``(K_r, K_y)`` of a 2-DOF controller ``u = K_r r + K_y y`` as SISO systems.

    Parameters
    ----------
    K : control.LTI
        1x2 controller, inputs ``[r, y]``.

    Returns
    -------
    K_r : control.StateSpace
        Feedforward part (input ``r``), with the full realization of ``K`` (not minimized).
    K_y : control.StateSpace
        Feedback part (input ``y``), same realization.

    Raises
    ------
    TypeError
        If ``K`` is not an LTI system.
    ValueError
        If ``K`` is not 1x2.
    """
    check_lti(K, "K")
    if K.ninputs != 2 or K.noutputs != 1:
        raise ValueError(f"K must be 1x2 (inputs r, y), got {K.noutputs}x{K.ninputs}")
    km = controller_matrices(K)
    return (control.ss(km.A, km.B_r, km.C, [[km.D_r]]),
            control.ss(km.A, km.B_y, km.C, [[km.D_y]]))


def closed_loop_2dof_matrices(A: np.ndarray, B: np.ndarray, C: np.ndarray,
                              controller: control.LTI | ControllerMatrices, D: float = 0.0
                              ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Closed loop of ``y = G u + d``, ``u = K_r r + K_y y`` for one plant or a stack (eq. 4.25-4.26).

    With ``den = 1 - D K_y(inf)``: ``u = (D_y C x + C_k x_k + D_r r + D_y d) / den`` and
    ``y = (C x + D C_k x_k + D D_r r + d) / den``.  For ``D = 0`` the state matrix is
    ``[[A + B D_y C, B C_k], [B_y C, A_k]]``.

    Parameters
    ----------
    A, B : numpy.ndarray
        Plant matrices, one plant (n, n), (n, 1) or a stack (N, n, n), (N, n, 1).
    C : numpy.ndarray
        Plant output row (1, n) (or stacked (N, 1, n)).
    controller : control.LTI or ControllerMatrices
        Inputs ``[r, y]`` or ``[y]``, see :func:`controller_matrices`.
    D : float
        Plant feedthrough [rad/rad] (0 for the plants of eq. 4.8).

    Returns
    -------
    Acl : numpy.ndarray
        (n + nk, n + nk) or stacked (N, n + nk, n + nk); states: plant, then controller.
    Bcl : numpy.ndarray
        Inputs ``[r, d]``: (n + nk, 2) or (N, n + nk, 2).
    Ccl : numpy.ndarray
        Outputs ``[y, u]``: (2, n + nk) or (N, 2, n + nk).
    Dcl : numpy.ndarray
        (2, 2).

    Raises
    ------
    ValueError
        On inconsistent plant shapes, a non-finite ``D``, an algebraic loop (``1 - D D_y = 0``) or a
        bad controller.
    """
    km = controller_matrices(controller)
    A = np.asarray(A, float)
    B = np.asarray(B, float)
    C = np.asarray(C, float)
    single = A.ndim == 2
    A3, B3 = (A[None], B[None]) if single else (A, B)
    N, n = A3.shape[0], A3.shape[1]
    if A3.ndim != 3 or A3.shape[2] != n or B3.shape[-2:] != (n, 1) or C.shape[-2:] != (1, n):
        raise ValueError(f"A, B, C must be (N,) n x n, n x 1, 1 x n, got {A.shape}, {B.shape}, {C.shape}")
    nk = km.A.shape[0]
    dg = check_real(D, "D")
    den = 1.0 - dg * km.D_y
    if abs(den) < 1e-12:
        raise ValueError("algebraic loop: 1 - D_G D_Ky = 0")
    fd, fr = km.D_y / den, km.D_r / den     # u = fd C x + Fk xk + fr r + fd d
    Fk = km.C / den
    if dg == 0.0:
        Cy, Cyk, dyr, dyd = C, None, 0.0, 1.0   # y = C x + d
    else:
        Cy, Cyk, dyr, dyd = C / den, dg * Fk, dg * fr, 1.0 / den
    Acl = np.zeros((N, n + nk, n + nk))
    Acl[:, :n, :n] = A3 + (fd * B3) @ C
    Acl[:, :n, n:] = B3 @ Fk
    Acl[:, n:, :n] = km.B_y @ Cy
    Acl[:, n:, n:] = km.A if Cyk is None else km.A + km.B_y @ Cyk
    Bcl = np.zeros((N, n + nk, 2))
    Bcl[:, :n, 0:1] = B3 * fr
    Bcl[:, :n, 1:2] = B3 * fd
    Bcl[:, n:, 0:1] = km.B_r if dyr == 0.0 else km.B_r + km.B_y * dyr
    Bcl[:, n:, 1:2] = km.B_y * dyd
    Ccl = np.zeros((N, 2, n + nk))
    Ccl[:, 0:1, :n] = Cy
    if Cyk is not None:
        Ccl[:, 0:1, n:] = Cyk
    Ccl[:, 1:2, :n] = fd * C
    Ccl[:, 1:2, n:] = Fk
    Dcl = np.array([[dyr, dyd], [fr, fd]])
    if single:
        return Acl[0], Bcl[0], Ccl[0], Dcl
    return Acl, Bcl, Ccl, Dcl


def closed_loop_2dof(G: control.LTI, K: control.LTI) -> control.StateSpace:
    """Closed loop of ``y = G u + d``, ``u = K [r; y]`` (eq. 4.25-4.26, Fig. 4.5).

    Parameters
    ----------
    G : control.LTI
        SISO plant from ``u = delta_c`` [rad] to ``y = theta_m`` [rad].
    K : control.LTI
        Controller with inputs ``[r, y]`` (or ``[y]``), positive convention ``u = K_r r + K_y y``.

    Returns
    -------
    control.StateSpace
        Inputs ``[r, d]`` [rad], outputs ``[y, u]`` [rad]; states: plant then controller.
        ``y/r = S G K_r``, ``y/d = S``, ``u/r = S K_r``, ``u/d = K_y S`` with ``S = 1/(1 - G K_y)``.

    Raises
    ------
    TypeError
        If ``G`` or ``K`` is not an LTI system.
    ValueError
        If ``G`` is not SISO, ``K`` is not a controller with inputs ``[r, y]`` or ``[y]`` and one
        output, or on an algebraic loop.
    """
    check_lti(G, "G", siso=True)
    check_lti(K, "controller K")
    Ag, Bg, Cg, Dg = abcd(G)
    Acl, Bcl, Ccl, Dcl = closed_loop_2dof_matrices(Ag, Bg, Cg, K, float(Dg[0, 0]))
    return control.ss(Acl, Bcl, Ccl, Dcl, inputs=["r", "d"], outputs=["y", "u"])


def sign_change_brackets(values: np.ndarray) -> np.ndarray:
    """Grid intervals over which a sampled real function changes sign strictly (vectorized).

    Parameters
    ----------
    values : numpy.ndarray
        Samples ``f(x_k)`` along the last axis, any leading shape.

    Returns
    -------
    numpy.ndarray
        Boolean, shape ``values.shape[:-1] + (n - 1,)``: True where
        ``sign(f_k) sign(f_k+1) < 0`` (an exact zero on the grid is not a bracket).

    Raises
    ------
    ValueError
        If ``values`` has no axis.
    """
    v = np.asarray(values)
    if v.ndim < 1:
        raise ValueError("values must have at least one axis (samples along the last)")
    return np.sign(v[..., :-1]) * np.sign(v[..., 1:]) < 0


def refine_crossing(fun: Callable[[float], float], lo: float, hi: float) -> float:
    """Zero of ``fun`` in the bracket ``[lo, hi]`` by Brent's method.

    Parameters
    ----------
    fun : callable
        Real scalar function with ``fun(lo)`` and ``fun(hi)`` of opposite signs.
    lo, hi : float
        Bracket.

    Returns
    -------
    float
        The zero, to ``xtol = 1e-12`` (absolute) and ``rtol = 1e-13``.

    Raises
    ------
    ValueError
        If ``fun(lo)`` and ``fun(hi)`` do not have opposite signs (or one is zero or not finite).
    """
    flo, fhi = fun(lo), fun(hi)
    if not (np.isfinite(flo) and np.isfinite(fhi) and flo * fhi < 0):
        raise ValueError(f"lo, hi must bracket a sign change of fun, got fun(lo)={flo!r}, fun(hi)={fhi!r}")
    return brentq(fun, lo, hi, xtol=1e-12, rtol=1e-13, maxiter=200)


def find_crossings(fun: Callable[[float], float], grid: np.ndarray,
                   values: np.ndarray | None = None) -> np.ndarray:
    """Every sign change of ``fun`` on ``grid``, each refined by Brent's method.

    Parameters
    ----------
    fun : callable
        Real scalar function of the grid variable.
    grid : numpy.ndarray
        Increasing grid, shape (n,).
    values : numpy.ndarray, optional
        ``fun`` on the grid, if already computed (vectorized); else ``fun`` is called per point.

    Returns
    -------
    numpy.ndarray
        Zeros in increasing order, one per bracket of :func:`sign_change_brackets`.

    Raises
    ------
    ValueError
        If ``grid`` is not one-dimensional and strictly increasing, or ``values`` has another shape.
    """
    x = np.asarray(grid, dtype=float)
    if x.ndim != 1 or np.any(np.diff(x) <= 0):
        raise ValueError("grid must be one-dimensional and strictly increasing")
    if values is not None and np.shape(values) != x.shape:
        raise ValueError(f"values must have the shape of grid {x.shape}, got {np.shape(values)}")
    f = np.array([fun(float(xk)) for xk in x]) if values is None else np.asarray(values)
    idx = np.nonzero(sign_change_brackets(f))[0]
    return np.array([refine_crossing(fun, x[i], x[i + 1]) for i in idx], dtype=float)


def interpolated_crossings(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Sign changes of sampled functions located by linear interpolation (vectorized grids).

    Parameters
    ----------
    values : numpy.ndarray
        Samples along the last axis, any leading shape (e.g. one row per Monte Carlo loop).

    Returns
    -------
    mask : numpy.ndarray
        :func:`sign_change_brackets` of ``values``.
    t : numpy.ndarray
        Fraction in ``[0, 1]`` of each interval at which the chord crosses zero,
        ``f_k / (f_k - f_k+1)`` (meaningful where ``mask``); interpolate any other sampled
        quantity ``q`` as ``q_k + t (q_k+1 - q_k)``.

    Raises
    ------
    ValueError
        If ``values`` has no axis.
    """
    v = np.asarray(values)
    mask = sign_change_brackets(v)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = v[..., :-1] / (v[..., :-1] - v[..., 1:])
    return mask, t


def append_output_weights(A: np.ndarray, B: np.ndarray,
                          signals: Sequence[tuple[np.ndarray, np.ndarray]],
                          weights: Sequence[control.LTI]
                          ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Series-connect SISO weights onto signals of a system: weighted outputs ``z_k = W_k s_k``.

    The base system is ``x' = A x + B w``; signal ``k`` is ``s_k = Cs_k x + Ds_k w``.  Weight
    ``W_k`` (realization ``Aw, Bw, Cw, Dw`` from :func:`abcd`) is driven by ``s_k``:
    ``x_k' = Aw x_k + Bw s_k``, ``z_k = Cw x_k + Dw s_k``.

    Parameters
    ----------
    A : numpy.ndarray
        Base state matrix (n, n).
    B : numpy.ndarray
        Base input matrix (n, m).
    signals : sequence of (numpy.ndarray, numpy.ndarray)
        ``(Cs_k, Ds_k)`` with shapes (1, n) and (1, m).
    weights : sequence of control.LTI
        SISO weights, one per signal.

    Returns
    -------
    A : numpy.ndarray
        Augmented state matrix, states ``[x, x_W1, x_W2, ...]``.
    B : numpy.ndarray
        Augmented input matrix (same inputs ``w``).
    Cz, Dz : numpy.ndarray
        Rows of the weighted outputs ``z_k``, shapes (K, n_aug) and (K, m).

    Raises
    ------
    ValueError
        If the numbers of signals and weights differ or a weight is not SISO.
    """
    if len(signals) != len(weights):
        raise ValueError(f"{len(signals)} signals but {len(weights)} weights")
    A0, B0 = np.asarray(A, float), np.asarray(B, float)
    n, m = B0.shape
    blocks = [abcd(W) for W in weights]
    for k, (_, Bw, Cw, _) in enumerate(blocks):
        if Bw.shape[1] != 1 or Cw.shape[0] != 1:
            raise ValueError(f"weight {k} must be SISO")
    ntot = n + sum(b[0].shape[0] for b in blocks)
    Aa = np.zeros((ntot, ntot))
    Aa[:n, :n] = A0
    Ba = np.zeros((ntot, m))
    Ba[:n, :] = B0
    Cz = np.zeros((len(blocks), ntot))
    Dz = np.zeros((len(blocks), m))
    off = n
    for k, ((Aw, Bw, Cw, Dw), (Cs, Ds)) in enumerate(zip(blocks, signals)):
        i = slice(off, off + Aw.shape[0])
        Cs_full = np.zeros((1, ntot))
        Cs_full[:, :n] = Cs
        Ds = np.asarray(Ds, float).reshape(1, m)
        Aa[i, :] += Bw @ Cs_full
        Aa[i, i] += Aw
        Ba[i, :] = Bw @ Ds
        Cz[k:k + 1, :] = Dw @ Cs_full
        Cz[k:k + 1, i] += Cw
        Dz[k:k + 1, :] = Dw @ Ds
        off = i.stop
    return Aa, Ba, Cz, Dz
