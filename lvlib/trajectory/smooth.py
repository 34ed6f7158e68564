"""Smooth guidance: a lexicographic smoothness stage, and guidance with attitude and rate as states.

A min-max cost (eq. 3.32: minimize the largest Q alpha_T) fixes the attitude history only where the
load is at its peak; elsewhere the solver's answer is arbitrary, and the optimum of
:func:`lvlib.trajectory.reference.solve_reference` rides the command-rate bound and turns sharply at
its nodes.  This module adds two things the dissertation does not have.

**The lexicographic smoothness stage** (:func:`solve_lexicographic`).  Among the trajectories whose
largest load is within a fraction ``epsilon`` of a min-max optimum ``J1`` (the first stage), it finds
the one whose commands are smoothest:

    minimize  integral of (theta''^2 + psi''^2) dt      subject to   max Q alpha_T <= (1 + epsilon) J1

and every constraint of the first stage.  The stage is well posed only for ``epsilon > 0`` (at
``epsilon = 0`` the feasible set is the set of min-max optima, which may have an empty interior) and
it is local: IPOPT finds a smoothest trajectory near its start (the first-stage solution), not the
smoothest of all.  Under the constraint the load bound is active, so the price in load is
``epsilon`` by construction.

**Two forms of the commands** (:class:`SmoothOptions`, ``form``):

* ``'commands'``: the yardstick's own transcription (:mod:`lvlib.trajectory.reference`): commands at the
  grid points, linear in between, ``|theta(t_0)|, |psi(t_0)| <= 5 deg`` (eq. 3.34-3.35) and the
  command-rate bound.  The smoothness measure is its discrete form, the sum of the squared changes of
  the rate at the grid points divided by the grid step (the integral of the squared acceleration of
  the commands' rate, read at the grid).  This stage keeps the dissertation's problem: it only chooses
  among its near-optima.
* ``'attitude'``: the guidance is solved with attitude and attitude rate as states and their
  acceleration as the control (``theta' = omega_theta``, ``omega_theta' = u_theta``, and the same in yaw),
  the acceleration linear between grid points.  The commands are then piecewise cubic and twice
  continuously differentiable everywhere (:class:`SmoothGuidance`), the rate bound holds at every grid
  point and midpoint, and the guidance starts at the attitude and rate the vertical flight ends with
  (:data:`VERTICAL_END`: theta = psi = 0 and zero rates, the dissertation's vertical-flight commands),
  instead of anywhere within eq. 3.34-3.35's 5 deg: no step at ``t_0``.  The smoothness measure is
  the exact integral of ``u_theta^2 + u_psi^2``.  Its first stage, :func:`solve_minmax_attitude`,
  minimizes the largest load in this form.

Transcription (both forms): Hermite-Simpson collocation of eq. 3.18 on ``n_intervals`` uniform intervals,
the load in epigraph form at grid points and midpoints, exact derivatives (CasADi), IPOPT; the same as
the yardstick's (a unit test solves the first stage of the commands form here and with
:func:`~lvlib.trajectory.reference.solve_reference` and compares).  The NLP of each structure is built
once (:func:`smooth_nlp`) with the boundary values, the wind, the load bound and the stage's weights as
parameters.

:func:`command_metrics` measures a guidance as a vehicle would feel it: smoothness, largest rate and
acceleration, the share of the flight at the rate bound, the largest change of rate within a window,
the attitude and rate step at ``t_0``.
"""
from __future__ import annotations

import time
from collections import OrderedDict
from dataclasses import dataclass, field, replace
from typing import Literal

import numpy as np

from lvlib.models.dynamics import FlightState3, evaluate3, qalpha_squared_symbolic, rhs3_symbolic
from lvlib.models.scenario import Mission, Scenario, Vehicle
from lvlib.models.wind import jet_shape
from lvlib.trajectory.problem import TrajectoryProblem, as_problem
from lvlib.trajectory.reference import warm_start_guess
from lvlib.trajectory.result import Guidance, TrajectoryResult, package_result
from lvlib.trajectory.scaling import ANGLE_LIMIT, LOAD_SCALE, STATE_SCALE
from lvlib.util.checks import check_bool, check_choice, check_int, check_real

__all__ = ["SmoothOptions", "SmoothGuidance", "SmoothNLP", "smooth_nlp", "solve_minmax_attitude",
           "solve_lexicographic", "CommandMetrics", "command_metrics", "VERTICAL_END", "DeltaVBudget",
           "delta_v_budget"]

Form = Literal["commands", "attitude"]
#: attitude and rate at the end of the vertical flight: (theta, psi [rad], theta_dot, psi_dot [rad/s]); the
#: dissertation's vertical flight commands theta = psi = 0 (section 3.3.1)
VERTICAL_END: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
#: radians to degrees, for the smoothness measure's units [(deg/s^2)^2 s]
_DEG = float(np.rad2deg(1.0))
#: number of NLP structures kept built
CACHE_SIZE = 4
_N_PARAM = 24   # t0, tf, r0 (3), v0 (3), rf (3), vf (3), wind (4), w_load, w_smooth, attitude at t0 (4)


@dataclass(frozen=True)
class SmoothOptions:
    """Options of the smooth-guidance solves (the transcription and the solver, not the problem).

    Attributes
    ----------
    form : {'commands', 'attitude'}
        ``'commands'``: commands linear between grid points (the yardstick's form); ``'attitude'``:
        attitude and rate as states, their acceleration (linear between grid points) as the control.
    n_intervals : int
        Collocation intervals, >= 4.
    tol : float
        IPOPT tolerance, > 0.
    max_iter : int
        IPOPT iteration limit, >= 1.
    reintegrate : bool
        Fly the solution through eq. 3.18 afterwards.

    Raises
    ------
    TypeError
        A field of the wrong type.
    ValueError
        A value outside its range or an unknown ``form``.
    """

    form: Form = "commands"
    n_intervals: int = 100
    tol: float = 1e-8
    max_iter: int = 1000
    reintegrate: bool = True

    def __post_init__(self):
        check_choice(self.form, "SmoothOptions: form", ("commands", "attitude"))
        check_int(self.n_intervals, "SmoothOptions: n_intervals", lo=4)
        check_real(self.tol, "SmoothOptions: tol", lo=0.0, lo_open=True)
        check_int(self.max_iter, "SmoothOptions: max_iter", lo=1)
        check_bool(self.reintegrate, "SmoothOptions: reintegrate")


