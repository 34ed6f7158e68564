"""Baseline 2-DOF optimal controllers: set-point LQG and LQI (section 4.2).

Every design is returned as a python-control ``StateSpace`` with inputs ``[r, y]``
and output ``u = delta_c`` in the positive convention ``u = K_r r + K_y y``
(eq. 4.25), wrapped in a frozen :class:`Design` with its gains.

Set-point LQG (eq. 4.9-4.13)
    ``u = N r - K x_hat``, ``N = -(C (A - B K)^-1 B)^-1`` (eq. 4.11), Kalman
    estimator ``x_hat' = (A - B K - L C) x_hat + B N r + L y`` (eq. 4.12).

LQI (eq. 4.14-4.20)
    Augmented state ``x~ = [x_dot; e]``, ``e = r - y``.  Eq. (4.14) prints the
    block matrix with its columns in the order ``[e; x_dot]`` while the state is
    ``[x_dot; e]``; the consistent form used here is
    ``A~ = [[A, 0], [-C, 0]]``, ``B~ = [B; 0]`` (constant ``r``), input ``nu = u_dot``.
    PI1 (eq. 4.19) weights ``e`` only; PI2 (eq. 4.20) adds ``y_dot^2 = x_dot^T C^T C x_dot``
    (so ``Q~ = blkdiag(p2 C^T C, p1)``).  ``nu = -K_x x_dot - K_I e`` integrates to
    ``u = -K_x x - K_I int e dt`` (eq. 4.17), realized with a Kalman estimate of ``x``
    (eq. 4.18): controller state ``[x_hat; int e]``.

The LQR/Kalman weights are not given in the dissertation; the values in
:mod:`lvlib.control.params` are calibrated to its nominal margins
(:func:`lvlib.experiments.calibration.calibrate`).  The closed loop and the split into
``K_r``, ``K_y`` are :func:`lvlib.control.lti.closed_loop_2dof` and
:func:`lvlib.control.lti.split_2dof`.
"""
from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np
from scipy.linalg import solve_continuous_are

from lvlib.control import params as cp
from lvlib.control.plant import X_THETA, X_THETA_DOT, PlantParams, plant_matrices
from lvlib.util.checks import check_matrix

__all__ = ["Design", "lqr_gain", "kalman_gain", "design_lqg", "design_lqi"]


@dataclass(frozen=True)
class Design:
    """A 2-DOF controller and the gains it was built from.

    Attributes
    ----------
    name : str
        Short label (``"set-point LQG"``, ``"LQI PI1"``, ``"LQI PI2"``).
    controller : control.StateSpace
        Inputs ``[r, y]`` [rad], output ``u = delta_c`` [rad].
    K : numpy.ndarray
        State-feedback gain (``K`` of eq. 4.9, or ``[K_x, K_I]`` of eq. 4.16).
    L : numpy.ndarray
        Kalman gain (n, 1).
    N : float
        Feedforward gain of eq. (4.11) (``nan`` for LQI).
    weights : LQGWeights or LQIWeights
        The weights dataclass used.
    """

    name: str
    controller: control.StateSpace
    K: np.ndarray
    L: np.ndarray
    N: float
    weights: cp.LQGWeights | cp.LQIWeights


def _check_psd(name: str, M: np.ndarray) -> None:
    M = np.atleast_2d(M)
    if not np.all(np.isfinite(M)):
        raise ValueError(f"{name} must be finite")
    if np.max(np.abs(M - M.T)) > 1e-10 * max(1.0, np.max(np.abs(M))):
        raise ValueError(f"{name} must be symmetric")
    if np.min(np.linalg.eigvalsh(M)) < -1e-12 * max(1.0, np.max(np.abs(M))):
        raise ValueError(f"{name} must be positive semidefinite")


