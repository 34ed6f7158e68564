"""Every assumed Chapter-4 value in one place, each with its provenance.

The dissertation (Kim 2018, section 4.1) gives only the rigid-body coefficients
``mu_alpha = 3.22 1/s^2`` and ``mu_c = 7.07 1/s^2`` and the uncertainty ranges of
Table 4.1.  The bending-mode gains, frequencies and damping, the actuator
bandwidth and damping, and all LQG/LQI weights are *not* given; the values here
were chosen (and, for the weights, calibrated to the reported nominal margins)
by this reproduction.  :data:`PROVENANCE` lists the plant, uncertainty, specification and
LQG/LQI values as rows ``(name, value, unit, provenance)`` for the book; the two-loop weights
carry their provenance in :class:`OuterWeights` (listed in the H-infinity chapter).

Nothing in this module is mutable: the plant defaults live in the frozen
:class:`PlantDefaults` instance :data:`PLANT`, the uncertainty ranges in
:data:`UNCERTAINTY`, the specifications in :data:`SPEC`, the controller
weights in :data:`LQG_WEIGHTS`, :data:`LQI_PI1_WEIGHTS` and
:data:`LQI_PI2_WEIGHTS`, and the outer weights of the two-loop design (section 4.3.5) in
:data:`TWO_LOOP_WEIGHTS`; the reading of W_u used by the primary H-infinity designs is
:data:`PRIMARY_WU_READING` (a calibration, with its provenance).  The calibrations that produced the
weights are book code:
:mod:`lvlib.experiments.calibration`.  The dissertation's published numbers are in
:mod:`lvlib.experiments.dissertation`.
"""
from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, fields

__all__ = [
    "PlantDefaults",
    "UncertaintyRanges",
    "Specification",
    "LQGWeights",
    "LQIWeights",
    "PLANT",
    "UNCERTAINTY",
    "SPEC",
    "LQG_WEIGHTS",
    "LQI_PI1_WEIGHTS",
    "LQI_PI2_WEIGHTS",
    "OuterWeights",
    "TWO_LOOP_WEIGHTS",
    "LEAD_FIG44",
    "PRIMARY_WU_READING",
    "PRIMARY_WU_READING_PROVENANCE",
    "PROVENANCE",
]


def _check_fields(obj: object, positive: tuple[str, ...] = ()) -> None:
    """Every field finite and >= 0 (those in ``positive``: > 0); ValueError naming the field."""
    for f in fields(obj):
        v = getattr(obj, f.name)
        if not isinstance(v, numbers.Real) or isinstance(v, bool):
            raise TypeError(f"{f.name} must be a real number, got {type(v).__name__}")
        if not math.isfinite(v) or v < 0 or (f.name in positive and v == 0):
            need = "> 0" if f.name in positive else ">= 0"
            raise ValueError(f"{f.name} must be finite and {need}, got {v!r}")


@dataclass(frozen=True)
class PlantDefaults:
    """Nominal pitch-plane plant data (eq. 4.1-4.8).

    Attributes
    ----------
    mu_alpha : float
        Aerodynamic moment coefficient [1/s^2] (eq. 4.1); unstable pole at
        ``sqrt(mu_alpha)`` rad/s.
    mu_c : float
        Control moment coefficient [1/s^2] (eq. 4.1).
    K : tuple of float
        Numerators of the three bending modes, eq. (4.4) as printed
        ``K_i / (s^2 + 2 zeta_i omega_i s + omega_i^2)`` [1/s^2].
    omega : tuple of float
        Bending-mode natural frequencies [rad/s].
    zeta : tuple of float
        Bending-mode damping ratios [-].
    omega_act : float
        Actuator natural frequency [rad/s] (eq. 4.6).
    zeta_act : float
        Actuator damping ratio [-] (eq. 4.6).
    """

    mu_alpha: float = 3.22
    mu_c: float = 7.07
    K: tuple[float, float, float] = (30.0, -12.0, 7.5)
    omega: tuple[float, float, float] = (30.0, 82.8, 162.0)
    zeta: tuple[float, float, float] = (0.01, 0.01, 0.01)
    omega_act: float = 30.0
    zeta_act: float = 0.7


