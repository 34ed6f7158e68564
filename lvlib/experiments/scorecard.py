"""The reproduction scorecard of Chapter 5: every result of the dissertation, ours, and a computed verdict.

Each row of the scorecard is one numeric result (Tables 3.3-3.6 and 4.2, the margins quoted with the
figures of sections 4.2 and 4.3.4) or one claim of the dissertation's conclusions, with the
dissertation's value, the book's value, and a **verdict computed by a rule stated in code** beside the
row (a tolerance, a sign, an ordering; the constants are the module-level ``*_TOL``/``*_FACTOR`` names):

- ``reproduced``: the rule's quantitative test holds, and no input was calibrated to make it hold;
- ``reproduced with calibrated inputs``: it holds, but because an input was chosen so that this
  result is met (the row names the input): then the result is an input of the book, not evidence;
- ``qualitatively``: the quantitative test fails, the rule's qualitative test (a trend, an ordering,
  a sign) holds;
- ``not reproduced``: neither holds;
- ``not measured``: the data the rule needs are absent (e.g. a study that has not been run).

The scorecard reads the data files under ``data/`` (:func:`load_data`, nothing cached) and a few
quantities of Chapter 4 that take seconds (:func:`control_measurements`).  :func:`sensitivity`
re-evaluates the same rules on data in which one assumed input was moved (``data/plant_sensitivity.json``,
``data/scorecard_sensitivity.json``, the wind sweeps, the other reading of W_u): a verdict *survives* a
variation when the rule gives the same verdict.
"""
from __future__ import annotations

import copy
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from lvlib.experiments.dissertation import (
    TABLE_3_3,
    TABLE_3_4,
    TABLE_3_5,
    TABLE_4_2,
    TEXT_MARGINS_4_2,
    TEXT_MARGINS_4_3,
)
from lvlib.experiments.provenance import ROOT, read_json

__all__ = ["VERDICTS", "ASSUMED", "DATA_FILES", "COST_REL_TOL", "ORDER_FACTOR", "TIME_FACTOR", "MARGIN_DB_TOL",
           "MARGIN_DEG_TOL", "GM_DB_TOL", "WORST_DB_TOL", "WORST_DEG_TOL", "FEASIBLE_SHARE", "Row", "Variation",
           "load_data", "control_measurements", "scorecard", "verdict_counts", "sensitivity"]

#: The verdict labels, in the order the chapter counts them.
VERDICTS: tuple[str, ...] = ("reproduced", "reproduced with calibrated inputs", "qualitatively", "not reproduced",
                             "not measured")

#: The assumed inputs a verdict can rest on: short name -> what it is.
ASSUMED: dict[str, str] = {
    "Isp, bucket": "specific impulse, throttle bucket (calibrated, Ch. 2)",
    "aero table": "aerodynamics of a generic slender launcher (Ch. 2)",
    "wind profile": "Gaussian wind jet in altitude (Ch. 2)",
    "rate bound": "the book's 2 deg/s command-rate bound (Ch. 2)",
    "bending data": "bending modes and actuator (assumed, Ch. 4a)",
    "W_u reading": "W_u read as the bound on |KS| (Ch. 4b)",
    "weights": "LQG, LQI, two-loop weights (calibrated, Ch. 4a-4b)",
    "mass properties": "mass layout, inertia, centre of pressure (Ch. 4c)",
    "flight models": "6-DOF sensor, actuator limits, control rate",
}

#: Data files the scorecard reads (key -> path under the repository root); flight_*.json and
#: campaign_*.json are read when present.
DATA_FILES: dict[str, str] = {
    "methods_timing": "data/methods_timing.json",
    "reference_multistart": "data/reference_multistart.json",
    "vmc_cases": "data/vmc_cases.json",
    "vmc_sweeps": "data/vmc_sweeps.json",
    "vmc_perturbation": "data/vmc_perturbation_published.json",
    "flyable_guidance": "data/flyable_guidance.json",
    "hinf_robustness": "data/hinf_robustness.json",
    "plant_sensitivity": "data/plant_sensitivity.json",
    "scheduling_checks": "data/scheduling_checks.json",
    "scheduling_discrete": "data/scheduling_discrete.json",
    "scorecard_sensitivity": "data/scorecard_sensitivity.json",
}
_OPTIONAL = ("scorecard_sensitivity",)

#: Rule constants.  A cost within COST_REL_TOL of the dissertation's at every node count is reproduced.
COST_REL_TOL = 0.15
#: Qualitative cost test: falls from 5 to 20 nodes, and within this factor of the dissertation's at 20.
ORDER_FACTOR = 2.0
#: A computation time within this factor of the dissertation's at every node count is reproduced.
TIME_FACTOR = 2.0
#: Nominal GRM [dB] and PM [deg] tolerances (Table 4.2, the margins quoted in the text).
MARGIN_DB_TOL, MARGIN_DEG_TOL = 0.5, 1.0
#: Nominal gain-margin tolerance [dB].
GM_DB_TOL = 1.0
#: Worst-of-50 tolerances [dB, deg] (other samples of another plant: wider).
WORST_DB_TOL, WORST_DEG_TOL = 1.0, 3.0
#: Share of perturbed starts that must reach a feasible subspace.
FEASIBLE_SHARE = 0.95
_NODES = (5, 10, 15, 20)
_SPEC_GRM, _SPEC_PM = -6.0, 25.0   # section 4.1.3
_DISS42 = {(m, c): (a, b, p) for m, c, a, b, p in TABLE_4_2}


@dataclass(frozen=True)
class Row:
    """One row of the scorecard.

    Attributes
    ----------
    key : str
        Short identifier (``"T3.3 cost c4"``).
    chapter : str
        The book chapter that shows it (document name, e.g. ``"03a_vmc"``).
    claim : str
        The dissertation's result or claim, short.
    diss, ours : str
        The dissertation's value and the book's, as text.
    verdict : str
        One of :data:`VERDICTS`.
    calibrated : str
        The calibrated inputs the verdict depends on ("" if none).
    why : str
        The reason, short.
    rule : str
        The rule, stated.
    rests_on : tuple of str
        Keys of :data:`ASSUMED`.
    """

    key: str
    chapter: str
    claim: str
    diss: str
    ours: str
    verdict: str
    calibrated: str
    why: str
    rule: str
    rests_on: tuple[str, ...]


@dataclass(frozen=True)
class Variation:
    """A verdict re-evaluated with one assumed input moved (:func:`sensitivity`).

    Attributes
    ----------
    key : str
        The row (:attr:`Row.key`).
    variation : str
        What was moved, and by how much.
    verdict : str
        The verdict the same rule gives on the varied data.
    survives : bool or None
        Same verdict as the nominal one (None: the rule could not be evaluated on the variation).
    """

    key: str
    variation: str
    verdict: str
    survives: bool | None


# ------------------------------------------------------------------------------------------------
# data
# ------------------------------------------------------------------------------------------------
def _strip(d: Mapping) -> dict:
    return {k: v for k, v in d.items() if k != "provenance"}


