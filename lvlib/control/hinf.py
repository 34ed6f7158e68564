"""2-DOF H-infinity synthesis with model reference (section 4.3.2, Fig. 4.15, eq. 4.28 / 4.31).

Sign convention (eq. 4.25-4.28): the controller is ``u = K_r r + K_y y`` (positive feedback),
so ``S = 1 / (1 - G K_y)`` and the classical margins are those of the loop ``L = -G K_y``.
This is also the convention of ``StateSpace.lft`` and of SB10AD (``u = K y_meas``), so the
2-DOF controller returned by the synthesis is ``K = [K_r, K_y]`` without sign changes.

Generalized plant (Fig. 4.15): exogenous inputs ``w = [r, d]`` (reference, output
disturbance ``y = G u + d``), control ``u``; performance outputs ``z1 = W_p (y - M r)``,
``z2 = W_u u`` and optionally ``z3 = W_T y`` (eq. 4.31); measurements ``[r, y]``.

Numerical regularization (all values in :class:`HinfSettings`, with provenance):

* Weights must be strictly stable (:func:`lvlib.control.weights.check_weight`): a pure integrator is
  replaced by ``1/(s + eps)`` by the caller; SB10AD fails at once otherwise.
* The generalized plant is pre-checked against SB10AD's assumptions (A1)-(A4) -- D12 full
  column rank, D21 full row rank, stabilizability/detectability, no generalized-plant pole or
  invariant zero of (A, B2, C1, D12) / (A, B1, C2, D21) on the imaginary axis -- because some
  violations (D12 = 0, an undamped mode) make SB10AD iterate for minutes without an error.
* SB10AD runs in a forked child process with a wall-clock bound (``timeout_s``).
* gamma_opt is bisected with SB10AD (the routine behind :func:`control.hinfsyn`) in its
  ``job=4`` admissibility mode; the controller used is the suboptimal one at
  ``backoff * gamma_opt``, because the optimal-gamma controller has a pole near 5e8 rad/s
  (measured with :func:`control.hinfsyn` on the Chapter-4 plant).  See :func:`hinfsyn_bounded`.
* BLAS runs single-threaded during synthesis, in the parent and in the forked child
  (:func:`lvlib.util.threads.single_thread_blas`, threadpoolctl): on this 2-core machine shared
  by several processes, multi-threaded OpenBLAS made a 17-state SB10AD solve 30x slower.

The weighted outputs are series-connected by :func:`lvlib.control.lti.append_output_weights`
(shared with the two-loop design), the split ``K = [K_r, K_y]`` is
:func:`lvlib.control.lti.split_2dof` and the closed loop :func:`lvlib.control.lti.closed_loop_2dof`.
"""
from __future__ import annotations

import gc
import multiprocessing as mp
from dataclasses import dataclass

import control
import numpy as np
import slycot

from lvlib.control.checks import check_lti
from lvlib.control.lti import abcd, append_output_weights, siso_freqresp, split_2dof
from lvlib.control.weights import WeightSet, check_weight
from lvlib.util.checks import check_frequencies, check_int
from lvlib.util.jitter import perturb
from lvlib.util.threads import single_thread_blas

__all__ = [
    "HinfSettings",
    "HINF_SETTINGS",
    "HinfResult",
    "TwoDofDesign",
    "generalized_plant",
    "check_hinf_assumptions",
    "hinfsyn_bounded",
    "design_2dof_hinf",
    "reduce_controller",
    "tzw_formula",
    "hinf_norm",
]


