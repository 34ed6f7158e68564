"""Flexible pitch-plane plant of a launch vehicle (Kim 2018, eq. 4.1-4.8).

Model
-----
Rigid body (eq. 4.2): ``theta'' = mu_alpha theta + mu_c delta``.
Bending mode i (eq. 4.4, numerator as printed):
``theta_b,i'' = -2 zeta_i omega_i theta_b,i' - omega_i^2 theta_b,i + K_i delta``.
Actuator (eq. 4.6): ``delta'' = -2 zeta_act omega_act delta' + omega_act^2 (delta_c - delta)``.
Measurement (eq. 4.5): ``theta_m = theta + sum_i theta_b,i``.

State order (eq. 4.8, the dissertation's)::

    x = [theta_dot, theta, thb1_dot, thb1, thb2_dot, thb2, thb3_dot, thb3, delta_dot, delta]

Units: angles in rad, rates in rad/s, ``delta_c`` in rad.  Without the actuator the
last two states are dropped and the input is the deflection ``delta`` itself.

One builder
-----------
Every plant matrix of the package comes from :func:`plant_matrices_batch`, which builds
the stacked matrices of many plants from their *parameter vectors* (order
:data:`PARAM_NAMES`, the eleven parameters of Table 4.1); the single plant
(:func:`plant_matrices`), the perturbed plants of Monte Carlo
(:func:`lvlib.control.uncertainty.batch_plant_matrices`) and the mu LFT
(:func:`lvlib.control.mu.plant_lft`) all use it or the index constants below
(``X_*`` for states, ``P_*`` for parameters).  Frequency responses likewise come from one
evaluation of the transfer functions, :func:`plant_freqresp_batch`.
"""
from __future__ import annotations

from dataclasses import dataclass, fields

import control
import numpy as np

from lvlib.control import params as cp
from lvlib.util.checks import check_bool, check_frequencies

__all__ = [
    "PlantParams",
    "STATE_NAMES",
    "RIGID_STATE_NAMES",
    "PARAM_NAMES",
    "X_THETA_DOT",
    "X_THETA",
    "X_MODE_RATE",
    "X_MODE",
    "X_DELTA_DOT",
    "X_DELTA",
    "P_MU_ALPHA",
    "P_MU_C",
    "P_K",
    "P_OMEGA",
    "P_ZETA",
    "param_vector",
    "plant_matrices_batch",
    "plant_matrices",
    "plant_freqresp_batch",
    "freqresp",
    "pitch_plant",
    "rigid_pitch_plant",
]

#: State names of :func:`pitch_plant` with the actuator (eq. 4.8 order).
STATE_NAMES: tuple[str, ...] = (
    "theta_dot", "theta", "thb1_dot", "thb1", "thb2_dot", "thb2",
    "thb3_dot", "thb3", "delta_dot", "delta",
)
#: State names of :func:`rigid_pitch_plant` with the actuator.
RIGID_STATE_NAMES: tuple[str, ...] = ("theta_dot", "theta", "delta_dot", "delta")

#: Indices into the state vector of eq. (4.8) (flexible plant with actuator).
X_THETA_DOT: int = 0
X_THETA: int = 1
#: ``theta_b,i_dot`` and ``theta_b,i`` of bending mode ``i = 0, 1, 2``.
X_MODE_RATE: tuple[int, int, int] = (2, 4, 6)
X_MODE: tuple[int, int, int] = (3, 5, 7)
#: Actuator states (the last two states whenever the actuator is present).
X_DELTA_DOT: int = 8
X_DELTA: int = 9

#: Order of the plant parameter vector: the eleven uncertain parameters of Table 4.1.
PARAM_NAMES: tuple[str, ...] = (
    "mu_alpha", "mu_c", "K1", "K2", "K3", "omega1", "omega2", "omega3",
    "zeta1", "zeta2", "zeta3",
)
#: Indices into a parameter vector (order :data:`PARAM_NAMES`).
P_MU_ALPHA: int = 0
P_MU_C: int = 1
P_K: tuple[int, int, int] = (2, 3, 4)
P_OMEGA: tuple[int, int, int] = (5, 6, 7)
P_ZETA: tuple[int, int, int] = (8, 9, 10)
_NPARAM = len(PARAM_NAMES)