def load_data(root: str | Path | None = None, control: Mapping | None = None) -> dict[str, Any]:
    """Read every data file the scorecard needs, fresh from disk.

    Parameters
    ----------
    root : str or path-like, optional
        Repository root (default: this checkout); files are ``root/data/*.json``.
    control : mapping, optional
        The result of :func:`control_measurements` (computed when omitted: a few seconds).

    Returns
    -------
    dict
        ``DATA_FILES`` key -> payload (``None`` for an absent optional file), plus ``"flight"`` and
        ``"campaign"`` (file stem -> payload, possibly empty), ``"robust"`` (design -> sampled
        stability and mu, from ``hinf_robustness`` and ``plant_sensitivity``) and ``"control"``.

    Raises
    ------
    ValueError
        If ``root`` is not a directory or a required data file is missing.
    TypeError
        If ``control`` is not a mapping.
    """
    if control is not None and not isinstance(control, Mapping):
        raise TypeError(f"control must be a mapping from control_measurements(), got {type(control).__name__}")
    base = Path(ROOT if root is None else root)
    if not base.is_dir():
        raise ValueError(f"root: no such directory {base}")
    data: dict[str, Any] = {}
    for key, rel in DATA_FILES.items():
        p = base / rel
        if not p.is_file():
            if key in _OPTIONAL:
                data[key] = None
                continue
            raise ValueError(f"root: data file {rel} is missing (run scripts/make_data.py)")
        data[key] = _strip(read_json(p))
    for kind in ("flight", "campaign"):
        data[kind] = {p.stem: _strip(read_json(p)) for p in sorted((base / "data").glob(f"{kind}_*.json"))}
    robust = {}
    for name, e in data["hinf_robustness"]["designs"].items():
        robust[name] = dict(n=data["hinf_robustness"]["meta"]["n_samples"], n_unstable=e["n_unstable"],
                            mu_upper=e["mu_peak_upper"], mu_lower=e["mu_lower"],
                            freq_range=e["unstable_freq_range"])
    for r in data["plant_sensitivity"]["rows"]:
        if r["variant"] == "nominal" and r["design"] not in robust:
            robust[r["design"]] = dict(n=r["n"], n_unstable=r["n_unstable"], mu_upper=r["mu_upper"],
                                       mu_lower=r["mu_lower"], freq_range=None)
    data["robust"] = robust
    data["control"] = dict(control_measurements() if control is None else control)
    return data


def control_measurements() -> dict[str, Any]:
    """The Chapter 4 quantities the scorecard needs that no data file holds (seconds to compute).

    Nominal margins of the designs of Table 4.2, the set-point LQG and the LQI with PI1; the exact
    worst case over Table 4.2's 50 seeded samples (:func:`lvlib.experiments.table42.worst_of_samples`,
    seed 2018 as Chapter 4b); step error, rise time and overshoot of the nominal closed loop; the
    two-loop and H-infinity feedback over the LQG feedback at 100 rad/s (roll-off).

    Returns
    -------
    dict
        ``nominal``: design -> {grm, gm, pm, pm_freq} [dB, dB, deg, rad/s]; ``worst50``: design ->
        {grm, gm, pm, n_unstable, n}; ``step``: design -> {ess, rise, over} [-, s, %]; ``roll``:
        {"two-loop", "H-inf"} -> ratio.
    """
    import control

    from lvlib.control.lqg import design_lqg
    from lvlib.control.lti import closed_loop_2dof, siso_freqresp
    from lvlib.control.margins import loop_margins
    from lvlib.control.plant import PlantParams, pitch_plant
    from lvlib.control.twoloop import design_two_loop
    from lvlib.experiments.table42 import design_by_name, worst_of_samples

    p0 = PlantParams()
    G = pitch_plant(p0)
    names = ("H-inf set 1", "H-inf set 2", "LQI PI2", "two-loop", "set-point LQG", "LQI PI1")
    K = {n: design_by_name(n, p0) for n in names}
    nominal, worst, step = {}, {}, {}
    for n in names:
        m = loop_margins(-(G * K[n][0, 1]))
        nominal[n] = dict(grm=float(m.grm_db), gm=float(m.gm_db), pm=float(m.pm_deg), pm_freq=float(m.pm_freq))
    for n in names[:4]:
        w = worst_of_samples(p0, K[n], n=50, seed=2018)
        worst[n] = dict(grm=float(w.worst_grm_db), gm=float(w.worst_gm_db), pm=float(w.worst_pm_deg),
                        n_unstable=int(w.n_unstable), n=int(w.n))
        cl = closed_loop_2dof(G, K[n])
        info = control.step_info(cl[0, 0], T=np.linspace(0, 20, 4001))
        step[n] = dict(ess=float(1.0 - np.real(cl(0j)[0, 0])), rise=float(info["RiseTime"]),
                       over=float(info["Overshoot"]))
    k_lqg = -design_lqg(p0).controller[0, 1]
    tl = design_two_loop(G, k_lqg)
    w100 = np.array([100.0])
    ref = siso_freqresp(tl.K_lqg, w100)[0]
    roll = {"two-loop": float(abs(siso_freqresp(-tl.design.K_y, w100)[0] / ref)),
            "H-inf": float(abs(siso_freqresp(K["H-inf set 2"][0, 1], w100)[0] / ref))}
    return dict(nominal=nominal, worst50=worst, step=step, roll=roll)


# ------------------------------------------------------------------------------------------------
# verdicts
# ------------------------------------------------------------------------------------------------
def _decide(holds: bool | None, qualitative: bool | None = False, calibrated: str = "") -> tuple[str, str]:
    """(verdict, calibrated inputs) from the rule's two tests; None = not measurable."""
    if holds is None:
        return VERDICTS[4], ""
    if holds:
        return (VERDICTS[1], calibrated) if calibrated else (VERDICTS[0], "")
    if qualitative is None:          # the quantitative test fails, the qualitative one cannot be evaluated
        return VERDICTS[4], ""
    return (VERDICTS[2], "") if qualitative else (VERDICTS[3], "")


def _get(d, *path):
    """d[path...] or None when any level is missing or None."""
    for p in path:
        if d is None:
            return None
        try:
            d = d[p]
        except (KeyError, IndexError, TypeError):
            return None
    return d


def _f(x, fmt=".0f"):
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, fmt)


_RULES: list[tuple[str, Callable[[Mapping], Row]]] = []


def _rule(key: str):
    def deco(fn):
        _RULES.append((key, fn))
        return fn
    return deco


def _row(key, chapter, claim, diss, ours, decided, why, rule, rests_on):
    verdict, cal = decided
    return Row(key, chapter, claim, diss, ours, verdict, cal, why, rule, tuple(rests_on))


# ---- Chapter 3: Tables 3.3-3.5 ------------------------------------------------------------------
def _cost_rule(ours: dict, diss: dict, ok: dict | None = None) -> tuple[bool | None, bool | None]:
    if any(ours.get(n) is None for n in _NODES):
        return None, None
    if ok is not None and not all(ok.get(n) for n in _NODES):   # a failed solve reproduces nothing
        return False, False
    holds = all(abs(ours[n] / diss[n] - 1) <= COST_REL_TOL for n in _NODES)
    qual = ours[20] < ours[5] and 1 / ORDER_FACTOR <= ours[20] / diss[20] <= ORDER_FACTOR
    return holds, qual


_COST_RULE = (f"reproduced: every solve succeeds and is within {COST_REL_TOL:.0%} at N = 5-20; qualitatively: "
              f"falls from N = 5 to 20 and within a factor {ORDER_FACTOR:.0f} at N = 20")
