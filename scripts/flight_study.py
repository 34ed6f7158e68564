"""Section 4.4 part 2: the 6-DOF closed-loop flights of the case-4 guidance (Fig. 4.27) and their checks.

Reads ``data/scheduling_vertices.json``, ``data/scheduling_discrete.json`` (the controllers and rate
of part 1) and ``data/flyable_guidance.json`` (the guidance of Chapter 3); writes
``data/flight_case4.json`` (about 2 minutes, most of it compiling the step at three step sizes):

* ``plan``: the guidance flown open loop through the 3-DOF model (eq. 3.18) from lift-off: attitude,
  Q alpha_T, terminal state and miss;
* ``flights``: for each controller of :data:`lvlib.experiments.flight_study.CONTROLLERS`, the nominal
  flight in wind case 4 (histories every 0.1 s, monitors, the verdict against
  :data:`lvlib.flight.CRITERIA`, the terminal miss and its decomposition, build and flight times);
* ``published``: the published sequential-VMC result of case 4 (20 nodes, not polished) flown
  through eq. 3.18 and with the scheduled H-infinity controller;
* ``cases``: the scheduled H-infinity controller in each wind case of section 3.3, flying that case's
  flyable guidance (monitors, verdict, miss decomposition);
* ``convergence``: the scheduled H-infinity flight at 1, 2 and 4 RK4 steps per controller sample;
* ``why`` (this book's analysis of why the flights fail their criteria): per controller, where the
  largest settled pointing error and the largest demanded gimbal rate occur, the pointing error split
  into the reference model's designed lag and the tracking error against the reference model's
  response (:func:`lvlib.experiments.tracking.reference_tracking`), the command's own rate and corners;
* ``handover``: the ramped hand-over variant (:func:`lvlib.experiments.flight_study.ramped_simulator`,
  at the command-rate bound of Chapter 3) flown with the same controllers and criteria.

Usage::

    .venv/bin/python scripts/flight_study.py
"""
from __future__ import annotations

import time

import control
import numpy as np

import lvlib.flight as lf
from lvlib.experiments import flight_study as fs
from lvlib.experiments.provenance import provenance, write_json
from lvlib.experiments.tracking import reference_tracking
from lvlib.experiments.vmc_study import table33_cell
from lvlib.util.report import print_table
from lvlib.util.threads import single_thread_blas

STEPS = ((2, 1), (4, 2), (8, 4))     # (actuator/mode RK4 steps, rigid-body RK4 steps) per sample
HISTORY_STEP = 20
#: the window and decimation of the recorded reference-model histories (the figure of the analysis)
WHY_WINDOW = (8.0, 40.0)
WHY_STEP = 10


def _vec(a) -> list[float]:
    return [round(float(x), 6) for x in np.asarray(a, float)]


def _verdict(v: lf.Verdict) -> dict:
    return {"passed": v.passed, "failure": v.failure,
            "checks": {k: {"value": float(a), "bound": float(b), "ok": bool(ok)} for k, (a, b, ok) in v.checks.items()}}


def _miss(md: lf.MissDecomposition) -> dict:
    return {"parts": {k: {"dr": _vec(a), "dv": _vec(b)} for k, (a, b) in md.parts().items()},
            "norms": {k: {"dr": round(a, 4), "dv": round(b, 5)} for k, (a, b) in md.norms().items()},
            "r": {k: _vec(v) for k, v in md.r.items()}, "v": {k: _vec(v) for k, v in md.v.items()},
            "dt_3dof": md.dt_3dof}


def _flight(sim: lf.FlightSimulator, flight: lf.Flight6, build_s: float) -> dict:
    sc = sim.model.scenario
    out = {"controller": flight.controller, "order": sim.n_controller, "backend": flight.backend,
           "monitors": {k: float(v) for k, v in flight.monitors.items()}, "verdict": _verdict(flight.verdict),
           "history": fs.history(flight, HISTORY_STEP), "build_s": build_s, "fly_s": flight.wall_time,
           "t_end": float(flight.t[-1])}
    if not flight.failed:
        out["miss"] = _miss(lf.miss_decomposition(sc, sim.plan, flight))
        out["r_end"], out["v_end"] = _vec(flight.r[-1]), _vec(flight.v[-1])
    return out