@dataclass(frozen=True)
class HinfSettings:
    """Every numerical choice of the synthesis, with its provenance.

    Attributes
    ----------
    backoff
        Controller computed at ``backoff * gamma_opt`` (-).  Provenance: measured on the Chapter-4
        plant -- the gamma_opt controller had a pole near 5e8 rad/s, 1.01 gamma_opt gave ~256 rad/s.
    gtol
        SB10AD relative gamma tolerance (-).  Provenance: SB10AD's documented default
        sqrt(machine eps) ~ 1.5e-8 made no difference in trials; 1e-6 is used.
    timeout_s
        Wall-clock bound of one SB10AD call (s).  Provenance: solves take 0.05-0.4 s here.
    jw_tol
        A pole or invariant zero with ``|Re| <= jw_tol * max(1, |lambda|)`` counts as lying on
        the imaginary axis (-).  Provenance: SB10AD uses sqrt(eps) ~ 1.5e-8 for rank tests;
        the lightly damped bending modes have ``|Re|/|lambda| = zeta >= 0.007``.
    rank_tol
        Relative singular-value tolerance of the rank tests (-), SB10AD's sqrt(eps).
    gamma_start, gamma_min, gamma_max
        Bracketing of gamma_opt: first trial, and the range searched (-).
    gamma_rtol
        Relative width of the final gamma bracket (-); far below the 1 % backoff.

    Raises
    ------
    ValueError
        If a setting is not finite and positive, ``backoff < 1``, ``gamma_rtol >= 1`` or
        ``gamma_min >= gamma_max``.
    """

    backoff: float = 1.01      # measured: the gamma_opt controller has a pole ~5e8 rad/s
    gtol: float = 1e-6         # SB10AD gamma tolerance; default sqrt(eps) gave the same gamma
    timeout_s: float = 20.0    # measured: solves take 0.05-0.4 s
    jw_tol: float = 1e-9       # imaginary-axis test, well below zeta_i ~ 0.007-0.013
    rank_tol: float = 1.5e-8   # sqrt(machine eps), as SB10AD
    gamma_start: float = 1.0   # first trial of the bracketing (a normalized design has gamma ~ 1)
    gamma_min: float = 1e-6    # below this gamma_opt is taken as 0
    gamma_max: float = 1e8     # above this the design is reported infeasible
    gamma_rtol: float = 1e-3   # bisection tolerance, 10x below the 1 % backoff

    def __post_init__(self) -> None:
        for name in ("backoff", "gtol", "timeout_s", "jw_tol", "rank_tol", "gamma_start", "gamma_min",
                     "gamma_max", "gamma_rtol"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and np.isfinite(v) and v > 0):
                raise ValueError(f"{name} must be finite and > 0, got {v!r}")
        if self.backoff < 1.0:
            raise ValueError(f"backoff must be >= 1 (the controller is computed above gamma_opt), "
                             f"got {self.backoff!r}")
        if self.gamma_rtol >= 1.0:
            raise ValueError(f"gamma_rtol must be < 1 (a relative bracket width), got {self.gamma_rtol!r}")
        if not self.gamma_min < self.gamma_max:
            raise ValueError(f"gamma_min must be < gamma_max, got {self.gamma_min!r}, {self.gamma_max!r}")


HINF_SETTINGS = HinfSettings()


@dataclass(frozen=True)
class HinfResult:
    """Output of one bounded SB10AD synthesis.

    Attributes
    ----------
    K
        Controller ``u = K y_meas`` (positive-feedback LFT convention).
    closed_loop
        ``F_l(P, K)`` from w to z.
    gamma_opt
        Estimated optimal gamma from SB10AD (bisection + scan) (-).
    gamma_solve
        Level at which K was computed, ``backoff * gamma_opt`` (-).
    gamma_achieved
        H-infinity norm of ``closed_loop`` recomputed by :func:`hinf_norm` (-).
    rcond
        SB10AD reciprocal condition estimates at the solve level.
    max_pole
        Largest modulus of a controller pole (rad/s).
    sb10ad_calls
        Number of SB10AD calls of the gamma iteration (-).
    """

    K: control.StateSpace
    closed_loop: control.StateSpace
    gamma_opt: float
    gamma_solve: float
    gamma_achieved: float
    rcond: tuple[float, ...]
    max_pole: float
    sb10ad_calls: int