_TIME_RULE = (f"reproduced: within a factor {TIME_FACTOR:.0f} at N = 5-20; qualitatively: at most the "
              f"dissertation's at every N and growing from N = 5 to 20")


def _time_rule(ours: dict, diss: dict) -> tuple[bool | None, bool | None]:
    if any(ours.get(n) is None for n in _NODES):
        return None, None
    holds = all(1 / TIME_FACTOR <= ours[n] / diss[n] <= TIME_FACTOR for n in _NODES)
    qual = all(ours[n] <= diss[n] for n in _NODES) and ours[20] > ours[5]
    return holds, qual


def _t33(d, case, key, config="published"):
    return {n: _get(d, "methods_timing", "table33", config, str(case), str(n), key) for n in _NODES}


def _full(d, method, key):
    return {n: _get(d, "methods_timing", "full_space", f"{method}/4/{n}", key) for n in _NODES}


def _members(d, method) -> str:
    """How each cell of Tables 3.4-3.5 was solved: the best of an ensemble of perturbed starts."""
    m = [_get(d, "methods_timing", "full_space", f"{method}/4/{n}", "ensemble", "m") for n in _NODES]
    if any(x is None for x in m):
        return "one start per cell"
    lo, hi = min(m), max(m)
    return f"each cell the best of {lo if lo == hi else f'{lo}-{hi}'} perturbed starts"


def _make_t33_cost(case):
    @_rule(f"T3.3 cost c{case}")
    def row(d):
        ours = _t33(d, case, "cost_nodal")
        diss = {n: TABLE_3_3[case][n][0] for n in _NODES}
        holds, qual = _cost_rule(ours, diss, _t33(d, case, "success"))
        tight = _get(d, "methods_timing", "table33", "tightened", str(case), "20", "cost_reint")
        vals = [v for v in ours.values() if v is not None]
        why = (f"published loop stops at the first feasible subspace: nodal {_f(min(vals) if vals else None)}-"
               f"{_f(max(vals) if vals else None)}; tightened variant flown {_f(tight)} at N = 20")
        return _row(f"T3.3 cost c{case}", "03a_vmc", f"Table 3.3 cost, case {case}", f"{diss[20]:.1f}",
                    _f(ours[20]), _decide(holds, qual, "Isp, bucket"), why, _COST_RULE,
                    ("Isp, bucket", "aero table", "wind profile", "rate bound"))
    return row


def _make_t33_time(case):
    @_rule(f"T3.3 time c{case}")
    def row(d):
        ours = _t33(d, case, "wall")
        diss = {n: TABLE_3_3[case][n][1] for n in _NODES}
        holds, qual = _time_rule(ours, diss)
        return _row(f"T3.3 time c{case}", "03a_vmc", f"Table 3.3 time, case {case}", f"{diss[20]:.2f} s",
                    f"{_f(ours[20], '.2f')} s", _decide(holds, qual),
                    "another machine and implementation: only the order and the trend compare", _TIME_RULE, ())
    return row


for _c in (1, 2, 3, 4):
    _make_t33_cost(_c)
    _make_t33_time(_c)


@_rule("T3.4 cost")
def _t34_cost(d):
    ours, diss = _full(d, "dip", "cost_nodal"), {n: TABLE_3_4[n][0] for n in _NODES}
    holds, qual = _cost_rule(ours, diss, _full(d, "dip", "success"))
    return _row("T3.4 cost", "03b_comparison", "Table 3.4 DIP cost, case 4", f"{diss[20]:.0f}", _f(ours[20]),
                _decide(holds, qual, "Isp, bucket"), "DIP shoots through eq. 3.18: nodal = flown cost; "
                f"{_members(d, 'dip')}",
                _COST_RULE, ("Isp, bucket", "aero table", "wind profile", "rate bound"))


@_rule("T3.4 time")
def _t34_time(d):
    ours, diss = _full(d, "dip", "wall"), {n: TABLE_3_4[n][1] for n in _NODES}
    holds, qual = _time_rule(ours, diss)
    return _row("T3.4 time", "03b_comparison", "Table 3.4 DIP time", f"{diss[20]:.0f} s", f"{_f(ours[20], '.2f')} s",
                _decide(holds, qual), "exact derivatives, compiled; another machine", _TIME_RULE, ())


@_rule("T3.5 cost")
def _t35_cost(d):
    ours, diss = _full(d, "psm", "cost_nodal"), {n: TABLE_3_5[n][0] for n in _NODES}
    holds, qual = _cost_rule(ours, diss, _full(d, "psm", "success"))
    miss = _get(d, "methods_timing", "full_space", "psm/4/20", "pos_error")
    return _row("T3.5 cost", "03b_comparison", "Table 3.5 PSM cost, case 4", f"{diss[20]:.1f}", _f(ours[20]),
                _decide(holds, qual, "Isp, bucket"),
                f"the 1 m/s^2 slack of eq. 3.33 is a relaxation: nodal cost below the optimum, flown miss "
                f"{_f(None if miss is None else miss / 1e3, '.1f')} km; {_members(d, 'psm')}", _COST_RULE,
                ("Isp, bucket", "aero table", "wind profile", "rate bound"))


@_rule("T3.5 time")
def _t35_time(d):
    ours, diss = _full(d, "psm", "wall"), {n: TABLE_3_5[n][1] for n in _NODES}
    holds, qual = _time_rule(ours, diss)
    return _row("T3.5 time", "03b_comparison", "Table 3.5 PSM time", f"{diss[20]:.2f} s",
                f"{_f(ours[20], '.2f')} s", _decide(holds, qual), "3N variables, local constraints; another machine",
                _TIME_RULE, ())


# ---- Chapter 3: claims ----------------------------------------------------------------------------
@_rule("VMC faster")
def _vmc_faster(d):
    vmc, psm, dip = _t33(d, 4, "wall"), _full(d, "psm", "wall"), _full(d, "dip", "wall")
    diss_psm, diss_dip = TABLE_3_5[20][1] / TABLE_3_3[4][20][1], TABLE_3_4[20][1] / TABLE_3_3[4][20][1]
    solved = [_get(d, "methods_timing", "full_space", f"{m}/4/20", "success") for m in ("dip", "psm")]
    if any(x.get(n) is None for x in (vmc, psm, dip) for n in _NODES) or not all(solved):
        holds = qual = None
        r_psm = r_dip = None
    else:
        r_psm, r_dip = psm[20] / vmc[20], dip[20] / vmc[20]
        fastest = all(vmc[n] < min(psm[n], dip[n]) for n in _NODES)
        holds = fastest and r_psm >= diss_psm / 2 and r_dip >= diss_dip / 2
        qual = r_psm > 1 and r_dip > 1
    slower = [] if holds is None else [n for n in _NODES if psm[n] <= vmc[n]]
    return _row("VMC faster", "03b_comparison", "VMC much faster than PSM, DIP",
                f"x{diss_psm:.1f}, x{diss_dip:.0f}", f"x{_f(r_psm, '.1f')}, x{_f(r_dip, '.1f')}", _decide(holds, qual),
                "one solver, exact derivatives for all" + (f"; PSM as fast at N = {', '.join(map(str, slower))}"
                                                           if slower else ""),
                "time ratios PSM/VMC, DIP/VMC, case 4 (both converged at N = 20). reproduced: VMC fastest at "
                "every N and both ratios at N = 20 "
                "at least half the dissertation's; qualitatively: both ratios > 1 at N = 20", ())