# ------------------------------------------------------------------------------------------------
# the twice-differentiable guidance
# ------------------------------------------------------------------------------------------------
def _cubic_nodes(t, theta0, rate0, acc):
    """Nodal attitude and rate of the piecewise cubic with acceleration ``acc`` linear between nodes."""
    h = np.diff(t)
    rate = np.concatenate([[rate0], rate0 + np.cumsum(0.5 * h * (acc[:-1] + acc[1:]))])
    step = rate[:-1] * h + h**2 * (2.0 * acc[:-1] + acc[1:]) / 6.0
    return np.concatenate([[theta0], theta0 + np.cumsum(step)]), rate


@dataclass(frozen=True)
class SmoothGuidance(Guidance):
    """Pitch and yaw commands that are twice continuously differentiable: acceleration linear between nodes.

    On ``[t_k, t_{k+1}]`` with ``tau = t - t_k`` and ``h = t_{k+1} - t_k``:
    ``theta = theta_k + omega_k tau + u_k tau^2 / 2 + (u_{k+1} - u_k) tau^3 / (6 h)``, and the same in yaw,
    so attitude, rate and acceleration are continuous everywhere (the third derivative jumps at the
    nodes).  Build it with :meth:`from_accelerations`; the nodal attitudes and rates are then the exact
    integrals of the accelerations, so the object is consistent by construction.

    Attributes
    ----------
    t_nodes : numpy.ndarray, shape (n,)
        Node times [s].
    theta, psi : numpy.ndarray, shape (n,)
        Commands at the nodes [rad].
    kind : str
        Always ``'cubic'``.
    theta_rate, psi_rate : numpy.ndarray, shape (n,)
        Command rates at the nodes [rad/s].
    theta_acc, psi_acc : numpy.ndarray, shape (n,)
        Command accelerations at the nodes [rad/s^2].

    Raises
    ------
    ValueError
        Node times not strictly increasing, shapes that differ, non-finite values, a ``kind`` other than
        ``'cubic'``, or nodal values that are not the integrals of the accelerations (relative 1e-9).
    """

    kind: str = "cubic"
    theta_rate: np.ndarray = field(default=None)
    psi_rate: np.ndarray = field(default=None)
    theta_acc: np.ndarray = field(default=None)
    psi_acc: np.ndarray = field(default=None)

    def __post_init__(self):
        t = np.asarray(self.t_nodes, float)
        if t.ndim != 1 or len(t) < 2 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
            raise ValueError("SmoothGuidance: t_nodes must be a finite, strictly increasing 1-D array of >= 2 times")
        if self.kind != "cubic":
            raise ValueError(f"SmoothGuidance: kind must be 'cubic', got {self.kind!r}")
        for name in ("theta", "psi", "theta_rate", "psi_rate", "theta_acc", "psi_acc"):
            a = getattr(self, name)
            if a is None or np.shape(a) != t.shape:
                raise ValueError(f"SmoothGuidance: {name} must be an array of the shape of t_nodes")
            if not np.all(np.isfinite(np.asarray(a, float))):
                raise ValueError(f"SmoothGuidance: {name} must be finite")
        for ang, rate, acc in (("theta", "theta_rate", "theta_acc"), ("psi", "psi_rate", "psi_acc")):
            a, w = _cubic_nodes(t, float(getattr(self, ang)[0]), float(getattr(self, rate)[0]),
                                np.asarray(getattr(self, acc), float))
            scale = 1.0 + float(np.max(np.abs(a)))
            if (np.max(np.abs(a - getattr(self, ang))) > 1e-9 * scale
                    or np.max(np.abs(w - getattr(self, rate))) > 1e-9 * (1.0 + float(np.max(np.abs(w))))):
                raise ValueError(f"SmoothGuidance: {ang} and {rate} are not the integrals of {acc} "
                                 "(build it with SmoothGuidance.from_accelerations)")

    @classmethod
    def from_accelerations(cls, t_nodes, theta0: float, psi0: float, theta_rate0: float, psi_rate0: float,
                           theta_acc, psi_acc) -> SmoothGuidance:
        """The guidance with given initial attitude and rate and nodal accelerations.

        Parameters
        ----------
        t_nodes : array_like, shape (n,)
            Node times [s], strictly increasing.
        theta0, psi0 : float
            Attitude at the first node [rad].
        theta_rate0, psi_rate0 : float
            Rate at the first node [rad/s].
        theta_acc, psi_acc : array_like, shape (n,)
            Accelerations at the nodes [rad/s^2], linear in between.

        Returns
        -------
        SmoothGuidance
            Nodal attitudes and rates integrated exactly from the accelerations.
        """
        t = np.asarray(t_nodes, float)
        ua, ub = np.asarray(theta_acc, float), np.asarray(psi_acc, float)
        if ua.shape != t.shape or ub.shape != t.shape:
            raise ValueError("from_accelerations: theta_acc and psi_acc must have the shape of t_nodes")
        for name, x in (("theta0", theta0), ("psi0", psi0), ("theta_rate0", theta_rate0), ("psi_rate0", psi_rate0)):
            check_real(x, f"from_accelerations: {name}")
        th, wth = _cubic_nodes(t, float(theta0), float(theta_rate0), ua)
        ps, wps = _cubic_nodes(t, float(psi0), float(psi_rate0), ub)
        return cls(t, th, ps, "cubic", wth, wps, ua, ub)

    def derivatives(self, t, order: int = 0):
        """(theta, psi) or their first or second derivative at times ``t`` (held outside the nodes).

        Parameters
        ----------
        t : array_like
            Times [s].
        order : {0, 1, 2}
            0: attitude [rad]; 1: rate [rad/s]; 2: acceleration [rad/s^2].  Outside the node interval the
            attitude is held and the derivatives are 0.

        Returns
        -------
        tuple of numpy.ndarray
            The theta and psi quantities at ``t``.
        """
        order = check_int(order, "derivatives: order", lo=0, hi=2)
        tn = np.asarray(self.t_nodes, float)
        t = np.asarray(t, float)
        tt = np.clip(t, tn[0], tn[-1])
        k = np.clip(np.searchsorted(tn, tt, side="right") - 1, 0, len(tn) - 2)
        h = tn[k + 1] - tn[k]
        tau = tt - tn[k]
        out = []
        for a, w, u in ((self.theta, self.theta_rate, self.theta_acc), (self.psi, self.psi_rate, self.psi_acc)):
            a, w, u = (np.asarray(x, float) for x in (a, w, u))
            du = (u[k + 1] - u[k]) / h
            if order == 0:
                y = a[k] + w[k] * tau + u[k] * tau**2 / 2 + du * tau**3 / 6
            elif order == 1:
                y = w[k] + u[k] * tau + du * tau**2 / 2
            else:
                y = u[k] + du * tau
            if order:
                y = np.where((t < tn[0]) | (t > tn[-1]), 0.0, y)
            out.append(y)
        return out[0], out[1]

    def __call__(self, t):
        """(theta, psi) at times ``t`` [s] (held constant outside the node interval)."""
        return self.derivatives(t, 0)

    def record(self) -> dict:
        """A JSON-friendly record (full precision): ``t_nodes``, the initial attitude and rate, the accelerations.

        Returns
        -------
        dict
            ``kind='cubic'``, ``t_nodes`` [s], ``theta0``, ``psi0`` [rad], ``theta_rate0``, ``psi_rate0``
            [rad/s], ``theta_acc``, ``psi_acc`` [rad/s^2].
        """
        return dict(kind="cubic", t_nodes=np.asarray(self.t_nodes, float).tolist(),
                    theta0=float(self.theta[0]), psi0=float(self.psi[0]), theta_rate0=float(self.theta_rate[0]),
                    psi_rate0=float(self.psi_rate[0]), theta_acc=np.asarray(self.theta_acc, float).tolist(),
                    psi_acc=np.asarray(self.psi_acc, float).tolist())

    @classmethod
    def from_record(cls, record: dict) -> SmoothGuidance:
        """The guidance of a record written by :meth:`record`.

        Parameters
        ----------
        record : dict
            The record.

        Returns
        -------
        SmoothGuidance
            The guidance.
        """
        if not isinstance(record, dict):
            raise TypeError(f"record: expected a dict, got {type(record).__name__}")
        need = {"t_nodes", "theta0", "psi0", "theta_rate0", "psi_rate0", "theta_acc", "psi_acc"}
        if need - set(record):
            raise ValueError(f"record: missing {sorted(need - set(record))}")
        return cls.from_accelerations(record["t_nodes"], record["theta0"], record["psi0"], record["theta_rate0"],
                                      record["psi_rate0"], record["theta_acc"], record["psi_acc"])


