"""The one trajectory-optimization problem that every method of Chapter 3 solves, and its yardstick rule.

:class:`TrajectoryProblem` is the ascent problem of dissertation eq. 3.32-3.41 for one scenario
(vehicle, mission and wind of Tables 3.1-3.2 and section 3.3):

* minimize the largest aerodynamic load ``max Q alpha_T`` over the transition turn (eq. 3.32);
* boundary conditions: the state at the end of the vertical flight (eq. 3.38-3.39) and the position
  and velocity of Table 3.2 at ``t_f`` (eq. 3.40-3.41), with the dynamics of eq. 3.18;
* ``|theta(t_0)|, |psi(t_0)| <= 5 deg`` (eq. 3.34-3.35) and ``|theta|, |psi| < 90 deg`` (eq. 3.36-3.37);
* the load limit of Table 3.1, ``Q alpha_T <= 2600 Pa rad`` (``qalpha_limit``);
* **a command-rate bound** ``|theta_dot|, |psi_dot| <= rate_max`` (``rate_max``, default 2 deg/s).
  The dissertation has none: it is this book's addition.  Without it the optimum spends the vehicle's
  surplus energy in pitch excursions of tens of degrees per second at low dynamic pressure (Chapter 2
  shows the rate-unbounded optimum), a program no attitude controller flies and no guidance would
  command.  2 deg/s is several times the turn rate of the zero-incidence ascent and rules out only
  those excursions.  ``rate_max=None`` gives the *rate-unbounded variant*, a different problem.

The success rule is one for every method and is applied after re-integration: the guidance flown
through eq. 3.18 from the initial state must end within :data:`~lvlib.trajectory.result.TERMINAL_POS_TOL`
(100 m) and :data:`~lvlib.trajectory.result.TERMINAL_VEL_TOL` (1 m/s) of the target
(:attr:`lvlib.trajectory.result.TrajectoryResult.terminal_ok`, :meth:`TrajectoryProblem.assess`).

Every method takes a :class:`TrajectoryProblem` (a :class:`~lvlib.models.scenario.Scenario` is
accepted as a convenience and means ``TrajectoryProblem(sc)``).  A method that cannot impose a
constraint exactly says how it imposes it: :data:`CONSTRAINT_HANDLING`, :func:`constraint_table`.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from lvlib.models.scenario import Scenario, default_scenario
from lvlib.models.wind import WindProfile
from lvlib.trajectory.boundary import Boundary
from lvlib.trajectory.result import TrajectoryResult
from lvlib.trajectory.scaling import ANGLE_LIMIT
from lvlib.util.checks import check_real

__all__ = ["TrajectoryProblem", "as_problem", "Assessment", "RATE_MAX", "CONSTRAINT_HANDLING",
           "constraint_table"]

#: the book's command-rate bound |theta_dot|, |psi_dot| <= RATE_MAX [rad/s] (2 deg/s; not in the dissertation)
RATE_MAX: float = float(np.deg2rad(2.0))


@dataclass(frozen=True)
class TrajectoryProblem:
    """The ascent problem of eq. 3.32-3.41 with Table 3.1's limit and the book's command-rate bound.

    Attributes
    ----------
    scenario : Scenario
        Vehicle, mission (boundary values, ``theta0_max``, ``qalpha_max``) and wind.
    rate_max : float or None
        Bound on |theta_dot| and |psi_dot| [rad/s] (default :data:`RATE_MAX`, 2 deg/s, this book's
        addition); ``None`` for the rate-unbounded variant (a different problem).
    qalpha_limit : bool
        Impose the load limit of Table 3.1, ``Q alpha_T <= scenario.mission.qalpha_max``.

    Raises
    ------
    TypeError
        If ``scenario`` is not a Scenario, ``rate_max`` not a real number (or None) or ``qalpha_limit`` not
        a bool.
    ValueError
        If ``rate_max`` is not positive and finite (or None).
    """

    scenario: Scenario
    rate_max: float | None = RATE_MAX
    qalpha_limit: bool = True

    def __post_init__(self):
        if not isinstance(self.scenario, Scenario):
            raise TypeError(f"scenario: expected a lvlib.models.scenario.Scenario, got {type(self.scenario).__name__}")
        if self.rate_max is not None:
            check_real(self.rate_max, "rate_max [rad/s, or None]", lo=0.0, lo_open=True)
            object.__setattr__(self, "rate_max", float(self.rate_max))
        if not isinstance(self.qalpha_limit, (bool, np.bool_)):
            raise TypeError(f"qalpha_limit: expected a bool, got {type(self.qalpha_limit).__name__}")

    @classmethod
    def from_case(cls, case: int, rate_max: float | None = RATE_MAX, qalpha_limit: bool = True) -> TrajectoryProblem:
        """The problem of one of the dissertation's wind cases in the book's calibrated scenario.

        Parameters
        ----------
        case : {1, 2, 3, 4}
            Wind case of section 3.3 (:func:`lvlib.models.scenario.default_scenario`).
        rate_max : float or None
            Command-rate bound [rad/s] (default 2 deg/s).
        qalpha_limit : bool
            Impose the load limit of Table 3.1.

        Returns
        -------
        TrajectoryProblem
            The problem.

        Raises
        ------
        ValueError
            If ``case`` is not 1, 2, 3 or 4.
        """
        return cls(default_scenario(case), rate_max, qalpha_limit)

    def with_wind(self, wind: WindProfile) -> TrajectoryProblem:
        """The same problem in another wind.

        Parameters
        ----------
        wind : WindProfile
            The new wind.

        Returns
        -------
        TrajectoryProblem
            A copy whose scenario has ``wind``.
        """
        return replace(self, scenario=self.scenario.with_wind(wind))

    @property
    def boundary(self) -> Boundary:
        """Boundary conditions eq. 3.38-3.41 (state after the vertical flight, Table 3.2 target)."""
        return Boundary.from_scenario(self.scenario)

    @property
    def theta0_max(self) -> float:
        """Bound on |theta(t_0)| and |psi(t_0)| [rad] (eq. 3.34-3.35)."""
        return float(self.scenario.mission.theta0_max)

    @property
    def qalpha_max(self) -> float:
        """Load limit of Table 3.1 [Pa rad]."""
        return float(self.scenario.mission.qalpha_max)

    @property
    def angle_limit(self) -> float:
        """|theta|, |psi| < 90 deg (eq. 3.36-3.37) as a closed bound [rad]."""
        return ANGLE_LIMIT

    @property
    def symmetric(self) -> bool:
        """No cross wind and a target in the X-Z plane: the problem is mirror-symmetric in Y."""
        sc = self.scenario
        return bool(sc.wind.peak_y == 0.0 and sc.r_f[1] == 0.0 and sc.v_f[1] == 0.0)

    @property
    def label(self) -> str:
        """Short description for tables: the rate bound and the load limit."""
        rate = "no rate bound" if self.rate_max is None else f"rate <= {np.rad2deg(self.rate_max):g} deg/s"
        return f"{rate}, load limit {'on' if self.qalpha_limit else 'off'}"

    def assess(self, result: TrajectoryResult) -> Assessment:
        """How a result's flown trajectory meets this problem (the one success rule, and the rest).

        Parameters
        ----------
        result : TrajectoryResult
            A result of any method, re-integrated (``result.reintegration`` not None).

        Returns
        -------
        Assessment
            Flown cost, terminal errors, the success rule (100 m / 1 m/s), and the flown load, initial
            angles and command rates against their bounds.

        Raises
        ------
        TypeError
            If ``result`` is not a TrajectoryResult.
        ValueError
            If ``result`` was not re-integrated.
        """
        if not isinstance(result, TrajectoryResult):
            raise TypeError(f"result: expected a TrajectoryResult, got {type(result).__name__}")
        if result.reintegration is None:
            raise ValueError(f"result: not re-integrated ({result.reintegration_error}); nothing flown to assess")
        fl = result.reintegration.flight
        pos, vel = result.terminal_errors
        rate = result.command_rate_max
        return Assessment(
            cost=float(result.cost_reintegrated), pos_error=float(pos), vel_error=float(vel),
            terminal_ok=bool(result.terminal_ok),
            load_ok=bool(not self.qalpha_limit or result.cost_reintegrated <= self.qalpha_max * (1 + 1e-6)),
            initial_angles_ok=bool(max(abs(fl.theta[0]), abs(fl.psi[0])) <= self.theta0_max + 1e-6),
            rate_max=float(rate),
            rate_ok=bool(self.rate_max is None or rate <= self.rate_max * (1 + 1e-3)))


@dataclass(frozen=True)
class Assessment:
    """A flown trajectory against a :class:`TrajectoryProblem` (:meth:`TrajectoryProblem.assess`).

    Attributes
    ----------
    cost : float
        Flown max Q alpha_T [Pa rad].
    pos_error, vel_error : float
        Flown terminal errors [m], [m/s].
    terminal_ok : bool
        The success rule: errors below 100 m and 1 m/s.
    load_ok : bool
        Flown load within Table 3.1's limit (True if the problem has no limit).
    initial_angles_ok : bool
        |theta(t_0)|, |psi(t_0)| within 5 deg.
    rate_max : float
        Largest flown command rate [rad/s] (finite differences on the 0.05 s re-integration grid).
    rate_ok : bool
        ``rate_max`` within the problem's bound (0.1 % tolerance; True if unbounded).

    Raises
    ------
    TypeError
        A field of the wrong type.
    """

    cost: float
    pos_error: float
    vel_error: float
    terminal_ok: bool
    load_ok: bool
    initial_angles_ok: bool
    rate_max: float
    rate_ok: bool

    def __post_init__(self):
        for name in ("cost", "pos_error", "vel_error", "rate_max"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float, np.floating)):
                raise TypeError(f"Assessment: {name} must be a float, got {type(v).__name__}")
        for name in ("terminal_ok", "load_ok", "initial_angles_ok", "rate_ok"):
            if not isinstance(getattr(self, name), (bool, np.bool_)):
                raise TypeError(f"Assessment: {name} must be a bool, got {type(getattr(self, name)).__name__}")


def as_problem(problem, name: str = "problem") -> TrajectoryProblem:
    """A :class:`TrajectoryProblem` from a problem or a scenario (the methods' API-boundary check).

    Parameters
    ----------
    problem : TrajectoryProblem or Scenario
        The problem, or a scenario (then ``TrajectoryProblem(problem)``: the default rate bound and
        load limit).
    name : str
        Argument name for the error message.

    Returns
    -------
    TrajectoryProblem
        The problem.

    Raises
    ------
    TypeError
        If ``problem`` is neither.
    """
    if isinstance(problem, TrajectoryProblem):
        return problem
    if isinstance(problem, Scenario):
        return TrajectoryProblem(problem)
    raise TypeError(f"{name}: expected a TrajectoryProblem or a Scenario, got {type(problem).__name__}")


#: how each method imposes each part of the problem (method -> constraint -> how); "at the nodes" means
#: only there (a polynomial interpolant may exceed the bound between nodes), "exact" everywhere
CONSTRAINT_HANDLING: dict[str, dict[str, str]] = {
    "svmc": {
        "dynamics (eq. 3.18)": "eq. 3.33 tolerance, nodes",
        "boundary conditions": "exact (Remark 1)",
        "5 deg at t_0 (eq. 3.34-35)": "bound at t_0",
        "90 deg (eq. 3.36-37)": "at the nodes",
        "load limit (Table 3.1)": "at the nodes",
        "rate 2 deg/s (this book)": "at the nodes",
        "objective max Q alpha_T": "max over the nodes",
    },
    "dip": {
        "dynamics (eq. 3.18)": "RK4 shooting, 1 s steps",
        "boundary conditions": "t_0 exact, t_f equalities",
        "5 deg at t_0 (eq. 3.34-35)": "bound at t_0",
        "90 deg (eq. 3.36-37)": "bounds, exact",
        "load limit (Table 3.1)": "at the RK4 points",
        "rate 2 deg/s (this book)": "exact (linear commands)",
        "objective max Q alpha_T": "max over RK4 points",
    },
    "psm": {
        "dynamics (eq. 3.18)": "eq. 3.33 tolerance, nodes",
        "boundary conditions": "equalities, end nodes",
        "5 deg at t_0 (eq. 3.34-35)": "bound at t_0",
        "90 deg (eq. 3.36-37)": "at the nodes",
        "load limit (Table 3.1)": "at the nodes",
        "rate 2 deg/s (this book)": "at the nodes",
        "objective max Q alpha_T": "max over the nodes",
    },
    "reference": {
        "dynamics (eq. 3.18)": "Hermite-Simpson",
        "boundary conditions": "equalities",
        "5 deg at t_0 (eq. 3.34-35)": "bound at t_0",
        "90 deg (eq. 3.36-37)": "bounds, exact",
        "load limit (Table 3.1)": "points and midpoints",
        "rate 2 deg/s (this book)": "exact (linear commands)",
        "objective max Q alpha_T": "points and midpoints",
    },
}


def constraint_table(methods=("svmc", "dip", "psm", "reference")) -> list[tuple[str, ...]]:
    """Rows (constraint, how each method imposes it) for the book's comparison table.

    Parameters
    ----------
    methods : sequence of str
        Keys of :data:`CONSTRAINT_HANDLING`.

    Returns
    -------
    list of tuple of str
        One row per part of the problem: its name, then one entry per method.

    Raises
    ------
    ValueError
        An unknown method name.
    """
    methods = tuple(methods)
    unknown = [m for m in methods if m not in CONSTRAINT_HANDLING]
    if unknown:
        raise ValueError(f"methods: unknown {unknown}, expected some of {sorted(CONSTRAINT_HANDLING)}")
    names = list(CONSTRAINT_HANDLING[methods[0]]) if methods else []
    return [(n, *(CONSTRAINT_HANDLING[m][n] for m in methods)) for n in names]
