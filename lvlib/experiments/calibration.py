"""Calibrations that produced the assumed controller weights of Chapter 4 (book code).

The dissertation gives neither the LQG/LQI/Kalman weights (section 4.2) nor the weights of the
two-loop design's outer controller (section 4.3.5).  This reproduction fixes them so that the
nominal margins equal the dissertation's quoted ones: :func:`calibrate` for the set-point LQG
and the LQI (targets: section 4.2 text, :data:`lvlib.experiments.dissertation.TEXT_MARGINS_4_2`)
and :func:`calibrate_outer_weights` for the two-loop design (target: Table 4.2's two-loop row,
:data:`TWO_LOOP_TARGET`).  The values found are stored, with their provenance, in
:mod:`lvlib.control.params` (``LQG_WEIGHTS``, ``LQI_PI1_WEIGHTS``, ``LQI_PI2_WEIGHTS``,
``TWO_LOOP_WEIGHTS``); they are calibration, not data.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import control
import numpy as np
from scipy.optimize import minimize

from lvlib.control import params as cp
from lvlib.control.checks import check_lti
from lvlib.control.lqg import design_lqg, design_lqi
from lvlib.control.margins import loop_gain, loop_margins
from lvlib.control.plant import PlantParams, pitch_plant
from lvlib.control.twoloop import design_two_loop
from lvlib.experiments.dissertation import TABLE_4_2
from lvlib.util.checks import check_real
from lvlib.util.jitter import perturb

__all__ = ["TWO_LOOP_TARGET", "Calibration", "calibrate", "calibrate_outer_weights"]

#: Calibration target of the two-loop design: Table 4.2, two-loop, nominal (GRM dB, PM deg).
TWO_LOOP_TARGET: tuple[float, float] = next((grm, pm) for method, case, grm, _, pm in TABLE_4_2
                                            if method == "Two-loop" and case == "nominal")

_KINDS = ("lqg", "pi1", "pi2")


@dataclass(frozen=True)
class Calibration:
    """Result of :func:`calibrate`: the weights found and the margins they give.

    Attributes
    ----------
    weights : LQGWeights or LQIWeights
        The calibrated weights.
    grm_db, pm_deg : float
        Their nominal GRM [dB] and PM [deg].
    success : bool
        Residual below ``1e-4`` (the targets are met to about 0.01 dB / 0.04 deg).
    """

    weights: cp.LQGWeights | cp.LQIWeights
    grm_db: float
    pm_deg: float
    success: bool


def calibrate(kind: str, target_grm_db: float, target_pm_deg: float,
              x0: tuple[float, float] = (1.0, 0.0), params: PlantParams = PlantParams(),
              fixed: dict | None = None) -> Calibration:
    """Find two weights that give the target nominal GRM and PM (a calibration).

    Nelder-Mead on two log10 weights minimizing ``(GRM - GRM*)^2 + ((PM - PM*)/4)^2``
    (dB, deg), margins by :func:`lvlib.control.margins.loop_margins`.

    Parameters
    ----------
    kind : {"lqg", "pi1", "pi2"}
        ``"lqg"`` (free: ``log10 q_theta``, ``log10 w_proc``), ``"pi1"`` (free:
        ``log10 p1``, ``log10 w_proc``) or ``"pi2"`` (free: ``log10 p1``, ``log10 p2``).
    target_grm_db : float
        Dissertation's quoted nominal gain reduction margin [dB].
    target_pm_deg : float
        Dissertation's quoted nominal phase margin [deg].
    x0 : tuple of float
        Starting point of the two free log10 weights.
    params : PlantParams
        Design plant.
    fixed : dict, optional
        Other weight fields.

    Returns
    -------
    Calibration
        Weights and the margins they give.

    Raises
    ------
    TypeError
        If ``params`` is not a ``PlantParams`` or a target is not a real number.
    ValueError
        Unknown ``kind``, a target out of range (GRM < 0 dB, 0 < PM < 180 deg), ``x0`` not two
        finite numbers, or ``fixed`` naming a field the weights do not have.
    """
    if kind not in _KINDS:
        raise ValueError(f"kind must be one of {_KINDS}, got {kind!r}")
    check_real(target_grm_db, "target_grm_db", hi=0.0, hi_open=True)
    check_real(target_pm_deg, "target_pm_deg", lo=0.0, hi=180.0, lo_open=True, hi_open=True)
    if np.shape(x0) != (2,) or not np.all(np.isfinite(np.asarray(x0, dtype=float))):
        raise ValueError(f"x0 must be two finite log10 weights, got {x0!r}")
    G = pitch_plant(params)
    fixed = dict(fixed or {})
    kind_fields = cp.LQGWeights.__dataclass_fields__ if kind == "lqg" else cp.LQIWeights.__dataclass_fields__
    unknown = sorted(set(fixed) - set(kind_fields))
    if unknown:
        raise ValueError(f"fixed names fields that {'LQGWeights' if kind == 'lqg' else 'LQIWeights'} "
                         f"does not have: {unknown}")

    def build(x: np.ndarray):
        a, b = 10.0 ** np.asarray(x)
        if kind == "lqg":
            w = cp.LQGWeights(**{"q_theta": a, "w_proc": b, "q_rate": 0.0, "w_rigid": 0.0,
                                 **fixed})
            return w, design_lqg(params, w)
        if kind == "pi1":
            w = cp.LQIWeights(**{"p1": a, "p2": 0.0, "w_proc": b, "w_rigid": 0.0, **fixed})
            return w, design_lqi(params, w)
        w = cp.LQIWeights(**{"p1": a, "p2": b, "w_proc": 1.0, "w_rigid": 0.0, **fixed})
        return w, design_lqi(params, w)

    def cost(x: np.ndarray) -> float:
        try:
            _, d = build(x)
            m = loop_margins(loop_gain(G, d.controller))
        except ValueError:
            return 1e6
        if not m.stable or not np.isfinite(m.grm_db) or not np.isfinite(m.pm_deg):
            return 1e6
        return (m.grm_db - target_grm_db) ** 2 + ((m.pm_deg - target_pm_deg) / 4.0) ** 2

    res = minimize(cost, perturb(np.asarray(x0, float), "calibration"), method="Nelder-Mead",
                   options={"xatol": 1e-4, "fatol": 1e-8, "maxiter": 400})
    w, d = build(res.x)
    m = loop_margins(loop_gain(G, d.controller))
    return Calibration(w, m.grm_db, m.pm_deg, bool(res.fun < 1e-4))


def calibrate_outer_weights(G: control.LTI, K_lqg: control.LTI,
                            target: tuple[float, float] = TWO_LOOP_TARGET,
                            start: cp.OuterWeights = cp.OuterWeights(omega_b=0.5, omega_u=10.0),
                            maxfev: int = 80) -> tuple[cp.OuterWeights, float]:
    """Fit ``omega_b`` and ``omega_u`` of the two-loop outer weights to nominal (GRM, PM) targets.

    Nelder-Mead on ``(log omega_b, log omega_u)`` minimizing
    ``(GRM - GRM*)^2 + ((PM - PM*)/4)^2`` (dB, deg), margins by
    :func:`lvlib.control.margins.loop_margins`.  About 70 syntheses (~20 s); the result is stored in
    :data:`lvlib.control.params.TWO_LOOP_WEIGHTS`.

    Parameters
    ----------
    G : control.LTI
        SISO plant.
    K_lqg : control.LTI
        Inner controller in negative-feedback form.
    target : tuple of float
        ``(GRM [dB], PM [deg])``; default Table 4.2's two-loop row.
    start : lvlib.control.params.OuterWeights
        Starting weights (the other fields are kept).
    maxfev : int
        Maximum number of syntheses.

    Returns
    -------
    tuple
        ``(weights, residual)``.

    Raises
    ------
    TypeError
        If ``start`` is not an :class:`~lvlib.control.params.OuterWeights`, or ``G``, ``K_lqg`` not
        LTI systems.
    ValueError
        If ``maxfev`` is not a positive integer, ``G`` or ``K_lqg`` not SISO, or ``target`` not a
        pair (GRM < 0 dB, 0 < PM < 180 deg).
    """

    if not isinstance(start, cp.OuterWeights):
        raise TypeError(f"start must be an OuterWeights, got {type(start).__name__}")
    if int(maxfev) != maxfev or maxfev < 1:
        raise ValueError(f"maxfev must be a positive integer, got {maxfev!r}")
    check_lti(G, "G", siso=True)
    check_lti(K_lqg, "K_lqg", siso=True)
    if np.shape(target) != (2,):
        raise ValueError(f"target must be (GRM [dB], PM [deg]), got {target!r}")
    check_real(target[0], "target GRM", hi=0.0, hi_open=True)
    check_real(target[1], "target PM", lo=0.0, hi=180.0, lo_open=True, hi_open=True)

    def cost(x: np.ndarray) -> float:
        w = replace(start, omega_b=float(np.exp(x[0])), omega_u=float(np.exp(x[1])))
        try:
            d = design_two_loop(G, K_lqg, w).design
            m = loop_margins(-(control.ss(G) * d.K_y))
        except (ValueError, RuntimeError):
            return 1e3
        return (m.grm_db - target[0]) ** 2 + ((m.pm_deg - target[1]) / 4.0) ** 2

    r = minimize(cost, perturb(np.log([start.omega_b, start.omega_u]), "calibration"), method="Nelder-Mead",
                 options={"maxfev": maxfev, "xatol": 1e-4, "fatol": 1e-7})
    w = replace(start, omega_b=float(np.exp(r.x[0])), omega_u=float(np.exp(r.x[1])))
    return w, float(r.fun)
