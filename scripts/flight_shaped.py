"""Section 4.4 part 2 revisited: the 6-DOF loop on the flown guidance with the shaped command (Chapter 4d).

Reads ``data/smooth_guidance.json`` (the flown guidance), ``data/vmc_cases.json`` (the sequential VMC as
published), ``data/scheduling_vertices.json``, ``data/scheduling_set2.json`` and ``data/scheduling_discrete.json``
(controllers and rate);
writes ``data/flight_shaped.json`` (about 2 minutes):

* ``settings``: the criteria (:func:`lvlib.experiments.shaped_flight.criteria`, the window from ``M``), ``M``;
* ``flights[case][name]``: per wind case, every flight of :data:`FLIGHTS` (guidance, command path,
  controller): the verdict with each check's value, bound and margin, the monitors, the terminal miss and its
  decomposition, the error against ``M r`` (diagnostic); case 4 also the histories (every 0.1 s) with the
  guidance beside the command;
* ``command_checks``: on case 4, how closely ``M r`` follows the guidance (continuous ``M`` and the discrete
  ``M`` of the loop's rate, each started at the guidance's attitude and rate at ``t_0``), and the command's
  and the guidance's steps at ``t_0``.

Usage::

    .venv/bin/python scripts/flight_shaped.py
"""
from __future__ import annotations

import time

import control
import numpy as np

import lvlib.flight as lf
from lvlib.experiments import flight_study as fs
from lvlib.experiments import shaped_flight as sf
from lvlib.experiments.provenance import ROOT, provenance, write_json
from lvlib.experiments.tracking import reference_tracking
from lvlib.flight.shaping import reference_model_parameters
from lvlib.models.rigid6 import body_frame6
from lvlib.util.threads import single_thread_blas

#: the flights of every wind case: name -> (guidance, command path, controller)
FLIGHTS: dict[str, tuple[str, str, str]] = {
    "hinf shaped": ("flown", "shaped", "hinf"),
    "hinf2 shaped": ("flown", "shaped", "hinf2"),
    "lqi raw": ("flown", "raw", "lqi"),
    "lqi shaped": ("flown", "shaped", "lqi"),
    "single shaped": ("flown", "shaped", "single"),
    "hinf raw": ("flown", "raw", "hinf"),
    "hinf advanced": ("flown", "advanced", "hinf"),
    "hinf published": ("published", "raw", "hinf"),
}
HISTORY_STEP = 20
HISTORY_CASE = 4


def _vec(a) -> list[float]:
    return [round(float(x), 6) for x in np.asarray(a, float)]


def _verdict(v: lf.Verdict) -> dict:
    return {"passed": v.passed, "failure": v.failure,
            "checks": {k: {"value": float(a), "bound": float(b), "ok": bool(ok), "margin": float(1.0 - a / b)}
                       for k, (a, b, ok) in v.checks.items()}}


def _axes(theta, psi):
    C = body_frame6(np.zeros_like(theta), theta, psi)
    return [np.stack([np.broadcast_to(np.asarray(C[i][j], float), np.shape(theta)) for j in range(3)], axis=-1)
            for i in range(3)]


def _components(plan, theta, psi):
    """Rotation-vector components, frame -> axis (theta, psi), on the frame's transverse axes (independent code)."""
    xf, yf, zf = _axes(plan.theta_frame, plan.psi_frame)
    xa = _axes(theta, psi)[0]
    n = np.cross(xf, xa)
    s = np.linalg.norm(n, axis=1)
    f = np.where(s > 1e-12, np.arctan2(s, np.sum(xf * xa, axis=1)) / np.maximum(s, 1e-300), 1.0)
    n = n * f[:, None]
    return np.stack([np.sum(n * yf, axis=1), np.sum(n * zf, axis=1)])


def command_checks(plan, M) -> dict:
    """How closely M (continuous, and discrete at the loop's rate) maps the command onto the guidance [deg]."""
    turn = plan.t >= plan.t0 - 1e-12
    t = plan.t[turn] - plan.t0
    r = _components(plan, plan.theta_cmd, plan.psi_cmd)[:, turn]
    g = _components(plan, plan.theta_guid, plan.psi_guid)[:, turn]
    out = {}
    for name, sys in (("continuous", control.ss(M)), ("discrete", control.ss(control.c2d(M, plan.dt, "tustin")))):
        err = 0.0
        for j in range(2):
            g1 = np.gradient(g[j], t, edge_order=2)
            if sys.isctime():
                x0 = np.linalg.solve(np.vstack([sys.C, sys.C @ sys.A]), [g[j, 0], g1[0]])
                y = control.forced_response(sys, t, r[j], X0=x0).outputs
            else:   # the state that reproduces the guidance's first two samples, then the recursion
                x0 = np.linalg.lstsq(np.vstack([sys.C, sys.C @ sys.A]), [g[j, 0] - sys.D[0, 0] * r[j, 0],
                                     g[j, 1] - (sys.C @ sys.B)[0, 0] * r[j, 0] - sys.D[0, 0] * r[j, 1]],
                                     rcond=None)[0]
                y = control.forced_response(sys, t, r[j], X0=x0).outputs
            err = max(err, float(np.max(np.abs(np.squeeze(y) - g[j]))))
        out[f"max_error_{name}_deg"] = float(np.degrees(err))
    k0 = int(np.argmax(turn))
    out["command_step_t0_deg"] = float(np.degrees(max(abs(plan.theta_cmd[k0] - plan.theta_cmd[k0 - 1]),
                                                      abs(plan.psi_cmd[k0] - plan.psi_cmd[k0 - 1]))))
    out["guidance_step_t0_deg"] = float(np.degrees(max(abs(plan.theta_guid[k0] - plan.theta_guid[k0 - 1]),
                                                       abs(plan.psi_guid[k0] - plan.psi_guid[k0 - 1]))))
    return out