@dataclass(frozen=True)
class UncertaintyRanges:
    """Relative half-widths of the uncertain parameters (section 4.1.1, Table 4.1).

    A parameter ``p`` with nominal ``p0`` and half-width ``r`` varies as
    ``p = p0 (1 + r delta)`` with ``delta in [-1, 1]``.

    ``mu_alpha``, ``omega`` and ``zeta`` must stay below 1 (a half-width of 1 or more reaches a zero or
    negative aerodynamic gain, frequency or damping).  ``mu_c`` and ``K`` may be 1 or more: then
    ``1 + r delta`` changes sign inside the box, a **sign uncertainty** (a control effectiveness or a
    modal slope whose sign is not known); the study of a reversed first-mode slope in Chapter 4b uses it.

    Raises
    ------
    ValueError
        A half-width that is not finite and >= 0, or ``mu_alpha``, ``omega`` or ``zeta`` >= 1.
    """

    mu_alpha: float = 0.10
    mu_c: float = 0.10
    K: float = 0.40
    omega: float = 0.25
    zeta: float = 0.30

    def __post_init__(self) -> None:
        _check_fields(self)
        for name in ("mu_alpha", "omega", "zeta"):
            if getattr(self, name) >= 1.0:
                raise ValueError(f"{name} must be < 1 (a relative half-width of 1 or more reaches a "
                                 f"non-physical plant), got {getattr(self, name)!r}")


@dataclass(frozen=True)
class Specification:
    """Design specification of section 4.1.3: GRM <= ``grm_max_db``, PM >= ``pm_min_deg``.

    Attributes
    ----------
    grm_max_db : float
        Largest admissible gain reduction margin [dB], < 0 (-6 dB in the dissertation).
    pm_min_deg : float
        Smallest admissible phase margin [deg], in (0, 180) (25 deg in the dissertation).

    Raises
    ------
    ValueError
        If ``grm_max_db`` is not finite and negative or ``pm_min_deg`` not in (0, 180).
    """

    grm_max_db: float = -6.0  #: gain reduction margin must be <= this [dB]
    pm_min_deg: float = 25.0  #: phase margin must be >= this [deg]

    def __post_init__(self) -> None:
        for name in ("grm_max_db", "pm_min_deg"):
            v = getattr(self, name)
            if not isinstance(v, numbers.Real) or isinstance(v, bool):
                raise TypeError(f"{name} must be a real number, got {type(v).__name__}")
        if not (math.isfinite(self.grm_max_db) and self.grm_max_db < 0):
            raise ValueError(f"grm_max_db must be finite and < 0 dB (a gain reduction), got {self.grm_max_db!r}")
        if not (math.isfinite(self.pm_min_deg) and 0 < self.pm_min_deg < 180):
            raise ValueError(f"pm_min_deg must be in (0, 180) deg, got {self.pm_min_deg!r}")

    def met(self, grm_db: float, pm_deg: float) -> bool:
        """Whether nominal margins meet the specification.

        Parameters
        ----------
        grm_db : float
            Gain reduction margin [dB].
        pm_deg : float
            Phase margin [deg].

        Returns
        -------
        bool
            ``grm_db <= grm_max_db and pm_deg >= pm_min_deg`` (False for NaN).
        """
        return bool(grm_db <= self.grm_max_db and pm_deg >= self.pm_min_deg)


@dataclass(frozen=True)
class LQGWeights:
    """Weights of the set-point LQG (eq. 4.9-4.13).

    LQR: ``J = int(q_theta theta_m^2 + q_rate theta_dot^2 + r u^2) dt`` with
    ``r = 1``.  Kalman filter: process noise of intensity ``w_proc`` entering
    through the input matrix ``B`` plus ``w_rigid`` on the rigid-body states
    ``(theta_dot, theta)``; measurement noise of intensity ``v_meas`` on ``theta_m``.

    Raises
    ------
    ValueError
        If a weight is negative or not finite, or ``v_meas <= 0``.
    """

    q_theta: float
    q_rate: float
    w_proc: float
    w_rigid: float
    v_meas: float = 1.0

    def __post_init__(self) -> None:
        _check_fields(self, positive=("v_meas",))


@dataclass(frozen=True)
class LQIWeights:
    """Weights of the LQI (eq. 4.14-4.20) and of its Kalman filter.

    ``PI = int(p1 e^2 + p2 y_dot^2 + r nu^2) dt`` with ``r = 1``; ``p2 = 0`` gives PI1
    (eq. 4.19), ``p2 > 0`` gives PI2 (eq. 4.20).  Kalman weights as in
    :class:`LQGWeights`.

    Raises
    ------
    ValueError
        If a weight is negative or not finite, or ``v_meas <= 0``.
    """

    p1: float
    p2: float
    w_proc: float
    w_rigid: float
    v_meas: float = 1.0

    def __post_init__(self) -> None:
        _check_fields(self, positive=("v_meas",))