# ------------------------------------------------------------------------------------------------
# the NLP
# ------------------------------------------------------------------------------------------------
class _Jet:
    """The wind jet with symbolic peaks, altitude and width."""

    def __init__(self, peak_y, peak_z, h_peak, width):
        self.peak_y, self.peak_z, self.h_peak, self.width = peak_y, peak_z, h_peak, width

    def components(self, h, xp):
        s = jet_shape(h, self.h_peak, self.width, xp)
        return 0.0 * s, self.peak_y * s, self.peak_z * s


class SmoothNLP:
    """The collocation NLP of one structure (vehicle, gravity, form, grid, IPOPT settings), built once.

    The objective is ``w_load * s + w_smooth * smoothness`` with both weights parameters, so the same NLP
    solves the min-max stage (``w_load = 1``, ``w_smooth = 0``) and the smoothness stage (``w_load = 0``,
    ``w_smooth = 1``, the load bound on ``s``).

    Parameters
    ----------
    vehicle : Vehicle
        Vehicle data.
    g : float
        Gravity [m/s^2].
    options : SmoothOptions
        Form, grid and IPOPT settings.

    Attributes
    ----------
    build_time : float
        Time spent building [s].
    n_variables : int
        Size of the decision vector.
    """

    def __init__(self, vehicle, g: float, options: SmoothOptions):
        import casadi as ca

        if not isinstance(vehicle, Vehicle):
            raise TypeError(f"vehicle: expected a Vehicle, got {type(vehicle).__name__}")
        if not isinstance(options, SmoothOptions):
            raise TypeError(f"options: expected SmoothOptions, got {type(options).__name__}")
        check_real(g, "g", lo=0.0, lo_open=True)
        tic = time.perf_counter()
        N = options.n_intervals
        self.options, self.n_intervals, self.form = options, N, options.form
        sc = Scenario(vehicle=vehicle, mission=replace(Mission(), g=float(g)))
        xs, pw = ca.SX.sym("x", 6), ca.SX.sym("pw", 4)
        th, ps, tt = ca.SX.sym("th"), ca.SX.sym("ps"), ca.SX.sym("t")
        xdot, forces = rhs3_symbolic(sc, tt, xs * STATE_SCALE, th, ps, wind=_Jet(*(pw[i] for i in range(4))))
        qa2 = qalpha_squared_symbolic(forces.q, forces.v_body)
        fnode = ca.Function("f", [tt, xs, th, ps, pw], [xdot / STATE_SCALE, qa2 / LOAD_SCALE**2])
        fmap, fmid = fnode.map(N + 1), fnode.map(N)
        P = ca.MX.sym("p", _N_PARAM)
        t0, tf = P[0], P[1]
        frac = np.linspace(0.0, 1.0, N + 1)
        tk = t0 + (tf - t0) * ca.DM(frac).T
        tm = t0 + (tf - t0) * ca.DM(0.5 * (frac[:-1] + frac[1:])).T
        h = (tf - t0) / N
        W = P[14:18]
        X = ca.MX.sym("X", 6, N + 1)
        S = ca.MX.sym("S")
        if self.form == "commands":
            TH, PS = ca.MX.sym("TH", 1, N + 1), ca.MX.sym("PS", 1, N + 1)
            THm, PSm = 0.5 * (TH[:, :-1] + TH[:, 1:]), 0.5 * (PS[:, :-1] + PS[:, 1:])
            extra = [ca.vec(TH), ca.vec(PS)]
            rates = [ca.vec(TH[:, 1:] - TH[:, :-1]) / h, ca.vec(PS[:, 1:] - PS[:, :-1]) / h]
            # discrete integral of the squared acceleration: rate changes at the interior points over h
            smooth = (ca.sumsqr(TH[:, 2:] - 2 * TH[:, 1:-1] + TH[:, :-2])
                      + ca.sumsqr(PS[:, 2:] - 2 * PS[:, 1:-1] + PS[:, :-2])) / h**3 * _DEG**2
            att_defects, initial = [], []
        else:
            A = ca.MX.sym("A", 4, N + 1)          # theta, psi, theta_dot, psi_dot
            U = ca.MX.sym("U", 2, N + 1)          # theta_ddot, psi_ddot
            Ad = ca.vertcat(A[2:4, :], U)
            Am = 0.5 * (A[:, :-1] + A[:, 1:]) + h / 8 * (Ad[:, :-1] - Ad[:, 1:])
            Adm = ca.vertcat(Am[2:4, :], 0.5 * (U[:, :-1] + U[:, 1:]))
            TH, PS, THm, PSm = A[0, :], A[1, :], Am[0, :], Am[1, :]
            extra = [ca.vec(A), ca.vec(U)]
            att_defects = [ca.vec(A[:, 1:] - A[:, :-1] - h / 6 * (Ad[:, :-1] + 4 * Adm + Ad[:, 1:]))]
            initial = [A[:, 0] - P[20:24]]
            rates = [ca.vec(A[2, :]), ca.vec(Am[2, :]), ca.vec(A[3, :]), ca.vec(Am[3, :])]
            smooth = h / 3 * ca.sum2(U[:, :-1] ** 2 + U[:, :-1] * U[:, 1:] + U[:, 1:] ** 2)
            smooth = ca.sum1(smooth) * _DEG**2
        F, QA = fmap(tk, X, TH, PS, ca.repmat(W, 1, N + 1))
        Xm = 0.5 * (X[:, :-1] + X[:, 1:]) + h / 8 * (F[:, :-1] - F[:, 1:])
        Fm, QAm = fmid(tm, Xm, THm, PSm, ca.repmat(W, 1, N))
        defects = X[:, 1:] - X[:, :-1] - h / 6 * (F[:, :-1] + 4 * Fm + F[:, 1:])
        sc6 = ca.DM(STATE_SCALE)
        eq = [ca.vec(defects), X[:, 0] - ca.vertcat(P[2:5], P[5:8]) / sc6,
              X[:, -1] - ca.vertcat(P[8:11], P[11:14]) / sc6]
        eq += att_defects + initial
        n_eq = int(sum(e.shape[0] for e in eq))
        epi = [ca.vec(QA) - S, ca.vec(QAm) - S]
        n_epi = 2 * N + 1
        n_rate = int(sum(r.shape[0] for r in rates))
        self._rows = {"equality": (0, n_eq), "epigraph": (n_eq, n_eq + n_epi),
                      "rate": (n_eq + n_epi, n_eq + n_epi + n_rate)}
        if initial:
            self._rows["initial"] = (n_eq - 4, n_eq)
        self.n_g = n_eq + n_epi + n_rate
        w = ca.vertcat(ca.vec(X), *extra, S)
        self.n_variables = int(w.shape[0])
        self._layout = {"X": (0, 6 * (N + 1))}
        off = 6 * (N + 1)
        if self.form == "commands":
            self._layout.update(theta=(off, off + N + 1), psi=(off + N + 1, off + 2 * (N + 1)))
        else:
            self._layout.update(A=(off, off + 4 * (N + 1)), U=(off + 4 * (N + 1), off + 6 * (N + 1)))
        nlp = {"x": w, "p": P, "f": P[18] * S + P[19] * smooth, "g": ca.vertcat(*eq, *epi, *rates)}
        opts = {"ipopt.tol": options.tol, "ipopt.max_iter": int(options.max_iter), "ipopt.print_level": 0,
                "print_time": False, "ipopt.sb": "yes", "expand": True}
        self._solver = ca.nlpsol("smooth", "ipopt", nlp, opts)
        self._smooth = ca.Function("smoothness", [w, P], [smooth])
        self.build_time = time.perf_counter() - tic

    def solve(self, problem: TrajectoryProblem, start: dict, load_bound: float | None, stage: str,
              attitude0=VERTICAL_END, acc_max: float | None = None) -> dict:
        """One IPOPT solve.

        Parameters
        ----------
        problem : TrajectoryProblem
            Boundary values, wind, bounds.
        start : dict
            ``X`` (n, 6) [m, m/s]; ``theta``, ``psi`` [rad] (commands form) or ``A`` (n, 4) and ``U`` (n, 2)
            (attitude form), on the grid.
        load_bound : float or None
            Upper bound on max Q alpha_T [Pa rad] (the smoothness stage's ``(1 + epsilon) J1``); None: Table
            3.1's limit if the problem imposes it.
        stage : {'minmax', 'smooth'}
            Which objective.
        attitude0 : tuple of 4 floats or None
            Attitude and rate at ``t_0`` (attitude form only) [rad, rad/s]; None: free within eq. 3.34-3.35
            and the rate bound (the yardstick's freedom, for comparison).
        acc_max : float or None
            Bound on |theta''|, |psi''| at the grid points [rad/s^2] (attitude form only; the acceleration
            is linear between them, so it holds everywhere).

        Returns
        -------
        dict
            ``w`` the solution, ``X``, commands (and ``A``, ``U``), ``S``, ``smoothness``
            [(deg/s^2)^2 s], ``stats``, ``violation``, ``solver_time`` [s].
        """
        check_choice(stage, "stage", ("minmax", "smooth"))
        N = self.n_intervals
        sc = problem.scenario
        bc = problem.boundary
        wind = sc.wind
        wl, ws = (1.0, 0.0) if stage == "minmax" else (0.0, 1.0)
        p = np.concatenate([[bc.t0, bc.tf], bc.r0, bc.v0, bc.rf, bc.vf,
                            [wind.peak_y, wind.peak_z, wind.h_peak, wind.width, wl, ws],
                            np.zeros(4) if attitude0 is None else np.asarray(attitude0, float)])
        lbw = np.full(self.n_variables, -np.inf)
        ubw = np.full(self.n_variables, np.inf)
        nX = 6 * (N + 1)
        lbw[:nX:6] = 0.0
        if self.form == "commands":
            a, b = self._layout["theta"][0], self._layout["psi"][1]
            lbw[a:b], ubw[a:b] = -ANGLE_LIMIT, ANGLE_LIMIT
            b0 = problem.theta0_max
            for off in (self._layout["theta"][0], self._layout["psi"][0]):
                lbw[off], ubw[off] = -b0, b0
            w0 = np.concatenate([(np.asarray(start["X"], float) / STATE_SCALE).ravel(), start["theta"], start["psi"]])
        else:
            a, _ = self._layout["A"]
            idx = a + 4 * np.arange(N + 1)              # A is stored column by column: theta, psi, rates
            for j in (0, 1):
                lbw[idx + j], ubw[idx + j] = -ANGLE_LIMIT, ANGLE_LIMIT
            if acc_max is not None:
                a, b = self._layout["U"]
                lbw[a:b], ubw[a:b] = -acc_max, acc_max
            w0 = np.concatenate([(np.asarray(start["X"], float) / STATE_SCALE).ravel(),
                                 np.asarray(start["A"], float).ravel(), np.asarray(start["U"], float).ravel()])
        lbw[-1] = 0.0
        bound = load_bound if load_bound is not None else (problem.qalpha_max if problem.qalpha_limit else None)
        if bound is not None:
            ubw[-1] = (bound / LOAD_SCALE) ** 2
        lbg, ubg = np.zeros(self.n_g), np.zeros(self.n_g)
        a, b = self._rows["epigraph"]
        lbg[a:b] = -np.inf
        a, b = self._rows["rate"]
        rmax = np.inf if problem.rate_max is None else problem.rate_max
        lbg[a:b], ubg[a:b] = -rmax, rmax
        if attitude0 is None and "initial" in self._rows:      # free start: eq. 3.34-3.35 and the rate bound
            a, b = self._rows["initial"]
            b0 = problem.theta0_max
            lbg[a:b], ubg[a:b] = [-b0, -b0, -rmax, -rmax], [b0, b0, rmax, rmax]
        w0 = np.clip(w0, lbw[:-1], ubw[:-1])
        tk = np.linspace(sc.t0, sc.tf, N + 1)
        th0, ps0 = self._commands(np.concatenate([w0, [0.0]]))
        s0 = (float(np.max(evaluate3(sc, tk, start["X"][:, :3], start["X"][:, 3:], th0, ps0,
                                     extrapolate=True).qalpha)) / LOAD_SCALE) ** 2
        w0 = np.concatenate([w0, [min(s0, ubw[-1])]])
        tic = time.perf_counter()
        sol = self._solver(x0=w0, p=p, lbx=lbw, ubx=ubw, lbg=lbg, ubg=ubg)
        solver_time = time.perf_counter() - tic
        stats = self._solver.stats()
        w = np.asarray(sol["x"]).ravel()
        if not np.all(np.isfinite(w)):
            raise RuntimeError(f"smooth solve: IPOPT returned a non-finite point ({stats['return_status']})")
        g = np.asarray(sol["g"]).ravel()
        viol = float(max(0.0, np.max(g - ubg), np.max(lbg - g)))
        out = dict(w=w, X=w[:nX].reshape(N + 1, 6) * STATE_SCALE, S=float(w[-1]), stats=stats, violation=viol,
                   solver_time=solver_time, smoothness=float(self._smooth(w, p)))
        out["theta"], out["psi"] = self._commands(w)
        if self.form == "attitude":
            a, b = self._layout["A"]
            out["A"] = w[a:b].reshape(N + 1, 4)
            a, b = self._layout["U"]
            out["U"] = w[a:b].reshape(N + 1, 2)
        return out

    def _commands(self, w):
        if self.form == "commands":
            return w[slice(*self._layout["theta"])], w[slice(*self._layout["psi"])]
        A = w[slice(*self._layout["A"])].reshape(self.n_intervals + 1, 4)
        return A[:, 0], A[:, 1]