@_rule("DIP below VMC")
def _dip_below(d):
    v, p = _get(d, "methods_timing", "table33", "published", "4", "20", "cost_nodal"), \
        _get(d, "methods_timing", "full_space", "dip/4/20", "cost_nodal")
    ok = _get(d, "methods_timing", "full_space", "dip/4/20", "success")
    holds = None if v is None or p is None or not ok else p < v     # no comparison with a failed solve
    return _row("DIP below VMC", "03b_comparison", "DIP's cost below VMC's (N = 20)",
                f"{TABLE_3_4[20][0]:.0f} < {TABLE_3_3[4][20][0]:.0f}", f"{_f(p)} < {_f(v)}", _decide(holds),
                "VMC as published stops at the first feasible subspace",
                "ordering: DIP nodal cost < VMC nodal cost (DIP converged)",
                ("Isp, bucket", "aero table", "wind profile"))


@_rule("VMC comparable")
def _vmc_comparable(d):
    v = _get(d, "methods_timing", "table33", "published", "4", "20", "cost_nodal")
    p = _get(d, "methods_timing", "full_space", "dip/4/20", "cost_nodal")
    p_fl = _get(d, "methods_timing", "full_space", "dip/4/20", "cost_reint")
    t = _get(d, "methods_timing", "table33", "tightened", "4", "20", "cost_reint")
    lim = 1.5
    if v is None or p is None or not _get(d, "methods_timing", "full_space", "dip/4/20", "success"):
        holds = qual = None
    else:
        holds = v / p <= lim
        qual = None if t is None or p_fl is None else t / p_fl <= lim
    return _row("VMC comparable", "03b_comparison", "VMC cost comparable with DIP, PSM",
                f"x{TABLE_3_3[4][20][0] / TABLE_3_4[20][0]:.2f} DIP", f"x{_f(None if v is None else v / p, '.2f')} DIP",
                _decide(holds, qual), f"tightened VMC (not the published method) flown x"
                f"{_f(None if t is None or p_fl is None else t / p_fl, '.2f')} DIP flown",
                f"reproduced: VMC nodal cost <= {lim} x DIP's (N = 20, case 4); qualitatively: the tightened "
                f"configuration's flown cost <= {lim} x DIP's flown", ("Isp, bucket", "aero table", "wind profile"))


@_rule("20 nodes reliable")
def _reliable(d):
    runs = [_get(d, "vmc_cases", "runs", f"published/{c}", "summary") for c in (1, 2, 3, 4)]
    if any(r is None for r in runs):
        holds = qual = None
        miss = None
    else:
        holds = all(r["terminal_ok"] for r in runs)
        miss = max(r["pos_error"] for r in runs)
        qual = False
    return _row("20 nodes reliable", "03a_vmc", "20-node VMC flown is reliable (Figs. 3.7-3.8)", "reliable",
                f"miss {_f(None if miss is None else miss / 1e3, '.2f')} km", _decide(holds, qual),
                "the 1 m/s^2 slack of eq. 3.33 integrates to the miss over the flight",
                "reproduced: the published 20-node guidance, flown, meets Table 3.2 in all four cases",
                ("Isp, bucket", "aero table", "wind profile"))


def _sweep_runs(d, peaks=None):
    sw = _get(d, "vmc_sweeps")
    if sw is None:
        return None, None
    pk = [p for p in sw["peaks"] if peaks is None or p in peaks]
    return sw, pk


@_rule("wind-aware lowers load")
def _wind_aware(d):
    sw, pk = _sweep_runs(d, d.get("_peaks"))
    cases = [(_get(d, "vmc_cases", "runs", f"flyable/{c}", "summary", "cost_reint"),
              _get(d, "vmc_cases", "runs", f"calm-plan/{c}", "summary", "cost_reint")) for c in (2, 3, 4)]
    if sw is None or any(a is None or b is None for a, b in cases):
        holds = qual = None
        k = n = kc = None
    else:
        winds = [sw["runs"][f"{ax}/{p:g}"] for ax in ("z", "y") for p in pk]
        k, n = sum(w["aware"]["cost_reint"] < w["blind"]["cost_reint"] for w in winds), len(winds)
        kc = sum(a < b for a, b in cases)
        holds = k == n and kc == len(cases)
        qual = k + kc > (n + len(cases)) / 2
    return _row("wind-aware lowers load", "03a_vmc", "wind-aware plan lowers the load", "lower",
                f"{_f(k)}/{_f(n)} winds, {_f(kc)}/3 cases", _decide(holds, qual),
                "flyable plans (VMC + polish) against the calm-air plan flown in the same wind",
                "reproduced: lower in every wind of the sweeps and in cases 2-4; qualitatively: in most",
                ("Isp, bucket", "aero table", "wind profile"))


@_rule("cross wind matters more")
def _cross_wind(d):
    sw, pk = _sweep_runs(d, d.get("_peaks"))
    if sw is None:
        holds = qual = None
        counts = None
    else:
        def count(f):
            return sum(f(sw["runs"][f"y/{p:g}"]) > f(sw["runs"][f"z/{p:g}"]) for p in pk)
        counts = (count(lambda r: r["seen"]["cost"]), count(lambda r: r["blind"]["cost_reint"]),
                  count(lambda r: r["aware"]["cost_reint"]))
        holds = all(c == len(pk) for c in counts)
        qual = any(c > len(pk) / 2 for c in counts)
    ours = "-" if counts is None else f"{'/'.join(map(str, counts))} of {len(pk)}"
    return _row("cross wind matters more", "03a_vmc", "cross wind worse than in-plane", "Y > Z", ours,
                _decide(holds, qual), "peaks where Y costs more: calm flight seen by the wind / calm plan flown / "
                "plan with the wind", "reproduced: Y > Z at every peak in all three measures; qualitatively: at more "
                "than half of the peaks in one", ("aero table", "wind profile", "Isp, bucket"))


@_rule("insensitive to guess")
def _insensitive(d):
    p = _get(d, "vmc_perturbation")
    if p is None:
        holds = qual = None
        a = b = None
    else:
        a = sum(r["success"] for r in p["rows"]) / len(p["rows"])
        b = sum(r["success"] for r in p["pcp_study"]["rows"]) / len(p["pcp_study"]["rows"])
        holds = a >= FEASIBLE_SHARE and b >= FEASIBLE_SHARE
        qual = a >= FEASIBLE_SHARE
    return _row("insensitive to guess", "03a_vmc", "sequential VMC insensitive to the initial guess", "insensitive",
                f"{_f(None if a is None else 100 * a)} %, {_f(None if b is None else 100 * b)} %", _decide(holds, qual),
                "feasible from random subspaces / from PCP starts perturbed at the nodes; the cost is where the "
                "correction lands", f"reproduced: >= {FEASIBLE_SHARE:.0%} of both studies feasible; qualitatively: "
                "of the subspace starts", ("Isp, bucket", "aero table", "wind profile"))


@_rule("correction finds feasible")
def _feasible(d):
    cells = [_get(d, "methods_timing", "table33", "published", str(c), str(n), "success") for c in (1, 2, 3, 4)
             for n in _NODES]
    holds = None if any(x is None for x in cells) else all(cells)
    return _row("correction finds feasible", "03a_vmc", "constraint correction reaches a feasible subspace",
                "feasible", f"{sum(bool(x) for x in cells)}/{len(cells)} cells", _decide(holds),
                "feasible at the nodes (eq. 3.43); not the same as a flight that meets Table 3.2",
                "reproduced: the published configuration feasible in every cell of Table 3.3",
                ("Isp, bucket", "aero table", "wind profile", "rate bound"))


