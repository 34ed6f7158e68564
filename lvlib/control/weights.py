"""Weighting functions and the model reference of the 2-DOF H-infinity design (section 4.3.3).

All weights are SISO :class:`control.TransferFunction` objects in rad/s.  They are built from
their parameters by pure functions; a weight that :func:`control.hinfsyn` cannot use (a pole in
the closed right half plane or on the imaginary axis, an improper weight, non-positive
parameters) raises :class:`ValueError`.

Readings of W_u (eq. 4.30 / 4.33)
--------------------------------
As printed, ``W_u = ((s / M_u**(1/k) + w_u) / (s + w_u * eps_u**(1/k)))**k`` is the
Skogestad performance-weight template (Skogestad & Postlethwaite 2005, eq. 2.105): a
LOW-pass filter with ``|W_u(0)| = 1/eps_u = 100`` and ``|W_u(j inf)| = 1/M_u = 0.1``.  The text
calls it a high-pass filter that limits K S, with ``M_u`` limiting the low-frequency control
gain and ``eps_u`` the roll-off magnitude.  Three readings are available:

``"printed"``
    the formula as printed (low-pass; contradicts the text).
``"role"``
    the reading implied by the described role (Skogestad's control-weight template):
    ``|K S| <= M_u`` at low frequency and ``|K S| <= eps_u`` at high frequency, i.e.
    ``W_u = ((s + w_u / M_u**(1/k)) / (eps_u**(1/k) * s + w_u))**k``,
    ``|W_u(0)| = 1/M_u``, ``|W_u(j inf)| = 1/eps_u``.
``"reciprocal"``
    the reciprocal of the printed formula, i.e. the printed expression read as the bound on
    ``|K S|`` itself: ``|W_u(0)| = eps_u``, ``|W_u(j inf)| = M_u``.

All three are biproper (D12 != 0, which SB10AD needs) and stable.

The primary design
------------------
The book's primary 2-DOF H-infinity design of each weight set uses the ``"reciprocal"`` reading
with every printed parameter value (:data:`lvlib.control.params.PRIMARY_WU_READING`, with its
provenance; :func:`primary_weight_set`): it is the reading under which the dissertation's own
weights meet its specification (GRM <= -6 dB, PM >= 25 deg, section 4.1.3).  That choice is a
calibration (the specification is then an input of the design, not a result); the other readings
stay available under their own names.  :func:`weight_set_1` and :func:`weight_set_2` default to it.
"""
from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Literal

import control
import numpy as np

from lvlib.control import params as cp
from lvlib.control.checks import check_lti
from lvlib.control.lti import refine_crossing, sign_change_brackets

__all__ = [
    "WU_READINGS",
    "WeightParams1",
    "WeightParams2",
    "WeightSet",
    "check_weight",
    "performance_weight_1",
    "performance_weight_2",
    "control_weight",
    "model_reference",
    "weight_set_1",
    "weight_set_2",
    "primary_weight_set",
    "crossover_frequency",
]

WuReading = Literal["printed", "role", "reciprocal"]
WU_READINGS: tuple[str, ...] = ("printed", "role", "reciprocal")


@dataclass(frozen=True)
class WeightParams1:
    """Weight set 1 (eq. 4.29, 4.30) and the model reference, values from section 4.3.3.

    Attributes
    ----------
    M_S, omega_b, eps_S
        W_p1: peak bound of S (-), bandwidth (rad/s), steady-state bound of S (-).
    M_u, omega_u, eps_u, k
        W_u1: low-frequency bound of K S (-), bandwidth (rad/s), roll-off bound of K S (-),
        order (-).
    zeta_m, omega_m
        Model reference M(s): damping (-) and natural frequency (rad/s).
    """

    M_S: float = 3.0          # eq. 4.29 text: "M_S = 3"
    omega_b: float = 0.8      # eq. 4.29 text: "omega_S = 0.8 rad/s"
    eps_S: float = 0.5        # eq. 4.29 text: "eps_S = 0.5"
    M_u: float = 10.0         # eq. 4.30 text: "M_u = 10"
    omega_u: float = 25.0     # eq. 4.30 text: "omega_u = 25"
    eps_u: float = 0.01       # eq. 4.30 text: "eps_u = 0.01"
    k: int = 3                # eq. 4.30 text: "k = 3"
    zeta_m: float = 0.9       # section 4.3.3: model reference damping
    omega_m: float = 2.0      # section 4.3.3: model reference natural frequency (rad/s)

    def __post_init__(self) -> None:
        for f in fields(self):
            _positive(f.name, getattr(self, f.name))
        _check_sensitivity_bounds(self.M_S, self.eps_S)
        if int(self.k) != self.k:
            raise ValueError(f"k must be a positive integer (the order of W_u), got {self.k!r}")