@dataclass(frozen=True)
class TwoDofDesign:
    """A 2-DOF controller ``u = K_r r + K_y y`` for a SISO plant.

    Attributes
    ----------
    K
        The 1x2 controller, inputs ``[r, y]`` (shared states).
    K_r, K_y
        Its columns (same realization as K, not minimized).
    order
        Number of states of K.
    synthesis
        The :class:`HinfResult`, or ``None`` for controllers not obtained by synthesis.
    weights
        The :class:`~lvlib.control.weights.WeightSet`, or ``None``.
    name
        Label.
    """

    K: control.StateSpace
    K_r: control.StateSpace
    K_y: control.StateSpace
    order: int
    synthesis: HinfResult | None = None
    weights: WeightSet | None = None
    name: str = ""


def generalized_plant(G: control.LTI, weights: WeightSet) -> control.StateSpace:
    """Generalized plant P of Fig. 4.15 (eq. 4.28), or of Fig. 4.16 (eq. 4.31) if ``W_T`` is set.

    The weighted outputs are series-connected by :func:`lvlib.control.lti.append_output_weights`.

    Parameters
    ----------
    G : control.LTI
        SISO plant from the control u (TVC command, rad) to the measured output y (rad).
    weights : WeightSet
        ``W_p``, ``W_u``, ``M`` and optionally ``W_T``.

    Returns
    -------
    control.StateSpace
        Inputs ``[r, d, u]``, outputs ``[z1, z2, (z3,) r, y]``; states
        ``[x_G, x_M, x_Wp, x_Wu, (x_WT)]``.  With ``K = [K_r, K_y]`` and ``u = K [r; y]``,
        ``P.lft(K)`` is T_zw of eq. 4.28 / 4.31.

    Raises
    ------
    TypeError
        If ``weights`` is not a :class:`~lvlib.control.weights.WeightSet` or ``G`` not an LTI system.
    ValueError
        If G is not SISO or a weight is unusable (:func:`~lvlib.control.weights.check_weight`).
    """
    if not isinstance(weights, WeightSet):
        raise TypeError(f"weights must be a WeightSet, got {type(weights).__name__}")
    check_lti(G, "G", siso=True)
    check_weight(weights.W_p, "W_p")
    check_weight(weights.W_u, "W_u", biproper=True)
    check_weight(weights.M, "M")
    if weights.W_T is not None:
        check_weight(weights.W_T, "W_T")
    Ag, Bg, Cg, Dg = abcd(G)
    Am, Bm, Cm, Dm = abcd(weights.M)
    ng, nm = Ag.shape[0], Am.shape[0]
    n0 = ng + nm
    ig, im = slice(0, ng), slice(ng, n0)
    # base system: plant y = Cg xg + Dg u + d and model reference m = Cm xm + Dm r; inputs [r, d, u]
    A0 = np.zeros((n0, n0))
    B0 = np.zeros((n0, 3))
    A0[ig, ig] = Ag
    B0[ig, 2:3] = Bg
    A0[im, im] = Am
    B0[im, 0:1] = Bm
    Cy = np.zeros((1, n0))
    Cy[:, ig] = Cg
    Dy = np.array([[0.0, 1.0, Dg[0, 0]]])
    # tracking error e = y - M r
    Ce = Cy.copy()
    Ce[:, im] -= Cm
    De = Dy + np.array([[-Dm[0, 0], 0.0, 0.0]])
    signals = [(Ce, De), (np.zeros((1, n0)), np.array([[0.0, 0.0, 1.0]]))]   # z1 = W_p e, z2 = W_u u
    ws = [weights.W_p, weights.W_u]
    if weights.W_T is not None:                                              # z3 = W_T y (eq. 4.31)
        signals.append((Cy, Dy))
        ws.append(weights.W_T)
    A, B, Cz, Dz = append_output_weights(A0, B0, signals, ws)
    n, nz = A.shape[0], len(ws)
    # measurements [r, y]
    Cm_rows = np.zeros((2, n))
    Cm_rows[1:2, :n0] = Cy
    Dm_rows = np.vstack([np.array([[1.0, 0.0, 0.0]]), Dy])
    C = np.vstack([Cz, Cm_rows])
    D = np.vstack([Dz, Dm_rows])
    outputs = ["z1", "z2"] + (["z3"] if nz == 3 else []) + ["r_m", "y_m"]
    return control.ss(A, B, C, D, inputs=["r", "d", "u"], outputs=outputs, name="P")


