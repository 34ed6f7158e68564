"""Speed of the 6-DOF closed-loop flight: what a user waits for, and the step alone.

Writes ``data/flight_bench.json`` (about 1.5 minutes):

* ``cold_build_s``: building the scheduled H-infinity simulator with an empty compile cache (the step
  generated as C and compiled once);
* ``warm_build_s``: the same with the compiled library cached (every later run), medians;
* ``plan_s``, ``controller_s``: the command plan (the guidance flown through eq. 3.18) and sampling
  the scheduled controller at every step, medians;
* ``fly_s``: one whole closed-loop flight from lift-off to t_f (histories at every sample), medians;
  ``step_us``: that time per controller sample; ``fly_reference_s``: the same flight stepped the
  former way (CasADi's Python call per chunk, ``FlightSimulator._fly_reference``: the same numbers),
  timed in turn with ``fly_s`` (the two alternate, so a drift of the machine's speed hits both);
* ``batch``: ``fly_batch`` of N flights (summaries only): time per flight;
* ``first_flight_s``: a new user's first flight: cold build + plan + controller + flight.

Usage::

    .venv/bin/python scripts/bench_flight.py              # writes data/flight_bench.json
    .venv/bin/python scripts/bench_flight.py --no-write   # prints only
"""
from __future__ import annotations

import argparse
import os
import tempfile
import time

import numpy as np

import lvlib.flight as lf
from lvlib.experiments import flight_study as fs
from lvlib.experiments.provenance import provenance, write_json
from lvlib.util.report import print_table
from lvlib.util.threads import single_thread_blas

REPEATS = 5
N_BATCH = 8
TARGET_FLY_S = 2.0


def _median(f, n=REPEATS):
    ts = []
    out = None
    for _ in range(n):
        tic = time.perf_counter()
        out = f()
        ts.append(time.perf_counter() - tic)
    return float(np.median(ts)), ts, out


def _median_pair(f, g, n=REPEATS):
    """Medians and all times of ``f`` and ``g`` called in turn (f g f g ...), and ``f``'s last result."""
    tf, tg = [], []
    out = None
    for _ in range(n):
        tic = time.perf_counter()
        out = f()
        tf.append(time.perf_counter() - tic)
        tic = time.perf_counter()
        g()
        tg.append(time.perf_counter() - tic)
    return float(np.median(tf)), tf, float(np.median(tg)), tg, out


def main(write: bool = True) -> None:
    sc = fs.scenario()
    dt = 1.0 / fs.flight_rate()
    plan_s, plan_all, plan = _median(lambda: lf.command_plan(sc, fs.case4_guidance(), dt), 3)
    ctrl_s, ctrl_all, K = _median(lambda: fs.case4_controller("hinf", dt), 3)
    model = fs.case4_model()
    old = os.environ.get("LVLIB_CACHE")
    with tempfile.TemporaryDirectory() as tmp:
        os.environ["LVLIB_CACHE"] = tmp
        tic = time.perf_counter()
        lf.FlightSimulator(model, plan, K)
        cold = time.perf_counter() - tic
    if old is None:
        os.environ.pop("LVLIB_CACHE", None)
    else:
        os.environ["LVLIB_CACHE"] = old
    warm_s, warm_all, sim = _median(lambda: lf.FlightSimulator(model, plan, K), 3)
    fly_s, fly_all, ref_s, ref_all, flight = _median_pair(sim.fly, sim._fly_reference)
    step_us = 1e6 * fly_s / plan.n_steps
    P = np.tile(lf.FlightParams.nominal(sc).vector(), (N_BATCH, 1))
    P[:, lf.PARAM_NAMES.index("cn_alpha_scale")] = np.linspace(0.9, 1.1, N_BATCH)
    batch_s, batch_all, _ = _median(lambda: sim.fly_batch(P), 3)
    payload = {"backend": sim.backend, "n_steps": plan.n_steps, "dt": dt, "substeps": sim.options.substeps,
               "rigid_steps": sim.options.rigid_steps,
               "cold_build_s": cold, "warm_build_s": warm_s, "warm_build_all": warm_all, "plan_s": plan_s,
               "plan_all": plan_all, "controller_s": ctrl_s, "controller_all": ctrl_all, "fly_s": fly_s,
               "fly_all": fly_all, "step_us": step_us, "fly_reference_s": ref_s, "fly_reference_all": ref_all,
               "batch": {"n": N_BATCH, "total_s": batch_s, "per_flight_s": batch_s / N_BATCH, "all": batch_all},
               "first_flight_s": cold + plan_s + ctrl_s + fly_s, "warm_flight_s": warm_s + plan_s + ctrl_s + fly_s,
               "target_fly_s": TARGET_FLY_S}
    print_table([("cold build (compile)", cold), ("warm build (cached)", warm_s), ("plan", plan_s),
                 ("controller sampling", ctrl_s), ("one flight", fly_s),
                 ("one flight, former path (Python call per chunk)", ref_s),
                 ("one flight in a batch", batch_s / N_BATCH),
                 ("first flight, all included", payload["first_flight_s"])], ["item", "s"], ["s", ".2f"],
                title=f"6-DOF closed-loop flight ({plan.n_steps} samples, backend {sim.backend})")
    print(f"step: {step_us:.1f} us per controller sample; one flight {ref_s / fly_s:.1f}x faster than the former path")
    if not write:
        return
    out = write_json("data/flight_bench.json", payload,
                     provenance(__file__, settings={"repeats": REPEATS, "n_batch": N_BATCH}))
    print(f"wrote {out}")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--no-write", action="store_true", help="print the figures, do not write data/flight_bench.json")
    args = ap.parse_args()
    with single_thread_blas():
        main(write=not args.no_write)