_CACHE: OrderedDict = OrderedDict()


def smooth_nlp(problem: TrajectoryProblem, options: SmoothOptions = SmoothOptions()) -> tuple[SmoothNLP, bool]:
    """The built NLP for a problem's structure (vehicle, gravity, options), from the cache or built now.

    Parameters
    ----------
    problem : TrajectoryProblem or Scenario
        The problem (its vehicle and gravity are the structure; everything else is a parameter).
    options : SmoothOptions
        Form, grid and IPOPT settings.

    Returns
    -------
    nlp : SmoothNLP
        The NLP.
    built : bool
        True if this call built it.
    """
    problem = as_problem(problem)
    if not isinstance(options, SmoothOptions):
        raise TypeError(f"options: expected SmoothOptions, got {type(options).__name__}")
    key = (problem.scenario.vehicle, float(problem.scenario.mission.g), options.form, options.n_intervals,
           float(options.tol), int(options.max_iter))
    nlp = _CACHE.get(key)
    if nlp is not None:
        _CACHE.move_to_end(key)
        return nlp, False
    nlp = SmoothNLP(problem.scenario.vehicle, problem.scenario.mission.g, options)
    _CACHE[key] = nlp
    while len(_CACHE) > CACHE_SIZE:
        _CACHE.popitem(last=False)
    return nlp, True