def _on_axis(values: np.ndarray, tol: float) -> np.ndarray:
    values = np.atleast_1d(values)
    return values[np.abs(values.real) <= tol * np.maximum(1.0, np.abs(values))]


def check_hinf_assumptions(P: control.StateSpace, nmeas: int, ncon: int,
                           settings: HinfSettings = HINF_SETTINGS) -> None:
    """Check SB10AD's assumptions (A1)-(A4) and raise a ValueError that says which one fails.

    Parameters
    ----------
    P : control.StateSpace
        Generalized plant, inputs ``[w, u]`` (u last ``ncon``), outputs ``[z, y]``
        (measurements last ``nmeas``).
    nmeas, ncon : int
        Numbers of measurements and controls.
    settings : HinfSettings
        Tolerances (``jw_tol``, ``rank_tol``).

    Raises
    ------
    TypeError
        If ``P`` is not an LTI system or ``settings`` not a :class:`HinfSettings`.
    ValueError
        A bad partition ``nmeas``/``ncon``,
        D12 not of full column rank (e.g. a strictly proper W_u), D21 not of full row rank,
        a pole of P on the imaginary axis (pure integrator, undamped mode), (A, B2) not
        stabilizable or (C2, A) not detectable, or an imaginary-axis invariant zero of
        (A, B2, C1, D12) or (A, B1, C2, D21).
    """
    check_lti(P, "P")
    if not isinstance(settings, HinfSettings):
        raise TypeError(f"settings must be a HinfSettings, got {type(settings).__name__}")
    A, B, C, D = abcd(P)
    n, m, p = A.shape[0], B.shape[1], C.shape[0]
    if not (0 < ncon < m and 0 < nmeas < p):
        raise ValueError(f"bad partition: {p}x{m} plant with nmeas={nmeas}, ncon={ncon}")
    mw, pz = m - ncon, p - nmeas
    B1, B2 = B[:, :mw], B[:, mw:]
    C1, C2 = C[:pz, :], C[pz:, :]
    D12, D21 = D[:pz, mw:], D[pz:, :mw]
    if not np.all(np.isfinite(A)) or not np.all(np.isfinite(B)) or not np.all(np.isfinite(C)) \
            or not np.all(np.isfinite(D)):
        raise ValueError("generalized plant has non-finite entries")
    tol = settings.rank_tol
    s12 = np.linalg.svd(D12, compute_uv=False)
    if D12.shape[0] < ncon or s12.min() <= tol * max(1.0, np.abs(D).max()):
        raise ValueError("(A2) D12 is not of full column rank (is W_u strictly proper?): "
                         "SB10AD would fail or hang")
    s21 = np.linalg.svd(D21, compute_uv=False)
    if D21.shape[1] < nmeas or s21.min() <= tol * max(1.0, np.abs(D).max()):
        raise ValueError("(A2) D21 is not of full row rank: SB10AD would fail")
    lam = np.linalg.eigvals(A) if n else np.array([])
    axis = _on_axis(lam, settings.jw_tol)
    if axis.size:
        raise ValueError(f"generalized plant has a pole on the imaginary axis at {axis[0]:.4g} "
                         "(pure integrator or undamped mode): shift it by a small epsilon")
    for lv in lam[lam.real >= 0]:
        nrm = max(1.0, np.abs(A).max())
        if np.linalg.svd(np.hstack([A - lv * np.eye(n), B2]), compute_uv=False)[-1] \
                <= tol * nrm:
            raise ValueError(f"(A1) (A, B2) is not stabilizable (mode {lv:.4g})")
        if np.linalg.svd(np.vstack([A - lv * np.eye(n), C2]), compute_uv=False)[-1] \
                <= tol * nrm:
            raise ValueError(f"(A1) (C2, A) is not detectable (mode {lv:.4g})")
    if n:
        z12 = control.ss(A, B2, C1, D12).zeros()
        z21 = control.ss(A, B1, C2, D21).zeros()
        for name, z in (("(A3) (A, B2, C1, D12)", z12), ("(A4) (A, B1, C2, D21)", z21)):
            za = _on_axis(np.asarray(z[np.isfinite(z)]), settings.jw_tol)
            if za.size:
                raise ValueError(f"{name} has an invariant zero on the imaginary axis at "
                                 f"{za[0]:.4g}")