@dataclass(frozen=True)
class PlantParams:
    """Parameters of the flexible pitch plant; defaults from :mod:`lvlib.control.params`.

    Attributes
    ----------
    mu_alpha : float
        Aerodynamic coefficient [1/s^2], > 0 (unstable rigid body), eq. (4.1).
    mu_c : float
        Control effectiveness [1/s^2], nonzero, eq. (4.1).
    K : tuple of 3 float
        Bending-mode numerators of eq. (4.4) [1/s^2].
    omega : tuple of 3 float
        Bending natural frequencies [rad/s], > 0.
    zeta : tuple of 3 float
        Bending damping ratios [-], > 0.
    omega_act : float
        Actuator natural frequency [rad/s], > 0, eq. (4.6).
    zeta_act : float
        Actuator damping [-], > 0, eq. (4.6).

    Raises
    ------
    ValueError
        On non-finite values, wrong tuple lengths, ``mu_alpha <= 0``, ``mu_c == 0``,
        non-positive frequencies or damping.
    """

    mu_alpha: float = cp.PLANT.mu_alpha
    mu_c: float = cp.PLANT.mu_c
    K: tuple[float, float, float] = cp.PLANT.K
    omega: tuple[float, float, float] = cp.PLANT.omega
    zeta: tuple[float, float, float] = cp.PLANT.zeta
    omega_act: float = cp.PLANT.omega_act
    zeta_act: float = cp.PLANT.zeta_act

    def __post_init__(self) -> None:
        for name in ("K", "omega", "zeta"):
            val = tuple(float(v) for v in getattr(self, name))
            if len(val) != 3:
                raise ValueError(f"{name} must have 3 entries (three bending modes), got {len(val)}")
            object.__setattr__(self, name, val)
        for f in fields(self):
            vals = np.atleast_1d(np.asarray(getattr(self, f.name), dtype=float))
            if not np.all(np.isfinite(vals)):
                raise ValueError(f"{f.name} must be finite, got {getattr(self, f.name)!r}")
        if self.mu_alpha <= 0:
            raise ValueError(f"mu_alpha must be > 0 (aerodynamically unstable), got {self.mu_alpha}")
        if self.mu_c == 0:
            raise ValueError("mu_c must be nonzero")
        if min(self.omega) <= 0 or self.omega_act <= 0:
            raise ValueError(f"natural frequencies must be > 0, got omega={self.omega}, "
                             f"omega_act={self.omega_act}")
        if min(self.zeta) <= 0 or self.zeta_act <= 0:
            raise ValueError(f"damping ratios must be > 0, got zeta={self.zeta}, "
                             f"zeta_act={self.zeta_act}")

    def replace(self, **changes: object) -> PlantParams:
        """Return a copy with some fields changed (validated).

        Parameters
        ----------
        **changes : object
            New field values by name.

        Returns
        -------
        PlantParams
            The changed copy.
        """
        kw = {f.name: getattr(self, f.name) for f in fields(self)}
        kw.update(changes)
        return PlantParams(**kw)


def _check_params(params: object) -> PlantParams:
    if not isinstance(params, PlantParams):
        raise TypeError(f"params must be a PlantParams, got {type(params).__name__}")
    return params


def param_vector(params: PlantParams) -> np.ndarray:
    """The eleven Table-4.1 parameters of a plant as a vector (order :data:`PARAM_NAMES`).

    Parameters
    ----------
    params : PlantParams
        Plant data.

    Returns
    -------
    numpy.ndarray
        Shape (11,): ``[mu_alpha, mu_c (1/s^2), K_1..3 (1/s^2), omega_1..3 (rad/s), zeta_1..3 (-)]``.

    Raises
    ------
    TypeError
        If ``params`` is not a :class:`PlantParams`.
    """
    p = _check_params(params)
    return np.array([p.mu_alpha, p.mu_c, *p.K, *p.omega, *p.zeta], dtype=float)


def _values(values: np.ndarray) -> np.ndarray:
    v = np.asarray(values, dtype=float)
    if v.ndim != 2 or v.shape[1] != _NPARAM:
        raise ValueError(f"values must have shape (N, {_NPARAM}), got {np.shape(values)}")
    return v


def _actuator(actuator: tuple[float, float] | None) -> tuple[float, float] | None:
    if actuator is None:
        return None
    if np.ndim(actuator) != 1 or len(actuator) != 2:
        raise ValueError(f"actuator must be None or (omega_act, zeta_act), got {actuator!r}")
    wa, za = (float(x) for x in actuator)
    if not (np.isfinite(wa) and np.isfinite(za) and wa > 0 and za > 0):
        raise ValueError(f"actuator must be (omega_act > 0, zeta_act > 0), got {actuator!r}")
    return wa, za


