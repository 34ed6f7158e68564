"""The launch scenario: Tables 3.1-3.2 of the dissertation plus every value it does not give.

Every number that is not in the dissertation is defined here once, and :func:`assumptions` lists
them with their provenance for the book (Chapter 1 summary table, Chapter 2 sensitivity study).
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from lvlib.models.aerodynamics import AeroTable, default_aero_table
from lvlib.models.atmosphere import G0
from lvlib.models.propulsion import ThrottleBucket
from lvlib.models.wind import NO_WIND, WindProfile, wind_case
from lvlib.util.checks import check_real

__all__ = ["Vehicle", "Mission", "Scenario", "default_scenario", "assumptions", "Assumption", "check_scenario"]

_S45 = float(np.sin(np.pi / 4))


@dataclass(frozen=True)
class Vehicle:
    """Launch-vehicle data.

    Attributes
    ----------
    m0 : float
        Lift-off mass [kg] (Table 3.1).
    t_vac : float
        Vacuum thrust at full throttle [N] (Table 3.1's 3000 kN read as the vacuum rating).
    isp : float
        Vacuum specific impulse [s] (assumed).
    exit_area : float
        Total nozzle exit area A_e [m^2] (assumed).
    s_ref : float
        Aerodynamic reference area [m^2] (assumed).
    throttle : ThrottleBucket
        Predetermined throttle schedule (assumed).
    aero : AeroTable
        Aerodynamic tables (assumed).

    Raises
    ------
    TypeError
        A scalar that is not a real number, ``throttle`` not a :class:`ThrottleBucket`, ``aero`` not
        an :class:`AeroTable`.
    ValueError
        ``m0``, ``t_vac``, ``isp`` or ``s_ref`` not finite and > 0, ``exit_area`` not finite and >= 0,
        or a sea-level thrust ``t_vac - exit_area p0`` not above the lift-off weight ``m0 g0``.

    Notes
    -----
    The 6-DOF model takes its mass properties, centre of pressure and gimbal station from
    :class:`lvlib.models.mass_properties.VehicleLayout`, not from here.
    """

    m0: float = 200_000.0
    t_vac: float = 3_000_000.0
    isp: float = 290.0
    exit_area: float = 3.0
    s_ref: float = 9.62
    throttle: ThrottleBucket = field(
        default_factory=lambda: ThrottleBucket(level=0.955, t_down=35.0, t_up=75.0, ramp=8.0))
    aero: AeroTable = field(default_factory=default_aero_table)

    def __post_init__(self):
        for name in ("m0", "t_vac", "isp", "s_ref"):
            check_real(getattr(self, name), f"Vehicle: {name}", lo=0.0, lo_open=True, hi_open=True)
        check_real(self.exit_area, "Vehicle: exit_area", lo=0.0, hi_open=True)
        for name, cls, what in (("throttle", ThrottleBucket, "a ThrottleBucket"), ("aero", AeroTable, "an AeroTable")):
            if not isinstance(getattr(self, name), cls):
                raise TypeError(f"Vehicle: {name} must be {what}, got {type(getattr(self, name)).__name__}")
        if self.t_vac - self.exit_area * 101_325.0 <= self.m0 * G0:
            raise ValueError(f"Vehicle: sea-level thrust {self.t_vac - self.exit_area * 101_325.0:.6g} N does not "
                             f"exceed the lift-off weight m0 g0 = {self.m0 * G0:.6g} N")


@dataclass(frozen=True)
class Mission:
    """Ascent mission (Table 3.2) and the optimization constraints (eq. 3.33-3.41).

    Attributes
    ----------
    t_vertical : float
        End of the vertical flight = start of the transition turn t_0 [s] (assumed).
    t_f : float
        Final time [s] (Table 3.2).
    r_f : tuple of 3 float
        Final position (X up, Y, Z down-range) [m] (Table 3.2).
    v_f : tuple of 3 float
        Final velocity [m/s] (Table 3.2).
    qalpha_max : float
        Maximum allowed aerodynamic load [Pa rad] (Table 3.1).
    theta0_max : float
        Bound on |theta(t_0)| and |psi(t_0)| [rad] (eq. 3.34-3.35).
    g : float
        Gravity, constant and along -X [m/s^2] (eq. 3.18).

    Raises
    ------
    TypeError
        A value that is not a real number (``r_f``, ``v_f``: not a sequence of 3 real numbers).
    ValueError
        A non-finite value, not ``0 < t_vertical < t_f``, ``r_f`` or ``v_f`` without exactly 3
        components, ``qalpha_max <= 0``, ``theta0_max`` outside (0, pi/2) or ``g <= 0``.

    Notes
    -----
    ``r_f`` and ``v_f`` are stored as tuples of 3 floats (a list or an array is converted), so that
    a :class:`Scenario` stays hashable.
    """

    t_vertical: float = 10.0
    t_f: float = 125.0
    r_f: tuple[float, float, float] = (57_000.0, 0.0, 35_000.0)
    v_f: tuple[float, float, float] = (1700.0 * _S45, 0.0, 1700.0 * _S45)
    qalpha_max: float = 2600.0
    theta0_max: float = float(np.deg2rad(5.0))
    g: float = G0

    def __post_init__(self):
        t0 = check_real(self.t_vertical, "Mission: t_vertical")
        tf = check_real(self.t_f, "Mission: t_f")
        if not (0.0 < t0 < tf):
            raise ValueError(f"Mission: need 0 < t_vertical < t_f, got t_vertical = {self.t_vertical!r}, "
                             f"t_f = {self.t_f!r}")
        for name, what in (("r_f", "position (X, Y, Z) [m]"), ("v_f", "velocity (X', Y', Z') [m/s]")):
            value = getattr(self, name)
            try:
                n = None if isinstance(value, (str, bytes)) else len(value)
            except TypeError:          # a number, a 0-d array, None ...
                n = None
            if n is None:
                raise TypeError(f"Mission: {name} must be a sequence of 3 real numbers (final {what}), "
                                f"got {type(value).__name__}")
            if n != 3:
                raise ValueError(f"Mission: {name} must have 3 components (final {what}), got {n}")
            comps = tuple(check_real(c, f"Mission: {name}[{i}]") for i, c in enumerate(value))
            object.__setattr__(self, name, comps)
        check_real(self.qalpha_max, "Mission: qalpha_max", lo=0.0, lo_open=True, hi_open=True)
        check_real(self.theta0_max, "Mission: theta0_max", lo=0.0, hi=np.pi / 2, lo_open=True, hi_open=True)
        check_real(self.g, "Mission: g", lo=0.0, lo_open=True, hi_open=True)


@dataclass(frozen=True)
class Scenario:
    """Vehicle + mission + wind: everything a trajectory method needs to know about the flight.

    The state after the vertical flight (the start of every optimization) is a consequence of the
    dynamics: :func:`lvlib.models.dynamics.initial_state`.

    Attributes
    ----------
    vehicle : Vehicle
        Launch-vehicle data (Table 3.1 and the assumed values).
    mission : Mission
        Ascent mission and constraints (Table 3.2, eq. 3.33-3.41).
    wind : WindProfile
        Wind along the ascent (section 3.3 cases).

    Raises
    ------
    TypeError
        If a field has the wrong type.
    """

    vehicle: Vehicle = field(default_factory=Vehicle)
    mission: Mission = field(default_factory=Mission)
    wind: WindProfile = NO_WIND

    def __post_init__(self):
        for name, cls in (("vehicle", Vehicle), ("mission", Mission), ("wind", WindProfile)):
            if not isinstance(getattr(self, name), cls):
                raise TypeError(f"Scenario: {name} must be a {cls.__name__}, got {type(getattr(self, name)).__name__}")

    def with_wind(self, wind: WindProfile) -> Scenario:
        """The same scenario in another wind.

        Parameters
        ----------
        wind : WindProfile
            The new wind.

        Returns
        -------
        Scenario
            A copy with ``wind`` replaced.
        """
        if not isinstance(wind, WindProfile):
            raise TypeError(f"wind: expected a WindProfile, got {type(wind).__name__}")
        return replace(self, wind=wind)

    @property
    def t0(self) -> float:
        """Start of the transition turn = end of the vertical flight [s]."""
        return self.mission.t_vertical

    @property
    def tf(self) -> float:
        """Final time [s]."""
        return self.mission.t_f

    @property
    def r_f(self) -> np.ndarray:
        """Final position (X, Y, Z) [m] (Table 3.2)."""
        return np.asarray(self.mission.r_f, float)

    @property
    def v_f(self) -> np.ndarray:
        """Final velocity (X', Y', Z') [m/s] (Table 3.2)."""
        return np.asarray(self.mission.v_f, float)


def check_scenario(sc, name: str = "sc") -> Scenario:
    """Return ``sc`` if it is a :class:`Scenario`, else raise (the API-boundary check of every method).

    Parameters
    ----------
    sc : object
        Candidate scenario.
    name : str
        Argument name for the error message.

    Returns
    -------
    Scenario
        ``sc`` itself.

    Raises
    ------
    TypeError
        If ``sc`` is not a :class:`Scenario`.
    """
    if not isinstance(sc, Scenario):
        raise TypeError(f"{name}: expected a lvlib.models.scenario.Scenario, got {type(sc).__name__}")
    return sc


def default_scenario(case: int = 1) -> Scenario:
    """The calibrated scenario of this book in one of the dissertation's wind cases.

    Parameters
    ----------
    case : {1, 2, 3, 4}
        Wind case of section 3.3 (see :func:`lvlib.models.wind.wind_case`): 1 no wind, 2 in-plane
        (Z) wind, 3 cross (Y) wind, 4 both.

    Returns
    -------
    Scenario
        Default :class:`Vehicle` and :class:`Mission` in that wind.

    Raises
    ------
    ValueError
        If ``case`` is not 1, 2, 3 or 4.
    """
    return Scenario(wind=wind_case(case))


@dataclass(frozen=True)
class Assumption:
    """One value the dissertation does not give.

    Attributes
    ----------
    name : str
        What the value is.
    value : str
        The value as printed in the book.
    unit : str
        Its unit.
    provenance : str
        Why this value.
    path : str
        Attribute path in :class:`Scenario` for the sensitivity study (``""`` if not a scalar).
    """

    name: str
    value: str
    unit: str
    provenance: str
    path: str


def assumptions() -> list[Assumption]:
    """Every assumed scenario value with its provenance (one source of truth for the book).

    Returns
    -------
    list of Assumption
        Name, value, unit, provenance and attribute path of each value the dissertation does not give.
    """
    v, m = Vehicle(), Mission()
    tb = v.throttle
    return [
        Assumption("T_vac (3000 kN of Table 3.1)", f"{v.t_vac/1e3:.0f}", "kN",
                   "Table 3.1's launch thrust read as the vacuum rating (sea level 2696 kN)", "vehicle.t_vac"),
        Assumption("Isp (vacuum)", f"{v.isp:.0f}", "s",
                   "calibration with the bucket (Chapter 2); low for a vacuum rating (the kerosene F-1: 263 s at sea "
                   "level, 304 s in vacuum)", "vehicle.isp"),
        Assumption("exit area A_e", f"{v.exit_area:.2f}", "m^2", "about 9 nozzles of 0.65 m exit diameter",
                   "vehicle.exit_area"),
        Assumption("reference area S", f"{v.s_ref:.2f}", "m^2", "3.5 m diameter body", "vehicle.s_ref"),
        Assumption("throttle bucket level", f"{tb.level:g}", "-",
                   "calibration: a zero-incidence ascent then nearly meets Table 3.2 (Chapter 2)",
                   "vehicle.throttle.level"),
        Assumption("bucket down-ramp start", f"{tb.t_down:.0f}", "s", "before the max-Q region",
                   "vehicle.throttle.t_down"),
        Assumption("bucket up-ramp start", f"{tb.t_up:.0f}", "s", "after the max-Q region", "vehicle.throttle.t_up"),
        Assumption("bucket ramp duration", f"{tb.ramp:.0f}", "s", "typical engine throttling rate",
                   "vehicle.throttle.ramp"),
        Assumption("C_D(M), C_N_alpha(M)", "table", "-", "generic slender launcher (NASA SP-8036 shape)", ""),
        Assumption("vertical flight", f"{m.t_vertical:.0f}", "s", "typical tower-clear time; hardly matters (notes)",
                   "mission.t_vertical"),
        Assumption("gravity", f"{m.g:.5f}", "m/s^2", "constant, flat Earth, as eq. 3.18", ""),
        Assumption("wind peak altitude", "11.0", "km", "jet-stream altitude of design wind profiles", ""),
        Assumption("wind profile width", "4.0", "km", "Gaussian bump, standard deviation", ""),
        Assumption("reference wind peak", "-30", "m/s", "mid-range of the dissertation's sweep 10/-10/-30/-50", ""),
    ]