def lqr_gain(A: np.ndarray, B: np.ndarray, Q: np.ndarray, R: np.ndarray) -> np.ndarray:
    """Continuous LQR gain ``K = R^-1 B^T P`` (``u = -K x``).

    Parameters
    ----------
    A, B : numpy.ndarray
        System matrices (n, n), (n, m).
    Q : numpy.ndarray
        State weight (n, n), symmetric positive semidefinite.
    R : numpy.ndarray
        Input weight (m, m), positive definite.

    Returns
    -------
    numpy.ndarray
        Gain (m, n).

    Raises
    ------
    ValueError
        Inconsistent shapes or non-finite entries, ``Q`` not PSD, ``R`` not positive definite, or no
        stabilizing Riccati solution.
    """
    A = check_matrix(A, "A", square=True)
    n = A.shape[0]
    B = check_matrix(B, "B", shape=(n, None))
    Q = check_matrix(Q, "Q", shape=(n, n))
    R = check_matrix(R, "R", shape=(B.shape[1], B.shape[1]))
    _check_psd("Q", Q)
    _check_psd("R", R)
    if np.min(np.linalg.eigvalsh(R)) <= 0:
        raise ValueError("R must be positive definite")
    try:
        P = solve_continuous_are(A, B, Q, R)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise ValueError(f"LQR Riccati equation has no stabilizing solution: {exc}") from exc
    return np.linalg.solve(R, B.T @ P)


def kalman_gain(A: np.ndarray, C: np.ndarray, W: np.ndarray, V: np.ndarray) -> np.ndarray:
    """Steady-state Kalman gain ``L = P C^T V^-1``.

    Parameters
    ----------
    A, C : numpy.ndarray
        System matrices (n, n), (p, n).
    W : numpy.ndarray
        Process-noise intensity (n, n), PSD.
    V : numpy.ndarray
        Measurement-noise intensity (p, p), positive definite.

    Returns
    -------
    numpy.ndarray
        Gain (n, p).

    Raises
    ------
    ValueError
        Inconsistent shapes or non-finite entries, ``W`` not PSD, ``V`` not positive definite, or
        no stabilizing Riccati solution.
    """
    A = check_matrix(A, "A", square=True)
    n = A.shape[0]
    C = check_matrix(C, "C", shape=(None, n))
    W = check_matrix(W, "W", shape=(n, n))
    V = check_matrix(V, "V", shape=(C.shape[0], C.shape[0]))
    _check_psd("W", W)
    _check_psd("V", V)
    if np.min(np.linalg.eigvalsh(V)) <= 0:
        raise ValueError("measurement noise intensity V must be positive definite")
    try:
        P = solve_continuous_are(A.T, C.T, W, V)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise ValueError(f"Kalman Riccati equation has no stabilizing solution: {exc}") from exc
    return P @ C.T @ np.linalg.inv(V)


def _check_inputs(params: object, weights: object, kind: type) -> None:
    # the weights validate their values themselves (lvlib.control.params)
    if not isinstance(params, PlantParams):
        raise TypeError(f"params must be a PlantParams, got {type(params).__name__}")
    if not isinstance(weights, kind):
        raise TypeError(f"weights must be a {kind.__name__}, got {type(weights).__name__}")


def _kalman(A: np.ndarray, B: np.ndarray, C: np.ndarray, w: cp.LQGWeights | cp.LQIWeights) -> np.ndarray:
    W = w.w_proc * (B @ B.T)
    rigid = [X_THETA_DOT, X_THETA]
    W[np.ix_(rigid, rigid)] += w.w_rigid * np.eye(2)
    return kalman_gain(A, C, W, np.array([[w.v_meas]]))