def _ramp_lag_time(M) -> float:
    """Steady lag of M behind a unit ramp [s]: -M'(0) / M(0) of the transfer function."""
    num, den = (np.asarray(c, float).ravel() for c in control.tfdata(control.tf(M))[:2])
    n0, n1 = num[-1], (num[-2] if num.size > 1 else 0.0)
    d0, d1 = den[-1], (den[-2] if den.size > 1 else 0.0)
    return float(d1 / d0 - n1 / n0)


def _argmax_after(t, a, t_from):
    w = t >= t_from - 1e-9
    k = int(np.argmax(np.where(w, a, -np.inf)))
    return float(a[k]), float(t[k])


def _why(flight: lf.Flight6, plan: lf.CommandPlan, M, history: bool) -> dict:
    """Where and why one flight misses the criteria (degrees, seconds)."""
    t, o = flight.t, flight.outputs
    t_set = plan.t0 + lf.CRITERIA.settle_after_turn
    tb = reference_tracking(M, flight, t_set)
    sm = tb.summary()
    e_set = np.maximum(np.abs(o["error_pitch"]), np.abs(o["error_yaw"]))
    err, t_err = _argmax_after(t, e_set, t_set)
    k = int(np.argmin(np.abs(t - t_err)))
    ch = int(np.abs(tb.error_command[1, k]) > np.abs(tb.error_command[0, k]))
    rate_cmd = np.maximum(np.abs(o["rate_cmd_y"]), np.abs(o["rate_cmd_z"]))
    rate = np.max(np.abs(flight.delta_rate), axis=1)
    rc, t_rc = _argmax_after(t, rate_cmd, 0.0)
    rf, t_rf = _argmax_after(t, rate, 0.0)
    after = t > plan.t0 + 1e-9
    cmd_rate = np.maximum(np.abs(np.diff(flight.theta_cmd)), np.abs(np.diff(flight.psi_cmd))) / plan.dt
    r_rate = np.max(np.abs(np.diff(tb.r, axis=1)), axis=0) / plan.dt
    w = t[1:] >= t_set
    out = {"t_settle": t_set,
           "error_settled_deg": float(np.degrees(err)), "error_settled_t": t_err, "error_settled_axis":
               ("pitch", "yaw")[ch],
           "at_worst_deg": {"error_command": float(np.degrees(tb.error_command[ch, k])),
                            "lag": float(np.degrees(tb.lag[ch, k])),
                            "error_reference": float(np.degrees(tb.error_reference[ch, k]))},
           "max_error_reference_deg": float(np.degrees(sm["error_reference"][0])),
           "max_error_reference_t": sm["error_reference"][1], "max_error_reference_axis": sm["error_reference"][2],
           "max_lag_deg": float(np.degrees(sm["lag"][0])), "max_lag_t": sm["lag"][1],
           "rate_cmd_deg_s": float(np.degrees(rc)), "rate_cmd_t": t_rc,
           "rate_flown_deg_s": float(np.degrees(rf)), "rate_flown_t": t_rf,
           "cmd_rate_max_deg_s": float(np.degrees(np.max(cmd_rate[after[1:] & (t[1:] > plan.t0 + plan.dt)]))),
           "ref_rate_max_deg_s": float(np.degrees(np.max(r_rate[w]))),
           "handover_step_deg": [float(np.degrees(plan.theta_cmd[np.searchsorted(plan.t, plan.t0 - 1e-9)])),
                                 float(np.degrees(plan.psi_cmd[np.searchsorted(plan.t, plan.t0 - 1e-9)]))]}
    if history:
        sel = np.nonzero((t >= WHY_WINDOW[0] - 1e-9) & (t <= WHY_WINDOW[1] + 1e-9))[0][::WHY_STEP]
        out["history"] = {"t": [round(float(x), 4) for x in t[sel]]}
        for name, a in (("r", tb.r), ("m", tb.m), ("y", tb.y)):
            for c, axis in enumerate(("pitch", "yaw")):
                out["history"][f"{name}_{axis}"] = [round(float(x), 5) for x in np.degrees(a[c, sel])]
    return out