@dataclass(frozen=True)
class WeightParams2:
    """Weight set 2 (eq. 4.32, 4.33) and the model reference, values from section 4.3.3.

    Attributes
    ----------
    wp_num, wp_den
        Coefficients of W_p2 in descending powers of s (eq. 4.32).
    M_u, omega_u, eps_u, k
        W_u2 parameters (eq. 4.33), meaning as in :class:`WeightParams1`.
    zeta_m, omega_m
        Model reference M(s): damping (-) and natural frequency (rad/s).
    """

    wp_num: tuple[float, ...] = (1.0, 3.511, 0.5178)        # eq. 4.32 numerator
    wp_den: tuple[float, ...] = (2.884, 2.027, 0.01546)     # eq. 4.32 denominator
    M_u: float = 10.0         # eq. 4.33 text: "M_u2 = 10"
    omega_u: float = 20.0     # eq. 4.33 text: "omega_u2 = 20"
    eps_u: float = 0.01       # eq. 4.33 text: "eps_u2 = 0.01"
    k: int = 3                # eq. 4.33 text: "k_2 = 3"
    zeta_m: float = 0.9       # section 4.3.3
    omega_m: float = 2.0      # section 4.3.3 (rad/s)

    def __post_init__(self) -> None:
        for f in fields(self):
            if f.name not in ("wp_num", "wp_den"):
                _positive(f.name, getattr(self, f.name))
        if int(self.k) != self.k:
            raise ValueError(f"k must be a positive integer (the order of W_u), got {self.k!r}")
        for name in ("wp_num", "wp_den"):
            c = np.asarray(getattr(self, name), dtype=float)
            if c.ndim != 1 or c.size == 0 or not np.all(np.isfinite(c)):
                raise ValueError(f"{name} must be a non-empty sequence of finite coefficients, "
                                 f"got {getattr(self, name)!r}")


@dataclass(frozen=True)
class WeightSet:
    """The weights of one 2-DOF H-infinity design (Fig. 4.15, eq. 4.28 / 4.31).

    Attributes
    ----------
    W_p
        Performance weight on e = y - M r.
    W_u
        Control weight on u.
    M
        Model reference from r to the desired y.
    W_T
        Optional weight on y (z3 of eq. 4.31); ``None`` for eq. 4.28.
    name
        Label for tables and plots.
    """

    W_p: control.TransferFunction
    W_u: control.TransferFunction
    M: control.TransferFunction
    W_T: control.TransferFunction | None = None
    name: str = ""

    def __post_init__(self) -> None:
        for name in ("W_p", "W_u", "M", "W_T"):
            W = getattr(self, name)
            if not (isinstance(W, control.LTI) or (name == "W_T" and W is None)):
                raise TypeError(f"{name} must be a python-control LTI system, got {type(W).__name__}")


def _positive(name: str, value: float) -> float:
    v = float(value)
    if not np.isfinite(v) or v <= 0.0:
        raise ValueError(f"{name} must be finite and > 0, got {value!r}")
    return v


