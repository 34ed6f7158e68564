"""The Chapter 3 pipeline rows again on a second ensemble of perturbed starts: do their verdicts hold?

``bench_methods.py`` states the flyable pipeline's verdicts (VMC + polish reaches the yardstick from k of m
perturbed starts, the median time to the same answer, how often the cold start converges) over one ensemble
of perturbed starts.  This script re-runs exactly the solves behind those rows, for every wind case, under a
process-wide jitter setting (``LVLIB_JITTER=<seed>``, what the book's portability harness sets): every
member of every ensemble then moves to another perturbed start
(:func:`lvlib.experiments.ensemble.perturbed_runs`), the sequential VMC runs that seed the polish included.
The rows are judged against the yardsticks recorded in ``data/methods_timing.json`` (the multi-start behind
them is not re-run), with the same rule (a flown cost within 2 % of the yardstick, Table 3.2 met).

Writes ``data/pipeline_jitter.json``: per case and row, the members, how many reach the yardstick, the median
time to it and the best flown cost, beside the figures of ``methods_timing.json``.  Times come from a second
run on the same machine and are not compared.  Usage: ``python scripts/pipeline_jitter.py [seed]`` (1).
"""
from __future__ import annotations

import math
import os
import sys
import time

from bench_methods import ENSEMBLE_PIPELINE, ENSEMBLE_REPEAT, SEED_NODES, med, svmc_call, timed, within

from lvlib.experiments.provenance import ROOT, provenance, read_json, write_json
from lvlib.experiments.vmc_study import CONFIGURATIONS, TABLE_3_3_CASES, reference_starts, solve_start
from lvlib.trajectory.problem import TrajectoryProblem
from lvlib.util.jitter import ENV_VAR, active

COLD = "cold: down-range gravity turn"


def rows_of(members: list[dict], yardstick: float, wall_before: float) -> dict:
    """Members reaching the yardstick, median time to it (inf: 'never'), best flown cost of the finished ones."""
    y = {"cost_reint": yardstick}
    t = [wall_before + mb["wall"] if within(mb, y) else math.inf for mb in members]
    ok = [mb["cost_reint"] for mb in members if mb["success"] and mb["terminal_ok"]]
    return dict(members=len(members), reached=int(sum(math.isfinite(x) for x in t)), time_to_same_answer=med(t),
                converged=int(sum(mb["success"] for mb in members)), best_cost=min(ok) if ok else None)


def main(seed: int = 1) -> None:
    os.environ[ENV_VAR] = str(seed)
    setting = active()
    tic = time.perf_counter()
    timing = read_json(ROOT / "data" / "methods_timing.json")
    out = {}
    for c in TABLE_3_3_CASES:
        problem = TrajectoryProblem.from_case(c)
        rec = timing["pipeline"][str(c)]
        y_svmc = rec["yardstick_without_svmc"]
        seeds, seed_wall = {}, {}
        for cfg in CONFIGURATIONS:
            res, tm = timed(ENSEMBLE_REPEAT, svmc_call, cfg, problem, SEED_NODES)
            seeds[f"sequential VMC, {cfg}, N={SEED_NODES}"] = ("svmc", res)
            seed_wall[cfg] = tm["wall"]
        starts = {s.name: s for s in reference_starts(problem, seeds)}
        case = {}
        published = {r["row"]: r for r in rec["rows"]}
        for cfg in CONFIGURATIONS:
            _, tm = timed(ENSEMBLE_PIPELINE, solve_start, problem, starts[f"sequential VMC, {cfg}, N={SEED_NODES}"],
                          flown=True)
            name = f"VMC ({cfg}) + polish"
            case[name] = dict(second=rows_of(tm["ensemble"]["members"], y_svmc, seed_wall[cfg]),
                              first=dict(reached=published[name]["reached"], members=published[name]["members"],
                                         time_to_same_answer=published[name]["time_to_same_answer"]))
        _, tm = timed(ENSEMBLE_PIPELINE, solve_start, problem, starts[COLD], flown=True)
        cold = published["cold reference"]
        case["cold reference"] = dict(second=rows_of(tm["ensemble"]["members"], y_svmc, 0.0),
                                      first=dict(reached=cold["reached"], members=cold["members"],
                                                 converged=cold["converged"],
                                                 time_to_same_answer=cold["time_to_same_answer"]))
        pub, cold2 = case["VMC (published) + polish"]["second"], case["cold reference"]["second"]
        t_pub, t_cold = pub["time_to_same_answer"], cold2["time_to_same_answer"]
        target = bool(math.isfinite(t_pub) and (not math.isfinite(t_cold) or t_pub <= 0.5 * t_cold))
        out[str(c)] = dict(rows=case, yardstick_without_svmc=y_svmc, target_met=dict(first=rec["target_met"],
                                                                                   second=target))
        print(f"case {c}: " + "; ".join(f"{k} {v['second']['reached']} of {v['second']['members']} "
                                        f"(was {v['first']['reached']} of {v['first']['members']})"
                                        for k, v in case.items())
              + f"; target met {target} (was {rec['target_met']})", flush=True)
    record = provenance(__file__, seeds={"LVLIB_JITTER": seed},
                        settings=dict(members=ENSEMBLE_PIPELINE, vmc_members=ENSEMBLE_REPEAT, jitter_size=setting.size,
                                      nodes=SEED_NODES))
    write_json(ROOT / "data" / "pipeline_jitter.json", dict(cases=out, run_time=time.perf_counter() - tic), record)

if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 1)
