"""Smooth guidance (Chapters 2-3): the lexicographic smoothness stage of the yardstick, and the flown guidance.

Reads ``data/flyable_guidance.json`` (the yardstick's and the flyable guidance of each wind case) and writes
``data/smooth_guidance.json`` (about 5 minutes):

* ``cases[c].yardstick``: the yardstick re-solved from its own guidance (the min-max stage), its cost and
  command metrics (:func:`lvlib.trajectory.smooth.command_metrics`);
* ``cases[c].curve``: the smoothness stage (:func:`lvlib.trajectory.smooth.solve_lexicographic`, commands
  linear between grid points, the yardstick's problem) for every epsilon of
  :data:`lvlib.experiments.smooth_study.EPSILONS`;
* ``cases[c].smoothed_yardstick``: the one with the book's epsilon, with its guidance;
* ``cases[c].flown``: the flown guidance (attitude and rate as states, acceleration bounded by
  :data:`~lvlib.experiments.smooth_study.ACC_MAX`, continuous with the vertical flight): the min-max stage
  from every start (gravity turns of the reference multi-start, the yardstick, the flyable guidance), the
  smoothness stage from the best, its guidance;
* ``cases[c].variants``: the same form without the acceleration bound, with other bounds, and with the
  start at t_0 left free within eq. 3.34-3.35 (what continuity at t_0 costs);
* ``calm``: case 1 in the vertical plane (psi = 0 imposed), the velocity budgets of the yawing and the
  planar optimum, the mirror image of the smoothed yardstick, and the specific-impulse what-if.

Usage::

    .venv/bin/python scripts/smooth_guidance.py
"""
from __future__ import annotations

import time
from dataclasses import asdict, replace

import numpy as np

from lvlib.experiments.provenance import ROOT, provenance, write_json
from lvlib.experiments.smooth_study import ACC_MAX, ACC_VARIANTS, EPSILON, EPSILONS, WINDOW, smooth_record
from lvlib.experiments.vmc_study import (
    TABLE_3_3_CASES,
    YARDSTICK_OPTIONS,
    flown_result,
    flyable_guidance,
    reference_starts,
    yardstick_guidance,
)
from lvlib.trajectory.guess import gravity_turn
from lvlib.trajectory.problem import TrajectoryProblem
from lvlib.trajectory.reference import reference_grid, solve_reference
from lvlib.trajectory.result import Guidance, reintegrate
from lvlib.trajectory.smooth import (
    VERTICAL_END,
    SmoothOptions,
    command_metrics,
    delta_v_budget,
    solve_lexicographic,
    solve_minmax_attitude,
)

ATT = SmoothOptions(form="attitude")
#: specific impulses of the what-if [s] (the scenario's is 290 s)
ISP_WHATIF = (289.0, 290.0, 291.0, 292.0, 293.0)
#: the share of the flight at high dynamic pressure that the velocity budget splits out (Q >= this x max Q)
HIGH_Q = 0.5


def metrics(guidance, problem) -> dict:
    return asdict(command_metrics(guidance, problem.rate_max, window=WINDOW))


def row(res, problem, **extra) -> dict:
    rei = res.reintegration
    out = dict(success=bool(res.success), message=res.message, epigraph_cost=res.info.get("epigraph_cost"),
               cost_reint=None if rei is None else rei.cost, pos_error=None if rei is None else rei.pos_error,
               vel_error=None if rei is None else rei.vel_error, terminal_ok=bool(res.terminal_ok),
               iterations=int(res.iterations), solver_time=float(res.solver_time), wall_time=float(res.wall_time),
               smoothness=res.info.get("smoothness"), start=res.info.get("start"),
               metrics=metrics(res.guidance, problem))
    out.update(extra)
    return out


def budget(flight, g) -> dict:
    b = asdict(delta_v_budget(flight, g))
    m = np.asarray(flight.mass, float)
    high = np.asarray(flight.q, float) >= HIGH_Q * float(np.max(flight.q))
    loss_rate = np.asarray(flight.thrust, float) / m * (1.0 - np.cos(np.asarray(flight.alpha_t, float)))
    b["steering_loss_high_q"] = float(np.trapezoid(np.where(high, loss_rate, 0.0), flight.t))
    b["max_qalpha"] = float(np.max(flight.qalpha))
    return b


def flown_starts(problem, case):
    """The starts of the flown guidance's min-max stage: (name, TrajectoryResult)."""
    out = [("yardstick guidance", flown_result(problem, yardstick_guidance(case), "yardstick guidance")),
           ("flyable guidance (sequential VMC as published + polish)",
            flown_result(problem, flyable_guidance(case), "flyable guidance"))]
    tk = reference_grid(problem, YARDSTICK_OPTIONS.n_intervals)
    for st in reference_starts(problem):
        if st.guess is not None and st.name.startswith("gravity turn"):
            _, _, th, ps = st.guess
            out.append((st.name, flown_result(problem, Guidance(tk, th, ps, kind="linear"), st.name)))
    return out