def check_weight(W: control.LTI, name: str = "weight", biproper: bool = False) -> None:
    """Raise ValueError unless ``W`` is a usable SISO weight for :func:`control.hinfsyn`.

    Parameters
    ----------
    W : control.LTI
        SISO transfer function or state-space system.
    name : str
        Name used in the error message.
    biproper : bool
        Also require a nonzero high-frequency gain (needed for W_u: D12 != 0).

    Raises
    ------
    TypeError
        If ``W`` is not a python-control LTI system.
    ValueError
        If ``W`` is not SISO, improper, has a pole with real part >= -1e-12 (unstable or on the
        imaginary axis, e.g. a pure integrator, which makes SB10AD fail), or has a zero
        high-frequency gain although ``biproper`` is requested.
    """
    if not isinstance(W, control.LTI):
        raise TypeError(f"{name} must be a python-control LTI system, got {type(W).__name__}")
    if W.ninputs != 1 or W.noutputs != 1:
        raise ValueError(f"{name} must be SISO, got {W.noutputs}x{W.ninputs}")
    if isinstance(W, control.TransferFunction):
        num = np.trim_zeros(np.atleast_1d(np.squeeze(W.num[0][0])), "f")
        den = np.trim_zeros(np.atleast_1d(np.squeeze(W.den[0][0])), "f")
        if num.size > den.size:
            raise ValueError(f"{name} is improper (numerator degree > denominator degree)")
        poles = np.roots(den) if den.size > 1 else np.array([])
        hf_gain = num[0] / den[0] if num.size == den.size else 0.0
    else:
        poles = np.linalg.eigvals(W.A) if W.nstates else np.array([])
        hf_gain = float(np.squeeze(W.D))
    if poles.size and np.max(poles.real) >= -1e-12:
        raise ValueError(
            f"{name} has a pole at {poles[np.argmax(poles.real)]:.4g}: weights must be strictly "
            "stable (replace a pure integrator 1/s by 1/(s + eps), eps ~ 1e-4)")
    if biproper and abs(hf_gain) < 1e-14:
        raise ValueError(f"{name} must be biproper (nonzero gain at infinity): D12 = 0 makes "
                         "SB10AD fail or hang")


def _check_sensitivity_bounds(M_S: float, eps_S: float) -> None:
    if M_S < 1.0:
        raise ValueError(f"M_S must be >= 1 (|S(j inf)| = 1 for a strictly proper loop), got {M_S!r}")
    if eps_S >= M_S:
        raise ValueError(f"eps_S must be < M_S (W_p1 is a low-pass weight), got eps_S={eps_S!r}, M_S={M_S!r}")


def performance_weight_1(M_S: float, omega_b: float, eps_S: float) -> control.TransferFunction:
    """Performance weight W_p1 of eq. 4.29: ``(s/M_S + omega_b) / (s + omega_b eps_S)``.

    Parameters
    ----------
    M_S : float
        Bound on the peak of |S| (-); ``|W_p1(j inf)| = 1/M_S``.
    omega_b : float
        Bandwidth (rad/s); the 0 dB crossing lies near omega_b.
    eps_S : float
        Bound on |S| at low frequency (-); ``|W_p1(0)| = 1/eps_S``.  ``eps_S = 0`` would be a
        pure integrator, which SB10AD rejects: use a small positive value instead.

    Returns
    -------
    control.TransferFunction
        First-order low-pass weight.

    Raises
    ------
    ValueError
        If a parameter is not finite and positive, ``M_S < 1`` (a strictly proper loop has
        ``|S(j inf)| = 1``: a peak bound below 1 cannot be met) or ``eps_S >= M_S`` (not a low-pass
        weight: the low-frequency bound must be tighter than the peak bound).
    """
    M_S, omega_b, eps_S = (_positive(n, v) for n, v in
                           (("M_S", M_S), ("omega_b", omega_b), ("eps_S", eps_S)))
    _check_sensitivity_bounds(M_S, eps_S)
    W = control.tf([1.0 / M_S, omega_b], [1.0, omega_b * eps_S])
    check_weight(W, "W_p1")
    return W


def performance_weight_2(num: tuple[float, ...] = WeightParams2.wp_num,
                         den: tuple[float, ...] = WeightParams2.wp_den
                         ) -> control.TransferFunction:
    """Performance weight W_p2 of eq. 4.32 (default coefficients as printed).

    Parameters
    ----------
    num, den : tuple of float
        Polynomial coefficients in descending powers of s (s in rad/s).

    Returns
    -------
    control.TransferFunction
        ``num(s) / den(s)``; the printed one has ``|W_p2(0)| = 33.5`` and
        ``|W_p2(j inf)| = 0.347``.

    Raises
    ------
    ValueError
        Non-finite coefficients, a zero denominator, or an unusable weight
        (:func:`check_weight`).
    """
    num_a = np.asarray(num, dtype=float)
    den_a = np.asarray(den, dtype=float)
    if not (np.all(np.isfinite(num_a)) and np.all(np.isfinite(den_a))) or den_a.size == 0 \
            or not np.any(den_a):
        raise ValueError("num and den (W_p2 coefficients) must be finite, den nonzero")
    W = control.tf(num_a, den_a)
    check_weight(W, "W_p2")
    return W


