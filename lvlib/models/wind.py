"""Parametric wind profiles and the four wind cases of dissertation section 3.3.

The reference wind profile (dissertation Fig. 3.6) is lost; :class:`WindProfile` is a horizontal
jet: a Gaussian bump in altitude with its peak near the tropopause, the altitude of the
strongest winds in design wind profiles.  Wind blows in the horizontal Y (cross-range) and
Z (down-range) directions; X is vertical.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lvlib.models.backend import NUMPY, Backend, check_backend
from lvlib.util.checks import check_real

__all__ = ["WindProfile", "NO_WIND", "wind_case", "WIND_CASES", "REFERENCE_PEAK", "MAX_PEAK", "jet_shape"]

#: largest allowed |peak| of a wind component [m/s]: twice the strongest jet streams observed (about
#: 100 m/s, which design wind profiles for launch vehicles envelope); the book's winds are at most
#: 60 m/s (the campaign's dispersion: up to twice the reference peak of 30 m/s).  A larger value is a
#: unit or order-of-magnitude mistake, not a wind.
MAX_PEAK = 200.0
_INF = float("inf")


def jet_shape(h, h_peak, width, xp: Backend = NUMPY):
    """The jet's altitude profile ``s(h) = exp(-((h - h_peak) / width)^2 / 2)`` in [0, 1] [-].

    The one expression of the wind model: :class:`WindProfile` evaluates it with its own numbers, the
    cached reference NLP (:mod:`lvlib.trajectory.reference`) with the peak altitude and width as
    symbolic parameters.

    Parameters
    ----------
    h : float, array or casadi.SX
        Altitude [m].
    h_peak : float or casadi.SX
        Altitude of the peak [m].
    width : float or casadi.SX
        Standard deviation of the bump in altitude [m], > 0 (a number is checked, a CasADi
        expression is not).
    xp : Backend
        :data:`~lvlib.models.backend.NUMPY` or :data:`~lvlib.models.backend.CASADI`.

    Returns
    -------
    array or casadi.SX
        The shape factor.

    Raises
    ------
    TypeError
        If ``xp`` is not a back-end.
    ValueError
        If ``width`` is a number (or array) that is not finite and > 0.
    """
    check_backend(xp)
    if isinstance(width, float):          # the common case: compared without a NumPy call
        bad = not 0.0 < width < _INF
    else:                                 # other numbers and arrays are checked, CasADi symbols are not
        bad = isinstance(width, (int, np.integer, np.ndarray)) and not np.all((width > 0) & (width < _INF))
    if bad:
        raise ValueError(f"width must be finite and > 0 [m] (the jet's standard deviation in altitude), "
                         f"got {width!r}")
    return xp.exp(-0.5 * ((h - h_peak) / width) ** 2)


@dataclass(frozen=True)
class WindProfile:
    """Wind velocity ``V_wind(h) = s(h) [0, peak_y, peak_z]`` with ``s = exp(-((h-h_peak)/width)^2/2)``.

    Attributes
    ----------
    peak_y, peak_z : float
        Peak wind velocity components along inertial Y (cross) and Z (down-range) [m/s].
    h_peak : float
        Altitude of the peak [m].
    width : float
        Standard deviation of the bump in altitude [m], > 0.

    Raises
    ------
    TypeError
        A field that is not a real number.
    ValueError
        A non-finite field, a peak with ``|peak| > MAX_PEAK`` (200 m/s, see :data:`MAX_PEAK`),
        ``h_peak < 0`` or ``width <= 0``.
    """

    peak_y: float = 0.0
    peak_z: float = 0.0
    h_peak: float = 11_000.0
    width: float = 4_000.0

    def __post_init__(self):
        for name in ("peak_y", "peak_z"):
            check_real(getattr(self, name), f"WindProfile: {name}", lo=-MAX_PEAK, hi=MAX_PEAK)
        check_real(self.h_peak, "WindProfile: h_peak", lo=0.0, hi_open=True)
        check_real(self.width, "WindProfile: width", lo=0.0, lo_open=True, hi_open=True)

    @property
    def is_calm(self) -> bool:
        """True when the profile is identically zero."""
        return self.peak_y == 0.0 and self.peak_z == 0.0

    def shape(self, h, xp: Backend = NUMPY):
        """Profile shape s(h) in [0, 1] [-].

        Parameters
        ----------
        h : float, array or casadi.SX
            Altitude [m].
        xp : Backend
            :data:`~lvlib.models.backend.NUMPY` or :data:`~lvlib.models.backend.CASADI`.

        Returns
        -------
        array or casadi.SX
            ``exp(-((h - h_peak) / width)^2 / 2)``.
        """
        return jet_shape(h, self.h_peak, self.width, xp)

    def components(self, h, xp: Backend = NUMPY):
        """Wind velocity components (X, Y, Z) at an altitude, any back-end.

        Parameters
        ----------
        h : float, array or casadi.SX
            Altitude [m].
        xp : Backend
            :data:`~lvlib.models.backend.NUMPY` or :data:`~lvlib.models.backend.CASADI`.

        Returns
        -------
        tuple of 3
            ``(0, peak_y s(h), peak_z s(h))`` [m/s].
        """
        s = self.shape(h, xp)
        return 0.0 * s, self.peak_y * s, self.peak_z * s

    def velocity(self, h) -> np.ndarray:
        """Wind velocity in the inertial frame (NumPy).

        Parameters
        ----------
        h : array_like
            Altitude [m].

        Returns
        -------
        numpy.ndarray, shape ``h.shape + (3,)``
            Wind velocity [m/s].
        """
        return np.stack(np.broadcast_arrays(*self.components(np.asarray(h, float))), axis=-1)


NO_WIND = WindProfile()

#: reference peak speed [m/s] of the in-plane and cross winds (chosen: mid-range of the
#: dissertation's sweep 10, -10, -30, -50 m/s; negative = towards -Y / against the flight)
REFERENCE_PEAK = -30.0

WIND_CASES = {
    1: "case 1: no wind",
    2: "case 2: in-plane wind along Z",
    3: "case 3: cross wind along Y",
    4: "case 4: Y and Z wind",
}


def wind_case(case: int, peak: float = REFERENCE_PEAK) -> WindProfile:
    """The dissertation's wind cases (section 3.3; the section titles' axes, see the errata).

    Parameters
    ----------
    case : {1, 2, 3, 4}
        1 no wind, 2 Z (in-plane) wind, 3 Y (cross) wind, 4 both.
    peak : float
        Peak speed of each active component [m/s], ``|peak| <= MAX_PEAK`` (200 m/s: twice the
        strongest jet streams, about 100 m/s; see :data:`MAX_PEAK`).

    Returns
    -------
    WindProfile
        The case's profile (the reference jet at 11 km).

    Raises
    ------
    TypeError
        If ``peak`` is not a real number.
    ValueError
        If ``case`` is not 1, 2, 3 or 4, or ``peak`` is not finite or ``|peak| > MAX_PEAK``.
    """
    if isinstance(case, bool) or case not in WIND_CASES:
        raise ValueError(f"case: wind case must be 1, 2, 3 or 4, got {case!r}")
    check_real(peak, "peak", lo=-MAX_PEAK, hi=MAX_PEAK)
    py = peak if case in (3, 4) else 0.0
    pz = peak if case in (2, 4) else 0.0
    return WindProfile(peak_y=py, peak_z=pz)