def design_lqg(params: PlantParams = PlantParams(),
               weights: cp.LQGWeights = cp.LQG_WEIGHTS) -> Design:
    """Set-point LQG of eq. (4.9)-(4.13) on the 10-state plant of eq. (4.8).

    Parameters
    ----------
    params : PlantParams
        Design (nominal) plant.
    weights : lvlib.control.params.LQGWeights
        LQR weights ``Q = q_theta C^T C + q_rate e1 e1^T``, ``R = 1``; Kalman weights.

    Returns
    -------
    Design
        Controller with inputs ``[r, y]``, output ``u``; ``N`` of eq. (4.11).

    Raises
    ------
    TypeError
        If ``params`` or ``weights`` has the wrong type.
    ValueError
        If ``q_theta <= 0`` (the weights validate themselves on construction).
    """
    _check_inputs(params, weights, cp.LQGWeights)
    if weights.q_theta <= 0:
        raise ValueError("q_theta must be > 0")
    A, B, C, _ = plant_matrices(params)
    Q = weights.q_theta * (C.T @ C)
    Q[X_THETA_DOT, X_THETA_DOT] += weights.q_rate
    K = lqr_gain(A, B, Q, np.eye(1))
    Lk = _kalman(A, B, C, weights)
    N = float(-1.0 / (C @ np.linalg.solve(A - B @ K, B))[0, 0])  # eq. (4.11)
    Ak = A - B @ K - Lk @ C  # eq. (4.12)
    Bk = np.hstack([B * N, Lk])
    Ck = -K  # eq. (4.13)
    Dk = np.array([[N, 0.0]])
    ctrl = control.ss(Ak, Bk, Ck, Dk, inputs=["r", "y"], outputs=["u"],
                      name="setpoint_lqg")
    return Design("set-point LQG", ctrl, K, Lk, N, weights)


def design_lqi(params: PlantParams = PlantParams(),
               weights: cp.LQIWeights = cp.LQI_PI2_WEIGHTS) -> Design:
    """LQI (integral LQG) of eq. (4.14)-(4.20).

    Parameters
    ----------
    params : PlantParams
        Design (nominal) plant.
    weights : lvlib.control.params.LQIWeights
        ``p1`` on ``e^2``, ``p2`` on ``y_dot^2`` (0 = PI1, eq. 4.19; > 0 = PI2, eq. 4.20),
        ``R = 1`` on ``nu^2``; Kalman weights.

    Returns
    -------
    Design
        Controller with states ``[x_hat (10); int e]``, inputs ``[r, y]``, output ``u``.

    Raises
    ------
    TypeError
        If ``params`` or ``weights`` has the wrong type.
    ValueError
        If ``p1 <= 0`` (the weights validate themselves on construction).
    """
    _check_inputs(params, weights, cp.LQIWeights)
    if weights.p1 <= 0:
        raise ValueError("p1 must be > 0")
    A, B, C, _ = plant_matrices(params)
    n = A.shape[0]
    At = np.block([[A, np.zeros((n, 1))], [-C, np.zeros((1, 1))]])  # eq. (4.14), fixed order
    Bt = np.vstack([B, np.zeros((1, 1))])
    Qt = np.zeros((n + 1, n + 1))
    Qt[:n, :n] = weights.p2 * (C.T @ C)  # y_dot = C x_dot, eq. (4.20)
    Qt[n, n] = weights.p1
    Kt = lqr_gain(At, Bt, Qt, np.eye(1))  # eq. (4.16)
    Kx, KI = Kt[:, :n], Kt[:, n:]
    Lk = _kalman(A, B, C, weights)
    Ak = np.block([[A - B @ Kx - Lk @ C, -B @ KI], [np.zeros((1, n)), np.zeros((1, 1))]])
    Bk = np.block([[np.zeros((n, 1)), Lk], [np.ones((1, 1)), -np.ones((1, 1))]])  # eq. (4.18)
    Ck = -Kt
    Dk = np.zeros((1, 2))
    name = "LQI PI2" if weights.p2 > 0 else "LQI PI1"
    ctrl = control.ss(Ak, Bk, Ck, Dk, inputs=["r", "y"], outputs=["u"],
                      name=name.replace(" ", "_").lower())
    return Design(name, ctrl, Kt, Lk, float("nan"), weights)
