"""The polytopic gain-scheduled controller of eq. 4.37-4.38.

Eq. 4.37 prints ``u = C_k(p) x_k + D_k(p) u``; the controller's second input is the measurement, so
it reads ``u = C_k(p) x_k + D_k(p) y`` (here ``D_k`` multiplies ``[r; y]``, the 2-DOF controller's
inputs).  The scheduling parameter is the flight time, as in the dissertation ("the state-space
matrices of the controller at the corresponding flight time are obtained by convex interpolation of
the controller set"):

    [[A_k(t), B_k(t)], [C_k(t), D_k(t)]] = sum_i alpha_i(t) [[A_k,i, B_k,i], [C_k,i, D_k,i]]      (4.38)

with the hat functions of the vertex times (``alpha_i + alpha_i+1 = 1`` between neighbouring
vertices, all others 0).  Rule outside the vertex times: clamp (the first / last vertex's matrices).

A convex combination of state-space matrices means something only if the vertex controllers share
state coordinates: each realization is defined only up to a similarity transform.  The raw
realizations of the H-infinity synthesis (SB10AD's central controller: an estimator of the
generalized plant's state, whose structure is the same at every vertex) and of the LQI (estimated
plant state and integrated error) share them by construction; a balanced or reduced realization
(:func:`balanced_realization`) picks its ordering and signs per vertex and does not.  The book
measures both (:func:`controller_distance`, :func:`realization_distance`).
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import control
import numpy as np
from scipy.linalg import solve_continuous_lyapunov

from lvlib.control.checks import check_lti
from lvlib.control.lti import ControllerMatrices, abcd, ss_freqresp
from lvlib.util.checks import check_frequencies

__all__ = ["PolytopicController", "polytopic_controller", "balanced_realization", "controller_distance",
           "realization_distance"]


@dataclass(frozen=True)
class PolytopicController:
    """Vertex controllers and their convex interpolation in time (eq. 4.38).

    Attributes
    ----------
    times : numpy.ndarray
        Vertex times [s], strictly increasing, shape (q,).
    A : numpy.ndarray
        Vertex state matrices, shape (q, n, n).
    B : numpy.ndarray
        Input matrices for ``[r, y]``, shape (q, n, 2).
    C : numpy.ndarray
        Output rows, shape (q, 1, n).
    D : numpy.ndarray
        Feedthrough from ``[r, y]``, shape (q, 1, 2).
    name : str
        Label.

    Raises
    ------
    ValueError
        Inconsistent shapes, non-finite entries, times not strictly increasing.
    """

    times: np.ndarray
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    name: str = ""

    def __post_init__(self) -> None:
        tt = np.asarray(self.times, dtype=float).ravel()
        q = tt.size
        if q < 1 or not np.all(np.isfinite(tt)) or np.any(np.diff(tt) <= 0):
            raise ValueError("times must be finite and strictly increasing, at least one vertex")
        A, B, C, D = (np.asarray(M, dtype=float) for M in (self.A, self.B, self.C, self.D))
        n = A.shape[-1] if A.ndim == 3 else -1
        want = {"A": (q, n, n), "B": (q, n, 2), "C": (q, 1, n), "D": (q, 1, 2)}
        for name, M in zip("ABCD", (A, B, C, D)):
            if n < 0 or M.shape != want[name] or not np.all(np.isfinite(M)):
                raise ValueError(f"{name} must be finite with shape {want[name]} (q = {q} vertices), got "
                                 f"{M.shape}")
        for name, M in zip(("times", "A", "B", "C", "D"), (tt, A, B, C, D)):
            M = M.copy()
            M.setflags(write=False)
            object.__setattr__(self, name, M)

    @property
    def n_states(self) -> int:
        """Controller order n."""
        return int(self.A.shape[-1])

    @property
    def n_vertices(self) -> int:
        """Number of vertices q."""
        return int(self.times.size)

    def weights(self, t: object) -> np.ndarray:
        """Polytopic coordinates ``alpha_i(t)`` of eq. 4.38 (hat functions; clamped outside).

        Parameters
        ----------
        t : float or array_like
            Flight times [s], finite.

        Returns
        -------
        numpy.ndarray
            Shape (N, q), rows non-negative and summing to 1.

        Raises
        ------
        ValueError
            If a time is not finite.
        """
        tt = np.atleast_1d(np.asarray(t, dtype=float)).ravel()
        if not np.all(np.isfinite(tt)):
            raise ValueError("t must be finite")
        q = self.n_vertices
        W = np.zeros((tt.size, q))
        if q == 1:
            W[:, 0] = 1.0
            return W
        tc = np.clip(tt, self.times[0], self.times[-1])
        i = np.clip(np.searchsorted(self.times, tc, side="right") - 1, 0, q - 2)
        s = (tc - self.times[i]) / (self.times[i + 1] - self.times[i])
        rows = np.arange(tt.size)
        W[rows, i] = 1.0 - s
        W[rows, i + 1] += s
        return W

    def matrices(self, t: object) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Interpolated controller matrices (eq. 4.38) at times ``t``.

        Parameters
        ----------
        t : float or array_like
            Flight times [s].

        Returns
        -------
        A, B, C, D : numpy.ndarray
            Shapes (N, n, n), (N, n, 2), (N, 1, n), (N, 1, 2).

        Raises
        ------
        ValueError
            If a time is not finite.
        """
        W = self.weights(t)
        return tuple(np.einsum("tq,q...->t...", W, M) for M in (self.A, self.B, self.C, self.D))

    def at(self, t: float) -> control.StateSpace:
        """The controller at one flight time as a ``StateSpace`` (inputs ``[r, y]``, output ``u``).

        Parameters
        ----------
        t : float
            Flight time [s].

        Returns
        -------
        control.StateSpace
            ``u = K_r(t) r + K_y(t) y``.

        Raises
        ------
        ValueError
            If ``t`` is not one finite time.
        """
        if np.ndim(t) != 0:
            raise ValueError(f"t must be one time, got shape {np.shape(t)}")
        A, B, C, D = (M[0] for M in self.matrices(t))
        return control.ss(A, B, C, D, inputs=["r", "y"], outputs=["u"])

    def controller_matrices(self, t: float) -> ControllerMatrices:
        """The controller at one time split into its ``r`` and ``y`` columns.

        Parameters
        ----------
        t : float
            Flight time [s].

        Returns
        -------
        lvlib.control.lti.ControllerMatrices
            ``A, B_r, B_y, C, D_r, D_y``.

        Raises
        ------
        ValueError
            If ``t`` is not one finite time.
        """
        if np.ndim(t) != 0:
            raise ValueError(f"t must be one time, got shape {np.shape(t)}")
        A, B, C, D = (M[0] for M in self.matrices(t))
        return ControllerMatrices(A, B[:, 0:1], B[:, 1:2], C, float(D[0, 0]), float(D[0, 1]))

    def vertex(self, i: int) -> control.StateSpace:
        """Vertex controller ``i`` as a ``StateSpace``.

        Parameters
        ----------
        i : int
            Vertex index, ``0 <= i < q``.

        Returns
        -------
        control.StateSpace
            Inputs ``[r, y]``, output ``u``.

        Raises
        ------
        IndexError
            If ``i`` is out of range.
        """
        if isinstance(i, bool) or not isinstance(i, (int, np.integer)) or not 0 <= i < self.n_vertices:
            raise IndexError(f"i must be a vertex index in [0, {self.n_vertices}), got {i!r}")
        return control.ss(self.A[i], self.B[i], self.C[i], self.D[i], inputs=["r", "y"], outputs=["u"])

    def freqresp(self, t: object, omega: object) -> np.ndarray:
        """Frequency responses of ``K_r(t)`` and ``K_y(t)`` for many times and frequencies.

        Parameters
        ----------
        t : float or array_like
            Flight times [s], shape (N,).
        omega : array_like
            Frequencies [rad/s], shape (F,), finite and >= 0.

        Returns
        -------
        numpy.ndarray
            Complex, shape (N, F, 2): ``[K_r(j omega), K_y(j omega)]`` at each time.

        Raises
        ------
        ValueError
            Non-finite times, or frequencies that are not finite and >= 0.
        """
        w = check_frequencies(omega)
        A, B, C, D = self.matrices(t)
        return np.stack([ss_freqresp(A[k], B[k], C[k], D[k], w)[:, 0, :] for k in range(A.shape[0])])

    def singular_values(self, t: object, omega: object) -> np.ndarray:
        """Largest singular value of the 1x2 controller ``[K_r, K_y](j omega)`` (Fig. 4.26).

        Parameters
        ----------
        t : float or array_like
            Flight times [s], shape (N,).
        omega : array_like
            Frequencies [rad/s], shape (F,).

        Returns
        -------
        numpy.ndarray
            Shape (N, F): ``sqrt(|K_r|^2 + |K_y|^2)`` [-].

        Raises
        ------
        ValueError
            As :meth:`freqresp`.
        """
        return np.sqrt(np.sum(np.abs(self.freqresp(t, omega)) ** 2, axis=-1))