# ---- Chapter 4: Table 4.2 and the quoted margins -----------------------------------------------------
_T42 = {"H-inf set 2": "2-DOF H-inf", "LQI PI2": "LQI", "two-loop": "Two-loop"}
_CAL = {"H-inf set 2": "W_u reading", "H-inf set 1": "W_u reading", "LQI PI2": "weights", "two-loop": "weights",
        "set-point LQG": "weights", "LQI PI1": "weights"}
_RESTS_CTRL = ("bending data", "weights", "W_u reading")
_MARGIN_RULE = f"reproduced: GRM within {MARGIN_DB_TOL} dB and PM within {MARGIN_DEG_TOL:.0f} deg"


def _margin_row(key, chapter, claim, d, name, target):
    m = _get(d, "control", "nominal", name)
    if m is None:
        holds, ours = None, "-"
    else:
        holds = abs(m["grm"] - target[0]) <= MARGIN_DB_TOL and abs(m["pm"] - target[1]) <= MARGIN_DEG_TOL
        ours = f"{m['grm']:.2f}, {m['pm']:.1f}"
    cal = _CAL[name]
    why = {"weights": "weights calibrated to these margins", "W_u reading": "reading chosen to meet the spec"}[cal]
    return _row(key, chapter, claim, f"{target[0]:.2f}, {target[1]:.1f}", ours, _decide(holds, False, cal), why,
                _MARGIN_RULE, _RESTS_CTRL)


def _make_t42_nominal(name):
    ref = _T42[name]
    key = f"T4.2 {ref} nominal"

    @_rule(key)
    def row(d):
        g, _, p = _DISS42[(ref, "nominal")]
        return _margin_row(key, "04b_hinf_control", f"Table 4.2 {ref}: GRM, PM", d, name, (g, p))
    return row


for _n in _T42:
    _make_t42_nominal(_n)


@_rule("T4.2 GM")
def _t42_gm(d):
    names = list(_T42)
    ours = [_get(d, "control", "nominal", n, "gm") for n in names]
    diss = [_DISS42[(_T42[n], "nominal")][1] for n in names]
    if any(o is None or (isinstance(o, float) and math.isnan(o)) for o in ours):
        holds = qual = None
    else:
        holds = all(abs(o - t) <= GM_DB_TOL for o, t in zip(ours, diss))
        qual = list(np.argsort(ours)) == list(np.argsort(diss))
    return _row("T4.2 GM", "04b_hinf_control", "Table 4.2 nominal GM (3 designs)",
                ", ".join(f"{x:.2f}" for x in diss), ", ".join(_f(x, ".2f") for x in ours), _decide(holds, qual),
                "set by the rigid-body phase crossover; no design was tuned to it",
                f"reproduced: each within {GM_DB_TOL:.0f} dB; qualitatively: the same ordering", _RESTS_CTRL)


def _make_t42_worst(name):
    ref = _T42[name]
    key = f"T4.2 {ref} worst"

    @_rule(key)
    def row(d):
        g, m, p = _DISS42[(ref, "worst of 50")]
        w = _get(d, "control", "worst50", name)
        if w is None:
            holds = qual = None
            ours = "-"
        else:
            holds = abs(w["grm"] - g) <= WORST_DB_TOL and abs(w["gm"] - m) <= WORST_DB_TOL and \
                abs(w["pm"] - p) <= WORST_DEG_TOL
            # a negative worst GM means unstable samples at unit gain; a positive one none
            qual = (w["n_unstable"] > 0) == (m < 0)
            ours = f"{w['grm']:.2f}, {w['gm']:.2f}, {w['pm']:.1f}"
        nu = _get(d, "control", "worst50", name, "n_unstable")
        return _row(key, "04b_hinf_control", f"Table 4.2 {ref}: worst of 50", f"{g:.2f}, {m:.2f}, {p:.1f}", ours,
                    _decide(holds, qual), f"{_f(nu)}/50 samples unstable; other samples of the assumed plant",
                    f"reproduced: GRM, GM within {WORST_DB_TOL:.0f} dB, PM within {WORST_DEG_TOL:.0f} deg; "
                    "qualitatively: unstable samples present exactly when the dissertation's GM < 0", ("bending data",))
    return row


for _n in _T42:
    _make_t42_worst(_n)

_TEXT = (("Fig. 4.8(b) LQG", "04a_baseline_control", "set-point LQG", TEXT_MARGINS_4_2["set-point LQG"]),
         ("Fig. 4.10(b) PI1", "04a_baseline_control", "LQI PI1", TEXT_MARGINS_4_2["LQI PI1"]),
         ("Fig. 4.11(b) PI2", "04a_baseline_control", "LQI PI2", TEXT_MARGINS_4_2["LQI PI2"]),
         ("4.3.4 set 1", "04b_hinf_control", "H-inf set 1", TEXT_MARGINS_4_3["set 1"]),
         ("4.3.4 set 2", "04b_hinf_control", "H-inf set 2", TEXT_MARGINS_4_3["set 2"]))


def _make_text(key, chapter, name, target):
    @_rule(key)
    def row(d):
        return _margin_row(key, chapter, f"{name} nominal GRM, PM", d, name, target)
    return row


for _k, _ch, _n, _t in _TEXT:
    _make_text(_k, _ch, _n, _t)


# ---- Chapter 4: claims ----------------------------------------------------------------------------
def _unstable(d, name):
    r = _get(d, "robust", name)
    if r is None or r.get("n_unstable") is None:
        return None
    mu_l = r.get("mu_lower")
    return r["n_unstable"] > 0 and (mu_l is None or (isinstance(mu_l, float) and math.isnan(mu_l)) or mu_l > 1)


def _robust(d, name):
    r = _get(d, "robust", name)
    if r is None or r.get("n_unstable") is None or r.get("mu_upper") is None:
        return None
    return r["n_unstable"] == 0 and r["mu_upper"] < 1


def _all3(vals):
    return None if any(v is None for v in vals) else all(vals)


@_rule("baselines not robust")
def _baselines(d):
    holds = _all3([_unstable(d, n) for n in ("set-point LQG", "LQI PI2")])
    r = {n: _get(d, "robust", n) or {} for n in ("set-point LQG", "LQI PI2")}
    ours = ", ".join(f"{_f(r[n].get('n_unstable'))}/{_f(r[n].get('n'))}" for n in r)
    return _row("baselines not robust", "04a_baseline_control", "set-point LQG, LQI not robustly stable", "not robust",
                f"{ours} unst.", _decide(holds), "the first bending mode near the actuator bandwidth",
                "reproduced: unstable samples of the Table 4.1 box for both, and mu lower bound > 1 where computed",
                ("bending data", "weights"))