def _package(problem, nlp, out, tic, built, info, options) -> TrajectoryResult:
    sc = problem.scenario
    N = nlp.n_intervals
    tk = np.linspace(sc.t0, sc.tf, N + 1)
    if nlp.form == "commands":
        guid = Guidance(tk, out["theta"], out["psi"], kind="linear")
    else:
        A, U = out["A"], out["U"]
        guid = SmoothGuidance.from_accelerations(tk, A[0, 0], A[0, 1], A[0, 2], A[0, 3], U[:, 0], U[:, 1])
    stats = out["stats"]
    info = dict(info, t_grid=tk, form=nlp.form, epigraph_cost=float(np.sqrt(max(out["S"], 0.0))) * LOAD_SCALE,
                smoothness=out["smoothness"], rate_max=problem.rate_max, built=built,
                build_time=nlp.build_time if built else 0.0, n_variables=nlp.n_variables, n_intervals=N,
                return_status=str(stats["return_status"]))
    if nlp.form == "attitude":
        info["attitude"] = out["A"]
        info["acceleration"] = out["U"]
    return package_result(sc, "reference", N + 1, tk, out["X"][:, :3], out["X"][:, 3:], guid.theta, guid.psi, guid,
                          success=bool(stats["success"]), message=str(stats["return_status"]),
                          constraint_violation=out["violation"], iterations=int(stats["iter_count"]),
                          n_fev=int(stats.get("n_call_nlp_f", 0) or 0), wall_time=time.perf_counter() - tic,
                          reintegrate_flight=options.reintegrate, require_terminal=True, info=info,
                          solver_time=out["solver_time"])