def fly(case: int, name: str, M) -> tuple[dict, lf.Flight6, lf.FlightSimulator]:
    guidance, path, controller = FLIGHTS[name]
    tic = time.perf_counter()
    sim = sf.simulator(case, controller, guidance, path)
    build = time.perf_counter() - tic
    f = sim.fly()
    t_set = sim.plan.t0 + sim.criteria.settle_after_turn
    out = {"guidance": guidance, "path": path, "controller": controller, "label": sf.CONTROLLER_LABELS[controller],
           "verdict": _verdict(f.verdict), "monitors": {k: float(v) for k, v in f.monitors.items()},
           "t_end": float(f.t[-1]), "build_s": build, "fly_s": f.wall_time,
           "plan_qalpha_max": float(np.max(sim.plan.flight.qalpha[sim.plan.flight.t >= sim.plan.t0 - 1e-9]))}
    if not f.failed:
        md = lf.miss_decomposition(sim.model.scenario, sim.plan, f)
        out["miss"] = {"norms": {k: {"dr": round(a, 4), "dv": round(b, 5)} for k, (a, b) in md.norms().items()}}
        tb = reference_tracking(M, f, t_set).summary()
        out["tracking"] = {k: {"deg": float(np.degrees(v[0])), "t": v[1], "axis": v[2]}
                           for k, v in tb.items() if k != "at_worst"}
        e = np.maximum(np.abs(f.outputs["error_pitch"]), np.abs(f.outputs["error_yaw"]))
        w = f.t >= t_set - 1e-9
        k = int(np.argmax(np.where(w, e, -np.inf)))
        out["worst_error_t"] = float(f.t[k])
    return out, f, sim


def main() -> None:
    single_thread_blas()
    tic = time.perf_counter()
    M = fs.reference_model()
    w, zeta = reference_model_parameters(M)
    cr = sf.criteria()
    flights, histories = {}, {}
    for c in (1, 2, 3, 4):
        flights[str(c)] = {}
        for name in FLIGHTS:
            rec, f, sim = fly(c, name, M)
            flights[str(c)][name] = rec
            if c == HISTORY_CASE:
                h = fs.history(f, HISTORY_STEP)
                idx = np.arange(0, f.t.size, HISTORY_STEP)
                if idx[-1] != f.t.size - 1:
                    idx = np.append(idx, f.t.size - 1)
                h["theta_guid"] = [round(float(x), 5) for x in np.degrees(sim.plan.theta_guid[idx])]
                h["psi_guid"] = [round(float(x), 5) for x in np.degrees(sim.plan.psi_guid[idx])]
                histories[name] = h
            v = rec["verdict"]
            print(f"case {c} {name:15s} passed {v['passed']!s:5s} " + " ".join(
                f"{k} {100 * x['margin']:+.0f}%" for k, x in v["checks"].items()) + f" {v['failure']}", flush=True)
    checks = command_checks(sf.plan(HISTORY_CASE, "flown", "shaped"), M)
    print("command checks", checks, flush=True)
    settings = {"criteria": {"attitude_error_max": cr.attitude_error_max, "settle_after_turn": cr.settle_after_turn,
                             "qalpha_max": cr.qalpha_max, "actuator_use_max": cr.actuator_use_max,
                             "bending_max": cr.bending_max, "divergence": cr.divergence},
                "reference_model": {"w": w, "zeta": zeta}, "flights": {k: list(v) for k, v in FLIGHTS.items()},
                "history_step": HISTORY_STEP, "history_case": HISTORY_CASE, "rate_hz": fs.flight_rate()}
    wall = time.perf_counter() - tic
    write_json(ROOT / "data" / "flight_shaped.json",
               dict(flights=flights, histories=histories, command_checks=checks, wall_time=wall),
               provenance(__file__, settings=settings))
    print(f"wrote data/flight_shaped.json in {wall:.0f} s")


if __name__ == "__main__":
    main()
