"""Shared state coordinates of vertex controllers, tested directly (the premise of eq. 4.38).

Two realizations ``(A_a, B_a, C_a, D_a)`` and ``(A_b, B_b, C_b, D_b)`` of the same transfer function
are related by a similarity transform ``T``: ``A_b T = T A_a``, ``B_b = T B_a``, ``C_b T = C_a``.
For two *different* controllers no ``T`` is exact; the best one in the least-squares sense,

    T* = argmin_T  ||A_b T - T A_a||_F^2 / ||A||^2 + ||B_b - T B_a||_F^2 / ||B||^2 + ||C_b T - C_a||_F^2 / ||C||^2

(each block normalized by the mean Frobenius norm of the two realizations' blocks; linear in ``T``,
solved through the Kronecker form), says in which coordinates ``b`` is closest to ``a``.  The
interpolation of eq. 4.38 combines the matrices as they are, i.e. assumes ``T* = I``.  How far ``T*``
is from the identity is measured by what it does to a realization, the *coordinate departure*

    delta = ||S_a(T*) - S_a||_F / ||S_a||_F,   S_a(T) = [[T A_a T^-1, T B_a], [C_a T^-1, D_a]]

(``||T* - I||_2`` itself is dominated by badly scaled states: the raw synthesis states span many
orders of magnitude).  If the realizations share coordinates, ``delta`` is no larger than the
controllers' transfer-function distance ``d_tf``; a sign flip or a reordering of states (as balanced
realizations do vertex by vertex) makes ``delta`` of order one whatever the transfer functions.

:func:`similarity` computes ``T*`` and the two sides of that comparison; :func:`shared_coordinates`
applies the criterion to a sequence of controllers.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import control
import numpy as np

from lvlib.control.checks import check_lti
from lvlib.control.lti import abcd
from lvlib.scheduling.polytopic import controller_distance
from lvlib.util.checks import check_frequencies, check_real

__all__ = ["Similarity", "similarity", "shared_coordinates", "SHARED_RATIO"]

#: Largest admissible ratio ``delta / d_tf`` for "shared coordinates" [-].  Chosen: the best change of
#: coordinates moves a realization no farther than the two transfer functions are apart, so the
#: matrices' convex combination is not dominated by a coordinate mismatch.
SHARED_RATIO: float = 1.0


@dataclass(frozen=True)
class Similarity:
    """The best similarity transform between two realizations (:func:`similarity`).

    Attributes
    ----------
    T : numpy.ndarray
        ``T*``, shape (n, n).
    departure : float
        Coordinate departure ``delta`` of ``T*`` on realization ``a`` [-] (module docstring).
    t_norm : float
        ``||T* - I||_2`` [-] (scale-dependent, for information).
    residual : float
        Relative residual of the fit at ``T*`` [-] (0: ``b`` is exactly ``a`` in other coordinates).
    residual_identity : float
        The same at ``T = I`` [-] (the mismatch the interpolation accepts).
    transfer : float
        Coordinate-free distance: the larger column of
        :func:`lvlib.scheduling.polytopic.controller_distance` [-].
    """

    T: np.ndarray
    departure: float
    t_norm: float
    residual: float
    residual_identity: float
    transfer: float

    @property
    def ratio(self) -> float:
        """``departure / transfer`` [-]: how much farther the coordinates are than the transfer functions."""
        return float(self.departure / max(self.transfer, 1e-300))


def _blocks(K: control.StateSpace, name: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    check_lti(K, name, statespace=True)
    return abcd(K)


def similarity(Ka: control.StateSpace, Kb: control.StateSpace, omega: object) -> Similarity:
    """Least-squares similarity transform from realization ``Ka`` to ``Kb``, and the transfer distance.

    Parameters
    ----------
    Ka, Kb : control.StateSpace
        Controllers of the same order and input/output dimensions.
    omega : array_like
        Frequencies of the transfer-function distance [rad/s], finite and > 0.

    Returns
    -------
    Similarity
        ``T*``, its departure from the identity, the fit residuals and the transfer distance.

    Raises
    ------
    TypeError
        If a controller is not a ``StateSpace``.
    ValueError
        Different orders or dimensions, or bad frequencies.
    """
    Aa, Ba, Ca, _ = _blocks(Ka, "Ka")
    Ab, Bb, Cb, _ = _blocks(Kb, "Kb")
    if Aa.shape != Ab.shape or Ba.shape != Bb.shape or Ca.shape != Cb.shape:
        raise ValueError(f"Ka and Kb must have the same order and dimensions, got {Aa.shape}, {Ba.shape}, "
                         f"{Ca.shape} and {Ab.shape}, {Bb.shape}, {Cb.shape}")
    w = check_frequencies(omega, positive=True)
    if w.size == 0:
        raise ValueError("omega: at least one frequency is needed, got none")
    n = Aa.shape[0]
    I = np.eye(n)
    sa = 0.5 * (np.linalg.norm(Aa) + np.linalg.norm(Ab))
    sb = 0.5 * (np.linalg.norm(Ba) + np.linalg.norm(Bb))
    sc = 0.5 * (np.linalg.norm(Ca) + np.linalg.norm(Cb))
    # vec (column-major): vec(X T Y) = (Y^T kron X) vec(T)
    rows = [(np.kron(I, Ab) - np.kron(Aa.T, I)) / sa, np.kron(Ba.T, I) / sb, np.kron(I, Cb) / sc]
    rhs = [np.zeros(n * n), Bb.ravel(order="F") / sb, Ca.ravel(order="F") / sc]
    M, y = np.vstack(rows), np.concatenate(rhs)
    x = np.linalg.lstsq(M, y, rcond=None)[0]
    T = x.reshape(n, n, order="F")
    ynorm = max(np.linalg.norm(y), 1e-300)
    res = float(np.linalg.norm(M @ x - y) / ynorm)
    res_i = float(np.linalg.norm(M @ I.ravel(order="F") - y) / ynorm)
    d = float(np.max(controller_distance(Ka, Kb, w)))
    try:
        Ti = np.linalg.inv(T)
    except np.linalg.LinAlgError:
        return Similarity(T, float("inf"), float("inf"), res, res_i, d)
    Sa = np.block([[Aa, Ba], [Ca, abcd(Ka)[3]]])
    St = np.block([[T @ Aa @ Ti, T @ Ba], [Ca @ Ti, abcd(Ka)[3]]])
    delta = float(np.linalg.norm(St - Sa) / max(np.linalg.norm(Sa), 1e-300))
    return Similarity(T, delta, float(np.linalg.norm(T - I, 2)), res, res_i, d)


def shared_coordinates(controllers: Sequence[control.StateSpace], omega: object,
                       ratio: float = SHARED_RATIO) -> tuple[bool, tuple[Similarity, ...]]:
    """Whether neighbouring controllers share state coordinates: ``delta <= ratio d_tf`` for every pair.

    Parameters
    ----------
    controllers : sequence of control.StateSpace
        At least two controllers of the same order, in schedule order.
    omega : array_like
        Frequencies of the transfer-function distance [rad/s].
    ratio : float
        Largest admissible ``departure / transfer`` (> 0; default :data:`SHARED_RATIO`).

    Returns
    -------
    shared : bool
        The criterion met by every neighbouring pair.
    pairs : tuple of Similarity
        One per neighbouring pair.

    Raises
    ------
    TypeError
        If a controller is not a ``StateSpace``.
    ValueError
        Fewer than two controllers, bad ``ratio``, or as :func:`similarity`.
    """
    ctrls = list(controllers)
    if len(ctrls) < 2:
        raise ValueError(f"controllers: at least two are needed, got {len(ctrls)}")
    ratio = check_real(ratio, "ratio", lo=0.0, lo_open=True)
    pairs = tuple(similarity(a, b, omega) for a, b in zip(ctrls[:-1], ctrls[1:]))
    return bool(all(p.ratio <= ratio for p in pairs)), pairs
