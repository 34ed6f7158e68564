"""Mass properties along the burn: centre of gravity, moments of inertia and the two lever arms of eq. 4.1.

Used only by the pitch plant of section 4.4 (:mod:`lvlib.scheduling`) and the 6-DOF model
(:mod:`lvlib.models.rigid6`); the trajectory chapters (eq. 3.18) never need them.

The vehicle
-----------
The dissertation gives the mass, thrust and burn (Tables 3.1-3.2) and, for the pitch plant, only the
two numbers ``mu_alpha = 3.22`` and ``mu_c = 7.07`` [1/s^2] "linearized at the most significant
dynamic pressure point" (section 4.1.1, eq. 4.1).  No geometry, centre of gravity or inertia.  This
module states a layout (:func:`default_layout`): a 47 m, 3.5 m-diameter, three-stage launcher of
200 t, its parts simple bodies on the axis (uniform solid cylinders or thin cylindrical shells), the
first-stage propellant in two tanks whose liquid columns drain from the tank bottoms (settled by the
thrust) in the mixture ratio.  Every value and its reasoning is in :func:`default_layout`.

Stations ``x`` are measured forward along the body axis from the nozzle exit plane [m].  Lever arms
(eq. 4.1): ``l_alpha(t) = x_cp - x_cg(t)`` (centre of pressure ahead of the centre of gravity, > 0:
aerodynamically unstable) and ``l_c(t) = x_cg(t) - x_gimbal`` (gimbal behind the centre of gravity).

Calibration and the compact inertia
-----------------------------------
With the layout as drawn, the transverse radius of gyration is about 11-12 m (a uniform 47 m rod:
13.6 m), and at the largest unstable pole of the case-4 ascent ``mu_alpha`` is about 1.3 and
``mu_c`` about 2.3, far from 3.22 and 7.07.  Meeting both values at that point is two equations in
three unknowns (``l_alpha``, ``l_c``, ``I_yy`` at that time): a one-parameter family
(:func:`calibrate_layout` with ``l_alpha``).  The member chosen keeps the gimbal where the layout puts
it, so ``l_c`` is the layout's; the two equations then fix the centre-of-pressure station and
``I_yy``: ``I_yy`` comes out at about a third of the layout's, a radius of gyration of about 6.5 m.
That factor (:attr:`VehicleLayout.inertia_scale`) is the one implausible number of the vehicle,
chosen knowingly so that the dissertation's plant is the plant at the largest unstable pole; the
centre of gravity and its motion are the layout's.  ``I_xx`` (roll) is the layout's, unscaled.

Errata / simplifications stated: the tanks' domes, ullage and the liquid's own transverse inertia
beyond that of a solid column are not modelled, nor slosh; the centre of pressure is a fixed
station (the aerodynamic table :class:`~lvlib.models.aerodynamics.AeroTable` has no pitching-moment
data); the inertia changes only through the propellant mass (no ``dI/dt`` or jet-damping terms in
the 6-DOF model, see :mod:`lvlib.models.rigid6`).

All functions take NumPy arrays of times or, with ``xp=CASADI``, symbolic times (for a compiled
6-DOF step).
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from lvlib.models.backend import NUMPY, Backend, check_backend
from lvlib.models.dynamics import FlightState3
from lvlib.models.propulsion import mass
from lvlib.models.scenario import Scenario, Vehicle, check_scenario
from lvlib.util.checks import check_int, check_real

__all__ = [
    "Body",
    "Tank",
    "VehicleLayout",
    "default_layout",
    "MassProperties",
    "mass_properties",
    "LayoutCalibration",
    "calibrate_layout",
    "check_layout",
    "LAYOUT_CALIBRATION",
]

_MASS_RTOL = 1e-9


@dataclass(frozen=True)
class Body:
    """A rigid part on the body axis: a uniform solid cylinder or a thin cylindrical shell.

    Attributes
    ----------
    name : str
        What the part is.
    mass : float
        Mass [kg], > 0.
    x_aft, x_fwd : float
        Stations of the aft and forward ends [m], ``x_aft < x_fwd`` (equal: a point mass).
    radius : float
        Radius [m], >= 0.
    shell : bool
        Thin shell (transverse inertia ``m (L^2/12 + R^2/2)``) instead of a solid cylinder
        (``m (L^2/12 + R^2/4)``).
    provenance : str
        Why this value (not compared).

    Raises
    ------
    ValueError
        Non-finite or non-positive mass, negative radius, ``x_fwd < x_aft``.
    """

    name: str
    mass: float
    x_aft: float
    x_fwd: float
    radius: float
    shell: bool = False
    provenance: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        check_real(self.mass, f"Body {self.name!r}: mass", lo=0.0, lo_open=True, hi_open=True)
        check_real(self.radius, f"Body {self.name!r}: radius", lo=0.0, hi_open=True)
        a = check_real(self.x_aft, f"Body {self.name!r}: x_aft")
        b = check_real(self.x_fwd, f"Body {self.name!r}: x_fwd")
        if b < a:
            raise ValueError(f"Body {self.name!r}: x_fwd must be >= x_aft, got {b} < {a}")


@dataclass(frozen=True)
class Tank:
    """A propellant tank: the liquid fills a column of the tank's cross-section from its aft end.

    Attributes
    ----------
    name : str
        Which propellant.
    x_aft, x_fwd : float
        Stations of the tank's aft and forward ends [m].
    radius : float
        Inner radius [m], > 0.
    density : float
        Liquid density [kg/m^3], > 0.
    share : float
        Fraction of the stage propellant in this tank (the mixture ratio), in (0, 1].
    provenance : str
        Why these values (not compared).

    Raises
    ------
    ValueError
        Non-finite values, ``x_fwd <= x_aft``, non-positive radius or density, share outside (0, 1].
    """

    name: str
    x_aft: float
    x_fwd: float
    radius: float
    density: float
    share: float
    provenance: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        a = check_real(self.x_aft, f"Tank {self.name!r}: x_aft")
        b = check_real(self.x_fwd, f"Tank {self.name!r}: x_fwd")
        if b <= a:
            raise ValueError(f"Tank {self.name!r}: x_fwd must be > x_aft, got {b} <= {a}")
        check_real(self.radius, f"Tank {self.name!r}: radius", lo=0.0, lo_open=True, hi_open=True)
        check_real(self.density, f"Tank {self.name!r}: density", lo=0.0, lo_open=True, hi_open=True)
        s = check_real(self.share, f"Tank {self.name!r}: share", lo=0.0, lo_open=True, hi_open=True)
        if s > 1:
            raise ValueError(f"Tank {self.name!r}: share must be <= 1, got {s}")

    @property
    def area(self) -> float:
        """Cross-section [m^2]."""
        return float(np.pi * self.radius ** 2)

    @property
    def capacity(self) -> float:
        """Mass of liquid that fills the tank [kg]."""
        return self.area * (self.x_fwd - self.x_aft) * self.density


@dataclass(frozen=True)
class VehicleLayout:
    """Where the mass sits: rigid bodies, propellant tanks, the gimbal and the centre of pressure.

    Attributes
    ----------
    bodies : tuple of Body
        Everything that does not burn (structure, engines, upper stages, payload).
    tanks : tuple of Tank
        The burning stage's tanks; their ``share`` values sum to 1.
    propellant : float
        Propellant loaded at lift-off [kg] (split over the tanks by ``share``).
    gimbal_station : float
        Station of the thrust-vector gimbal [m] (finite; a member of the calibration family of
        :func:`calibrate_layout` may place it aft of the nozzle exit, so it is not bounded by the vehicle).
    cp_station : float
        Station of the aerodynamic centre of pressure [m] (finite; a model point, not bounded either).
    inertia_scale : float
        Factor applied to the transverse moments of inertia about the centre of gravity (> 0;
        1 = the layout's own); see the module docstring (the compact inertia).
    length : float
        Overall length [m] (nose tip station).
    provenance : str
        Where the values come from (not compared).

    Raises
    ------
    TypeError
        If ``bodies`` or ``tanks`` hold other types.
    ValueError
        Empty bodies or tanks, shares that do not sum to 1, propellant that does not fit a tank,
        non-finite or non-positive values, a body's or a tank's end outside ``[0, length]``.
    """

    bodies: tuple[Body, ...]
    tanks: tuple[Tank, ...]
    propellant: float
    gimbal_station: float
    cp_station: float
    inertia_scale: float = 1.0
    length: float = 47.0
    provenance: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "bodies", tuple(self.bodies))
        object.__setattr__(self, "tanks", tuple(self.tanks))
        if not self.bodies or not all(isinstance(b, Body) for b in self.bodies):
            raise TypeError("VehicleLayout: bodies must be a non-empty sequence of Body")
        if not self.tanks or not all(isinstance(k, Tank) for k in self.tanks):
            raise TypeError("VehicleLayout: tanks must be a non-empty sequence of Tank")
        shares = sum(k.share for k in self.tanks)
        if abs(shares - 1.0) > 1e-9:
            raise ValueError(f"VehicleLayout: tank shares must sum to 1, got {shares:.12g}")
        p = check_real(self.propellant, "VehicleLayout: propellant", lo=0.0, lo_open=True, hi_open=True)
        for k in self.tanks:
            if k.share * p > k.capacity * (1 + 1e-12):
                raise ValueError(f"VehicleLayout: propellant {k.share * p:.0f} kg does not fit tank "
                                 f"{k.name!r} (capacity {k.capacity:.0f} kg)")
        check_real(self.gimbal_station, "VehicleLayout: gimbal_station")
        check_real(self.cp_station, "VehicleLayout: cp_station")
        check_real(self.inertia_scale, "VehicleLayout: inertia_scale", lo=0.0, lo_open=True, hi_open=True)
        L = check_real(self.length, "VehicleLayout: length", lo=0.0, lo_open=True, hi_open=True)
        # stations run from the nozzle exit plane (0) to the nose tip (length): every part lies on the vehicle
        where = [(f"body {b.name!r}", x) for b in self.bodies for x in (b.x_aft, b.x_fwd)]
        where += [(f"tank {k.name!r}", x) for k in self.tanks for x in (k.x_aft, k.x_fwd)]
        for what, x in where:
            if not 0.0 <= x <= L:
                raise ValueError(f"VehicleLayout: {what} at station {x!r} m lies off the vehicle: stations run from "
                                 f"the nozzle exit plane (0) to the nose tip (length = {L:g} m)")

    @property
    def dry_mass(self) -> float:
        """Mass of the bodies (everything but the propellant) [kg]."""
        return float(sum(b.mass for b in self.bodies))

    @property
    def liftoff_mass(self) -> float:
        """Bodies plus propellant [kg]."""
        return self.dry_mass + float(self.propellant)

    def replace(self, **changes: object) -> VehicleLayout:
        """A copy with some fields changed (validated).

        Parameters
        ----------
        **changes : object
            New field values by name.

        Returns
        -------
        VehicleLayout
            The changed copy.
        """
        return replace(self, **changes)


def check_layout(layout: object, vehicle: Vehicle, name: str = "layout") -> VehicleLayout:
    """Return ``layout`` if it is a :class:`VehicleLayout` whose lift-off mass is the vehicle's.

    Parameters
    ----------
    layout : object
        Candidate layout.
    vehicle : Vehicle
        The vehicle flown (its lift-off mass ``m0``).
    name : str
        Argument name for the error message.

    Returns
    -------
    VehicleLayout
        ``layout`` itself.

    Raises
    ------
    TypeError
        If ``layout`` is not a :class:`VehicleLayout` or ``vehicle`` not a :class:`Vehicle`.
    ValueError
        If bodies plus propellant differ from ``vehicle.m0``.
    """
    if not isinstance(layout, VehicleLayout):
        raise TypeError(f"{name} must be a VehicleLayout, got {type(layout).__name__}")
    if not isinstance(vehicle, Vehicle):
        raise TypeError(f"vehicle must be a lvlib.models.scenario.Vehicle, got {type(vehicle).__name__}")
    if abs(layout.liftoff_mass - vehicle.m0) > _MASS_RTOL * vehicle.m0:
        raise ValueError(f"{name}: bodies plus propellant ({layout.liftoff_mass:.3f} kg) must equal the "
                         f"vehicle's lift-off mass m0 = {vehicle.m0:.3f} kg")
    return layout


#: Propellant densities [kg/m^3]: RP-1 kerosene about 810 and liquid oxygen about 1141 at their
#: normal boiling / storage temperatures (handbook values).
_RHO_RP1 = 810.0
_RHO_LOX = 1141.0
#: Oxidizer-to-fuel mass ratio of a kerosene gas-generator engine (2.2-2.6 typical).
_OF = 2.4

#: The calibration of :func:`default_layout` (centre-of-pressure station [m] and the inertia factor
#: [-]): :func:`calibrate_layout` on the case-4 reference ascent (rate-bounded full-space optimum of
#: Chapter 3, flown through eq. 3.18, with the vertical flight from lift-off), targets
#: ``mu_alpha = 3.22``, ``mu_c = 7.07`` [1/s^2] at the largest unstable pole, gimbal at the layout's
#: station.  Recomputed by ``scripts/scheduling_vehicle.py`` (recorded in
#: ``data/scheduling_vehicle.json``; a test checks that these frozen values still reproduce the
#: targets on the recorded flight).  Frozen, so that the vehicle does not move with the guidance.
LAYOUT_CALIBRATION: dict[str, float] = {"cp_station": 37.13, "inertia_scale": 0.3324}


def default_layout(calibrated: bool = True) -> VehicleLayout:
    """The book's vehicle: a 200 t, 47 m, 3.5 m-diameter three-stage launcher (values and reasoning).

    Stations from the nozzle exit plane, forward [m].  Every mass sums to Table 3.1's 200 t.

    ========================  ========  =============  ====================================================
    part                      mass [t]  stations [m]   reasoning (all chosen: the dissertation gives none)
    ========================  ========  =============  ====================================================
    engines, thrust frame       6.0      0.0 -  3.0    four ~1.2 t kerosene engines (3000 kN) + frame
    stage-1 structure          11.0      3.0 - 21.0    tanks, intertank, skirts: thin shell, ~8 % of stage
    interstage                  1.0     21.0 - 23.0    thin shell
    stage 2 (loaded)           40.0     23.0 - 35.0    not burning during the first-stage flight
    stage 3, payload, fairing   9.0     35.0 - 46.0    nose tip at 47 m
    fuel tank (RP-1)           39.1      3.5 -  9.0    2.4 : 1 mixture, 810 kg/m^3, 5.0 m column full
    LOX tank                   93.9     10.0 - 19.0    1141 kg/m^3, 8.6 m column full
    ========================  ========  =============  ====================================================

    Propellant loaded: 133 t = the 130.0 t burned by t_f = 125 s (eq. 2.18 with the throttle bucket
    of :class:`~lvlib.models.scenario.Vehicle`) plus a 3 t residual.  Diameter 3.5 m from the
    reference area S = 9.62 m^2.  Gimbal at 2.5 m (top of the engines).

    Parameters
    ----------
    calibrated : bool
        Apply :data:`LAYOUT_CALIBRATION` (centre of pressure and the compact inertia, see the module
        docstring); ``False`` gives the layout's own inertia (``inertia_scale = 1``) with the same
        centre of pressure, the plausible vehicle shown beside the calibrated one.

    Returns
    -------
    VehicleLayout
        The layout.

    Raises
    ------
    TypeError
        If ``calibrated`` is not a bool.
    """
    if not isinstance(calibrated, (bool, np.bool_)):
        raise TypeError(f"calibrated must be a bool, got {type(calibrated).__name__}")
    R = 1.75
    why = "chosen (the dissertation gives no layout): "
    bodies = (
        Body("engines and thrust frame", 6_000.0, 0.0, 3.0, 1.4, False,
             why + "four ~1.2 t kerosene gas-generator engines of 750 kN and their frame"),
        Body("stage-1 structure", 11_000.0, 3.0, 21.0, R, True,
             why + "tank walls, intertank and skirts, thin shell, ~8 % of the stage"),
        Body("interstage", 1_000.0, 21.0, 23.0, R, True, why + "thin shell"),
        Body("stage 2", 40_000.0, 23.0, 35.0, R, False, why + "loaded upper stage, not burning before 125 s"),
        Body("stage 3, payload and fairing", 9_000.0, 35.0, 46.0, R, False, why + "nose tip at 47 m"),
    )
    prop = 133_000.0
    tanks = (
        Tank("RP-1", 3.5, 9.0, R, _RHO_RP1, 1.0 / (1.0 + _OF),
             why + f"aft tank, kerosene {_RHO_RP1:.0f} kg/m^3, mixture ratio {_OF}"),
        Tank("LOX", 10.0, 19.0, R, _RHO_LOX, _OF / (1.0 + _OF),
             why + f"forward tank, liquid oxygen {_RHO_LOX:.0f} kg/m^3"),
    )
    cal = LAYOUT_CALIBRATION
    return VehicleLayout(
        bodies=bodies, tanks=tanks, propellant=prop, gimbal_station=2.5,
        cp_station=cal["cp_station"], inertia_scale=cal["inertia_scale"] if calibrated else 1.0,
        length=47.0,
        provenance=("chosen layout (see default_layout); cp_station and inertia_scale calibrated to "
                    "mu_alpha = 3.22, mu_c = 7.07 at the largest unstable pole of the case-4 ascent"
                    + ("" if calibrated else "; inertia_scale = 1: the layout's own inertia")))


@dataclass(frozen=True)
class MassProperties:
    """Mass properties at one or many times (arrays, or CasADi expressions with ``xp=CASADI``).

    Attributes
    ----------
    t : array
        Time since lift-off [s].
    mass : array
        Vehicle mass [kg] (eq. 2.18, :func:`lvlib.models.propulsion.mass`).
    propellant : array
        Propellant left in the tanks [kg].
    x_cg : array
        Station of the centre of gravity [m].
    i_xx : array
        Roll moment of inertia about the centre of gravity [kg m^2] (the layout's).
    i_yy : array
        Pitch (= yaw, axisymmetric) moment of inertia about the centre of gravity [kg m^2],
        times :attr:`VehicleLayout.inertia_scale`.
    l_alpha : array
        ``x_cp - x_cg`` [m], eq. 4.1.
    l_c : array
        ``x_cg - x_gimbal`` [m], eq. 4.1.
    """

    t: Any
    mass: Any
    propellant: Any
    x_cg: Any
    i_xx: Any
    i_yy: Any
    l_alpha: Any
    l_c: Any

    @property
    def radius_of_gyration(self) -> Any:
        """Transverse radius of gyration ``sqrt(I_yy / m)`` [m]."""
        return (self.i_yy / self.mass) ** 0.5


def mass_properties(layout: VehicleLayout, vehicle: Vehicle, t, xp: Backend = NUMPY,
                    burn_scale: Any = 1.0) -> MassProperties:
    """Centre of gravity, inertia and the lever arms of eq. 4.1 at times ``t`` along the burn.

    The propellant left is ``layout.propellant - burn_scale (m0 - m(t))`` with ``m(t)`` of eq. 2.18
    (:func:`lvlib.models.propulsion.mass`), split over the tanks by their shares; each tank's liquid
    is a solid column from the tank's aft end.  Centre of gravity and inertia by the parallel-axis
    theorem over all parts.

    Parameters
    ----------
    layout : VehicleLayout
        Where the mass sits (its lift-off mass must be ``vehicle.m0``).
    vehicle : Vehicle
        Thrust, specific impulse and throttle schedule (the mass flow, eq. 2.18).
    t : float, array_like or casadi.SX
        Time since lift-off [s]; NumPy: finite, >= 0 and before the propellant runs out.
    xp : Backend
        :data:`~lvlib.models.backend.NUMPY` (checked) or :data:`~lvlib.models.backend.CASADI`
        (symbolic, no checks).
    burn_scale : float or casadi.SX
        Factor on the propellant consumed since lift-off, > 0: a thrust or specific-impulse
        dispersion scales the mass flow of eq. 2.18 by ``T_vac / Isp``, so ``burn_scale =
        k_thrust / k_isp`` (1: the vehicle as given).  A CasADi symbol with ``xp=CASADI`` (one
        compiled function for many flights).

    Returns
    -------
    MassProperties
        Arrays of the shape of ``t`` (or CasADi expressions).

    Raises
    ------
    TypeError
        If ``layout`` or ``vehicle`` has the wrong type.
    ValueError
        (NumPy) ``t`` not finite, negative, or after the tanks are empty; a layout whose lift-off
        mass is not ``vehicle.m0``; a ``burn_scale`` that is not finite and > 0.
    """
    check_layout(layout, vehicle)
    check_backend(xp)
    numeric = xp.name == "numpy"
    nominal = isinstance(burn_scale, (int, float, np.integer, np.floating)) and not isinstance(burn_scale, bool) \
        and float(burn_scale) == 1.0
    if numeric:
        t = np.asarray(t, dtype=float)
        if not np.all(np.isfinite(t)):
            raise ValueError("t must be finite")
        if np.any(t < 0):
            raise ValueError(f"t must be >= 0 (time since lift-off), got min {float(np.min(t))}")
        if not nominal:
            try:
                bs = np.asarray(burn_scale, dtype=float)
            except (TypeError, ValueError):
                raise TypeError(f"burn_scale must be a number, got {type(burn_scale).__name__}") from None
            if not (np.all(np.isfinite(bs)) and np.all(bs > 0)):
                raise ValueError(f"burn_scale must be finite and > 0, got {burn_scale!r}")
            burn_scale = bs
    m = mass(t, vehicle.m0, vehicle.t_vac, vehicle.isp, vehicle.throttle, xp)
    if not nominal:
        m = vehicle.m0 - burn_scale * (vehicle.m0 - m)
    prop = layout.propellant - (vehicle.m0 - m)
    if numeric and np.any(prop < -1e-6):
        raise ValueError(f"t: the tanks are empty before t = {float(np.max(t)):.3f} s "
                         f"(propellant left {float(np.min(prop)):.1f} kg)")
    # parts: (mass, centre station, own transverse inertia, own roll inertia)
    parts = [(b.mass, 0.5 * (b.x_aft + b.x_fwd),
              b.mass * ((b.x_fwd - b.x_aft) ** 2 / 12.0 + b.radius ** 2 * (0.5 if b.shell else 0.25)),
              b.mass * b.radius ** 2 * (1.0 if b.shell else 0.5)) for b in layout.bodies]
    for k in layout.tanks:
        mk = k.share * prop
        h = mk / (k.density * k.area)                     # liquid column height [m]
        parts.append((mk, k.x_aft + 0.5 * h, mk * (h * h / 12.0 + k.radius ** 2 / 4.0),
                      0.5 * mk * k.radius ** 2))
    mt = sum(p[0] for p in parts)
    x_cg = sum(p[0] * p[1] for p in parts) / mt
    i_yy = sum(p[2] + p[0] * (p[1] - x_cg) ** 2 for p in parts)
    i_xx = sum(p[3] for p in parts)
    i_yy = layout.inertia_scale * i_yy
    if numeric:
        mt, x_cg, i_yy, i_xx, prop = (np.asarray(a, dtype=float) for a in (mt, x_cg, i_yy, i_xx, prop))
    return MassProperties(t=t, mass=mt, propellant=prop, x_cg=x_cg, i_xx=i_xx, i_yy=i_yy,
                          l_alpha=layout.cp_station - x_cg, l_c=x_cg - layout.gimbal_station)


@dataclass(frozen=True)
class LayoutCalibration:
    """A layout calibrated to ``(mu_alpha, mu_c)`` at the largest unstable pole of a flight.

    Attributes
    ----------
    layout : VehicleLayout
        The calibrated layout (``cp_station``, ``inertia_scale`` and, for a family member, the
        ``gimbal_station`` changed).
    t_star : float
        Time of the largest ``mu_alpha`` along the flight [s] (with the calibrated layout).
    mu_alpha, mu_c : float
        The targets met at ``t_star`` [1/s^2].
    l_alpha, l_c : float
        Lever arms at ``t_star`` [m].
    i_yy : float
        Pitch inertia at ``t_star`` [kg m^2].
    radius_of_gyration : float
        ``sqrt(I_yy / m)`` at ``t_star`` [m].
    radius_of_gyration_layout : float
        The same with the layout's own inertia [m].
    iterations : int
        Fixed-point iterations on ``t_star``.
    """

    layout: VehicleLayout
    t_star: float
    mu_alpha: float
    mu_c: float
    l_alpha: float
    l_c: float
    i_yy: float
    radius_of_gyration: float
    radius_of_gyration_layout: float
    iterations: int


def _check_flight(flight: object) -> FlightState3:
    if not isinstance(flight, FlightState3):
        raise TypeError(f"flight must be a lvlib.models.dynamics.FlightState3, got {type(flight).__name__}")
    t = np.asarray(flight.t, float)
    if t.ndim != 1 or t.size < 3 or np.any(np.diff(t) <= 0) or t[0] < 0:
        raise ValueError("flight: times must be increasing from t >= 0 with at least 3 samples")
    return flight


def calibrate_layout(layout: VehicleLayout, sc: Scenario, flight: FlightState3, mu_alpha: float = 3.22,
                     mu_c: float = 7.07, l_alpha: float | None = None, max_iter: int = 30) -> LayoutCalibration:
    """Calibrate a layout so that eq. 4.1 gives ``(mu_alpha, mu_c)`` at the flight's largest unstable pole.

    With ``L_alpha = Q S C_N_alpha(M)`` and ``T_c = T`` along ``flight``, eq. 4.1 at the time ``t*`` of
    the largest ``mu_alpha`` is two equations, ``L_alpha l_alpha / I_yy = mu_alpha`` and
    ``T_c l_c / I_yy = mu_c``, in ``l_alpha``, ``l_c`` and ``I_yy``.

    * ``l_alpha=None`` (the book's vehicle): the gimbal stays at the layout's station, so ``l_c`` is
      the layout's; the equations fix ``I_yy`` (through ``inertia_scale``) and ``l_alpha`` (through
      ``cp_station``).
    * ``l_alpha`` given (a family member): ``I_yy = L_alpha l_alpha / mu_alpha`` and
      ``l_c = mu_c I_yy / T_c``; the centre of pressure, the gimbal and ``inertia_scale`` are set
      from them (the gimbal then in general off the layout's station: a shape, not a vehicle).

    ``t*`` depends on ``cp_station`` (``l_alpha(t)`` changes with the centre of gravity): fixed-point
    iteration on the flight's samples until ``t*`` repeats.

    Parameters
    ----------
    layout : VehicleLayout
        The layout (bodies and tanks kept).
    sc : Scenario
        Vehicle (mass flow, aerodynamic table, reference area).
    flight : FlightState3
        Flight from lift-off (``q``, ``mach``, ``thrust`` at increasing times ``t >= 0``).
    mu_alpha, mu_c : float
        Targets [1/s^2], > 0.
    l_alpha : float, optional
        Lever arm at ``t*`` [m], > 0, for a family member.
    max_iter : int
        Bound on the fixed-point iterations.

    Returns
    -------
    LayoutCalibration
        The calibrated layout and the values at ``t*``.

    Raises
    ------
    TypeError
        Wrong argument types (``max_iter`` not an integer).
    ValueError
        Non-positive targets or ``l_alpha``, ``max_iter < 1``, a bad flight, a layout that does not
        match the vehicle.
    RuntimeError
        If ``t*`` does not settle within ``max_iter`` iterations.
    """
    check_scenario(sc)
    veh = sc.vehicle
    check_layout(layout, veh)
    fl = _check_flight(flight)
    mu_alpha = check_real(mu_alpha, "mu_alpha", lo=0.0, lo_open=True, hi_open=True)
    mu_c = check_real(mu_c, "mu_c", lo=0.0, lo_open=True, hi_open=True)
    if l_alpha is not None:
        l_alpha = check_real(l_alpha, "l_alpha", lo=0.0, lo_open=True, hi_open=True)
    check_int(max_iter, "max_iter", lo=1)
    t = np.asarray(fl.t, float)
    base = layout.replace(inertia_scale=1.0)
    mp = mass_properties(base, veh, t)
    L_a = np.asarray(fl.q) * veh.s_ref * veh.aero.normal_force_slope(np.asarray(fl.mach))
    T = np.asarray(fl.thrust, float)
    cp = layout.cp_station
    gimbal = layout.gimbal_station
    i_prev = -1
    for it in range(1, max_iter + 1):
        i = int(np.argmax(L_a * (cp - mp.x_cg) / mp.i_yy))
        xcg, I0 = float(mp.x_cg[i]), float(mp.i_yy[i])
        if l_alpha is None:
            lc = xcg - gimbal
            I_star = T[i] * lc / mu_c
            la = mu_alpha * I_star / L_a[i]
        else:
            la = l_alpha
            I_star = L_a[i] * la / mu_alpha
            lc = mu_c * I_star / T[i]
            gimbal = xcg - lc
        cp = xcg + la
        scale = I_star / I0
        if i == i_prev:
            out = layout.replace(cp_station=float(cp), gimbal_station=float(gimbal), inertia_scale=float(scale))
            return LayoutCalibration(layout=out, t_star=float(t[i]), mu_alpha=mu_alpha, mu_c=mu_c,
                                     l_alpha=float(la), l_c=float(lc), i_yy=float(I_star),
                                     radius_of_gyration=float(np.sqrt(I_star / mp.mass[i])),
                                     radius_of_gyration_layout=float(np.sqrt(I0 / mp.mass[i])),
                                     iterations=it)
        i_prev = i
    raise RuntimeError(f"calibrate_layout: t* did not settle in {max_iter} iterations")