def control_weight(M_u: float, omega_u: float, eps_u: float, k: int,
                   reading: WuReading = cp.PRIMARY_WU_READING) -> control.TransferFunction:
    """Control weight W_u of eq. 4.30 / 4.33 in one of three readings (see module docstring).

    Parameters
    ----------
    M_u : float
        Low-frequency bound of |K S| in the ``"role"`` reading (-).
    omega_u : float
        Bandwidth (rad/s); |W_u| crosses 0 dB near omega_u in every reading.
    eps_u : float
        Roll-off bound of |K S| in the ``"role"`` reading (-).
    k : int
        Order (positive integer); slope 20 k dB/decade between the corner frequencies.
    reading : {"printed", "role", "reciprocal"}
        Which reading of eq. (4.30) (module docstring); default the primary reading
        :data:`lvlib.control.params.PRIMARY_WU_READING`.

    Returns
    -------
    control.TransferFunction
        Biproper, stable, order ``k``.

    Raises
    ------
    ValueError
        Non-positive parameters, a non-integer order or an unknown reading.
    """
    M_u, omega_u, eps_u = (_positive(n, v) for n, v in
                           (("M_u", M_u), ("omega_u", omega_u), ("eps_u", eps_u)))
    if int(k) != k or k < 1:
        raise ValueError(f"k must be a positive integer, got {k!r}")
    k = int(k)
    m_k, e_k = M_u ** (1.0 / k), eps_u ** (1.0 / k)
    if reading == "printed":            # eq. 4.30 as printed
        num1, den1 = [1.0 / m_k, omega_u], [1.0, omega_u * e_k]
    elif reading == "role":             # |W_u(0)| = 1/M_u, |W_u(inf)| = 1/eps_u
        num1, den1 = [1.0, omega_u / m_k], [e_k, omega_u]
    elif reading == "reciprocal":       # 1 / (eq. 4.30 as printed)
        num1, den1 = [1.0, omega_u * e_k], [1.0 / m_k, omega_u]
    else:
        raise ValueError(f"reading must be one of {WU_READINGS}, got {reading!r}")
    W1 = control.tf(num1, den1)
    W = W1
    for _ in range(k - 1):
        W = W * W1
    check_weight(W, f"W_u ({reading})", biproper=True)
    return W


def model_reference(zeta: float, omega_n: float) -> control.TransferFunction:
    """Model reference ``M(s) = omega_n^2 / (s^2 + 2 zeta omega_n s + omega_n^2)`` (section 4.3.3).

    Parameters
    ----------
    zeta : float
        Damping ratio (-), > 0.
    omega_n : float
        Natural frequency (rad/s), > 0.

    Returns
    -------
    control.TransferFunction
        Second-order low-pass with unit DC gain.

    Raises
    ------
    ValueError
        If a parameter is not finite and positive.
    """
    zeta, omega_n = _positive("zeta", zeta), _positive("omega_n", omega_n)
    return control.tf([omega_n ** 2], [1.0, 2.0 * zeta * omega_n, omega_n ** 2])


def weight_set_1(params: WeightParams1 = WeightParams1(),
                 reading: WuReading = cp.PRIMARY_WU_READING) -> WeightSet:
    """Weight set 1: W_p1 (eq. 4.29), W_u1 (eq. 4.30) and the model reference M(s).

    Parameters
    ----------
    params : WeightParams1
        Parameters (defaults: the dissertation's values of section 4.3.3).
    reading : {"printed", "role", "reciprocal"}
        Reading of eq. (4.30) for W_u1 (see :func:`control_weight`); default the primary
        reading :data:`lvlib.control.params.PRIMARY_WU_READING`.

    Returns
    -------
    WeightSet
        ``W_p``, ``W_u``, ``M``; no ``W_T``.
    """
    if not isinstance(params, WeightParams1):
        raise TypeError(f"params must be a WeightParams1, got {type(params).__name__}")
    return WeightSet(
        W_p=performance_weight_1(params.M_S, params.omega_b, params.eps_S),
        W_u=control_weight(params.M_u, params.omega_u, params.eps_u, params.k, reading),
        M=model_reference(params.zeta_m, params.omega_m),
        name=f"set 1 ({reading})")