PLANT = PlantDefaults()
UNCERTAINTY = UncertaintyRanges()
SPEC = Specification()

# Calibrated weights: found by lvlib.experiments.calibration.calibrate (a two-parameter
# search on the nominal plant) so that the nominal GRM/PM equal the dissertation's quoted
# values (section 4.2 text).  They are calibration, not data from the dissertation.
LQG_WEIGHTS = LQGWeights(q_theta=2.369, q_rate=0.0, w_proc=25.97, w_rigid=0.0)
LQI_PI1_WEIGHTS = LQIWeights(p1=15.78, p2=0.0, w_proc=133.4, w_rigid=0.0)
LQI_PI2_WEIGHTS = LQIWeights(p1=8.205, p2=3.093, w_proc=133.4, w_rigid=0.0)


@dataclass(frozen=True)
class OuterWeights:
    """Weights of the outer H-infinity controller K_inf of the two-loop design (section 4.3.5).

    Templates of eq. (4.29) (``W_p`` on ``S'``) and eq. (4.30) (``W_u`` on ``K_inf S'``,
    ``"role"`` reading).  The dissertation does not give them.

    Attributes
    ----------
    M_S, omega_b, eps_S : float
        W_p: peak bound (-), bandwidth (rad/s), low-frequency bound (-).
    M_u, omega_u, eps_u : float
        W_u: low-frequency bound (-), bandwidth (rad/s), roll-off bound (-).
    k : int
        Order of W_u (-).

    Raises
    ------
    ValueError
        If a value is not finite and positive, or ``k`` is not a positive integer.
    """

    M_S: float = 3.0          # as W_p1 (eq. 4.29)
    omega_b: float = 0.3345   # CALIBRATED: nominal GRM -4.94 dB, PM 21.2 deg (Table 4.2)
    eps_S: float = 0.01       # chosen: 1 % low-frequency bound (integral-like outer loop)
    M_u: float = 10.0         # as W_u1 (eq. 4.30)
    omega_u: float = 2.163    # CALIBRATED together with omega_b (lvlib.experiments.calibration)
    eps_u: float = 0.01       # as W_u1 (eq. 4.30)
    k: int = 3                # as W_u1 (eq. 4.30)

    def __post_init__(self) -> None:
        _check_fields(self, positive=tuple(f.name for f in fields(self)))
        if int(self.k) != self.k:
            raise ValueError(f"k must be a positive integer, got {self.k!r}")


#: K_inf weights used in the book (``omega_b``, ``omega_u`` calibrated by
#: :func:`lvlib.experiments.calibration.calibrate_outer_weights` to the nominal GRM and PM of
#: Table 4.2's two-loop row; the others chosen as weight set 1).
TWO_LOOP_WEIGHTS = OuterWeights()

#: Reading of eq. 4.30 / 4.33 used by the book's primary 2-DOF H-infinity designs, one per weight set
#: (:func:`lvlib.control.weights.primary_weight_set`).  A calibration: the reading is a choice the
#: text leaves open (the formula as printed is a low-pass filter, the text calls W_u a high-pass
#: filter), and this one was chosen because with it the dissertation's printed parameter values meet
#: the specification of section 4.1.3 for both weight sets; see
#: :data:`PRIMARY_WU_READING_PROVENANCE`.  The section 4.4 designs start from it.
PRIMARY_WU_READING: str = "reciprocal"

#: Why :data:`PRIMARY_WU_READING` (parameter, from what to what, why; measured by
#: ``scripts/bench_hinf.py``, shown in Chapter 4 part 2).
PRIMARY_WU_READING_PROVENANCE: str = (
    "calibrated: reading of W_u changed from 'role' (|W_u(0)| = 1/M_u, |W_u(j inf)| = 1/eps_u) to "
    "'reciprocal' (|W_u(0)| = eps_u, |W_u(j inf)| = M_u); every printed value (M_u, omega_u, eps_u, k, "
    "W_p1, W_p2, M) kept; with 'role' neither weight set meets GRM <= -6 dB and PM >= 25 deg, and no "
    "grid point of (omega_u, M_S) for set 1 meets it while keeping every sampled plant stable; with "
    "'reciprocal' both sets meet it at the printed values")

#: Rigid-body lead ``K(s) = k (s + z)/(s + p)`` (negative feedback) used only to draw the
#: root locus of Fig. 4.4: ``(k, z, p)`` with ``k`` [rad/rad], ``z, p`` [rad/s].
LEAD_FIG44: tuple[float, float, float] = (3.0, 2.0, 10.0)