def _guidance_corners(g) -> dict:
    """The guidance's slopes between nodes and their largest change at a node (deg/s)."""
    tn = np.asarray(g.t_nodes, float)
    slopes = np.stack([np.diff(np.degrees(g.theta)) / np.diff(tn), np.diff(np.degrees(g.psi)) / np.diff(tn)])
    return {"node_spacing_s": float(np.median(np.diff(tn))), "slope_max_deg_s": float(np.max(np.abs(slopes))),
            "slope_change_max_deg_s": float(np.max(np.abs(np.diff(slopes, axis=1)))),
            "at_rate_bound_frac": float(np.mean(np.abs(slopes) > 0.99 * np.degrees(fs.HANDOVER_RATE)))}


def _plan_record(plan: lf.CommandPlan, sc) -> dict:
    f = plan.flight
    k = np.arange(0, f.t.size, 2)
    return {"t": _vec(f.t[k]), "theta": _vec(np.degrees(f.theta[k])), "psi": _vec(np.degrees(f.psi[k])),
            "qalpha": _vec(f.qalpha[k]), "alpha_t": _vec(np.degrees(f.alpha_t[k])),
            "r_end": _vec(f.r[-1]), "v_end": _vec(f.v[-1]),
            "pos_miss": float(np.linalg.norm(f.r[-1] - sc.r_f)), "vel_miss": float(np.linalg.norm(f.v[-1] - sc.v_f)),
            "qalpha_max": float(np.max(f.qalpha))}


