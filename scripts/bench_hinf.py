"""Benchmark of the H-infinity syntheses of Chapter 4 (issue 6: <= 0.5 s per design).

Usage::

    .venv/bin/python scripts/bench_hinf.py [--repeat 7]

Times, per design, the whole :func:`lvlib.hinf.design_2dof` call (generalized plant,
SB10AD pre-checks, bracketing + bisection of gamma with SB10AD in a forked child, the
suboptimal controller at 1.01 gamma_opt, closed loop and its H-infinity norm) and prints
the median and the minimum over ``--repeat`` runs after one warm-up run.  For comparison
it also times one :func:`control.hinfsyn` call (gamma iteration from 1e100) per design.
"""
from __future__ import annotations

import argparse
import statistics
import time

import control

from lvlib import lqg
from lvlib.flexplant import plant
from lvlib.hinf import blas_threads, design_2dof, generalized_plant
from lvlib.report import print_table
from lvlib.twoloop import design_two_loop
from lvlib.weights import weight_set_1, weight_set_2


def _time(fn, repeat: int) -> tuple[float, float, object]:
    out = fn()                      # warm-up
    ts = []
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t)
    return statistics.median(ts), min(ts), out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--no-hinfsyn", action="store_true", help="skip the control.hinfsyn timing")
    args = ap.parse_args()
    G = plant()
    K_lqg = -lqg.setpoint_lqg().controller[0, 1]
    cases = [(f"2-DOF {ws.name}", (lambda ws=ws: design_2dof(G, ws)), ws)
             for ws in (weight_set_1(reading="role"), weight_set_2(reading="role"),
                        weight_set_1(reading="reciprocal"), weight_set_2(reading="reciprocal"))]
    cases.append(("two-loop (outer K_inf)", lambda: design_two_loop(G, K_lqg), None))
    rows = []
    for name, fn, ws in cases:
        med, best, out = _time(fn, args.repeat)
        syn = out.synthesis
        order = out.design.order if hasattr(out, "design") else out.order
        ref = float("nan")
        if ws is not None and not args.no_hinfsyn:
            P = generalized_plant(G, ws)
            with blas_threads(1):
                t = time.perf_counter()
                control.hinfsyn(P, 2, 1)
                ref = time.perf_counter() - t
        rows.append((name, syn.gamma_opt, order, syn.sb10ad_calls, med, best, ref))
    print_table(rows, ["design", "gamma_opt", "order", "SB10AD calls", "median s", "min s",
                       "control.hinfsyn s"],
                [None, ".4f", "d", "d", ".3f", ".3f", ".3f"],
                title=f"H-infinity synthesis, {args.repeat} runs after a warm-up (target <= 0.5 s)")


if __name__ == "__main__":
    main()