def main() -> None:
    tic = time.perf_counter()
    cases = {}
    for c in TABLE_3_3_CASES:
        P = TrajectoryProblem.from_case(c)
        y_guid = yardstick_guidance(c)
        base = solve_reference(P, YARDSTICK_OPTIONS, warm=flown_result(P, y_guid), label="yardstick guidance")
        rec = dict(yardstick=row(base, P, recorded_metrics=metrics(y_guid, P)))
        curve = []
        for eps in EPSILONS:
            r = solve_lexicographic(P, base, eps)
            curve.append(row(r, P, epsilon=eps, J1=r.info["J1"], smoothness_base=r.info["smoothness_base"]))
            if eps == EPSILON:
                rec["smoothed_yardstick"] = dict(curve[-1], guidance=smooth_record(r.guidance))
                smoothed = r
            print(f"case {c} eps {eps:.3f}: {r.message[:16]} load {r.info['epigraph_cost']:.1f} "
                  f"smoothness {r.info['smoothness']:.1f} (from {r.info['smoothness_base']:.1f})", flush=True)
        rec["curve"] = curve
        # the flown guidance: min-max stage from every start, smoothness stage from the best
        stage1 = []
        best = None
        for name, warm in flown_starts(P, c):
            a = solve_minmax_attitude(P, warm, ATT, attitude0=VERTICAL_END, acc_max=ACC_MAX, label=name)
            stage1.append(row(a, P))
            ok = a.success and a.terminal_ok
            if ok and (best is None or a.info["epigraph_cost"] < best.info["epigraph_cost"]):
                best = a
            print(f"case {c} flown, min-max from {name}: {a.message[:16]} {a.info['epigraph_cost']:.1f}", flush=True)
        s = solve_lexicographic(P, best, EPSILON, ATT)
        rec["flown"] = dict(row(s, P, J1=s.info["J1"], smoothness_base=s.info["smoothness_base"],
                                acc_max=ACC_MAX, base_start=best.info["start"]),
                            guidance=smooth_record(s.guidance), stage1=stage1)
        # flown-guidance curve against epsilon, and the variants (from the same best start)
        rec["flown_curve"] = [row(solve_lexicographic(P, best, e, ATT), P, epsilon=e) for e in (0.001, 0.005, 0.02)]
        warm = dict(flown_starts(P, c))[best.info["start"]]
        variants = []
        for name, a0, am in [("start free within eq. 3.34-3.35, acceleration unbounded", None, None)] + [
                (f"continuous at t_0, acceleration {'unbounded' if am is None else f'<= {np.rad2deg(am):.2f} deg/s^2'}",
                 VERTICAL_END, am) for am in ACC_VARIANTS]:
            a = solve_minmax_attitude(P, warm, ATT, attitude0=a0, acc_max=am, label=best.info["start"])
            v = solve_lexicographic(P, a, EPSILON, ATT)
            variants.append(row(v, P, name=name, acc_max=am, start_free=a0 is None, J1=a.info["epigraph_cost"],
                                J1_success=bool(a.success)))
            print(f"case {c} variant {name}: {a.info['epigraph_cost']:.1f} -> {v.info['epigraph_cost']:.1f}",
                  flush=True)
        rec["variants"] = variants
        if c == 1:
            g = P.scenario.mission.g
            mirror = reintegrate(P.scenario, Guidance(smoothed.guidance.t_nodes, smoothed.guidance.theta,
                                                      -np.asarray(smoothed.guidance.psi), kind="linear"))
            planar = solve_reference(P, replace(YARDSTICK_OPTIONS, yaw="zero"), label="cold, psi = 0 imposed")
            calm = dict(mirror_cost=mirror.cost, smoothed_cost=smoothed.reintegration.cost,
                        planar=row(planar, P), budget_yawing=budget(base.reintegration.flight, g),
                        budget_planar=budget(planar.reintegration.flight, g),
                        budget_flown=budget(s.reintegration.flight, g), high_q=HIGH_Q)
            whatif = []
            for isp in ISP_WHATIF:
                sc = replace(P.scenario, vehicle=replace(P.scenario.vehicle, isp=isp))
                Pi = replace(P, scenario=sc)
                tk = reference_grid(Pi, YARDSTICK_OPTIONS.n_intervals)
                free = [solve_reference(Pi, YARDSTICK_OPTIONS, label=f"gravity turn, kick 3.5 deg, yaw {y:+g} deg",
                                        guess=gravity_turn(sc, tk, np.deg2rad(3.5), yaw_amplitude=np.deg2rad(y)))
                        for y in (5.0, -5.0)]
                free = [r for r in free if r.success and r.terminal_ok]
                zero = solve_reference(Pi, replace(YARDSTICK_OPTIONS, yaw="zero"), label="cold, psi = 0 imposed")
                fb = min(free, key=lambda r: r.reintegration.cost) if free else None
                whatif.append(dict(isp=isp, free=None if fb is None else row(fb, Pi),
                                   planar=row(zero, Pi) if zero.success and zero.terminal_ok else None,
                                   budget_planar=budget(zero.reintegration.flight, g) if zero.reintegration else None))
                print(f"isp {isp}: free {'-' if fb is None else round(fb.reintegration.cost, 1)}, "
                      f"planar {zero.message[:16]}", flush=True)
            calm["isp_whatif"] = whatif
            cases_calm = calm
        cases[str(c)] = rec
    settings = dict(epsilon=EPSILON, epsilons=list(EPSILONS), acc_max=ACC_MAX, acc_variants=list(ACC_VARIANTS),
                    window=WINDOW, isp_whatif=list(ISP_WHATIF), attitude_options=asdict(ATT),
                    yardstick_options=asdict(YARDSTICK_OPTIONS), vertical_end=list(VERTICAL_END))
    wall = time.perf_counter() - tic
    write_json(ROOT / "data" / "smooth_guidance.json", dict(cases=cases, calm=cases_calm, wall_time=wall),
               provenance(__file__, settings=settings))
    print(f"wrote data/smooth_guidance.json in {wall:.0f} s")


if __name__ == "__main__":
    main()