def polytopic_controller(controllers: Sequence[control.StateSpace], times: Sequence[float],
                         name: str = "") -> PolytopicController:
    """Build the polytopic controller of eq. 4.38 from vertex controllers (their realizations as given).

    Parameters
    ----------
    controllers : sequence of control.StateSpace
        Vertex controllers, inputs ``[r, y]``, one output, all of the same order.
    times : sequence of float
        Their design times [s], strictly increasing.
    name : str
        Label.

    Returns
    -------
    PolytopicController
        Interpolation in the given realizations (no coordinate change).

    Raises
    ------
    TypeError
        If a controller is not a ``StateSpace``.
    ValueError
        Unequal lengths or orders, a controller that is not 1x2, bad times.
    """
    ctrls = list(controllers)
    tt = list(np.asarray(times, dtype=float).ravel())
    if len(ctrls) != len(tt) or not ctrls:
        raise ValueError(f"controllers and times must have the same non-zero length, got {len(ctrls)} and {len(tt)}")
    mats = []
    for k, K in enumerate(ctrls):
        check_lti(K, f"controllers[{k}]", statespace=True)
        if K.ninputs != 2 or K.noutputs != 1:
            raise ValueError(f"controllers[{k}] must be 1x2 (inputs r, y), got {K.noutputs}x{K.ninputs}")
        mats.append(abcd(K))
    orders = {m[0].shape[0] for m in mats}
    if len(orders) != 1:
        raise ValueError(f"controllers must all have the same order, got {sorted(orders)}")
    return PolytopicController(np.array(tt), *(np.stack([m[i] for m in mats]) for i in range(4)), name=name)