def _sb10ad(P_abcd, ncon: int, nmeas: int, gamma: float, gtol: float):
    """One SB10AD ``job=4`` call (suboptimal controller at ``gamma``); None if inadmissible."""
    A, B, C, D = P_abcd
    try:
        return slycot.sb10ad(A.shape[0], B.shape[1], C.shape[0], ncon, nmeas, gamma,
                             A, B, C, D, job=4, gtol=gtol)
    except slycot.exceptions.SlycotArithmeticError as exc:
        if getattr(exc, "info", None) in (6, 7, 8, 12):   # gamma too small / not admissible
            return None
        raise


def _gamma_iteration(P_abcd, ncon: int, nmeas: int, settings: HinfSettings):
    """Bracket and bisect gamma_opt with SB10AD job=4, then solve at ``backoff * gamma_opt``.

    Returns ``(gamma_opt, n_calls, sb10ad output at the solve level)``.
    """
    calls = 0
    g = settings.gamma_start
    out = _sb10ad(P_abcd, ncon, nmeas, g, settings.gtol); calls += 1
    if out is None:                           # increase until admissible
        lo = g
        while out is None:
            g *= 4.0
            if g > settings.gamma_max:
                raise RuntimeError(f"no admissible controller for gamma <= {settings.gamma_max:g}")
            out = _sb10ad(P_abcd, ncon, nmeas, g, settings.gtol); calls += 1
            if out is None:
                lo = g
        hi = g
    else:                                     # decrease until inadmissible
        hi = g
        while True:
            g /= 4.0
            if g < settings.gamma_min:
                lo = 0.0
                break
            t = _sb10ad(P_abcd, ncon, nmeas, g, settings.gtol); calls += 1
            if t is None:
                lo = g
                break
            hi = g
    while hi - lo > settings.gamma_rtol * hi:
        mid = 0.5 * (lo + hi) if lo == 0.0 else np.sqrt(lo * hi)
        t = _sb10ad(P_abcd, ncon, nmeas, mid, settings.gtol); calls += 1
        if t is None:
            lo = mid
        else:
            hi = mid
    gamma_solve = settings.backoff * hi
    out = _sb10ad(P_abcd, ncon, nmeas, gamma_solve, settings.gtol); calls += 1
    if out is None:
        raise RuntimeError(f"SB10AD rejected gamma = {gamma_solve:.6g} above the bisected "
                           f"gamma_opt = {hi:.6g}")
    return hi, calls, out


def _child(conn, fn, args):
    gc.disable()          # a collection would touch every inherited object (copy-on-write)
    try:
        with single_thread_blas():            # single-threaded BLAS in the child as well
            result = fn(*args)
        conn.send(("ok", result))
    except Exception as exc:  # noqa: BLE001 - reported to the parent
        conn.send(("err", f"{type(exc).__name__}: {exc}"))
    finally:
        conn.close()


def _run_bounded(fn, args, timeout_s: float, what: str):
    """Run ``fn(*args)`` in a forked child process; return its value or raise after timeout."""
    ctx = mp.get_context("fork")
    recv, send = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(send, fn, args), daemon=True)
    proc.start()
    send.close()
    try:
        if not recv.poll(timeout_s):
            raise TimeoutError(f"{what} did not finish within {timeout_s:.1f} s")
        status, payload = recv.recv()
    except EOFError as exc:
        raise RuntimeError(f"{what} crashed (exit code {proc.exitcode})") from exc
    finally:
        if proc.is_alive():
            proc.terminate()
        proc.join(1.0)
        recv.close()
    if status != "ok":
        raise RuntimeError(f"{what} failed: {payload}")
    return payload


