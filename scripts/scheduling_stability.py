"""Section 4.4 part 1, stability of the scheduled loop beyond frozen time, in the form the flight uses: sampled
at the controller rate (ZOH, one sample of delay), plant and controller both varying.

Reads ``data/scheduling_vehicle.json``, ``data/scheduling_vertices.json`` (the set-1 vertices, the flight's
controller), ``data/scheduling_discrete.json`` (the flight's rate) and ``data/scheduling_set2.json`` (the
set-2 vertices) and writes ``data/scheduling_stability.json`` (about 3 minutes):

* ``frozen``: the largest spectral radius of the per-step closed-loop matrices over the flight;
* ``transition``: the transition matrix from lift-off to the end and its largest 2-norm over
  sub-intervals starting every second (:func:`lvlib.scheduling.stability.transition_growth`), both sets;
* ``lmi``: a common quadratic Lyapunov function (:func:`lvlib.scheduling.stability.common_lyapunov`,
  CVXPY + Clarabel) over spans of the flight, on a grid every :data:`GRID_S` seconds refined by cuts: each
  solution is checked at every step of its span (:func:`lvlib.scheduling.stability.lyapunov_decrease`)
  and the worst steps are added to the grid until the check passes or the LMI is infeasible.

Usage::

    .venv/bin/python scripts/scheduling_stability.py
"""
from __future__ import annotations

import time

import numpy as np

from lvlib.experiments import scheduling_study as ss
from lvlib.experiments.provenance import provenance, read_json, write_json
from lvlib.scheduling.polytopic import polytopic_controller
from lvlib.scheduling.stability import (
    ClosedLoopSteps,
    closed_loop_steps,
    common_lyapunov,
    lyapunov_decrease,
    transition_growth,
)
from lvlib.util.report import print_table
from lvlib.util.threads import single_thread_blas

GRID_S = 5.0          # initial LMI grid [s]
DECAY = 0.01          # decay rate required of V [1/s] (the slowest frozen mode decays at 0.03-0.2 /s)
COND_MAX = 1e4        # bound on the condition number of P (P >= I, in the Lyapunov-scaled coordinates)
COND_MAX_WIDE = 1e6   # the same, relaxed, for the spans found infeasible
MAX_CUTS = 8          # refinement rounds
CUTS_PER_ROUND = 6    # worst steps added per round
SPANS = ((45.0, 75.0), (30.0, 90.0), (15.0, 105.0), (15.0, 125.0), (5.0, 125.0), (0.0, 125.0))
START_EVERY_S = 1.0   # sub-intervals of the transition matrix start every second
STRIDE = 10           # and their ends are checked every 10 steps


def _span(S: ClosedLoopSteps, a: float, b: float) -> ClosedLoopSteps:
    idx = np.nonzero((S.t >= a - 1e-9) & (S.t <= b + 1e-9))[0]
    return ClosedLoopSteps(S.t[idx], S.dt, S.Phi[idx], S.T, S.scaling, S.t_ref, S.n_plant, S.n_controller)


def _grid(S: ClosedLoopSteps, idx: np.ndarray) -> ClosedLoopSteps:
    return ClosedLoopSteps(S.t[idx], S.dt, S.Phi[idx], S.T, S.scaling, S.t_ref, S.n_plant, S.n_controller)


def lmi_span(S: ClosedLoopSteps, cond_max: float) -> dict:
    """The LMI over one span: grid every GRID_S s, cut in the worst steps until every step checks."""
    every = int(round(GRID_S / S.dt))
    idx = np.unique(np.r_[np.arange(0, S.t.size, every), S.t.size - 1])
    rounds = []
    for _ in range(MAX_CUTS + 1):
        r = common_lyapunov(_grid(S, idx), decay=DECAY, cond_max=cond_max)
        rec = {"n_grid": int(idx.size), "status": r.status, "feasible": r.feasible, "solve_s": r.solve_s}
        if not np.all(np.isfinite(r.P)):
            rounds.append(rec)
            break
        d = lyapunov_decrease(S, r.P)
        rec.update({"max_rate": float(d.max()), "max_rate_t": float(S.t[int(np.argmax(d))]),
                    "cond_P": float(np.linalg.cond(r.P))})
        rounds.append(rec)
        if r.feasible and d.max() < 0:
            break
        worst = np.argsort(d)[::-1]
        new = [k for k in worst if np.min(np.abs(idx - k)) > 20][:CUTS_PER_ROUND]
        idx = np.unique(np.r_[idx, new])
    last = rounds[-1]
    verified = bool(last["feasible"] and last.get("max_rate", 1.0) < 0)
    return {"t0": float(S.t[0]), "t1": float(S.t[-1]), "cond_max": cond_max, "decay": DECAY, "verified": verified,
            "infeasible": last["status"] == "infeasible", "rounds": rounds, "n_steps": int(S.t.size)}