def _attitude_start(tk, theta, psi):
    """Attitude, rate and acceleration on the grid from commands (finite differences)."""
    wth, wps = np.gradient(theta, tk), np.gradient(psi, tk)
    A = np.column_stack([theta, psi, wth, wps])
    U = np.column_stack([np.gradient(wth, tk), np.gradient(wps, tk)])
    return A, U


def solve_minmax_attitude(problem: TrajectoryProblem, warm: TrajectoryResult,
                          options: SmoothOptions = SmoothOptions(form="attitude"),
                          attitude0=VERTICAL_END, acc_max: float | None = None,
                          label: str | None = None) -> TrajectoryResult:
    """The min-max stage (eq. 3.32-3.41) with attitude and rate as states, started from a previous result.

    The guidance starts at ``attitude0`` (the end of the vertical flight, :data:`VERTICAL_END`) instead of
    eq. 3.34-3.35's ``|theta(t_0)|, |psi(t_0)| <= 5 deg``; the rate bound holds at grid points and midpoints.

    Parameters
    ----------
    problem : TrajectoryProblem or Scenario
        The problem.
    warm : TrajectoryResult
        A result of any method to start from (its flight and guidance interpolated onto the grid).
    options : SmoothOptions
        ``form`` must be ``'attitude'``.
    attitude0 : tuple of 4 floats or None
        theta, psi [rad], theta_dot, psi_dot [rad/s] at t_0; None: free within eq. 3.34-3.35 and the rate
        bound (the yardstick's freedom at t_0, to measure what continuity at t_0 costs).
    acc_max : float or None
        Bound on the command acceleration |theta''|, |psi''| [rad/s^2], > 0; None: unbounded.
    label : str, optional
        Name of the start recorded in ``info['start']``.

    Returns
    -------
    TrajectoryResult
        ``method='reference'``, guidance a :class:`SmoothGuidance`; ``info['epigraph_cost']`` is the
        stage's optimum [Pa rad], ``info['stage'] = 'minmax'``.
    """
    tic = time.perf_counter()
    problem = as_problem(problem)
    if not isinstance(options, SmoothOptions) or options.form != "attitude":
        raise ValueError("options: expected SmoothOptions with form='attitude'")
    a0 = None if attitude0 is None else _check_attitude0(attitude0)
    if acc_max is not None:
        acc_max = check_real(acc_max, "acc_max [rad/s^2]", lo=0.0, lo_open=True)
    sc = problem.scenario
    tk = np.linspace(sc.t0, sc.tf, options.n_intervals + 1)
    r, v, theta, psi = warm_start_guess(warm, tk)
    A, U = _attitude_start(tk, theta, psi)
    nlp, built = smooth_nlp(problem, options)
    out = nlp.solve(problem, dict(X=np.hstack([r, v]), A=A, U=U), None, "minmax", a0, acc_max)
    info = dict(stage="minmax", start=label or f"warm: {warm.method} result with {warm.n_nodes} nodes",
                attitude0=None if a0 is None else list(a0), acc_max=acc_max)
    return _package(problem, nlp, out, tic, built, info, options)


def _check_attitude0(attitude0):
    a0 = np.asarray(attitude0, float)
    if a0.shape != (4,) or not np.all(np.isfinite(a0)):
        raise ValueError(f"attitude0: expected 4 finite values (theta, psi, theta_dot, psi_dot), got {attitude0!r}")
    return tuple(float(x) for x in a0)