def hinf_norm(sys: control.StateSpace) -> float:
    """H-infinity norm (-) of a stable system (SLICOT AB13DD via :func:`control.norm`).

    Parameters
    ----------
    sys : control.StateSpace
        Stable system.

    Returns
    -------
    float
        ``sup_w sigma_max(sys(j w))``.

    Raises
    ------
    TypeError
        If ``sys`` is not a python-control LTI system.
    ValueError
        If ``sys`` has a pole with a non-negative real part.
    """
    check_lti(sys, "sys")
    poles = control.ss(sys).poles()
    if poles.size and np.max(poles.real) >= 0:
        raise ValueError(f"sys must be stable (its H-infinity norm is otherwise not defined), pole "
                         f"{poles[np.argmax(poles.real)]:.4g}")
    return float(control.norm(sys, p="inf"))


def hinfsyn_bounded(P: control.StateSpace, nmeas: int, ncon: int,
                    settings: HinfSettings = HINF_SETTINGS) -> HinfResult:
    """H-infinity synthesis with SB10AD (the SLICOT routine behind :func:`control.hinfsyn`).

    :func:`control.hinfsyn` starts SB10AD's own gamma iteration at gamma = 1e100 (0.7 s here)
    and returns the controller at the optimal gamma, which has a pole near 5e8 rad/s.  Instead,
    gamma_opt is bracketed (factors of 4 from ``gamma_start``) and bisected to the relative
    tolerance ``gamma_rtol`` with SB10AD ``job=4`` (admissibility test, ~3 ms per call), and the
    controller is computed at ``backoff * gamma_opt``.  The gamma_opt found agrees with
    :func:`control.hinfsyn`'s to ``gamma_rtol`` (tested).  Everything runs in one forked child
    process bounded by ``timeout_s``, with single-threaded BLAS.

    Parameters
    ----------
    P : control.StateSpace
        Generalized plant (inputs ``[w, u]``, outputs ``[z, y_meas]``).
    nmeas, ncon : int
        Numbers of measurements and controls.
    settings : HinfSettings
        Numerical settings.

    Returns
    -------
    HinfResult
        Controller at ``backoff * gamma_opt``, its closed loop and the gamma values.

    Raises
    ------
    TypeError
        If ``P`` is not an LTI system or ``settings`` not a :class:`HinfSettings`.
    ValueError
        An SB10AD assumption fails (:func:`check_hinf_assumptions`).
    TimeoutError
        SB10AD ran longer than ``settings.timeout_s``.
    RuntimeError
        SB10AD reported an error, no admissible gamma up to ``gamma_max``, or the closed loop
        is not stable.
    """
    with single_thread_blas():
        check_hinf_assumptions(P, nmeas, ncon, settings)
        # perturb: the identity unless a harness asks for perturbed data (structural zeros kept)
        P_abcd = tuple(perturb(M, "sb10ad", zeros=False) for M in abcd(P))
        gamma_opt, calls, out = _run_bounded(_gamma_iteration, (P_abcd, ncon, nmeas, settings),
                                             settings.timeout_s, "SB10AD gamma iteration")
        Ak, Bk, Ck, Dk = out[1:5]
        K = control.ss(Ak, Bk, Ck, Dk)
        CL = P.lft(K, nu=ncon, ny=nmeas)
        cl_poles = CL.poles()
        if cl_poles.size and np.max(cl_poles.real) >= 0:
            raise RuntimeError("closed loop unstable (pole "
                               f"{cl_poles[np.argmax(cl_poles.real)]:.4g})")
        kp = K.poles()
        return HinfResult(K=K, closed_loop=CL, gamma_opt=float(gamma_opt),
                          gamma_solve=float(settings.backoff * gamma_opt),
                          gamma_achieved=hinf_norm(CL),
                          rcond=tuple(float(x) for x in np.ravel(out[9])),
                          max_pole=float(np.max(np.abs(kp))) if kp.size else 0.0,
                          sb10ad_calls=int(calls))