@_rule("failures at mode 1")
def _mode1(d):
    fr = [_get(d, "robust", n, "freq_range") for n in ("LQI PI2", "two-loop")]
    holds = None if any(f is None or f[0] is None for f in fr) else all(15 < f[0] and f[1] < 45 for f in fr)
    ours = "-" if holds is None else f"{min(f[0] for f in fr):.0f}-{max(f[1] for f in fr):.0f} rad/s"
    return _row("failures at mode 1", "04a_baseline_control", "instability through bending mode 1", "mode 1", ours,
                _decide(holds), "poles of the unstable samples (LQI, two-loop)",
                "reproduced: every unstable sample's pole between 15 and 45 rad/s", ("bending data",))


@_rule("H-inf robust")
def _hinf_robust(d):
    holds = _all3([_robust(d, n) for n in ("H-inf set 1", "H-inf set 2")])
    mu = [_get(d, "robust", n, "mu_upper") for n in ("H-inf set 1", "H-inf set 2")]
    return _row("H-inf robust", "04b_hinf_control", "2-DOF H-inf robustly stable", "mu < 1",
                "mu " + ", ".join(_f(m, ".2f") for m in mu), _decide(holds), "certified D-G bound, no unstable sample",
                "reproduced: mu upper bound < 1 and no unstable sample, both weight sets",
                ("bending data", "W_u reading"))


@_rule("Wp2 tracks better")
def _wp2(d):
    e1, e2 = _get(d, "control", "step", "H-inf set 1", "ess"), _get(d, "control", "step", "H-inf set 2", "ess")
    m1, m2 = _get(d, "robust", "H-inf set 1", "mu_upper"), _get(d, "robust", "H-inf set 2", "mu_upper")
    holds = None if None in (e1, e2, m1, m2) else (e2 < e1 and m2 <= m1)
    return _row("Wp2 tracks better", "04b_hinf_control", "W_p2 tracks better than W_p1", "smaller error",
                f"{_f(None if e1 is None else 100 * e1, '.1f')} -> {_f(None if e2 is None else 100 * e2, '.2f')} %",
                _decide(holds), "step error 1 - T_yr(0); mu upper bound not larger",
                "reproduced: step error of set 2 < set 1 and mu upper bound of set 2 <= set 1", ("W_u reading",))


@_rule("two-loop loses roll-off")
def _twoloop(d):
    roll = _get(d, "control", "roll", "two-loop")
    unst = _unstable(d, "two-loop")
    holds = None if roll is None or unst is None else (abs(roll - 1) < 0.1 and unst)
    return _row("two-loop loses roll-off", "04b_hinf_control", "two-loop loses roll-off and robustness", "lost",
                f"ratio {_f(roll, '.2f')}", _decide(holds), "feedback = the LQG's above a few rad/s; unstable samples",
                "reproduced: |K_y / K_LQG| at 100 rad/s within 0.1 of 1 and not robustly stable",
                ("bending data", "weights"))


@_rule("non-conservative")
def _nonconservative(d):
    m = [_get(d, "control", "nominal", n) for n in ("H-inf set 1", "H-inf set 2")]
    r2, rl = _get(d, "control", "step", "H-inf set 2", "rise"), _get(d, "control", "step", "LQI PI2", "rise")
    rob = _all3([_robust(d, n) for n in ("H-inf set 1", "H-inf set 2")])
    if any(x is None for x in m) or r2 is None or rl is None or rob is None:
        holds = None
    else:
        holds = all(x["grm"] <= _SPEC_GRM and x["pm"] >= _SPEC_PM for x in m) and rob and r2 <= rl
    return _row("non-conservative", "04b_hinf_control", "non-conservative H-inf (margins and speed)", "both",
                f"rise {_f(r2, '.2f')} vs {_f(rl, '.2f')} s", _decide(holds, False, "W_u reading"),
                "meets the spec, mu < 1, as fast as the LQI",
                "reproduced: both sets meet the spec, are robustly stable and rise no slower than the LQI",
                ("W_u reading", "bending data"))


@_rule("PI1 misses, PI2 meets")
def _pi12(d):
    a, b = _get(d, "control", "nominal", "LQI PI1"), _get(d, "control", "nominal", "LQI PI2")
    holds = None if a is None or b is None else (not (a["grm"] <= _SPEC_GRM and a["pm"] >= _SPEC_PM)
                                                 and b["grm"] <= _SPEC_GRM and b["pm"] >= _SPEC_PM)
    return _row("PI1 misses, PI2 meets", "04a_baseline_control", "PI1 misses the spec, PI2 meets it", "yes",
                f"PM {_f(_get(a, 'pm'), '.1f')}, {_f(_get(b, 'pm'), '.1f')}", _decide(holds, False, "weights"),
                "weights calibrated to the quoted margins", "reproduced: the spec test of section 4.1.3 on both",
                ("weights",))


@_rule("PI2 slower")
def _pi2_slower(d):
    a, b = _get(d, "control", "nominal", "LQI PI1", "pm_freq"), _get(d, "control", "nominal", "LQI PI2", "pm_freq")
    holds = None if a is None or b is None else b < a
    return _row("PI2 slower", "04a_baseline_control", "PI2 crosses over lower than PI1", "lower",
                f"{_f(a, '.2f')} -> {_f(b, '.2f')} rad/s", _decide(holds), "both calibrations set the same crossover",
                "reproduced: PI2's gain-crossover frequency below PI1's", ("weights",))


@_rule("LQI sluggish")
def _lqi_slow(d):
    r = {n: _get(d, "control", "step", n, "rise") for n in ("LQI PI2", "H-inf set 2", "two-loop")}
    holds = None if None in r.values() else r["LQI PI2"] > max(r["H-inf set 2"], r["two-loop"])
    return _row("LQI sluggish", "04b_hinf_control", "the LQI is the slowest response", "slowest",
                f"rise {_f(r['LQI PI2'], '.2f')} s", _decide(holds), "the two-loop design rises slowest",
                "reproduced: LQI rise time > H-inf set 2 and two-loop", ("weights",))


@_rule("two-loop oscillates")
def _tl_osc(d):
    o = _get(d, "control", "step", "two-loop", "over")
    holds = None if o is None else o > 5.0
    return _row("two-loop oscillates", "04b_hinf_control", "the two-loop response oscillates", "oscillates",
                f"overshoot {_f(o, '.1f')} %", _decide(holds), "calibrated to nominal GRM, PM only",
                "reproduced: step overshoot > 5 %", ("weights",))


# ---- Section 4.4 ---------------------------------------------------------------------------------
@_rule("scheduling necessary")
def _sched(d):
    c = _get(d, "scheduling_checks")
    if c is None:
        holds, ours = None, "-"
    else:
        single_unst = sum(not s for s in c["frozen"]["single"]["stable"])
        sched_ok = all(c["frozen"]["schedule"]["stable"]) and not c["ltv"]["schedule"]["diverged"]
        holds = sched_ok and single_unst > 0 and bool(c["ltv"]["single"]["diverged"])
        ours = f"single unstable at {single_unst} times"
    return _row("scheduling necessary", "04c_gain_scheduling", "gain scheduling is necessary", "necessary", ours,
                _decide(holds), "mu_c grows as the propellant burns; the single controller's loop gain with it",
                "reproduced: the schedule stable at every frozen time and in the time-varying loop; the single max-Q "
                "controller unstable at some frozen time and diverging", ("mass properties", "bending data"))