def main() -> None:
    tic = time.perf_counter()
    fl = ss.flight_from_payload(read_json("data/scheduling_vehicle.json")["flight"])
    vd = read_json("data/scheduling_vertices.json")
    rate = float(read_json("data/scheduling_discrete.json")["chosen_rate"])
    s2 = read_json("data/scheduling_set2.json")
    plant = ss.study_plant(fl)
    dt = 1.0 / rate
    scheds = {"set1": polytopic_controller([ss.controller_from_payload(v["K"]) for v in vd["hinf"]],
                                           vd["vertex_times"]),
              "set2": polytopic_controller([ss.controller_from_payload(v["K"]) for v in s2["set2"]],
                                           s2["vertex_times"])}
    out: dict = {"rate_hz": rate, "t_range": list(plant.t_range), "scaling": {}, "frozen": {}, "transition": {}}
    with single_thread_blas():
        steps = {}
        for k, K in scheds.items():
            S = closed_loop_steps(plant, K, dt)
            steps[k] = S
            rho = S.spectral_radius()
            out["scaling"][k] = {"kind": S.scaling, "t_ref": S.t_ref, "cond_T": float(np.linalg.cond(S.T)),
                                 "order": S.order}
            out["frozen"][k] = {"max_radius": float(rho.max()), "max_radius_t": float(S.t[int(np.argmax(rho))]),
                                "slowest_decay_per_s": float(-np.log(rho.max()) / dt)}
            t0 = time.perf_counter()
            g = transition_growth(S, start_every=int(round(START_EVERY_S / dt)), stride=STRIDE)
            i = int(np.argmax(g.max_norm))
            out["transition"][k] = {"full": g.full, "worst": g.worst, "worst_from": float(g.t_start[i]),
                                    "worst_to": float(g.max_at[i]), "t_start": g.t_start.tolist(),
                                    "max_norm": g.max_norm.tolist(), "end_norm": g.end_norm.tolist(),
                                    "seconds": time.perf_counter() - t0}
        lmi = []
        S = steps["set1"]
        for a, b in SPANS:
            res = lmi_span(_span(S, a, b), COND_MAX)
            if res["infeasible"]:
                res["relaxed"] = lmi_span(_span(S, a, b), COND_MAX_WIDE)
            lmi.append(res)
            print(f"LMI {a:.0f}-{b:.0f} s: verified {res['verified']}, infeasible {res['infeasible']}, "
                  f"{len(res['rounds'])} rounds, grid {res['rounds'][-1]['n_grid']}", flush=True)
    out["lmi"] = lmi
    out["lmi_settings"] = {"grid_s": GRID_S, "decay": DECAY, "cond_max": COND_MAX, "cond_max_wide": COND_MAX_WIDE,
                           "max_cuts": MAX_CUTS, "cuts_per_round": CUTS_PER_ROUND, "solver": "CLARABEL",
                           "spans": [list(s) for s in SPANS]}
    out["transition_settings"] = {"start_every_s": START_EVERY_S, "stride": STRIDE}
    rows = [(k, out["frozen"][k]["max_radius"], out["transition"][k]["full"], out["transition"][k]["worst"],
             out["transition"][k]["worst_from"], out["transition"][k]["worst_to"]) for k in scheds]
    print_table(rows, ["set", "max radius", "||Phi(tf,0)||", "worst", "from s", "to s"],
                ["", ".6f", ".2e", ".2f", ".1f", ".1f"])
    out["timing_s"] = {"total": time.perf_counter() - tic}
    path = write_json("data/scheduling_stability.json", out,
                      provenance(__file__, settings={**out["lmi_settings"], **out["transition_settings"]}))
    print(f"wrote {path} in {time.perf_counter() - tic:.0f} s")


if __name__ == "__main__":
    main()