def main() -> None:
    sc = fs.scenario()
    payload: dict = {"rate_hz": fs.flight_rate(), "criteria": {k: getattr(lf.CRITERIA, k) for k in (
        "attitude_error_max", "settle_after_turn", "divergence", "qalpha_max", "actuator_use_max", "bending_max")},
        "actuator": {k: getattr(lf.ACTUATOR, k) for k in ("omega", "zeta", "delta_max", "rate_max")},
        "sensor_station": lf.SENSOR.station, "t0": sc.t0, "tf": sc.tf, "r_f": _vec(sc.r_f), "v_f": _vec(sc.v_f)}
    plan = fs.case4_plan()
    payload["plan"] = _plan_record(plan, sc)
    payload["flights"] = {}
    sims, flown = {}, {}
    for name in fs.CONTROLLERS:
        tic = time.perf_counter()
        sim = fs.case4_simulator(name)
        build = time.perf_counter() - tic
        sims[name] = sim
        f = sim.fly()
        flown[name] = f
        payload["flights"][name] = _flight(sim, f, build)
        print(f"{name}: passed {f.verdict.passed}; {'; '.join(f.verdict.reasons) or 'all checks met'} "
              f"(build {build:.1f} s, flight {f.wall_time:.2f} s)")

    # the published sequential-VMC result beside the flyable guidance
    tic = time.perf_counter()
    _, res = table33_cell("published", fs.WIND_CASE, 20)
    solve_s = time.perf_counter() - tic
    pub = {"solve_s": solve_s, "success": bool(res.success), "kind": res.guidance.kind,
           "n_nodes": len(res.guidance.t_nodes)}
    try:
        pplan = lf.command_plan(sc, res.guidance, plan.dt)
        pub["plan"] = _plan_record(pplan, sc)
        hsim = sims["hinf"]
        psim = lf.FlightSimulator(hsim.model, pplan, hsim.controller, hsim.options)
        pf = psim.fly()
        pub["flight"] = _flight(psim, pf, 0.0)
        print(f"published sVMC: plan miss {pub['plan']['pos_miss']:.0f} m / {pub['plan']['vel_miss']:.1f} m/s, "
              f"6-DOF passed {pf.verdict.passed}; {'; '.join(pf.verdict.reasons)}")
    except ValueError as err:             # a guidance that leaves the model's range: recorded, not dropped
        pub["error"] = str(err)
        print(f"published sVMC: {err}")
    payload["published"] = pub

    # the four wind cases, each with its own flyable guidance
    payload["cases"] = {}
    for case in (1, 2, 3, 4):
        tic = time.perf_counter()
        csim = fs.case_simulator(case, "hinf")
        build = time.perf_counter() - tic
        f = csim.fly()
        rec = _flight(csim, f, build)
        rec.pop("history")
        rec["plan"] = {k: v for k, v in _plan_record(csim.plan, csim.model.scenario).items()
                       if not isinstance(v, list) or k in ("r_end", "v_end")}
        payload["cases"][str(case)] = rec
        print(f"case {case}: passed {f.verdict.passed}; {'; '.join(f.verdict.reasons) or 'all checks met'}")

    # why the flights fail their criteria (this book's analysis): reference model and hand-over
    M = fs.reference_model()
    num, den = (np.asarray(c, float).ravel().tolist() for c in control.tfdata(M)[:2])
    why = {"reference_model": {"num": num, "den": den, "ramp_lag_s": _ramp_lag_time(M)},
           "guidance": _guidance_corners(plan.guidance), "window": list(WHY_WINDOW), "flights": {}}
    for name in fs.CONTROLLERS:
        why["flights"][name] = _why(flown[name], plan, M, history=(name == "hinf"))
    payload["why"] = why
    ho = {"rate_deg_s": float(np.degrees(fs.HANDOVER_RATE)),
          "basis": "the command-rate bound of Chapter 3 (lvlib.trajectory.problem.RATE_MAX)",
          "join_t": list(lf.handover_join_times(plan, fs.HANDOVER_RATE)), "flights": {}}
    for name in fs.CONTROLLERS:
        rsim = lf.FlightSimulator(sims[name].model, lf.ramped_handover(plan, fs.HANDOVER_RATE), sims[name].controller,
                                  sims[name].options)
        f = rsim.fly()
        ho["flights"][name] = {"monitors": {k: float(v) for k, v in f.monitors.items()},
                               "verdict": _verdict(f.verdict), "t_end": float(f.t[-1]),
                               "why": _why(f, rsim.plan, M, history=(name == "hinf"))}
        print(f"ramped hand-over, {name}: passed {f.verdict.passed}; "
              f"{'; '.join(f.verdict.reasons) or 'all checks met'}")
    payload["handover"] = ho

    # step halving (the controller rate is part of the design and stays)
    conv = []
    base = sims["hinf"]
    for s, r in STEPS:
        tic = time.perf_counter()
        same = (s, r) == (base.options.substeps, base.options.rigid_steps)
        sim = base if same else lf.FlightSimulator(base.model, base.plan, base.controller,
                                                   lf.FlightOptions(substeps=s, rigid_steps=r))
        build = time.perf_counter() - tic
        f = sim.fly()
        conv.append({"substeps": s, "rigid_steps": r, "h_ms": 1e3 * base.plan.dt / s,
                     "h_rigid_ms": 1e3 * base.plan.dt / r,
                     "monitors": {k: float(v) for k, v in f.monitors.items()},
                     "r_end": _vec(f.r[-1]), "v_end": _vec(f.v[-1]), "fly_s": f.wall_time, "build_s": build})
    payload["convergence"] = conv
    rows = [(c["h_ms"], c["h_rigid_ms"], c["monitors"]["qalpha"], np.degrees(c["monitors"]["error_settled"]),
             np.degrees(c["monitors"]["rate_y"]), c["fly_s"]) for c in conv]
    print_table(rows, ["h fast ms", "h rigid ms", "max Qa", "err deg", "rate deg/s", "fly s"],
                [".3f", ".2f", ".3f", ".5f", ".5f", ".2f"], title="step halving")
    out = write_json("data/flight_case4.json", payload,
                     provenance(__file__, settings={"steps": [list(x) for x in STEPS], "history_step": HISTORY_STEP,
                                                    "options": {"substeps": lf.FlightOptions().substeps,
                                                                "rigid_steps": lf.FlightOptions().rigid_steps,
                                                                "chunk": lf.FlightOptions().chunk}}))
    print(f"wrote {out}")


if __name__ == "__main__":
    with single_thread_blas():
        main()