@_rule("schedule meets spec")
def _sched_spec(d):
    s = _get(d, "scheduling_checks", "frozen", "schedule")
    if s is None:
        holds, ours = None, "-"
    else:
        g, p = max(s["grm_db"]), min(s["pm_deg"])
        holds = all(s["stable"]) and g <= _SPEC_GRM and p >= _SPEC_PM
        ours = f"{g:.2f}, {p:.1f}"
    return _row("schedule meets spec", "04c_gain_scheduling", "scheduled H-inf meets the spec in flight", "met", ours,
                _decide(holds), "worst GRM, PM over the frozen times",
                "reproduced: every frozen loop stable with GRM <= -6 dB and PM >= 25 deg",
                ("mass properties", "bending data", "W_u reading"))


@_rule("sampled schedule meets spec")
def _sampled(d):
    c = _get(d, "scheduling_discrete", "chosen")
    rate = _get(d, "scheduling_discrete", "chosen_rate")
    if c is None:
        holds, ours = None, "-"
    else:
        g, p = max(c["grm_db"]), min(c["pm_deg"])
        holds = all(c["stable"]) and g <= _SPEC_GRM and p >= _SPEC_PM
        ours = f"{g:.2f}, {p:.1f} at {rate:.0f} Hz"
    return _row("sampled schedule meets spec", "04c_gain_scheduling", "the schedule, sampled, keeps the spec",
                "(continuous)", ours, _decide(holds), "zero-order hold and one sample of delay at the chosen rate",
                "reproduced: every frozen sampled loop stable with GRM <= -6 dB and PM >= 25 deg",
                ("mass properties", "bending data", "W_u reading"))


_FLIGHT_DOC = "04d_flight" if (ROOT / "book" / "04d_flight.ipynb").is_file() else "04c_gain_scheduling"
#: Table 3.2 met: the success rule of the book (terminal position within 100 m and velocity within 1 m/s)
_TERMINAL_TOL = (100.0, 1.0)


def _flight_hinf(d):
    """The 6-DOF flight of the flyable guidance with the scheduled H-infinity controller (None if absent)."""
    for payload in (d.get("flight") or {}).values():
        f = _get(payload, "flights", "hinf")
        if isinstance(f, Mapping) and isinstance(f.get("verdict"), Mapping):
            return f
    return None


def _reference_tracking_note(d) -> str:
    """How closely the flight follows the design's reference-model response (data/flight_case4.json 'why')."""
    for payload in (d.get("flight") or {}).values():
        w = _get(payload, "why", "flights", "hinf")
        if isinstance(w, Mapping) and w.get("max_error_reference_deg") is not None:
            split = w.get("at_worst_deg") or {}
            at_worst = (f": of it, {abs(split['lag']):.2f} deg is the designed lag of the reference model and"
                        f" {abs(split['error_reference']):.2f} deg the error against the model's response"
                        if {"lag", "error_reference"} <= set(split) else "")
            return (f"; the largest error after the settling window, {w['error_settled_deg']:.2f} deg at"
                    f" {w['error_settled_t']:.2f} s{at_worst}; over the whole flight it follows the reference model's"
                    f" response within {w['max_error_reference_deg']:.2f} deg (largest at"
                    f" {w['max_error_reference_t']:.2f} s)")
    return ""


@_rule("6-DOF tracking")
def _tracking(d):
    f = _flight_hinf(d)
    if f is None:
        holds = qual = None
        ours = "-"
    else:
        v = f["verdict"]
        holds = bool(v["passed"])
        qual = not v["failure"] and bool(_get(v, "checks", "qalpha", "ok"))
        failed = [k for k, c in v["checks"].items() if not c["ok"]]
        ours = "passes" if holds else ("fails " + ", ".join(failed) if failed else "fails")
    return _row("6-DOF tracking", _FLIGHT_DOC, "scheduled controller tracks VMC guidance (6-DOF)", "tracks", ours,
                _decide(holds, qual), "no 6-DOF flight data" if f is None else
                "flyable guidance of case 4, scheduled H-inf, pass/fail criteria stated before the flight"
                + _reference_tracking_note(d),
                "reproduced: the 6-DOF flight meets every criterion; qualitatively: it does not diverge and keeps "
                "the load limit", ("mass properties", "bending data", "flight models"))


@_rule("guidance + control complete")
def _complete(d):
    f = _flight_hinf(d)
    dr, dv = _get(f, "miss", "norms", "total", "dr"), _get(f, "miss", "norms", "total", "dv")
    if f is None or dr is None or dv is None:
        holds = qual = None
    else:
        holds = bool(f["verdict"]["passed"]) and dr <= _TERMINAL_TOL[0] and dv <= _TERMINAL_TOL[1]
        qual = not f["verdict"]["failure"]
    return _row("guidance + control complete", _FLIGHT_DOC, "guidance plus control is complete", "complete",
                "-" if dr is None else f"miss {dr:.0f} m, {dv:.1f} m/s", _decide(holds, qual),
                "no 6-DOF flight data" if f is None else "open-loop guidance, fixed final time: the 6-DOF flight "
                "ends off the target", f"reproduced: the 6-DOF flight meets its criteria and Table 3.2 "
                f"({_TERMINAL_TOL[0]:.0f} m, {_TERMINAL_TOL[1]:.0f} m/s); qualitatively: it completes the ascent "
                "without divergence", ("Isp, bucket", "mass properties", "bending data", "flight models"))


# ------------------------------------------------------------------------------------------------
# the table, counts and the sensitivity
# ------------------------------------------------------------------------------------------------
def scorecard(data: Mapping[str, Any]) -> tuple[Row, ...]:
    """Every row of the scorecard, each verdict computed by its rule from ``data``.

    Parameters
    ----------
    data : mapping
        From :func:`load_data` (or a modified copy).

    Returns
    -------
    tuple of Row
        In the order of the book's chapters.

    Raises
    ------
    TypeError
        If ``data`` is not a mapping.
    ValueError
        If ``data`` lacks an entry :func:`load_data` provides (a required data file, ``"robust"`` or
        ``"control"``): the rows would read "not measured" for data that exist.
    """
    if not isinstance(data, Mapping):
        raise TypeError(f"data must be a mapping from load_data(), got {type(data).__name__}")
    need = [k for k in DATA_FILES if k not in _OPTIONAL] + ["flight", "campaign", "robust", "control"]
    missing = [k for k in need if k not in data]
    if missing:
        raise ValueError(f"data: missing {missing}; read it with load_data() (a modified copy keeps every key)")
    return tuple(fn(data) for _, fn in _RULES)


def verdict_counts(rows: tuple[Row, ...]) -> dict[str, int]:
    """Number of rows per verdict, every label of :data:`VERDICTS` included.

    Parameters
    ----------
    rows : tuple of Row
        From :func:`scorecard`.

    Returns
    -------
    dict
        verdict -> count.

    Raises
    ------
    TypeError
        If ``rows`` is not a sequence of :class:`Row`.
    """
    if isinstance(rows, (str, bytes, Mapping)) or not all(isinstance(r, Row) for r in rows):
        raise TypeError("rows must be a sequence of Row (from scorecard())")
    out = dict.fromkeys(VERDICTS, 0)
    for r in rows:
        out[r.verdict] += 1
    return out


