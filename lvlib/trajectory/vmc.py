"""Virtual motion camouflage (VMC) trajectory optimization in one subspace (dissertation 3.1.2-3.2.3).

The aggressor (the vehicle) moves on the "camouflage" path (eq. 3.6, 3.19-3.21)

    x_a(t) = x_r + v(t) (x_p(t) - x_r),

fixed by the reference point ``x_r`` (constant), the virtual prey ``x_p(t)`` and the path control
parameter (PCP) ``v(t)`` {cite}`xu2010phantom,xu2012sequential`.  ``v`` is a polynomial through its
values at ``n_nodes`` LGL nodes (eq. 3.12-3.14, :mod:`lvlib.trajectory.lgl`): the dissertation's
``v_0 .. v_N`` with LGL order ``N = n_nodes - 1``.  ``n_nodes`` is what every method of
:mod:`lvlib.trajectory` calls the number of nodes (Tables 3.3-3.6); VMC needs ``n_nodes >= 5``.

Subspace (eq. 3.30-3.31).  The reference point starts on the initial-velocity tangent,
``x_r = x_a,0 + k xdot_a,0``; the prey is the cubic (per axis) meeting the 12 boundary conditions,
(:func:`lvlib.trajectory.boundary.hermite_prey`) plus an optional correction ``delta(t)`` that keeps
them (used by the sequential VMC of :mod:`lvlib.trajectory.svmc`), in one of two parametrizations:

* ``'smooth'`` (default): ``delta(t) = sum_k c_k (1 - tau^2)^2 P_k(tau)``, ``k < n_modes``, one set of
  coefficients per axis; each mode vanishes with its slope at both ends;
* ``'nodes'`` (the dissertation's eq. 3.47): the prey values at the interior nodes 2..N-2 (nodes 1 and
  N-1 computed so that the prey's end velocities stay put).

Boundary conditions (Remark 1): ``v_0 = v_N = 1`` and ``x_a = x_p`` at both ends give the positions;
``v_1`` and ``v_(N-1)`` are computed from ``(D v)_0 = (D v)_N = 0`` (then ``xdot_a = xdot_p`` at both
ends, the velocities).  Only ``v_2 .. v_(N-2)`` are optimized, and every boundary condition holds
exactly, whatever they are.

Guidance inversion (eq. 3.22-3.23, :func:`lvlib.models.dynamics.attitude_from_acceleration`):
``theta = asin(-m Z''/f_x)`` (the sine clipped at ``VMCOptions.asin_clip``), ``psi = atan2(Y'', X'' + g)``
from the path acceleration and the predetermined thrust f_x = T - D (sign convention of
:mod:`lvlib.models.dynamics`).  Dynamic consistency (eq. 3.24-3.27, 3.33): the path's speed rate
``Vdot = xdot_a . xddot_a / V`` must match ``Vdot_d = (f_x/m) e . (xdot_a / V) - g Xdot_a / V`` (eq.
3.24 with f_y = f_z = 0, see the errata) within ``vdot_tol``; with ``consistency='norm'`` the exact
condition ``| xddot_a + g e_X | - f_x/m`` is bounded instead.  alpha, beta, Q and Q alpha_T come from
the body axis ``e(theta, psi)`` and the air-relative velocity (the model of :mod:`lvlib.models.dynamics`).

Objective (eq. 3.32, 3.42) in a smooth epigraph form: minimize ``S`` subject to
``(Q alpha_T)_k^2 <= S`` at every node [(kPa rad)^2], with the constraints of eq. 3.43 (plus the
limit of Table 3.1, ``Q alpha_T <= qalpha_max``, and the command-rate bound of the
:class:`~lvlib.trajectory.problem.TrajectoryProblem`, ``|d theta/dt|, |d psi/dt| <= rate_max`` at the
nodes (the derivative of the nodal commands' LGL polynomial, eq. 3.14), and altitude >= 0).
One elastic slack with an exact penalty relaxes all constraints, so that an infeasible subspace
returns its least-infeasible path instead of an arbitrary iterate.  Everything is one CasADi
expression graph: exact derivatives (the constraint Jacobian assembled by the chain rule through the
bilinear path), compiled once per problem (:class:`VMCProblem`), solved by the shared SQP solver
:mod:`lvlib.trajectory.sqp` with the free PCP values preconditioned by the whitened constraint Jacobian.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from typing import Literal

import numpy as np

from lvlib.models.backend import CASADI
from lvlib.models.dynamics import attitude_from_acceleration, body_air_velocity, forces3, qalpha_squared_symbolic
from lvlib.models.frames import body_axis
from lvlib.models.scenario import Scenario
from lvlib.trajectory.boundary import Boundary, check_n_nodes, hermite_prey
from lvlib.trajectory.lgl import lgl, time_nodes
from lvlib.trajectory.problem import TrajectoryProblem, as_problem
from lvlib.trajectory.result import Guidance, TrajectoryResult, package_result
from lvlib.trajectory.scaling import ALTITUDE_SCALE, LOAD_SCALE, VMC_PREY_SCALE, VMC_REFERENCE_POINT_SCALE
from lvlib.trajectory.sqp import NLP, SQPOptions
from lvlib.util.checks import check_bool, check_choice, check_int, check_real

__all__ = ["VMCOptions", "Subspace", "VMCProblem", "VMCSolution", "solve_vmc", "end_elimination",
           "MIN_NODES"]

#: smallest node count: the LGL order N = n_nodes - 1 must leave N - 3 >= 1 free PCP value
MIN_NODES = 5


@dataclass(frozen=True)
class VMCOptions:
    """Options of the VMC subspace problem (eq. 3.42-3.43).

    Attributes
    ----------
    vdot_tol : float
        Bound on |Vdot - Vdot_d| (eq. 3.33) [m/s^2]; the dissertation's value is 1.
    consistency : {'vdot', 'norm'}
        'vdot' (eq. 3.24-3.27, the speed rate) or 'norm' (``|r'' + g e_X| - f_x/m``).
    k_ref : float
        Scale factor k of the reference point on the initial-velocity tangent (eq. 3.30) [s].
    v_bounds : tuple of 2 float
        Bounds on the free PCP values v_2 .. v_(N-2) [-] (keeps SLSQP from diverging).
    theta_max : float
        Bound on |theta| and |psi| (eq. 3.36-3.37), slightly inside pi/2 [rad].
    asin_clip : float
        The sine of eq. 3.22 is clipped to ``[-asin_clip, asin_clip]`` before asin, so that its
        derivative stays finite for SLSQP (:func:`lvlib.models.dynamics.attitude_from_acceleration`).
    prey : {'smooth', 'nodes'}
        Parametrization of the prey correction (module docstring).
    n_modes : int
        Smooth prey-correction modes per axis ('smooth' only; capped at N - 1 = n_nodes - 2), >= 0;
        0: the cubic prey is never corrected (only the reference point moves in the sequential VMC).
    elastic_penalty : float
        Weight of the slack that relaxes every constraint in the subspace NLP, > 0.
    graph : {'mx', 'sx'}
        CasADi graph type ('mx' builds fast).
    expand : bool
        Expand the compiled MX functions to SX for evaluation.
    interp : {'lagrange', 'pchip', 'linear'}
        Interpolation of the nodal commands for re-integration.
    reintegrate : bool
        Fly the guidance through eq. 3.18 after solving.
    sqp : SQPOptions
        The shared SLSQP settings.

    Raises
    ------
    TypeError
        A field of the wrong kind: a number that is not a real (an integer for ``n_modes``), ``v_bounds``
        not a pair, a choice that is not a str, ``expand`` or ``reintegrate`` not a bool, ``sqp`` not an
        SQPOptions.
    ValueError
        Any value outside its range: ``vdot_tol``, ``elastic_penalty`` not finite and > 0; ``k_ref`` or
        ``v_bounds`` not finite, ``lo < 1 < hi`` not met; ``theta_max`` outside (0, pi/2); ``asin_clip``
        outside (0, 1); ``n_modes < 0``; ``consistency``, ``prey``, ``graph`` or ``interp`` not one of
        their choices.
    """

    vdot_tol: float = 1.0
    consistency: Literal["vdot", "norm"] = "vdot"
    k_ref: float = -20.0
    v_bounds: tuple[float, float] = (0.2, 3.0)
    theta_max: float = float(np.deg2rad(89.0))
    asin_clip: float = 0.99999
    prey: Literal["smooth", "nodes"] = "smooth"
    n_modes: int = 5
    elastic_penalty: float = 100.0
    graph: str = "mx"
    expand: bool = True
    interp: str = "lagrange"
    reintegrate: bool = True
    sqp: SQPOptions = field(default_factory=SQPOptions)

    def __post_init__(self):
        check_real(self.vdot_tol, "VMCOptions: vdot_tol", lo=0.0, lo_open=True)
        check_choice(self.consistency, "VMCOptions: consistency", ("vdot", "norm"))
        check_real(self.k_ref, "VMCOptions: k_ref")
        try:
            lo, hi = self.v_bounds
        except (TypeError, ValueError):
            raise TypeError(f"VMCOptions: v_bounds must be a pair (lo, hi), got {self.v_bounds!r}") from None
        check_real(lo, "VMCOptions: v_bounds[0]")
        check_real(hi, "VMCOptions: v_bounds[1]")
        if not (lo < 1.0 < hi):
            raise ValueError(f"VMCOptions: need finite v_bounds with lo < 1 < hi, got {self.v_bounds!r}")
        check_real(self.theta_max, "VMCOptions: theta_max", lo=0.0, hi=np.pi / 2, lo_open=True, hi_open=True)
        check_real(self.asin_clip, "VMCOptions: asin_clip", lo=0.0, hi=1.0, lo_open=True, hi_open=True)
        check_choice(self.prey, "VMCOptions: prey", ("smooth", "nodes"))
        check_int(self.n_modes, "VMCOptions: n_modes", lo=0)
        check_real(self.elastic_penalty, "VMCOptions: elastic_penalty", lo=0.0, lo_open=True)
        check_choice(self.graph, "VMCOptions: graph", ("mx", "sx"))
        check_bool(self.expand, "VMCOptions: expand")
        check_choice(self.interp, "VMCOptions: interp", ("lagrange", "pchip", "linear"))
        check_bool(self.reintegrate, "VMCOptions: reintegrate")
        if not isinstance(self.sqp, SQPOptions):
            raise TypeError(f"VMCOptions: sqp must be an SQPOptions, got {type(self.sqp).__name__}")


@dataclass(frozen=True)
class Subspace:
    """A VMC subspace: the reference point and the prey correction.

    Attributes
    ----------
    x_r : numpy.ndarray, shape (3,)
        Reference point [m] (eq. 3.30).
    c : numpy.ndarray, shape (n_c, 3)
        Prey-correction coefficients [m], one column per axis X, Y, Z; zeros give the cubic prey of
        eq. 3.31.

    Raises
    ------
    ValueError
        ``x_r`` without 3 entries, ``c`` whose size is not a multiple of 3, non-finite values.
    """

    x_r: np.ndarray
    c: np.ndarray

    def __post_init__(self):
        if np.size(self.x_r) != 3:
            raise ValueError(f"Subspace: x_r must have 3 entries, got shape {np.shape(self.x_r)}")
        if np.size(self.c) % 3:
            raise ValueError(f"Subspace: c must have 3 columns (X, Y, Z), got shape {np.shape(self.c)}")
        object.__setattr__(self, "x_r", np.asarray(self.x_r, float).reshape(3))
        object.__setattr__(self, "c", np.asarray(self.c, float).reshape(-1, 3))
        if not (np.all(np.isfinite(self.x_r)) and np.all(np.isfinite(self.c))):
            raise ValueError("Subspace: x_r and c must be finite")

    def vector(self) -> np.ndarray:
        """Scaled parameter vector of the compiled problem.

        Returns
        -------
        numpy.ndarray
            ``[x_r / VMC_REFERENCE_POINT_SCALE, c.ravel() / VMC_PREY_SCALE]`` (10 km and 1 km units).
        """
        return np.concatenate([self.x_r / VMC_REFERENCE_POINT_SCALE, self.c.ravel() / VMC_PREY_SCALE])

    @classmethod
    def from_vector(cls, p) -> Subspace:
        """The subspace of a scaled parameter vector (inverse of :meth:`vector`).

        Parameters
        ----------
        p : array_like, shape (3 + 3 n_c,)
            Scaled parameters.

        Returns
        -------
        Subspace
            In physical units [m].
        """
        p = np.asarray(p, float)
        return cls(p[:3] * VMC_REFERENCE_POINT_SCALE, p[3:].reshape(-1, 3) * VMC_PREY_SCALE)


def end_elimination(D: np.ndarray, y0: float, yN: float) -> tuple[np.ndarray, np.ndarray]:
    """Affine map ``y = P w + q`` from the interior node values to all node values, zero end slopes.

    With ``n`` nodes ``y_0 .. y_(n-1)``: ``y_0 = y0``, ``y_(n-1) = yN`` and ``y_1``, ``y_(n-2)`` solve
    ``(D y)_0 = (D y)_(n-1) = 0`` (zero slope at both ends: Lemmas 1-3 of {cite}`xu2012sequential`,
    Remark 1 of the dissertation); ``w = y_2 .. y_(n-3)`` are free.

    Parameters
    ----------
    D : numpy.ndarray, shape (n, n)
        LGL differentiation matrix (:func:`lvlib.trajectory.lgl.lgl`), n >= 5.
    y0, yN : float
        Values at the first and last node.

    Returns
    -------
    P : numpy.ndarray, shape (n, n - 4)
        Linear part.
    q : numpy.ndarray, shape (n,)
        Constant part.

    Raises
    ------
    ValueError
        If ``D`` has fewer than 5 rows.
    """
    N = D.shape[0] - 1
    if N < 4:
        raise ValueError(f"D: need the differentiation matrix of at least {MIN_NODES} nodes, got {N + 1}")
    nf = N - 3
    free = np.arange(2, N - 1)
    M = np.array([[D[0, 1], D[0, N - 1]], [D[N, 1], D[N, N - 1]]])
    Minv = np.linalg.inv(M)
    P = np.zeros((N + 1, nf))
    q = np.zeros(N + 1)
    q[0], q[N] = y0, yN
    P[free, np.arange(nf)] = 1.0
    # rows 0 and N of D applied to the known part
    rhs_q = -np.array([D[0, 0] * y0 + D[0, N] * yN, D[N, 0] * y0 + D[N, N] * yN])
    rhs_P = -np.vstack([D[0, free], D[N, free]])
    s_q = Minv @ rhs_q
    s_P = Minv @ rhs_P
    q[1], q[N - 1] = s_q
    P[1], P[N - 1] = s_P
    return P, q


def _node_function(sc: Scenario, consistency: str, asin_clip: float):
    """CasADi function of one node: ``(t, r, rdot, rddot) -> (theta, psi, (Q alpha_T)^2, res, sarg, axg, h)``.

    Guidance inversion eq. 3.22-3.23, load in (kPa rad)^2, consistency residual ``res`` [m/s^2]
    (eq. 3.24-3.27 or the exact norm form), ``sarg = -m Z''/f_x`` (= sin theta), ``(X'' + g)/g`` and the
    altitude in km.
    """
    import casadi as ca

    t = ca.SX.sym("t")
    r, vv, a = ca.SX.sym("r", 3), ca.SX.sym("v", 3), ca.SX.sym("a", 3)
    g = sc.mission.g
    # thrust, drag, mass, Q and the air-relative velocity do not depend on the attitude: evaluate the
    # force model once at zero attitude, invert for the attitude, then rotate the air velocity
    f0 = forces3(sc, t, r[0], (vv[0], vv[1], vv[2]), 0.0, 0.0, CASADI)
    fx, m = f0.f_x, f0.mass
    att = attitude_from_acceleration((a[0], a[1], a[2]), fx, m, g, form="asin", clip=asin_clip,
                                     xp=CASADI)                                    # eq. 3.22-3.23
    th, ps = att.theta, att.psi
    qa2 = qalpha_squared_symbolic(f0.q, body_air_velocity(th, ps, f0.v_rel, CASADI)) / LOAD_SCALE**2
    V = ca.sqrt(ca.sumsqr(vv))
    if consistency == "vdot":
        e = ca.vertcat(*body_axis(th, ps, CASADI))
        vdot = ca.dot(vv, a) / V                                                   # eq. 3.27
        vdot_d = fx / m * ca.dot(e, vv) / V - g * vv[0] / V                        # eq. 3.24
        res = vdot - vdot_d
    else:
        res = ca.sqrt(att.axg**2 + a[1] ** 2 + a[2] ** 2) - fx / m
    return ca.Function("vmc_node", [t, r, vv, a], [th, ps, qa2, res, att.s, att.axg / g, r[0] / ALTITUDE_SCALE])


def _smooth_modes(tau, n_modes: int, T: float):
    """Values and time derivatives of ``phi_k = (1 - tau^2)^2 P_k(tau)`` at ``tau`` (k < n_modes)."""
    from numpy.polynomial import Polynomial
    from numpy.polynomial import legendre as L

    bump = Polynomial([1.0, 0.0, -1.0]) ** 2
    B, B1, B2 = (np.zeros((len(tau), n_modes)) for _ in range(3))
    for k in range(n_modes):
        pk = Polynomial(L.leg2poly(np.eye(k + 1)[k])) * bump
        B[:, k] = pk(tau)
        B1[:, k] = pk.deriv(1)(tau) * (2.0 / T)
        B2[:, k] = pk.deriv(2)(tau) * (2.0 / T) ** 2
    return B, B1, B2


@dataclass(frozen=True)
class VMCSolution:
    """Result of one subspace solve (:meth:`VMCProblem.solve`).

    Attributes
    ----------
    u : numpy.ndarray, shape (n_nodes - 4,)
        Free PCP values v_2 .. v_(N-2) [-].
    S : float
        Epigraph value [(kPa rad)^2] (eq. 3.42 squared).
    subspace : Subspace
        The subspace solved in.
    success : bool
        SLSQP converged and every constraint of eq. 3.43 holds (to ``sqp.feas_tol``).
    violation : float
        Largest constraint violation (scaled rows: fractions of each bound).
    status : int
        SLSQP exit mode (:class:`lvlib.trajectory.sqp.SQPResult`).
    message : str
        SLSQP's message.
    iterations, n_fev : int
        SQP iterations and objective evaluations.
    wall_time : float
        Solve time [s].
    """

    u: np.ndarray
    S: float
    subspace: Subspace
    success: bool
    violation: float
    status: int
    message: str
    iterations: int
    n_fev: int
    wall_time: float


class VMCProblem:
    """The VMC subspace problem for one scenario and node count, compiled once (CasADi + SLSQP).

    Parameters
    ----------
    problem : TrajectoryProblem or Scenario
        The problem (a Scenario means ``TrajectoryProblem(sc)``).
    n_nodes : int
        Number of LGL nodes of the path (>= 5); the PCP polynomial has LGL order
        ``order = n_nodes - 1`` (the dissertation's N, eq. 3.12) and ``n_nodes - 4`` free values
        v_2 .. v_(N-2).
    options : VMCOptions
        Problem options.
    boundary : Boundary, optional
        Boundary conditions; default the scenario's (end of the vertical flight to t_f).

    Raises
    ------
    ValueError
        ``n_nodes`` not an integer >= 5, t_f <= t_0, non-finite boundary conditions, or a wind that is
        not finite.

    Attributes
    ----------
    n_nodes, order, nu, n_c : int
        Nodes, LGL order, free PCP values, prey-correction modes.
    t : numpy.ndarray, shape (n_nodes,)
        Node times [s].
    qp_cache : dict
        Constraint-correction QPs built for this problem, by their options (filled by
        :func:`lvlib.trajectory.svmc.svmc_from_problem`; building one costs about 0.1 s).
    """

    def __init__(self, problem: TrajectoryProblem, n_nodes: int = 20, options: VMCOptions = VMCOptions(),
                 boundary: Boundary | None = None):
        import casadi as ca

        problem = as_problem(problem)
        sc = problem.scenario
        n_nodes = check_n_nodes(n_nodes, MIN_NODES)
        if not isinstance(options, VMCOptions):
            raise TypeError(f"options: expected VMCOptions, got {type(options).__name__}")
        if boundary is not None and not isinstance(boundary, Boundary):
            raise TypeError(f"boundary: expected a Boundary or None, got {type(boundary).__name__}")
        N = n_nodes - 1                                  # LGL order of eq. 3.12
        hs = np.linspace(0.0, 80_000.0, 33)
        if not np.all(np.isfinite(sc.wind.velocity(hs))):
            raise ValueError("VMC: the wind profile must be finite")
        bc = Boundary.from_scenario(sc) if boundary is None else boundary
        self.problem, self.sc, self.n_nodes, self.order, self.options, self.bc = problem, sc, n_nodes, N, options, bc
        self.qp_cache: dict = {}
        T = bc.tf - bc.t0
        tau, w, D = lgl(N)
        self.tau, self.weights, self.D = tau, w, D
        self.t = time_nodes(N, bc.t0, bc.tf)
        self.T = T
        D1, D2 = (2.0 / T) * D, (2.0 / T) ** 2 * (D @ D)
        Pv, qv = end_elimination(D, 1.0, 1.0)
        self.Pv, self.qv = Pv, qv
        # prey: cubic + B c  (values, d/dt, d2/dt2 at the nodes)
        xp0, xp1, xp2 = hermite_prey(bc, self.t)
        self.prey0 = (xp0, xp1, xp2)
        if options.prey == "smooth":
            nc = min(options.n_modes, N - 1)
            B, B1, B2 = _smooth_modes(tau, nc, T)
        else:
            nc = N - 3
            Pd, _ = end_elimination(D, 0.0, 0.0)
            B, B1, B2 = Pd, D1 @ Pd, D2 @ Pd
        self.n_c = nc
        self.B = (B, B1, B2)
        nu = N - 3
        self.nu = nu
        n = n_nodes

        SYM = ca.MX if options.graph == "mx" else ca.SX
        u = SYM.sym("u", nu)
        p = SYM.sym("p", 3 + 3 * nc)
        S = SYM.sym("S")
        xr = p[:3] * VMC_REFERENCE_POINT_SCALE
        C = ca.reshape(p[3:], 3, nc).T * VMC_PREY_SCALE if nc else SYM.zeros(0, 3)   # (nc, 3), row-major c
        v = ca.DM(Pv) @ u + ca.DM(qv)
        vd = ca.DM(D1) @ v
        vdd = ca.DM(D2) @ v
        fnode = _node_function(sc, options.consistency, options.asin_clip)
        # path at all nodes (eq. 3.19-3.21), as (n, 3) SX matrices
        XP = ca.DM(xp0) + (ca.DM(B) @ C if nc else 0)
        XPd = ca.DM(xp1) + (ca.DM(B1) @ C if nc else 0)
        XPdd = ca.DM(xp2) + (ca.DM(B2) @ C if nc else 0)
        REL = XP - ca.repmat(xr.T, n, 1)
        vv, vdv, vddv = ca.repmat(v, 1, 3), ca.repmat(vd, 1, 3), ca.repmat(vdd, 1, 3)
        RA = ca.repmat(xr.T, n, 1) + vv * REL                                   # eq. 3.19
        VA = vdv * REL + vv * XPd                                               # eq. 3.20
        AA = vddv * REL + 2 * vdv * XPd + vv * XPdd                             # eq. 3.21
        # node outputs y_k and their Jacobians w.r.t. the node's (r, rdot, rddot), one mapped call
        rva = ca.SX.sym("rva", 9)
        tt = ca.SX.sym("t")
        yk = ca.vertcat(*fnode(tt, rva[0:3], rva[3:6], rva[6:9]))
        fj = ca.Function("vmc_node_jac", [tt, rva], [yk, ca.jacobian(yk, rva)])
        Y, JY = fj.map(n)(ca.DM(self.t).T, ca.horzcat(RA, VA, AA).T)           # 6 x n, 6 x 9n
        NY = 7
        theta, psi, qa2, res, sarg, axg, alt = (Y[i, :].T for i in range(NY))
        # chain rule to the free PCP values: the path is bilinear in v and (x_r, prey), so
        # d(path_k)/du is assembled in closed form (AD through the whole graph is ~3x costlier)
        PvM, D1P, D2P = ca.DM(Pv), ca.DM(D1 @ Pv), ca.DM(D2 @ Pv)
        Jrows = []
        for k in range(n):
            relk, xpdk, xpddk = REL[k, :].T, XPd[k, :].T, XPdd[k, :].T
            dRA = relk @ PvM[k, :]
            dVA = relk @ D1P[k, :] + xpdk @ PvM[k, :]
            dAA = relk @ D2P[k, :] + 2 * xpdk @ D1P[k, :] + xpddk @ PvM[k, :]
            Jrows.append(JY[:, 9 * k:9 * k + 9] @ ca.vertcat(dRA, dVA, dAA))    # 6 x nu
        Jy = ca.vertcat(*[ca.vertcat(*[Jrows[k][i, :] for k in range(n)]) for i in range(NY)])  # 7n x nu
        tol = options.vdot_tol
        D1M = ca.DM(D1)
        b0 = sc.mission.theta0_max
        smax = float(np.sin(options.theta_max))
        # constraints of eq. 3.43, each scaled to O(1), as c(u, p) >= 0; affine in the node outputs
        def make_cons(theta, psi, qa2, res, sarg, axg, alt):
            cons = {
                "vdot_hi": (tol - res) / tol,                              # eq. 3.33
                "vdot_lo": (tol + res) / tol,
                "theta0": ca.vertcat(b0 - theta[0], b0 + theta[0]) / b0,   # eq. 3.34
                "psi0": ca.vertcat(b0 - psi[0], b0 + psi[0]) / b0,         # eq. 3.35
                "theta": ca.vertcat(smax - sarg, smax + sarg),             # eq. 3.36 as |sin theta| <= sin(theta_max)
                "psi": axg - 1e-3,                                         # eq. 3.37: X'' + g > 0
                "altitude": alt[1:],                                       # stay above ground (the model's range)
            }
            if problem.qalpha_limit:                                           # Table 3.1
                cons["qalpha"] = 1.0 - qa2 / (problem.qalpha_max / LOAD_SCALE) ** 2
            if problem.rate_max is not None:                                   # the book's rate bound
                rm = problem.rate_max
                dth, dps = D1M @ theta, D1M @ psi                              # eq. 3.14 at the nodes
                cons["rate"] = ca.vertcat(rm - dth, rm + dth, rm - dps, rm + dps) / rm
            return cons

        cons = make_cons(theta, psi, qa2, res, sarg, axg, alt)
        ysym = ca.SX.sym("y", NY * n)
        gy = ca.vertcat(*make_cons(*(ysym[i * n:(i + 1) * n] for i in range(NY))).values())
        L = np.asarray(ca.evalf(ca.jacobian(gy, ysym)))     # gvec = c0 + L y: its Jacobian is L Jy
        self.cons_names = list(cons)
        self.cons_slices = {}
        i0 = 0
        for name, c in cons.items():
            self.cons_slices[name] = slice(i0, i0 + c.shape[0])
            i0 += c.shape[0]
        gvec = ca.vertcat(*cons.values())
        self.n_cons = int(gvec.shape[0])
        Jg_u = ca.DM(ca.Sparsity.dense(*L.shape), L.ravel(order="F")) @ Jy
        Jq_u = Jy[2 * n:3 * n, :]
        tol_scale = np.ones(self.n_cons)
        tol_scale[self.cons_slices["vdot_hi"]] = tol_scale[self.cons_slices["vdot_lo"]] = tol
        self._g_unit = tol_scale                       # multiply a scaled row by this for physical units
        # elastic form: one slack sigma >= 0 relaxes every row of eq. 3.43, with an exact L-inf
        # penalty; sigma = 0 at the optimum of a feasible subspace, and an infeasible subspace gives
        # its least-infeasible path (the point where the constraint correction linearizes)
        sig = SYM.sym("sigma")
        epi = S - qa2                                   # epigraph of eq. 3.32 in squared form
        # preconditioned variables: SLSQP iterates on w with v_free = u0 + A w, where A whitens the
        # constraint Jacobian at the start point (A = V Sigma^-1 from its SVD, see precondition()):
        # one unit of w changes the scaled constraints by O(1).  Plain v is badly scaled
        # (sensitivities 1e3-1e5 per unit of v, amplified by D^2 near the clustered end nodes) and
        # SLSQP's BFGS then needs 100+ iterations.  The transformation is applied by lvlib.trajectory.sqp in
        # NumPy (NLP.solve(precondition=A)): no recompilation per subspace.
        lo, hi = options.v_bounds
        vbox = ca.vertcat(u - lo, hi - u)
        z = ca.vertcat(u, S, sig)
        m = self.n_cons
        I = ca.DM.eye(nu)
        Jz = ca.vertcat(ca.horzcat(-Jq_u, ca.DM.ones(n, 1), ca.DM.zeros(n, 1)),
                        ca.horzcat(Jg_u, ca.DM.zeros(m, 1), ca.DM.ones(m, 1)),
                        ca.horzcat(I, ca.DM.zeros(nu, 2)),
                        ca.horzcat(-I, ca.DM.zeros(nu, 2)))
        self.nlp = NLP(z, S + options.elastic_penalty * sig, c_ineq=[epi, gvec + sig, vbox], p=p,
                       name=f"vmc{n_nodes}", expand=options.expand, jac_ineq=Jz)
        self._jac_u = ca.Function("vmc_jac_u", [u, p], [Jg_u])
        X = ca.vertcat(u, p)
        self._cons_fun = ca.Function("vmc_cons", [u, p], [gvec, ca.jacobian(gvec, X)])
        self._path_fun = ca.Function("vmc_path", [u, p], [ca.horzcat(RA, VA, AA), theta, psi, qa2, res, v])
        self._qa_fun = ca.Function("vmc_qa", [u, p], [qa2, ca.jacobian(qa2, X)])

    # ------------------------------------------------------------------------------------------
    def initial_subspace(self, k: float | None = None, c=None) -> Subspace:
        """The initial subspace: reference point on the initial-velocity tangent (eq. 3.30), cubic prey.

        Parameters
        ----------
        k : float, optional
            Scale factor of eq. 3.30 [s], ``x_r = x_a,0 + k xdot_a,0``; default ``options.k_ref``.
        c : array_like, shape (n_c, 3), optional
            Prey-correction coefficients [m]; default 0 (the cubic prey of eq. 3.31).

        Returns
        -------
        Subspace
            The subspace.
        """
        k = self.options.k_ref if k is None else float(k)
        cc = np.zeros((self.n_c, 3)) if c is None else np.asarray(c, float).reshape(self.n_c, 3)
        return Subspace(self.bc.r0 + k * self.bc.v0, cc)

    def path(self, u, sub: Subspace) -> dict:
        """Node quantities of the path (eq. 3.19-3.21) and its guidance inversion (eq. 3.22-3.23).

        Parameters
        ----------
        u : array_like, shape (nu,)
            Free PCP values.
        sub : Subspace
            The subspace.

        Returns
        -------
        dict
            ``t`` (n,) [s]; ``r``, ``v``, ``a`` (n, 3) [m, m/s, m/s^2]; ``theta``, ``psi`` (n,) [rad];
            ``qalpha`` (n,) [Pa rad]; ``res`` (n,) consistency residual [m/s^2]; ``pcp`` (n,) [-].
        """
        P, th, ps, qa2, res, pcp = self._path_fun(np.asarray(u, float), sub.vector())
        P = np.asarray(P)
        return dict(t=self.t.copy(), r=P[:, 0:3], v=P[:, 3:6], a=P[:, 6:9], theta=np.asarray(th).ravel(),
                    psi=np.asarray(ps).ravel(), qalpha=np.sqrt(np.maximum(np.asarray(qa2).ravel(), 0)) * LOAD_SCALE,
                    res=np.asarray(res).ravel(), pcp=np.asarray(pcp).ravel())

    def constraints(self, u, sub: Subspace):
        """Scaled constraint vector of eq. 3.43 (``c >= 0`` holds when met) and its Jacobian.

        Parameters
        ----------
        u : array_like, shape (nu,)
            Free PCP values.
        sub : Subspace
            The subspace.

        Returns
        -------
        c : numpy.ndarray, shape (n_cons,)
            Constraint values (groups in ``cons_slices``).
        J : numpy.ndarray, shape (n_cons, nu + 3 + 3 n_c)
            Jacobian w.r.t. ``[u, sub.vector()]``.
        """
        c, J = self._cons_fun(np.asarray(u, float), sub.vector())
        return np.asarray(c).ravel(), np.asarray(J)

    def load(self, u, sub: Subspace):
        """Nodal load ``(Q alpha_T)^2`` and its Jacobian.

        Parameters
        ----------
        u : array_like, shape (nu,)
            Free PCP values.
        sub : Subspace
            The subspace.

        Returns
        -------
        q : numpy.ndarray, shape (n_nodes,)
            ``(Q alpha_T)^2`` [(kPa rad)^2].
        J : numpy.ndarray, shape (n_nodes, nu + 3 + 3 n_c)
            Jacobian w.r.t. ``[u, sub.vector()]``.
        """
        q, J = self._qa_fun(np.asarray(u, float), sub.vector())
        return np.asarray(q).ravel(), np.asarray(J)

    def violation(self, u, sub: Subspace) -> float:
        """Largest violation of eq. 3.43.

        Parameters
        ----------
        u : array_like, shape (nu,)
            Free PCP values.
        sub : Subspace
            The subspace.

        Returns
        -------
        float
            ``max(0, -c)`` over the scaled rows (fractions of each bound).
        """
        c, _ = self.constraints(u, sub)
        return float(max(0.0, np.max(-c)))

    def precondition(self, u, sub: Subspace) -> np.ndarray:
        """Preconditioner of the free PCP values: the whitened constraint Jacobian.

        Parameters
        ----------
        u : array_like, shape (nu,)
            Free PCP values.
        sub : Subspace
            The subspace.

        Returns
        -------
        numpy.ndarray, shape (nu, nu)
            ``A = V Sigma^-1`` from the SVD ``U Sigma V^T`` of the constraint Jacobian w.r.t. ``u``.
        """
        J = np.asarray(self._jac_u(np.asarray(u, float), sub.vector()))
        if self.nu == 0 or not np.all(np.isfinite(J)):
            return np.eye(self.nu)
        _, sv, Vt = np.linalg.svd(J, full_matrices=False)
        sv = np.maximum(sv, 1e-8 * max(sv[0], 1e-300)) if sv.size else sv
        return Vt.T / sv[None, :]

    def solve(self, sub: Subspace | None = None, u0=None) -> VMCSolution:
        """Optimize the free PCP values in one subspace (eq. 3.42-3.43).

        Parameters
        ----------
        sub : Subspace, optional
            The subspace; default :meth:`initial_subspace`.
        u0 : array_like, shape (nu,), optional
            Start values (clipped to ``options.v_bounds``); default 1 (the prey itself).

        Returns
        -------
        VMCSolution
            The solution and SLSQP's status.

        Raises
        ------
        ValueError
            If ``sub`` has the wrong number of prey modes.
        """
        tic = time.perf_counter()
        sub = self.initial_subspace() if sub is None else sub
        if sub.c.shape != (self.n_c, 3):
            raise ValueError(f"VMCProblem.solve: subspace has {sub.c.shape[0]} prey modes, expected {self.n_c}")
        lo, hi = self.options.v_bounds
        u0 = np.ones(self.nu) if u0 is None else np.clip(np.asarray(u0, float), lo, hi)
        qa = self.path(u0, sub)["qalpha"]
        S0 = float(np.max((qa / LOAD_SCALE) ** 2)) if np.all(np.isfinite(qa)) else 1.0
        A = self.precondition(u0, sub)
        lb = np.concatenate([np.full(self.nu, -np.inf), [0.0, 0.0]])
        z0 = np.concatenate([u0, [S0, max(self.violation(u0, sub), 0.0)]])
        r = self.nlp.solve(z0, lb, None, p=sub.vector(), options=self.options.sqp, precondition=A)
        u, S = r.z[:self.nu], float(r.z[self.nu])
        viol = self.violation(u, sub)
        ok = bool(r.status == 0 and viol <= self.options.sqp.feas_tol)
        message = r.message
        if not np.isfinite(viol):  # pragma: no cover - defensive: the model gave NaN at SLSQP's point
            u, S, viol, ok = u0, S0, self.violation(u0, sub), False
            message = f"constraints not finite at SLSQP's final point ({r.message}); u is the start point"
        wall = time.perf_counter() - tic
        return VMCSolution(u=u, S=S, subspace=sub, success=ok, violation=viol, status=r.status,
                           message=message, iterations=r.iterations, n_fev=r.n_fev, wall_time=wall)

    # ------------------------------------------------------------------------------------------
    def violations_by_group(self, u, sub: Subspace) -> dict[str, float]:
        """Largest violation of each constraint group of eq. 3.43, in physical units.

        Parameters
        ----------
        u : array_like, shape (nu,)
            Free PCP values.
        sub : Subspace
            The subspace.

        Returns
        -------
        dict
            Group name ('vdot_hi', 'vdot_lo', 'theta0', 'psi0', 'theta', 'psi', 'altitude', 'qalpha', 'rate')
            -> largest violation (m/s^2 for the consistency rows, fractions of the bound otherwise; 0
            if met).
        """
        c, _ = self.constraints(u, sub)
        return {name: float(max(0.0, np.max(-c[s] * self._g_unit[s]))) for name, s in self.cons_slices.items()}

    def result(self, sol: VMCSolution, method: str = "vmc", wall_time: float | None = None,
               iterations: int | None = None, n_fev: int | None = None, info: dict | None = None,
               success: bool | None = None, message: str | None = None,
               solver_time: float | None = None) -> TrajectoryResult:
        """Package a subspace solution as a :class:`~lvlib.trajectory.result.TrajectoryResult`.

        Parameters
        ----------
        sol : VMCSolution
            The subspace solution.
        method : str
            Method name recorded in the result.
        wall_time : float, optional
            Overrides ``sol.wall_time`` [s] (e.g. a whole correction loop).
        iterations, n_fev : int, optional
            Override the solution's counts.
        info : dict, optional
            Extras merged into ``info``.
        success : bool, optional
            Overrides ``sol.success``.
        message : str, optional
            Overrides ``sol.message``.
        solver_time : float, optional
            The solver time to report [s] (default ``sol.wall_time``, the subspace solve).

        Returns
        -------
        TrajectoryResult
            Nodal flight at the ``n_nodes`` LGL nodes, the guidance (``options.interp``) and its
            re-integration (if ``options.reintegrate`` and the boundary is the scenario's);
            ``info`` holds the subspace, the PCP values, the path acceleration, the consistency
            residuals and the violations by constraint group.
        """
        P = self.path(sol.u, sol.subspace)
        guid = Guidance(P["t"], P["theta"], P["psi"], kind=self.options.interp)
        same_bc = self.bc.same_as(self.sc)
        inf = dict(subspace=sol.subspace, u=sol.u, pcp=P["pcp"], path_accel=P["a"], consistency=P["res"],
                   violations=self.violations_by_group(sol.u, sol.subspace), sqp_status=sol.status,
                   k_ref=self.options.k_ref, n_nodes=self.n_nodes, order=self.order, options=self.options)
        inf.update(info or {})
        res = package_result(
            self.sc, method, self.n_nodes, P["t"], P["r"], P["v"], P["theta"], P["psi"], guid,
            success=sol.success if success is None else success,
            message=sol.message if message is None else message,
            constraint_violation=sol.violation,
            iterations=sol.iterations if iterations is None else iterations,
            n_fev=sol.n_fev if n_fev is None else n_fev,
            wall_time=sol.wall_time if wall_time is None else wall_time,
            reintegrate_flight=self.options.reintegrate and same_bc, info=inf,
            solver_time=sol.wall_time if solver_time is None else solver_time)
        if self.options.reintegrate and not same_bc:
            res = replace(res, reintegration_error="not re-integrated: the boundary is not the scenario's")
        return res


def solve_vmc(problem: TrajectoryProblem, n_nodes: int = 20, options: VMCOptions = VMCOptions(),
              subspace: Subspace | None = None, u0=None) -> TrajectoryResult:
    """One VMC subspace optimization (eq. 3.42-3.43), without subspace correction.

    Parameters
    ----------
    problem : TrajectoryProblem or Scenario
        The problem (a Scenario means ``TrajectoryProblem(sc)``).
    n_nodes : int
        Number of LGL nodes (>= 5; LGL order ``n_nodes - 1``).
    options : VMCOptions
        Problem options.
    subspace : Subspace, optional
        The subspace; default the initial one (eq. 3.30-3.31).
    u0 : array_like, optional
        Start values of the ``n_nodes - 4`` free PCP values (default 1: the prey itself).

    Returns
    -------
    TrajectoryResult
        ``method='vmc'``.  ``success`` is False when the subspace holds no feasible path (the case of
        this problem's initial subspace, shown in the book's Chapter 3); then ``message`` names the
        largest violation and that :func:`lvlib.trajectory.svmc.solve_svmc` corrects the subspace.
    """
    tic = time.perf_counter()
    prob = VMCProblem(problem, n_nodes, options)
    sol = prob.solve(subspace, u0)
    message = None
    if not sol.success and sol.violation > options.sqp.feas_tol:
        groups = prob.violations_by_group(sol.u, sol.subspace)
        worst = max(groups, key=groups.get)
        message = (f"infeasible subspace: no path in it meets eq. 3.43; largest violation {sol.violation:.3g} "
                   f"(scaled), worst group '{worst}' ({groups[worst]:.3g}); solve_svmc corrects the subspace "
                   f"(SLSQP: {sol.message})")
    return prob.result(sol, method="vmc", message=message, wall_time=time.perf_counter() - tic)