def balanced_realization(K: control.StateSpace) -> tuple[control.StateSpace, np.ndarray]:
    """Balanced realization of a stable controller (square-root method), ordered by Hankel singular value.

    Each state's sign and the ordering follow from the singular value decompositions, so two
    balanced realizations of nearby controllers need not share coordinates: the point of the
    comparison in the book.

    Parameters
    ----------
    K : control.StateSpace
        Stable controller.

    Returns
    -------
    Kb : control.StateSpace
        The same transfer function in balanced coordinates (full order).
    hsv : numpy.ndarray
        Hankel singular values, decreasing.

    Raises
    ------
    TypeError
        If ``K`` is not a ``StateSpace``.
    ValueError
        If ``K`` is not stable or its gramians are singular (not minimal).
    """
    check_lti(K, "K", statespace=True)
    A, B, C, D = abcd(K)
    lam = np.linalg.eigvals(A)
    if lam.size and lam.real.max() >= 0:
        raise ValueError("K must be stable for a balanced realization")

    def sqrt_psd(W: np.ndarray) -> np.ndarray:
        w, V = np.linalg.eigh(0.5 * (W + W.T))
        if w.min() <= 1e-14 * max(w.max(), 1e-300):
            raise ValueError("K: a gramian is singular (the realization is not minimal)")
        return V * np.sqrt(w)

    Lc = sqrt_psd(solve_continuous_lyapunov(A, -B @ B.T))
    Lo = sqrt_psd(solve_continuous_lyapunov(A.T, -C.T @ C))
    U, s, Vt = np.linalg.svd(Lo.T @ Lc)
    S = np.diag(s ** -0.5)
    T, Ti = Lc @ Vt.T @ S, S @ U.T @ Lo.T
    return control.ss(Ti @ A @ T, Ti @ B, C @ T, D, inputs=K.input_labels, outputs=K.output_labels), s


def controller_distance(Ka: control.StateSpace, Kb: control.StateSpace, omega: object) -> np.ndarray:
    """Coordinate-free distance of two 2-DOF controllers: largest relative difference of each column.

    Parameters
    ----------
    Ka, Kb : control.StateSpace
        1x2 controllers (inputs ``[r, y]``).
    omega : array_like
        Frequencies [rad/s], finite and > 0.

    Returns
    -------
    numpy.ndarray
        Shape (2,): ``max_w |K_a - K_b| / max(|K_a|, |K_b|)`` for the ``r`` and ``y`` columns [-].

    Raises
    ------
    TypeError
        If a controller is not an LTI system.
    ValueError
        Controllers that are not 1x2 or bad frequencies.
    """
    w = check_frequencies(omega, positive=True)
    if w.size == 0:
        raise ValueError("omega: at least one frequency is needed, got none")
    out = []
    for name, K in (("Ka", Ka), ("Kb", Kb)):
        check_lti(K, name)
        if K.ninputs != 2 or K.noutputs != 1:
            raise ValueError(f"{name} must be 1x2 (inputs r, y), got {K.noutputs}x{K.ninputs}")
        out.append(ss_freqresp(*abcd(K), w)[:, 0, :])
    fa, fb = out
    den = np.maximum(np.maximum(np.abs(fa), np.abs(fb)), 1e-300)
    return np.max(np.abs(fa - fb) / den, axis=0)


def realization_distance(Ka: control.StateSpace, Kb: control.StateSpace) -> float:
    """Relative distance of two realizations: ``||S_a - S_b||_F / ||S_a||_F`` of ``S = [[A, B], [C, D]]``.

    Small only if the realizations are close *and* use the same coordinates (unlike
    :func:`controller_distance`, which compares transfer functions).

    Parameters
    ----------
    Ka, Kb : control.StateSpace
        Controllers of the same order and input/output dimensions.

    Returns
    -------
    float
        The relative Frobenius distance [-].

    Raises
    ------
    TypeError
        If a controller is not a ``StateSpace``.
    ValueError
        Different orders or dimensions.
    """
    check_lti(Ka, "Ka", statespace=True)
    check_lti(Kb, "Kb", statespace=True)
    Sa, Sb = (np.block([[M[0], M[1]], [M[2], M[3]]]) for M in (abcd(Ka), abcd(Kb)))
    if Sa.shape != Sb.shape:
        raise ValueError(f"Ka and Kb must have the same order and dimensions, got {Sa.shape} and {Sb.shape}")
    return float(np.linalg.norm(Sa - Sb) / max(np.linalg.norm(Sa), 1e-300))