#: rows re-evaluated under the trajectory variations (the pure timing rows are not: single timed calls of a
#: varied problem on a shared machine say more about the machine than about the input)
_TRAJ_KEYS = ("T3.3 cost c4", "T3.4 cost", "T3.5 cost", "VMC faster", "DIP below VMC", "VMC comparable")
_PLANT_KEYS = ("T4.2 2-DOF H-inf nominal", "T4.2 LQI nominal", "T4.2 Two-loop nominal", "T4.2 GM",
               "4.3.4 set 1", "4.3.4 set 2", "Fig. 4.8(b) LQG", "Fig. 4.11(b) PI2", "baselines not robust",
               "H-inf robust", "two-loop loses roll-off", "non-conservative", "Wp2 tracks better")


def _trajectory_variant(d: Mapping, v: Mapping) -> dict:
    out = copy.deepcopy(dict(d))
    mt = out["methods_timing"]
    for n in _NODES:
        cell = v.get(f"svmc/{n}")
        mt["table33"]["published"]["4"][str(n)] = None if cell is None else {**cell, "wall": cell["wall_time"]}
        for m in ("dip", "psm"):
            mt["full_space"][f"{m}/4/{n}"] = v.get(f"{m}/{n}")
    mt["table33"]["tightened"]["4"]["20"] = None      # not re-solved
    return out


def _plant_variant(d: Mapping, rows: list[Mapping]) -> dict:
    out = copy.deepcopy(dict(d))
    out["control"] = {"nominal": {}, "worst50": {}, "step": {}, "roll": {}}
    out["robust"] = {}
    for r in rows:
        if not r["stable"]:
            out["robust"][r["design"]] = dict(n=r["n"], n_unstable=r["n"], mu_upper=None, mu_lower=None,
                                              freq_range=None)
            continue
        out["control"]["nominal"][r["design"]] = dict(grm=r["grm_db"], gm=r["gm_db"], pm=r["pm_deg"], pm_freq=None)
        mu_u = r["mu_upper"] if r["mu_upper"] is not None and not math.isnan(r["mu_upper"]) else None
        out["robust"][r["design"]] = dict(n=r["n"], n_unstable=r["n_unstable"], mu_upper=mu_u,
                                          mu_lower=r["mu_lower"], freq_range=None)
    return out


def _reading_variant(d: Mapping) -> dict:
    out = copy.deepcopy(dict(d))
    for s in ("1", "2"):
        role = out["hinf_robustness"]["designs"][f"H-inf set {s} (role W_u)"]
        out["control"]["nominal"][f"H-inf set {s}"] = dict(grm=role["nominal"][0], gm=role["nominal"][1],
                                                          pm=role["nominal"][2], pm_freq=None)
        out["robust"][f"H-inf set {s}"] = dict(n=out["robust"][f"H-inf set {s}"]["n"],
                                               n_unstable=role["n_unstable"], mu_upper=role["mu_peak_upper"],
                                               mu_lower=role["mu_lower"], freq_range=None)
        out["control"]["step"].pop(f"H-inf set {s}", None)
        out["control"]["worst50"].pop(f"H-inf set {s}", None)
    return out


def _campaign_worst(summ: Mapping) -> dict:
    """A dispersion campaign's summary as one flight record: passed only if every flight passed."""
    fails = summ["failures"]
    diverged = sum(v for k, v in fails.items() if k not in ("failed", "attitude", "qalpha", "deflection", "rate",
                                                             "bending"))
    worst = {}
    for k in ("miss_position", "miss_velocity"):
        vals = _get(summ, "percentiles", k, "values")
        worst[k] = None if not vals else vals[-1]
    return {"verdict": {"passed": summ["passed"] == summ["n_flights"], "failure": "diverged" if diverged else "",
                        "checks": {"qalpha": {"ok": fails.get("qalpha", 0) == 0}}},
            "miss": {"norms": {"total": {"dr": worst["miss_position"], "dv": worst["miss_velocity"]}}}}


def sensitivity(data: Mapping[str, Any]) -> tuple[Variation, ...]:
    """Each verdict re-evaluated on data in which one assumed input was moved.

    Variations (each stated in :attr:`Variation.variation`): Isp and the throttle-bucket level +-2 % and
    the drag coefficient of the aerodynamic table +-10 % (case 4, ``data/scorecard_sensitivity.json``) for
    the cost rows of Tables 3.3 (case 4) to 3.5 and the comparisons of Table 3.6; each
    wind peak speed of the sweeps alone for the wind claims; the sign of K_1 (``data/plant_sensitivity.json``)
    and omega_1 +-20 % (``data/scorecard_sensitivity.json``) for the Chapter 4 rows those studies
    recompute; the role reading of W_u for the H-infinity rows.  Quantities a variation does not
    recompute are removed, so a rule that needs them gives "not measured" (``survives`` None).  A
    dispersion campaign (``data/campaign_*.json``) is a variation of the 6-DOF rows: its flights taken
    together (every flight must pass; the largest terminal miss).

    Parameters
    ----------
    data : mapping
        From :func:`load_data`.

    Returns
    -------
    tuple of Variation
        Row-major.

    Raises
    ------
    TypeError
        If ``data`` is not a mapping.
    """
    if not isinstance(data, Mapping):
        raise TypeError(f"data must be a mapping from load_data(), got {type(data).__name__}")
    nominal = {r.key: r for r in scorecard(data)}
    fns = dict(_RULES)
    out = []

    def add(key, label, varied):
        r = fns[key](varied)
        surv = None if r.verdict == VERDICTS[4] else r.verdict == nominal[key].verdict
        out.append(Variation(key, label, r.verdict, surv))

    ss = data.get("scorecard_sensitivity")
    if ss is not None:
        for v in ss["trajectory"].values():
            if v["input"] == "nominal":
                continue
            name = {"isp": "Isp", "throttle level": "bucket level", "drag": "drag coefficient"}.get(v["input"],
                                                                                                  v["input"])
            varied = _trajectory_variant(data, v)
            for key in _TRAJ_KEYS:
                add(key, f"{name} {v['step']:+.0%}", varied)
    sw = data.get("vmc_sweeps")
    if sw is not None:
        for mag in sorted({abs(p) for p in sw["peaks"]}):
            varied = dict(data, _peaks=[p for p in sw["peaks"] if abs(p) == mag])
            for key in ("wind-aware lowers load", "cross wind matters more"):
                add(key, f"wind peak {mag:g} m/s only", varied)
    plant_rows: dict[str, list] = {}
    for r in data["plant_sensitivity"]["rows"]:
        if r["variant"] == "K1 = -30":
            plant_rows.setdefault("K1 sign reversed", []).append(r)
    if ss is not None:
        for r in ss["control"]["rows"]:
            plant_rows.setdefault(f"{r['variant']} rad/s", []).append(r)
    for label, rows in plant_rows.items():
        varied = _plant_variant(data, rows)
        for key in _PLANT_KEYS:
            add(key, label, varied)
    for _, payload in sorted((data.get("campaign") or {}).items()):
        summ = _get(payload, "summary")
        if not isinstance(summ, Mapping) or "passed" not in summ or "failures" not in summ:
            continue
        varied = dict(data, flight={"campaign": {"flights": {"hinf": _campaign_worst(summ)}}})
        for key in ("6-DOF tracking", "guidance + control complete"):
            add(key, f"dispersions, {summ['n_flights']} flights", varied)
    varied = _reading_variant(data)
    for key in ("T4.2 2-DOF H-inf nominal", "4.3.4 set 1", "4.3.4 set 2", "H-inf robust", "non-conservative"):
        add(key, "role reading of W_u", varied)
    return tuple(out)