def reduce_controller(K: control.StateSpace, order: int) -> control.StateSpace:
    """Balanced truncation (unstable part kept, SLICOT AB09MD via :func:`control.balred`).

    Parameters
    ----------
    K : control.StateSpace
        Controller.
    order : int
        Number of states kept (>= number of unstable poles of K).

    Returns
    -------
    control.StateSpace
        The reduced controller (``K`` itself if ``order == K.nstates``).

    Raises
    ------
    TypeError
        If ``K`` is not a ``StateSpace`` or ``order`` not an integer.
    ValueError
        If ``order`` is not in ``1..K.nstates``.
    """
    check_lti(K, "K", statespace=True)
    order = check_int(order, "order", lo=1, hi=K.nstates)
    if order == K.nstates:
        return K
    return control.balred(K, order, method="truncate")


def design_2dof_hinf(G: control.LTI, weights: WeightSet, settings: HinfSettings = HINF_SETTINGS,
                     order: int | None = None, name: str = "") -> TwoDofDesign:
    """2-DOF H-infinity controller of section 4.3.2 (Fig. 4.15, eq. 4.28) for a plant and weights.

    Parameters
    ----------
    G : control.LTI
        SISO nominal plant (input TVC command [rad], output measured pitch [rad]), e.g. eq. 4.7.
    weights : WeightSet
        Weight set (eq. 4.29-4.33), optionally with ``W_T`` (eq. 4.31).
    settings : HinfSettings
        Numerical settings.
    order : int, optional
        If given, the controller is reduced to this order by balanced truncation.
    name : str
        Label of the design (default: the weight set's name).

    Returns
    -------
    TwoDofDesign
        ``u = K_r r + K_y y``; ``synthesis.gamma_achieved`` is for the full-order controller.

    Raises
    ------
    TypeError
        If ``weights`` is not a :class:`~lvlib.control.weights.WeightSet`, ``G`` not an LTI system
        or ``settings`` not a :class:`HinfSettings`.
    ValueError
        Non-SISO plant, unusable weight, ``order < 1`` or larger than the controller, or a violated
        SB10AD assumption.
    TimeoutError
        SB10AD ran longer than ``settings.timeout_s``.
    RuntimeError
        SB10AD failed or no admissible gamma up to ``settings.gamma_max``.
    """
    if order is not None:
        check_int(order, "order", lo=1)
    P = generalized_plant(G, weights)
    res = hinfsyn_bounded(P, nmeas=2, ncon=1, settings=settings)
    K = res.K if order is None else reduce_controller(res.K, order)
    K_r, K_y = split_2dof(K)
    return TwoDofDesign(K=K, K_r=K_r, K_y=K_y, order=K.nstates, synthesis=res,
                        weights=weights, name=name or weights.name)


def tzw_formula(G: control.LTI, K_r: control.LTI, K_y: control.LTI, weights: WeightSet,
                omega: np.ndarray) -> np.ndarray:
    """Frequency response of T_zw by the closed-form expressions of eq. 4.28 / 4.31.

    Parameters
    ----------
    G, K_r, K_y : control.LTI
        Plant and controller parts (SISO).
    weights : WeightSet
        Weight set.
    omega : numpy.ndarray
        Frequencies (rad/s).

    Returns
    -------
    numpy.ndarray
        Complex array of shape ``(nz, 2, len(omega))``.

    Raises
    ------
    TypeError
        If ``weights`` is not a :class:`~lvlib.control.weights.WeightSet`.
    ValueError
        If a frequency is not finite and >= 0, or a system is not SISO.
    """
    if not isinstance(weights, WeightSet):
        raise TypeError(f"weights must be a WeightSet, got {type(weights).__name__}")
    w = check_frequencies(omega)
    g, kr, ky = (siso_freqresp(sys, w) for sys in (G, K_r, K_y))
    wp, wu, m = (siso_freqresp(sys, w) for sys in (weights.W_p, weights.W_u, weights.M))
    S = 1.0 / (1.0 - g * ky)
    rows = [[wp * (S * g * kr - m), wp * S], [wu * S * kr, wu * ky * S]]
    if weights.W_T is not None:
        wt = siso_freqresp(weights.W_T, w)
        rows.append([wt * S * g * kr, wt * S])
    return np.array(rows)
