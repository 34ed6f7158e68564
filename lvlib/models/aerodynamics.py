"""Aerodynamic coefficient tables and air-data quantities (dissertation eq. 2.8-2.16).

The dissertation gives no aerodynamic data.  :func:`default_aero_table` is a generic slender
two-stage launcher (fineness ratio about 15, ogive nose): a drag rise from 0.30 to 0.62 through the
transonic region and a supersonic decay, and a normal-force slope of 2.2-3.1 per radian, the shape
and magnitudes of published launcher data (e.g. NASA SP-8036 {cite}`nasa_sp8036`).  Tables are
interpolated with a monotone piecewise-cubic (PCHIP) so that the interpolant has no overshoot and a
continuous slope; the same piecewise polynomials are used by the symbolic (CasADi) back-end.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from scipy.interpolate import PchipInterpolator

from lvlib.models.backend import NUMPY, Backend, check_backend

__all__ = [
    "AeroTable",
    "default_aero_table",
    "air_data",
    "AirData",
    "aero_angles",
]


@dataclass(frozen=True)
class AeroTable:
    """Mach-indexed coefficient table.

    Attributes
    ----------
    mach : tuple of float
        Strictly increasing Mach breakpoints, starting at 0.
    cd : tuple of float
        Axial (drag) coefficient C_D at zero angle of attack [-].
    cn_alpha : tuple of float
        Normal-force slope C_N_alpha [1/rad]; C_Y_beta = C_N_alpha for an axisymmetric body.
    provenance : str
        Where the data come from (not compared).
    """

    mach: tuple[float, ...]
    cd: tuple[float, ...]
    cn_alpha: tuple[float, ...]
    provenance: str = field(default="", compare=False)

    def __post_init__(self):
        m = np.asarray(self.mach, float)
        if not (len(m) == len(self.cd) == len(self.cn_alpha) and len(m) >= 3):
            raise ValueError("AeroTable: mach, cd and cn_alpha need the same length >= 3")
        if np.any(np.diff(m) <= 0) or m[0] != 0.0:
            raise ValueError("AeroTable: mach must start at 0 and increase strictly")
        if not (np.all(np.isfinite(self.cd)) and np.all(np.isfinite(self.cn_alpha))):
            raise ValueError("AeroTable: cd and cn_alpha must be finite")
        if np.any(np.asarray(self.cd) <= 0) or np.any(np.asarray(self.cn_alpha) <= 0):
            raise ValueError("AeroTable: coefficients cd and cn_alpha must be positive")

    @property
    def mach_max(self) -> float:
        """Largest tabulated Mach number."""
        return float(self.mach[-1])

    @cached_property
    def _pchip(self) -> tuple[PchipInterpolator, PchipInterpolator]:
        m = np.asarray(self.mach, float)
        return PchipInterpolator(m, np.asarray(self.cd)), PchipInterpolator(m, np.asarray(self.cn_alpha))

    def _check(self, M) -> np.ndarray:
        M = np.asarray(M, dtype=float)
        if not np.all(np.isfinite(M)):
            raise ValueError("M: Mach number must be finite")
        if np.any(M < 0.0) or np.any(M > self.mach_max):
            raise ValueError(
                f"M: Mach number outside the aerodynamic table [0, {self.mach_max:g}]: "
                f"range [{M.min():.4f}, {M.max():.4f}]"
            )
        return M

    def drag_coefficient(self, M) -> np.ndarray:
        """Drag coefficient C_D(M) [-] by PCHIP interpolation.

        Parameters
        ----------
        M : array_like
            Mach number [-], within ``[0, mach_max]``.

        Returns
        -------
        numpy.ndarray
            C_D at ``M``.

        Raises
        ------
        ValueError
            Outside the table or non-finite.
        """
        return self._pchip[0](self._check(M))

    def normal_force_slope(self, M) -> np.ndarray:
        """Normal-force slope C_N_alpha(M) [1/rad] by PCHIP interpolation.

        Parameters
        ----------
        M : array_like
            Mach number [-], within ``[0, mach_max]``.

        Returns
        -------
        numpy.ndarray
            C_N_alpha at ``M``.

        Raises
        ------
        ValueError
            Outside the table or non-finite.
        """
        return self._pchip[1](self._check(M))

    def symbolic(self, M, which: str = "cd"):
        """The same PCHIP interpolant as a CasADi expression of ``M`` (no range check).

        Parameters
        ----------
        M : casadi.SX or casadi.MX
            Mach number [-].
        which : {'cd', 'cn_alpha'}
            The coefficient.

        Returns
        -------
        casadi.SX or casadi.MX
            The piecewise cubic; beyond the last breakpoint the last piece is extrapolated.
        """
        import casadi as ca

        if which not in ("cd", "cn_alpha"):
            raise ValueError(f"which: must be 'cd' or 'cn_alpha', got {which!r}")
        pp = self._pchip[0 if which == "cd" else 1]
        x, c = pp.x, pp.c
        out = None
        for k in range(len(x) - 1):
            dx = M - x[k]
            piece = ((c[0, k] * dx + c[1, k]) * dx + c[2, k]) * dx + c[3, k]
            out = piece if out is None else ca.if_else(M >= x[k], piece, out)
        return out


def default_aero_table() -> AeroTable:
    """Generic slender launcher, Mach 0-10 (see module docstring for provenance).

    Returns
    -------
    AeroTable
        C_D and C_N_alpha at 18 Mach breakpoints.
    """
    return AeroTable(
        mach=(0.0, 0.4, 0.6, 0.8, 0.9, 1.0, 1.1, 1.2, 1.4, 1.7, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0),
        cd=(0.30, 0.29, 0.29, 0.31, 0.38, 0.55, 0.62, 0.61, 0.57,
            0.51, 0.46, 0.40, 0.36, 0.31, 0.28, 0.26, 0.25, 0.24),
        cn_alpha=(2.20, 2.22, 2.25, 2.35, 2.50, 2.80, 3.05, 3.10, 3.00,
                  2.85, 2.75, 2.62, 2.52, 2.40, 2.32, 2.27, 2.22, 2.20),
        provenance="generic slender launcher, shape of NASA SP-8036 data; chosen, not from the dissertation",
    )


@dataclass(frozen=True)
class AirData:
    """Air-relative quantities (arrays).

    Attributes
    ----------
    v_rel : numpy.ndarray
        Air-relative speed [m/s].
    mach : numpy.ndarray
        Mach number [-].
    q : numpy.ndarray
        Dynamic pressure [Pa] (eq. 2.13).
    """

    v_rel: np.ndarray
    mach: np.ndarray
    q: np.ndarray


def air_data(v_rel_vec, rho, a) -> AirData:
    """Speed, Mach number and dynamic pressure from the air-relative velocity (eq. 2.12-2.13).

    Parameters
    ----------
    v_rel_vec : array_like, shape (..., 3)
        Air-relative velocity V - V_wind [m/s] (eq. 2.8), any frame; finite.
    rho : array_like
        Density [kg/m^3], finite and >= 0.
    a : array_like
        Speed of sound [m/s], finite and > 0.

    Returns
    -------
    AirData
        Air-relative speed [m/s], Mach number [-] and dynamic pressure [Pa].

    Raises
    ------
    TypeError
        If ``rho`` or ``a`` is not numeric.
    ValueError
        If ``v_rel_vec`` has no last dimension of 3 components or is not finite, ``rho`` is negative
        or not finite, or ``a`` is not finite and > 0 (the Mach number would be infinite).
    """
    vec = np.asarray(v_rel_vec, float)
    if vec.ndim < 1 or vec.shape[-1] != 3:
        raise ValueError(f"v_rel_vec: the last dimension must have 3 components, got shape {vec.shape}")
    if not np.all(np.isfinite(vec)):
        raise ValueError("v_rel_vec: the air-relative velocity must be finite")
    rho_a, a_a = np.asarray(rho), np.asarray(a)
    for name, x, given in (("rho", rho_a, rho), ("a", a_a, a)):
        if x.dtype.kind not in "iuf":
            raise TypeError(f"{name} must be real numbers, got {type(given).__name__} of dtype {x.dtype}")
    if not np.all((rho_a >= 0) & (rho_a < np.inf)):
        raise ValueError(f"rho: the density must be finite and >= 0 [kg/m^3], got {rho!r}")
    if not np.all((a_a > 0) & (a_a < np.inf)):
        raise ValueError(f"a: the speed of sound must be finite and > 0 [m/s], got {a!r}")
    v = np.linalg.norm(vec, axis=-1)
    return AirData(v, v / a_a, 0.5 * rho_a * v**2)


def aero_angles(v_rel_body, xp: Backend = NUMPY):
    """Angle of attack, sideslip and total angle of attack from the body-axis air velocity.

    Parameters
    ----------
    v_rel_body : tuple (u, v, w)
        Air-relative velocity components in body axes [m/s] (eq. 2.9).
    xp : Backend
        :data:`~lvlib.models.backend.NUMPY` or :data:`~lvlib.models.backend.CASADI`.

    Returns
    -------
    alpha, beta, alpha_total : rad
        ``alpha = atan2(w, u)`` (eq. 2.10 as corrected), ``beta = asin(v / V)`` (eq. 2.11) and
        ``alpha_T = atan2(sqrt(v^2 + w^2), u)``, the angle between the body axis and the air-relative
        velocity (the load measure of eq. 3.32).

    Raises
    ------
    ValueError
        If ``v_rel_body`` does not have 3 components.
    TypeError
        If ``xp`` is not a back-end.

    Notes
    -----
    At zero airspeed (``u = v = w = 0``, e.g. lift-off from rest in calm air) the angles are not
    defined; with NumPy they are ``alpha = beta = alpha_T = 0`` there, the limit along a vertical
    rise in calm air (where ``Q = 0``, so the load ``Q alpha_T`` is 0 either way).  Every sample with
    a non-zero airspeed is computed by the formulas above.  The CasADi expression is the formulas
    as they are (``beta`` is undefined at zero airspeed).
    """
    if len(v_rel_body) != 3:
        raise ValueError(f"v_rel_body: expected the 3 components (u, v, w), got {len(v_rel_body)}")
    check_backend(xp)
    u, v, w = v_rel_body
    V = xp.sqrt(u * u + v * v + w * w)
    if xp.name == "numpy":
        still = V == 0.0
        if np.any(still):      # zero airspeed: the angles' limit in a vertical rise, 0 (see Notes)
            with np.errstate(invalid="ignore", divide="ignore"):
                alpha = np.where(still, 0.0, np.arctan2(w, u))[()]
                beta = np.where(still, 0.0, np.arcsin(v / np.where(still, 1.0, V)))[()]
                alpha_t = np.where(still, 0.0, np.arctan2(np.sqrt(v * v + w * w + 1e-300), u))[()]
            return alpha, beta, alpha_t
    alpha = xp.arctan2(w, u)
    beta = xp.arcsin(v / V)
    alpha_t = xp.arctan2(xp.sqrt(v * v + w * w + 1e-300), u)
    return alpha, beta, alpha_t