def weight_set_2(params: WeightParams2 = WeightParams2(),
                 reading: WuReading = cp.PRIMARY_WU_READING) -> WeightSet:
    """Weight set 2: W_p2 (eq. 4.32), W_u2 (eq. 4.33) and the model reference M(s).

    Parameters
    ----------
    params : WeightParams2
        Parameters (defaults: the dissertation's values of section 4.3.3).
    reading : {"printed", "role", "reciprocal"}
        Reading of eq. (4.33) for W_u2 (see :func:`control_weight`); default the primary
        reading :data:`lvlib.control.params.PRIMARY_WU_READING`.

    Returns
    -------
    WeightSet
        ``W_p``, ``W_u``, ``M``; no ``W_T``.
    """
    if not isinstance(params, WeightParams2):
        raise TypeError(f"params must be a WeightParams2, got {type(params).__name__}")
    return WeightSet(
        W_p=performance_weight_2(params.wp_num, params.wp_den),
        W_u=control_weight(params.M_u, params.omega_u, params.eps_u, params.k, reading),
        M=model_reference(params.zeta_m, params.omega_m),
        name=f"set 2 ({reading})")


def primary_weight_set(n: int) -> WeightSet:
    """The weights of the book's primary 2-DOF H-infinity design for weight set ``n`` (1 or 2).

    Weight set 1 (eq. 4.29, 4.30) or 2 (eq. 4.32, 4.33) with every printed parameter value and
    W_u in the reading :data:`lvlib.control.params.PRIMARY_WU_READING` (``"reciprocal"``), the
    reading under which both sets meet the specification of section 4.1.3 (a calibration, see
    :data:`lvlib.control.params.PRIMARY_WU_READING_PROVENANCE`).  Section 4.4 starts from these.

    Parameters
    ----------
    n : int
        Weight set, 1 or 2.

    Returns
    -------
    WeightSet
        Named ``"set n (primary)"``.

    Raises
    ------
    ValueError
        If ``n`` is not 1 or 2.
    """
    if isinstance(n, bool) or n not in (1, 2):
        raise ValueError(f"n must be weight set 1 or 2, got {n!r}")
    ws = weight_set_1() if n == 1 else weight_set_2()
    return WeightSet(ws.W_p, ws.W_u, ws.M, ws.W_T, name=f"set {n} (primary)")


def crossover_frequency(W: control.LTI, w_lo: float = 1e-4, w_hi: float = 1e5,
                        n: int = 4000) -> float:
    """First frequency where ``|W(j omega)|`` crosses 1 (0 dB).

    The first sign change of ``log |W|`` on a log grid is refined by Brent's method in
    ``log omega`` (:func:`lvlib.control.lti.sign_change_brackets`,
    :func:`lvlib.control.lti.refine_crossing`).

    Parameters
    ----------
    W : control.LTI
        SISO system.
    w_lo, w_hi : float
        Search interval [rad/s], ``0 < w_lo < w_hi``.
    n : int
        Number of log-spaced grid points before refinement (>= 2).

    Returns
    -------
    float
        Crossover frequency [rad/s], or NaN if ``|W|`` does not cross 1 inside the interval.

    Raises
    ------
    TypeError
        If ``W`` is not a python-control LTI system.
    ValueError
        If ``W`` is not SISO, or the interval or ``n`` is invalid.
    """
    check_lti(W, "W", siso=True)
    if not (0 < w_lo < w_hi and np.isfinite(w_hi)) or n < 2:
        raise ValueError(f"need 0 < w_lo < w_hi and n >= 2, got w_lo={w_lo}, w_hi={w_hi}, n={n}")
    x = np.linspace(np.log(w_lo), np.log(w_hi), n)

    def f(xk: float) -> float:
        return float(np.log(np.abs(W(1j * np.exp(xk)))))

    g = np.log(np.abs(W(1j * np.exp(x)))).ravel()
    hits = np.nonzero(g == 0.0)[0]
    idx = np.nonzero(sign_change_brackets(g))[0]
    if hits.size and (idx.size == 0 or hits[0] <= idx[0]):
        return float(np.exp(x[hits[0]]))
    if idx.size == 0:
        return float("nan")
    return float(np.exp(refine_crossing(f, x[idx[0]], x[idx[0] + 1])))