def solve_lexicographic(problem: TrajectoryProblem, base: TrajectoryResult, epsilon: float,
                        options: SmoothOptions = SmoothOptions(), label: str | None = None) -> TrajectoryResult:
    """The smoothness stage: the smoothest commands whose largest load is within ``epsilon`` of ``base``'s.

    Minimizes the smoothness measure (module docstring) subject to ``max Q alpha_T <= (1 + epsilon) J1``
    at every grid point and midpoint, ``J1 = base.info['epigraph_cost']``, and every constraint of the
    first stage, starting from ``base``'s nodal solution.  Local (IPOPT), and well posed for
    ``epsilon > 0`` only.

    Parameters
    ----------
    problem : TrajectoryProblem or Scenario
        The problem ``base`` solved.
    base : TrajectoryResult
        The first stage on the same grid: :func:`~lvlib.trajectory.reference.solve_reference` for the
        commands form, :func:`solve_minmax_attitude` for the attitude form.
    epsilon : float
        Allowed relative increase of the largest load, in (0, 1).
    options : SmoothOptions
        Form and grid (as ``base``'s).
    label : str, optional
        Recorded in ``info['start']``.

    Returns
    -------
    TrajectoryResult
        ``info``: ``stage='smooth'``, ``epsilon``, ``J1`` [Pa rad], ``smoothness`` and
        ``smoothness_base`` [(deg/s^2)^2 s], ``epigraph_cost``.

    Raises
    ------
    ValueError
        ``epsilon`` outside (0, 1), or ``base`` not a first stage on this grid and form.
    """
    tic = time.perf_counter()
    problem = as_problem(problem)
    if not isinstance(options, SmoothOptions):
        raise TypeError(f"options: expected SmoothOptions, got {type(options).__name__}")
    check_real(epsilon, "epsilon", lo=0.0, hi=1.0, lo_open=True, hi_open=True)
    if not isinstance(base, TrajectoryResult):
        raise TypeError(f"base: expected a TrajectoryResult, got {type(base).__name__}")
    N = options.n_intervals
    tk = np.asarray(base.info.get("t_grid", []), float)
    if tk.shape != (N + 1,) or "epigraph_cost" not in base.info:
        raise ValueError(f"base: expected a first-stage result on the grid of {N} intervals (with t_grid and "
                         "epigraph_cost in its info)")
    if options.form == "attitude" and "attitude" not in base.info:
        raise ValueError("base: the attitude form needs a first stage of solve_minmax_attitude")
    J1 = float(base.info["epigraph_cost"])
    X = np.hstack([np.asarray(base.nodal.r, float), np.asarray(base.nodal.v, float)])
    nlp, built = smooth_nlp(problem, options)
    if options.form == "commands":
        start = dict(X=X, theta=np.asarray(base.nodal.theta, float), psi=np.asarray(base.nodal.psi, float))
        a0, acc_max = VERTICAL_END, None
    else:
        start = dict(X=X, A=np.asarray(base.info["attitude"], float), U=np.asarray(base.info["acceleration"], float))
        a0 = base.info["attitude0"]
        a0 = None if a0 is None else _check_attitude0(a0)
        acc_max = base.info.get("acc_max")
    smooth_base = float(nlp._smooth(_w_of(nlp, start), _p_time(problem)))
    out = nlp.solve(problem, start, (1.0 + epsilon) * J1, "smooth", a0, acc_max)
    info = dict(stage="smooth", epsilon=float(epsilon), J1=J1, smoothness_base=smooth_base,
                start=label or f"first stage ({base.info.get('start', 'unknown start')})",
                attitude0=None if a0 is None else list(a0), acc_max=acc_max)
    return _package(problem, nlp, out, tic, built, info, options)


def _p_time(problem):
    p = np.zeros(_N_PARAM)
    p[0], p[1] = problem.boundary.t0, problem.boundary.tf
    return p


def _w_of(nlp: SmoothNLP, start: dict) -> np.ndarray:
    if nlp.form == "commands":
        parts = [np.asarray(start["X"], float) / STATE_SCALE, start["theta"], start["psi"]]
    else:
        parts = [np.asarray(start["X"], float) / STATE_SCALE, start["A"], start["U"]]
    return np.concatenate([np.ravel(x) for x in parts] + [[0.0]])


# ------------------------------------------------------------------------------------------------
# what a vehicle feels: the metrics of a guidance
# ------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class CommandMetrics:
    """How smooth a guidance is, as a vehicle flying it would feel it (both axes; the worse one counts).

    Attributes
    ----------
    smoothness : float
        Integral of theta''^2 + psi''^2 over [t_0, t_f] [(deg/s^2)^2 s]; for piecewise-linear commands the
        discrete form (rate changes at the nodes over the node spacing).
    max_rate : float
        Largest |rate| [deg/s].
    max_acceleration : float
        Largest |acceleration| [deg/s^2]; for piecewise-linear commands the largest rate change at a node
        divided by the node spacing (the acceleration is a Dirac impulse there).
    share_at_rate_bound : float
        Fraction of [t_0, t_f] where the larger |rate| is within 1 % of the bound [-].
    max_rate_change : float
        Largest change of rate within any window of ``window`` seconds [deg/s].
    window : float
        That window [s].
    step_attitude : float
        Largest |attitude| at t_0 against the vertical flight's end (0) [deg].
    step_rate : float
        Largest |rate| just after t_0 against the vertical flight's (0) [deg/s].
    max_abs_yaw : float
        Largest |psi| [deg].
    """

    smoothness: float
    max_rate: float
    max_acceleration: float
    share_at_rate_bound: float
    max_rate_change: float
    window: float
    step_attitude: float
    step_rate: float
    max_abs_yaw: float