def plant_matrices_batch(values: np.ndarray, actuator: tuple[float, float] | None,
                         flexible: bool = True
                         ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Stacked state-space matrices of eq. (4.8) for many parameter vectors (the one builder).

    Parameters
    ----------
    values : numpy.ndarray
        Parameter vectors, shape (N, 11), order :data:`PARAM_NAMES` (physical values:
        1/s^2, rad/s, -).
    actuator : tuple of float or None
        ``(omega_act [rad/s], zeta_act [-])`` of eq. (4.6); the input is then ``delta_c``
        [rad].  ``None``: no actuator, the input is ``delta`` [rad].
    flexible : bool
        Include the three bending modes (eq. 4.3-4.4).

    Returns
    -------
    A : numpy.ndarray
        Shape (N, n, n) with ``n = 2 + 6 flexible + 2 (actuator given)``, states ordered as
        :data:`STATE_NAMES` (absent blocks omitted).
    B : numpy.ndarray
        Shape (N, n, 1).
    C : numpy.ndarray
        Shape (1, n): ``theta_m`` (eq. 4.5); the same for every plant.
    D : numpy.ndarray
        Shape (1, 1), zero.

    Raises
    ------
    ValueError
        Wrong shape of ``values`` or a non-positive actuator frequency or damping.
    """
    v = _values(values)
    act = _actuator(actuator)
    nm = 3 if flexible else 0
    n = 2 + 2 * nm + (2 if act is not None else 0)
    N = v.shape[0]
    A = np.zeros((N, n, n))
    Bd = np.zeros((N, n))  # column through which delta acts
    C = np.zeros((1, n))
    # rigid body, eq. (4.1)-(4.2) with alpha ~ theta
    A[:, X_THETA, X_THETA_DOT] = 1.0
    A[:, X_THETA_DOT, X_THETA] = v[:, P_MU_ALPHA]
    Bd[:, X_THETA_DOT] = v[:, P_MU_C]
    C[0, X_THETA] = 1.0
    # bending modes, eq. (4.4)
    for i in range(nm):
        j, k = X_MODE_RATE[i], X_MODE[i]
        A[:, j, j] = -2.0 * v[:, P_ZETA[i]] * v[:, P_OMEGA[i]]
        A[:, j, k] = -v[:, P_OMEGA[i]] ** 2
        A[:, k, j] = 1.0
        Bd[:, j] = v[:, P_K[i]]
        C[0, k] = 1.0  # eq. (4.5)
    if act is not None:  # eq. (4.6): the actuator states are the last two
        ja = n - 2
        wa, za = act
        A[:, :ja, ja + 1] = Bd[:, :ja]
        A[:, ja, ja] = -2.0 * za * wa
        A[:, ja, ja + 1] = -wa ** 2
        A[:, ja + 1, ja] = 1.0
        B = np.zeros((N, n, 1))
        B[:, ja, 0] = wa ** 2
    else:
        B = Bd.reshape(N, n, 1)
    return A, B, C, np.zeros((1, 1))


def plant_matrices(params: PlantParams = PlantParams(), actuator: bool = True,
                   flexible: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """State-space matrices ``(A, B, C, D)`` of eq. (4.8) for one plant.

    A batch of one of :func:`plant_matrices_batch`.

    Parameters
    ----------
    params : PlantParams
        Plant data.
    actuator : bool
        Include the actuator (eq. 4.6); input is then ``delta_c`` [rad], else ``delta``.
    flexible : bool
        Include the three bending modes (eq. 4.3-4.4).

    Returns
    -------
    A : numpy.ndarray
        (n, n) with n = 2 + 6*flexible + 2*actuator, states ordered as in
        :data:`STATE_NAMES` (omitting absent blocks).
    B : numpy.ndarray
        (n, 1).
    C : numpy.ndarray
        (1, n), output ``theta_m`` (eq. 4.5).
    D : numpy.ndarray
        (1, 1), zero.

    Raises
    ------
    TypeError
        If ``params`` is not a :class:`PlantParams`, or ``actuator`` or ``flexible`` not a bool.
    """
    p = _check_params(params)
    check_bool(actuator, "actuator")
    check_bool(flexible, "flexible")
    A, B, C, D = plant_matrices_batch(param_vector(p)[None],
                                      (p.omega_act, p.zeta_act) if actuator else None, flexible)
    return A[0], B[0], C, D


def plant_freqresp_batch(values: np.ndarray, omega: np.ndarray, actuator: tuple[float, float] | None,
                         flexible: bool = True) -> np.ndarray:
    """Frequency responses of many plants from their transfer functions (eq. 4.2, 4.4, 4.6).

    Exact evaluation of ``(G_r + G_f) G_act`` (eq. 4.7), no state-space solve.

    Parameters
    ----------
    values : numpy.ndarray
        Parameter vectors, shape (N, 11), order :data:`PARAM_NAMES`.
    omega : numpy.ndarray
        Frequencies [rad/s], shape (F,).
    actuator : tuple of float or None
        ``(omega_act [rad/s], zeta_act [-])``, or ``None`` for the plant without actuator.
    flexible : bool
        Include the bending modes.

    Returns
    -------
    numpy.ndarray
        Complex, shape (N, F): ``G(j omega)`` [rad/rad].

    Raises
    ------
    ValueError
        Wrong shape of ``values``, a bad actuator, or a frequency that is not finite and >= 0.
    """
    p = _values(values)
    act = _actuator(actuator)
    s = 1j * check_frequencies(omega)[None, :]
    g = p[:, P_MU_C, None] / (s * s - p[:, P_MU_ALPHA, None])  # eq. (4.2)
    if flexible:
        for i in range(3):  # eq. (4.4)
            K, w, z = p[:, P_K[i], None], p[:, P_OMEGA[i], None], p[:, P_ZETA[i], None]
            g = g + K / (s * s + 2 * z * w * s + w * w)
    if act is not None:  # eq. (4.6)
        wa, za = act
        g = g * wa * wa / (s * s + 2 * za * wa * s + wa * wa)
    return g


def freqresp(params: PlantParams, omega: np.ndarray, actuator: bool = True,
             flexible: bool = True) -> np.ndarray:
    """Complex frequency response of one plant from its transfer functions (eq. 4.7).

    A batch of one of :func:`plant_freqresp_batch`.

    Parameters
    ----------
    params : PlantParams
        Plant data.
    omega : numpy.ndarray
        Frequencies [rad/s], any shape.
    actuator : bool
        Include the actuator (eq. 4.6).
    flexible : bool
        Include the bending modes (eq. 4.4).

    Returns
    -------
    numpy.ndarray
        ``G(j omega)`` [rad/rad], complex, same shape as ``omega``.

    Raises
    ------
    TypeError
        If ``params`` is not a :class:`PlantParams` or ``actuator`` not a bool.
    ValueError
        If a frequency is not finite and >= 0.
    """
    p = _check_params(params)
    check_bool(actuator, "actuator")
    w = np.asarray(omega, dtype=float)
    check_frequencies(w)
    g = plant_freqresp_batch(param_vector(p)[None], w.ravel(),
                             (p.omega_act, p.zeta_act) if actuator else None, flexible)
    return g[0].reshape(w.shape)


def pitch_plant(params: PlantParams = PlantParams(), actuator: bool = True) -> control.StateSpace:
    """Flexible pitch plant ``G_p = (G_r + G_f) G_act`` (eq. 4.7-4.8).

    Parameters
    ----------
    params : PlantParams
        Plant data.
    actuator : bool
        With the actuator: input ``delta_c`` [rad], 10 states.  Without: input
        ``delta`` [rad], 8 states (``G_r + G_f``, eq. 4.5).

    Returns
    -------
    control.StateSpace
        SISO, output ``theta_m`` [rad] (rigid pitch plus bending, eq. 4.5); states in
        the order of :data:`STATE_NAMES`.

    Raises
    ------
    TypeError
        If ``params`` is not a :class:`PlantParams` or ``actuator`` not a bool.
    """
    A, B, C, D = plant_matrices(params, actuator=actuator, flexible=True)
    states = list(STATE_NAMES if actuator else STATE_NAMES[:8])
    return control.ss(A, B, C, D, inputs=["delta_c" if actuator else "delta"],
                      outputs=["theta_m"], states=states, name="G_p" if actuator else "G_rf")


def rigid_pitch_plant(params: PlantParams = PlantParams(), actuator: bool = True) -> control.StateSpace:
    """Rigid-body pitch plant ``G_r`` (eq. 4.2), optionally with the actuator (eq. 4.6).

    Parameters
    ----------
    params : PlantParams
        Plant data (the bending-mode data are not used).
    actuator : bool
        Include the actuator: input ``delta_c`` [rad], else ``delta`` [rad].

    Returns
    -------
    control.StateSpace
        States ``[theta_dot, theta(, delta_dot, delta)]``; output ``theta`` [rad].

    Raises
    ------
    TypeError
        If ``params`` is not a :class:`PlantParams` or ``actuator`` not a bool.
    """
    A, B, C, D = plant_matrices(params, actuator=actuator, flexible=False)
    states = list(RIGID_STATE_NAMES if actuator else RIGID_STATE_NAMES[:2])
    return control.ss(A, B, C, D, inputs=["delta_c" if actuator else "delta"],
                      outputs=["theta"], states=states, name="G_r")