def _provenance() -> tuple[tuple[str, object, str, str], ...]:
    p, u = PLANT, UNCERTAINTY
    rows: list[tuple[str, object, str, str]] = [
        ("mu_alpha", p.mu_alpha, "1/s^2", "dissertation sec. 4.1.1"),
        ("mu_c", p.mu_c, "1/s^2", "dissertation sec. 4.1.1"),
    ]
    mode = {
        "K": ("assumed (not given): sign of mu_c, so that a rigid-body lead destabilizes mode 1 only "
              "with the actuator, as Fig. 4.4 describes",
              "assumed (not given): -0.4 K1",
              "assumed (not given): 0.25 K1"),
        "omega": ("assumed (not given): equal to omega_act, so the actuator lag destabilizes mode 1 "
                  "(Fig. 4.3, 4.4)",
                  "assumed (not given): 2.76 omega1, the free-free beam ratio",
                  "assumed (not given): 5.40 omega1, the free-free beam ratio"),
    }
    for i in range(3):
        rows += [
            (f"K{i + 1}", p.K[i], "1/s^2", mode["K"][i]),
            (f"omega{i + 1}", p.omega[i], "rad/s", mode["omega"][i]),
            (f"zeta{i + 1}", p.zeta[i], "-", "assumed (not given): light damping, zeta << 1 as sec. 4.1.2 says"),
        ]
    rows += [
        ("omega_act", p.omega_act, "rad/s", "assumed (not given): equal to omega1 (sec. 4.1.2: mode 1 is "
                                            "close to the actuator bandwidth)"),
        ("zeta_act", p.zeta_act, "-", "assumed (not given): a well-damped second-order actuator"),
        ("dmu_alpha", u.mu_alpha, "rel.", "dissertation sec. 4.1.1 (+-10 %)"),
        ("dmu_c", u.mu_c, "rel.", "dissertation sec. 4.1.1 (+-10 %)"),
        ("dK", u.K, "rel.", "dissertation Table 4.1 (+-40 %)"),
        ("domega", u.omega, "rel.", "dissertation Table 4.1 (+-25 %)"),
        ("dzeta", u.zeta, "rel.", "dissertation Table 4.1 (+-30 %)"),
        ("GRM_max", SPEC.grm_max_db, "dB", "dissertation sec. 4.1.3"),
        ("PM_min", SPEC.pm_min_deg, "deg", "dissertation sec. 4.1.3"),
    ]
    for name, w in (("LQG", LQG_WEIGHTS),):
        rows += [
            (f"{name} q_theta", w.q_theta, "1/rad^2", "calibrated to GRM -6.66 dB, PM 26.6 deg"),
            (f"{name} q_rate", w.q_rate, "s^2/rad^2", "chosen: no rate weight"),
            (f"{name} w_proc", w.w_proc, "-", "calibrated to GRM -6.66 dB, PM 26.6 deg"),
            (f"{name} w_rigid", w.w_rigid, "-", "chosen: no extra rigid-body noise"),
            (f"{name} v_meas", w.v_meas, "-", "chosen (normalization)"),
        ]
    for name, w, tgt in (("LQI-PI1", LQI_PI1_WEIGHTS, "GRM -5.6 dB, PM 23.4 deg"),
                         ("LQI-PI2", LQI_PI2_WEIGHTS, "GRM -6.86 dB, PM 25.3 deg")):
        rows += [
            (f"{name} p1", w.p1, "1/rad^2", f"calibrated to {tgt}"),
            (f"{name} p2", w.p2, "s^2/rad^2",
             "0 by definition of PI1" if w.p2 == 0 else f"calibrated to {tgt}"),
            (f"{name} w_proc", w.w_proc, "-", "calibrated with PI1, shared by PI2" if name == "LQI-PI1"
             else "as PI1 (the two differ only in the performance index)"),
            (f"{name} w_rigid", w.w_rigid, "-", "chosen: no extra rigid-body noise"),
            (f"{name} v_meas", w.v_meas, "-", "chosen (normalization)"),
        ]
    rows += [("lead k", LEAD_FIG44[0], "rad/rad", "chosen: stable w/o actuator, not with (Fig. 4.4)"),
             ("lead z", LEAD_FIG44[1], "rad/s", "chosen (Fig. 4.4 illustration)"),
             ("lead p", LEAD_FIG44[2], "rad/s", "chosen (Fig. 4.4 illustration)")]
    return tuple(rows)


#: Every assumed value as ``(name, value, unit, provenance)``.
PROVENANCE: tuple[tuple[str, object, str, str], ...] = _provenance()