def command_metrics(guidance: Guidance, rate_max: float, window: float = 1.2, dt: float = 0.005,
                    attitude0=VERTICAL_END) -> CommandMetrics:
    """The :class:`CommandMetrics` of a guidance over its node interval.

    Parameters
    ----------
    guidance : Guidance
        Piecewise-linear (``kind='linear'``) or :class:`SmoothGuidance`.
    rate_max : float
        The rate bound [rad/s], > 0.
    window : float
        Window of the largest rate change [s], > 0.
    dt : float
        Sampling step of the measurement [s], > 0 and < window.
    attitude0 : tuple of 4 floats
        Attitude and rate the vertical flight ends with.

    Returns
    -------
    CommandMetrics
        The metrics (degrees).
    """
    if not isinstance(guidance, Guidance):
        raise TypeError(f"guidance: expected a Guidance, got {type(guidance).__name__}")
    if guidance.kind not in ("linear", "cubic"):
        raise ValueError(f"guidance: kind must be 'linear' or 'cubic', got {guidance.kind!r}")
    check_real(rate_max, "rate_max", lo=0.0, lo_open=True)
    check_real(window, "window", lo=0.0, lo_open=True)
    check_real(dt, "dt", lo=0.0, hi=window, lo_open=True, hi_open=True)
    a0 = _check_attitude0(attitude0)
    tn = np.asarray(guidance.t_nodes, float)
    t = np.arange(tn[0], tn[-1] + 0.5 * dt, dt)
    t = np.unique(np.concatenate([t[t < tn[-1]], tn]))
    if isinstance(guidance, SmoothGuidance):
        rates = np.column_stack(guidance.derivatives(t, 1))
        acc = np.column_stack(guidance.derivatives(t, 2))
        s = 0.0
        for u in (guidance.theta_acc, guidance.psi_acc):
            u = np.asarray(u, float)
            s += float(np.sum(np.diff(tn) / 3 * (u[:-1] ** 2 + u[:-1] * u[1:] + u[1:] ** 2)))
        smooth, max_acc = s * _DEG**2, float(np.max(np.abs(acc)))
        rate0 = np.abs(rates[0] - np.asarray(a0[2:]))
    else:
        h = np.diff(tn)
        seg = np.column_stack([np.diff(guidance.theta) / h, np.diff(guidance.psi) / h])   # rate on each interval
        k = np.clip(np.searchsorted(tn, t, side="right") - 1, 0, len(tn) - 2)
        rates = seg[k]
        jumps = np.diff(seg, axis=0)                                                         # at interior nodes
        hm = 0.5 * (h[:-1] + h[1:])
        smooth = float(np.sum(jumps**2 / hm[:, None])) * _DEG**2
        max_acc = float(np.max(np.abs(jumps) / hm[:, None])) if len(jumps) else 0.0
        rate0 = np.abs(seg[0] - np.asarray(a0[2:]))
    rmag = np.max(np.abs(rates), axis=1)
    at_bound = rmag >= 0.99 * rate_max
    w = np.diff(t)
    share = float(np.sum(w[at_bound[:-1] & at_bound[1:]]) / (t[-1] - t[0]))
    m = int(round(window / dt))
    change = 0.0
    for j in range(2):
        r = rates[:, j]
        for shift in range(1, m + 1):
            if shift < len(r):
                change = max(change, float(np.max(np.abs(r[shift:] - r[:-shift]))))
    th0, ps0 = guidance(tn[0])
    step_att = max(abs(float(th0) - a0[0]), abs(float(ps0) - a0[1]))
    return CommandMetrics(smoothness=smooth, max_rate=float(np.max(rmag)) * _DEG, max_acceleration=max_acc * _DEG,
                          share_at_rate_bound=share, max_rate_change=change * _DEG, window=float(window),
                          step_attitude=step_att * _DEG, step_rate=float(np.max(rate0)) * _DEG,
                          max_abs_yaw=float(np.max(np.abs(guidance(t)[1]))) * _DEG)


# ------------------------------------------------------------------------------------------------
# where the vehicle's energy goes: the velocity budget of a flight
# ------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class DeltaVBudget:
    """The velocity budget of a 3-DOF flight over [t_0, t_f] (all in m/s).

    ``ideal = speed_gain + gravity_loss + drag_loss + steering_loss + wind_term`` where ``ideal`` is the
    integral of T/m (fixed by the predetermined thrust, whatever the trajectory), ``speed_gain`` is
    |v(t_f)| - |v(t_0)| (fixed by the end conditions), ``gravity_loss`` the integral of g v_X / |v|,
    ``drag_loss`` the integral of the axial aerodynamic deceleration projected on the velocity, and
    ``steering_loss`` the integral of (T/m)(1 - cos alpha_T) (thrust not along the flight path).  In calm
    air the residual ``wind_term`` is the normal aerodynamic force's share, small.

    Attributes
    ----------
    ideal, speed_gain, gravity_loss, drag_loss, steering_loss, residual : float
        The terms [m/s]; ``residual = ideal - speed_gain - gravity_loss - drag_loss - steering_loss``.
    surplus : float
        ``ideal - speed_gain - gravity_loss - drag_loss``: what the guidance must spend by steering [m/s].
    """

    ideal: float
    speed_gain: float
    gravity_loss: float
    drag_loss: float
    steering_loss: float
    residual: float
    surplus: float


def delta_v_budget(flight: FlightState3, g: float) -> DeltaVBudget:
    """The velocity budget of a flight (see :class:`DeltaVBudget`), trapezoidal integrals.

    Parameters
    ----------
    flight : FlightState3
        A flight of eq. 3.18 (e.g. ``result.reintegration.flight``) with its thrust, drag, mass and
        total angle of attack.
    g : float
        Gravity [m/s^2].

    Returns
    -------
    DeltaVBudget
        The terms [m/s].
    """
    if not isinstance(flight, FlightState3):
        raise TypeError(f"flight: expected a FlightState3, got {type(flight).__name__}")
    check_real(g, "g", lo=0.0, lo_open=True)
    t = np.asarray(flight.t, float)
    v = np.asarray(flight.v, float)
    speed = np.linalg.norm(v, axis=1)
    m = np.asarray(flight.mass, float)
    aT = np.asarray(flight.thrust, float) / m
    ca = np.cos(np.asarray(flight.alpha_t, float))
    ideal = float(np.trapezoid(aT, t))
    gravity = float(np.trapezoid(g * v[:, 0] / speed, t))
    drag = float(np.trapezoid(np.asarray(flight.drag, float) / m * ca, t))
    steering = float(np.trapezoid(aT * (1.0 - ca), t))
    gain = float(speed[-1] - speed[0])
    surplus = ideal - gain - gravity - drag
    return DeltaVBudget(ideal=ideal, speed_gain=gain, gravity_loss=gravity, drag_loss=drag, steering_loss=steering,
                        residual=surplus - steering, surplus=surplus)
