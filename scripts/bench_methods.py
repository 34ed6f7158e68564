"""The Chapter 3 benchmark: every method on the one problem per wind case, one run on one machine.

Everything the chapters print about time comes from this one run (medians of ``repeats`` calls), and
so do the yardstick and the flyable guidance:

1. **Table 3.3**: sequential VMC in both configurations of ``lvlib.experiments.vmc_study`` ('published':
   1 m/s^2, first feasible subspace; 'tightened': 0.1 m/s^2 and cost-improvement steps), 4 wind cases x
   N = 5, 10, 15, 20 nodes; and one VMC subspace solve (case 4, 20 nodes).
2. **DIP and PSM**: case 4 at N = 5, 10, 15, 20 (Tables 3.4-3.5), and N = 20 in every case (as seeds).
3. **The yardstick** of each case: the full-space reference (100 Hermite-Simpson intervals) from every
   start of ``vmc_study.reference_starts`` (the down-range gravity turn = the cold start, gravity turns
   with three kicks and three yaw programs, the no-wind optimum, each method's N = 20 result); the best
   flown cost that meets Table 3.2, of all starts and without each method's own starts.
4. **The flyable pipeline**: VMC (20 nodes) + polish (the full-space solve from VMC's flight) in both
   configurations, against the cold start, with time to the same answer (a flown cost within 2 % of the
   yardstick, Table 3.2 met).
5. **The Pareto points** (case 4): both VMC configurations, VMC + polish, DIP and PSM at N = 5 ... 20,
   the reference at several meshes (cold start; the NLP's one-off construction measured separately).

Every solve whose landing can depend on the last bits of the arithmetic is run as an **ensemble of perturbed
starts** (:mod:`lvlib.experiments.ensemble`: the unperturbed start and ``m - 1`` starts perturbed by 1e-12
relative, with rounding-sized noise on what the solver receives at every iteration): ``ENSEMBLE_TABLE``
members for every DIP and PSM cell of Tables 3.4-3.5 (``ENSEMBLE_DIP5`` for DIP with 5 nodes),
``ENSEMBLE_PIPELINE`` for the pipeline's and the cold start's full-space solves, ``ENSEMBLE_REPEAT`` (the
timing repeats) for everything else, every other start of the multi-start included.  A cell records its best
member (the method's own answer as a multi-start would give it: lowest nodal cost of the converged
members; for the full-space solves the lowest flown cost that meets Table 3.2), its landings grouped into
distinct optima, and the median times over the members.  The pipeline's verdicts are stated over the
ensemble: how many members reach the same answer, and the median time to it.

Times: ``wall`` is what the call takes until its nodal solution, problem construction included (the
reference NLP is built once per structure and reused across wind cases and starts: its construction is
reported once, ``reference_build``), re-integration excluded; ``solver`` is the solver alone (SLSQP and
QP calls, or IPOPT); both are medians over an ensemble's members.

Writes ``data/methods_timing.json`` (tables), ``data/reference_multistart.json`` (the starts, their local
optima and the yardsticks), ``data/flyable_guidance.json`` (the flyable guidance of each case, for
``vmc_study.flyable_guidance``) and ``data/methods_n20.json`` (case 4, N = 20 time histories for Figs.
3.21-3.22), each with its provenance record.  Usage: ``python scripts/bench_methods.py [repeats]`` (3).
"""
from __future__ import annotations

import math
import statistics
import sys
import time
from dataclasses import replace

from lvlib.experiments.ensemble import landings, perturbed_runs
from lvlib.experiments.provenance import ROOT, provenance, write_json
from lvlib.experiments.vmc_study import (
    CONFIGURATIONS,
    TABLE_3_3_CASES,
    TABLE_3_3_NODES,
    TO_WITHIN,
    YARDSTICK_OPTIONS,
    guidance_record,
    polish,
    reference_starts,
    series,
    solve_configuration,
    solve_start,
    summary,
    yardstick,
)
from lvlib.trajectory.dip import solve_dip
from lvlib.trajectory.problem import TrajectoryProblem, constraint_table
from lvlib.trajectory.psm import solve_psm
from lvlib.trajectory.reference import reference_nlp, solve_reference
from lvlib.trajectory.vmc import VMCProblem

PARETO_CASE = 4
SEED_NODES = 20
#: members of the perturbed-start ensemble of each DIP / PSM cell of Tables 3.4-3.5: 10 find, with 99 %
#: probability, every optimum that at least 37 % of starts reach (rarer optima are found or not by chance)
ENSEMBLE_TABLE = 10
#: members for DIP with 5 nodes in case 4, the cell with several optima within reach of its start (a landing
#: in the second most frequent optimum is rare, ~5 %): 100 estimate each optimum's share to about +-0.07
ENSEMBLE_DIP5 = 100
#: members for the full-space solves of the pipeline rows and the cold start (each 2-25 s): 8 find, with 99 %
#: probability, an outcome that at least 44 % of starts reach, i.e. any outcome that decides a median
ENSEMBLE_PIPELINE = 8
#: members (= timing repeats) of every other solve
ENSEMBLE_REPEAT = 3
#: grouping tolerance of landings [Pa rad]: two costs closer than this are the same optimum
LANDING_TOL = 0.5
MESHES = (20, 40, 60, 100, 150)
METHODS = ("svmc", "dip", "psm")


def med(xs):
    return float(statistics.median(xs))


def seeds_of(m: int) -> list:
    """Seeds of an ensemble of m members: the unperturbed start, then 1 .. m - 1."""
    return [None] + list(range(1, m))


def best_index(results, flown: bool) -> int:
    """The member a multi-start would keep: lowest nodal cost of the converged members, or (``flown``) lowest
    flown cost of the converged members that meet Table 3.2; the unperturbed member if none qualifies."""
    ok = [i for i, r in enumerate(results) if r.success and (r.terminal_ok or not flown)]
    if not ok:
        return 0
    return min(ok, key=lambda i: (results[i].cost_reintegrated if flown else results[i].cost_nodal, i))


def timed(m: int, fn, *args, flown: bool = False):
    """Run ``fn(*args)`` as an ensemble of ``m`` perturbed starts.

    Returns the best member (:func:`best_index`) and a record: median wall and solver times, every member's
    figures, and the landings (nodal and flown costs) grouped into distinct optima.
    """
    seeds = seeds_of(m)
    results = perturbed_runs(lambda: fn(*args), seeds)
    walls = [r.wall_time for r in results]
    solvers = [r.solver_time for r in results]
    b = best_index(results, flown)
    members = [dict(seed=sd, success=bool(r.success), terminal_ok=bool(r.terminal_ok), cost_nodal=float(r.cost_nodal),
                    cost_reint=float(r.cost_reintegrated), pos_error=float(r.terminal_errors[0]),
                    vel_error=float(r.terminal_errors[1]), wall=float(r.wall_time), solver=float(r.solver_time),
                    iterations=int(r.iterations)) for sd, r in zip(seeds, results)]
    conv = [r.success for r in results]
    ens = dict(m=m, best=b, members=members)
    for key, attr in (("nodal", "cost_nodal"), ("flown", "cost_reintegrated")):
        vals = [getattr(r, attr) for r in results]
        ens[f"landings_{key}"] = landings(vals, seeds, LANDING_TOL, conv).to_dict() if any(conv) else None
    return results[b], dict(wall=med(walls), solver=med(solvers), wall_all=walls,
                            cost_spread=float(max(r.cost_nodal for r in results) - min(r.cost_nodal for r in results)),
                            ensemble=ens, results=results)


def row(res, times=None, **extra) -> dict:
    out = summary(res)
    out.pop("message")
    out["message"] = res.message[:160]
    if times is not None:
        out.update(wall=times["wall"], solver=times["solver"], wall_all=times["wall_all"],
                   cost_spread=times["cost_spread"], ensemble=times["ensemble"])
    out.update(extra)
    return out


def within(r: dict, y: dict | None) -> bool:
    """Whether a row reached the same answer as the yardstick ``y``: within 2 %, Table 3.2 met."""
    return bool(y is not None and r["success"] and r["terminal_ok"]
                and r["cost_reint"] <= (1 + TO_WITHIN) * y["cost_reint"])


def svmc_call(config: str, problem, n: int):
    return solve_configuration(config, problem, n)[0]


def log(*a):
    print(*a, flush=True)


def main(repeats: int = ENSEMBLE_REPEAT) -> None:
    tic_all = time.perf_counter()
    problems = {c: TrajectoryProblem.from_case(c) for c in TABLE_3_3_CASES}
    # ---- the reference NLP: built once per structure (measured), then cached --------------------------
    builds = {}
    for m in sorted(set(MESHES) | {YARDSTICK_OPTIONS.n_intervals}):
        nlp, _ = reference_nlp(problems[1], replace(YARDSTICK_OPTIONS, n_intervals=m), rebuild=True)
        builds[m] = nlp.build_time
        log(f"reference NLP, {m} intervals: built in {nlp.build_time:.2f} s ({nlp.n_variables} variables)")
    # ---- 1. Table 3.3 ------------------------------------------------------------------------------------
    t33, vmc_res = {}, {}
    for name in CONFIGURATIONS:
        t33[name] = {}
        for c in TABLE_3_3_CASES:
            t33[name][str(c)] = {}
            for n in TABLE_3_3_NODES:
                res, tm = timed(repeats, svmc_call, name, problems[c], n)
                vmc_res[(name, c, n)] = res
                t33[name][str(c)][str(n)] = row(res, tm, build_time=res.info["build_time"])
                log(f"svmc {name:9s} case {c} N={n:2d}: wall {tm['wall']:.2f} s, nodal {res.cost_nodal:7.1f}, "
                    f"flown {res.cost_reintegrated:7.1f}, miss {res.terminal_errors[0]:7.1f} m")
    prob = VMCProblem(problems[PARETO_CASE], SEED_NODES, CONFIGURATIONS["published"].vmc)
    sub = vmc_res[("published", PARETO_CASE, SEED_NODES)].info["subspace"]
    sols = [prob.solve(sub) for _ in range(max(repeats, 5))]
    subspace_solve = dict(case=PARETO_CASE, n_nodes=SEED_NODES, wall=med([s.wall_time for s in sols]),
                          iterations=int(sols[-1].iterations), success=bool(sols[-1].success))
    # ---- 2. DIP and PSM ----------------------------------------------------------------------------------
    full = {}
    for c in TABLE_3_3_CASES:
        for n in (TABLE_3_3_NODES if c == PARETO_CASE else (SEED_NODES,)):
            for m, fn in (("dip", solve_dip), ("psm", solve_psm)):
                m_cell = (ENSEMBLE_DIP5 if (m, n) == ("dip", 5) else ENSEMBLE_TABLE) if c == PARETO_CASE else repeats
                res, tm = timed(m_cell, fn, problems[c], n)
                full[(m, c, n)] = (res, row(res, tm))
                log(f"{m} case {c} N={n:2d}: wall {tm['wall']:.2f} s, nodal {res.cost_nodal:7.1f}, "
                    f"flown {res.cost_reintegrated:7.1f}, miss {res.terminal_errors[0]:7.1f} m")
    # ---- 3. the multi-start yardstick per case -----------------------------------------------------------
    ms, best_res, timed_starts = {}, {}, {}
    no_wind, no_wind_lineage = None, frozenset({"gravity turn"})
    for c in TABLE_3_3_CASES:
        seeds = {f"sequential VMC, {cfg}, N={SEED_NODES}": ("svmc", vmc_res[(cfg, c, SEED_NODES)])
                 for cfg in CONFIGURATIONS}
        seeds[f"DIP, N={SEED_NODES}"] = ("dip", full[("dip", c, SEED_NODES)][0])
        seeds[f"PSM, N={SEED_NODES}"] = ("psm", full[("psm", c, SEED_NODES)][0])
        starts = reference_starts(problems[c], seeds, no_wind if c != 1 else None, no_wind_lineage)
        rows, results, members = [], {}, {}
        for st in starts:
            pipe = st.name.startswith("cold") or st.name.startswith("sequential VMC")   # the pipeline's solves
            m = ENSEMBLE_PIPELINE if pipe else repeats
            res, tm = timed(m, solve_start, problems[c], st, flown=True)
            results[st.name] = res
            members[st.name] = tm.pop("results")
            rows.append(row(res, tm, name=st.name, lineage=sorted(st.lineage), repeats=m))
            log(f"case {c} start {st.name:42s}: {res.message[:22]:22s} flown {res.cost_reintegrated:7.1f} "
                f"it {res.iterations:3d} wall {tm['wall']:.2f} s")
        ys = {"all": yardstick(rows)}
        ys.update({f"without {m}": yardstick(rows, {m}) for m in METHODS})
        ms[str(c)] = dict(rows=rows, yardstick={k: (None if v is None else dict(name=v["name"], cost=v["cost_reint"],
                                                                                  lineage=v["lineage"]))
                                                 for k, v in ys.items()})
        best = ys["all"]
        best_res[c] = results[best["name"]]
        timed_starts[c] = (starts, results, rows, members)
        if c == 1:
            no_wind, no_wind_lineage = best_res[1], frozenset(best["lineage"])
        log(f"case {c} yardstick: " + ", ".join(f"{k} {v['cost_reint']:.1f} ({v['name']})" for k, v in ys.items() if v))
    # variants that are not the problem (never called the yardstick): the symmetric restriction psi = 0 in
    # the cases without cross wind (cold start), and the rate-unbounded problem (from the yardstick solution)
    variants = {}
    for c in TABLE_3_3_CASES:
        v = {}
        if problems[c].symmetric:
            r = solve_reference(problems[c], replace(YARDSTICK_OPTIONS, yaw="zero"), label="cold, psi = 0 imposed")
            v["psi_zero"] = row(r)
        r = solve_reference(replace(problems[c], rate_max=None), YARDSTICK_OPTIONS, warm=best_res[c],
                            label="yardstick solution, rate bound dropped")
        fl = r.reintegration.flight if r.reintegration is not None else r.nodal
        v["rate_unbounded"] = row(r, theta_min_deg=float(math.degrees(fl.theta.min())),
                                  theta_max_deg=float(math.degrees(fl.theta.max())))
        variants[str(c)] = v
        ms[str(c)]["variants"] = v
        log(f"case {c} variants: " + ", ".join(f"{k} {x['cost_reint']:.1f} ({x['message'][:20]}, rate "
                                               f"{x['rate_max_deg']:.1f} deg/s)" for k, x in v.items()))
    # time to the same answer, for every start: seed method's time + polish time, if within 2 %
    seed_time = {}
    for c in TABLE_3_3_CASES:
        for cfg in CONFIGURATIONS:
            seed_time[(c, f"sequential VMC, {cfg}, N={SEED_NODES}")] = t33[cfg][str(c)][str(SEED_NODES)]["wall"]
        seed_time[(c, f"DIP, N={SEED_NODES}")] = full[("dip", c, SEED_NODES)][1]["wall"]
        seed_time[(c, f"PSM, N={SEED_NODES}")] = full[("psm", c, SEED_NODES)][1]["wall"]
    for c in TABLE_3_3_CASES:
        y = ms[str(c)]["yardstick"]
        for r in ms[str(c)]["rows"]:
            own = [m for m in r["lineage"] if m in METHODS]
            y_own = y[f"without {own[0]}"] if own else y["all"]
            sw = seed_time.get((c, r["name"]), 0.0)
            r["seed_wall"] = sw
            y_cost = y_own and {"cost_reint": y_own["cost"]}
            # per member: the seed method's (median) time + this member's solve, if it reaches the same answer
            t_same = [sw + mb["wall"] if within(mb, y_cost) else math.inf for mb in r["ensemble"]["members"]]
            t_best = [sw + mb["wall"] if within(mb, {"cost_reint": y["all"]["cost"]}) else math.inf
                      for mb in r["ensemble"]["members"]]
            r["ensemble"]["time_to_same_answer"] = t_same
            r["reached"] = int(sum(math.isfinite(t) for t in t_same))
            r["time_to_same_answer"] = med(t_same)        # over the ensemble: "never" if most members miss
            r["time_to_best_of_all"] = med(t_best)
            r["judged_against"] = "all starts" if not own else f"starts without {own[0]}"
    # ---- 4. the flyable pipeline (headline table) --------------------------------------------------------
    pipeline, flyable = {}, {}
    for c in TABLE_3_3_CASES:
        y = ms[str(c)]["yardstick"]
        rows_by = {r["name"]: r for r in ms[str(c)]["rows"]}
        out = []
        for cfg in CONFIGURATIONS:
            v = t33[cfg][str(c)][str(SEED_NODES)]
            out.append(dict(row=f"VMC alone ({cfg})", wall=v["wall"], solver=v["solver"], iterations=v["iterations"],
                            cost_reint=v["cost_reint"], pos_error=v["pos_error"], vel_error=v["vel_error"],
                            terminal_ok=v["terminal_ok"], time_to_same_answer=math.inf))
        for cfg in CONFIGURATIONS:
            name = f"sequential VMC, {cfg}, N={SEED_NODES}"
            v, p = t33[cfg][str(c)][str(SEED_NODES)], rows_by[name]
            mb = p["ensemble"]["members"]
            out.append(dict(row=f"VMC ({cfg}) + polish", wall=v["wall"] + p["wall"], solver=v["solver"] + p["solver"],
                            iterations=v["iterations"] + med([x["iterations"] for x in mb]),
                            polish_iterations=med([x["iterations"] for x in mb]),
                            cost_reint=p["cost_reint"], cost_reint_median=med([x["cost_reint"] for x in mb]),
                            pos_error=p["pos_error"], vel_error=p["vel_error"], members=len(mb), reached=p["reached"],
                            terminal_ok=p["terminal_ok"], time_to_same_answer=p["time_to_same_answer"]))
        cold = rows_by["cold: down-range gravity turn"]
        y_svmc = y["without svmc"]
        cmb = cold["ensemble"]["members"]
        cold_times = [x["wall"] if within(x, y_svmc and {"cost_reint": y_svmc["cost"]}) else math.inf for x in cmb]
        cold_t = med(cold_times)
        out.append(dict(row="cold reference", wall=cold["wall"], solver=cold["solver"],
                        iterations=med([x["iterations"] for x in cmb]), polish_iterations=None,
                        cost_reint=cold["cost_reint"], cost_reint_median=med([x["cost_reint"] for x in cmb]),
                        pos_error=cold["pos_error"], vel_error=cold["vel_error"], members=len(cmb),
                        reached=int(sum(math.isfinite(t) for t in cold_times)), terminal_ok=cold["terminal_ok"],
                        time_to_same_answer=cold_t, success=cold["success"],
                        converged=int(sum(x["success"] for x in cmb))))
        pub = out[2]
        target_met = bool(pub["terminal_ok"] and math.isfinite(pub["time_to_same_answer"])
                          and (not math.isfinite(cold_t) or pub["time_to_same_answer"] <= 0.5 * cold_t))
        pipeline[str(c)] = dict(rows=out, yardstick_without_svmc=None if y_svmc is None else y_svmc["cost"],
                                yardstick_all=y["all"]["cost"], target_met=target_met)
        res = timed_starts[c][1][f"sequential VMC, published, N={SEED_NODES}"]   # the ensemble's best member
        a = problems[c].assess(res)
        flyable[str(c)] = dict(guidance=guidance_record(res.guidance),
                               yardstick_guidance=guidance_record(best_res[c].guidance),
                               converged=bool(res.success), message=res.message,
                               cost_reint=a.cost, pos_error=a.pos_error,
                               vel_error=a.vel_error, terminal_ok=a.terminal_ok, rate_max_deg=math.degrees(a.rate_max),
                               load_ok=a.load_ok, yardstick_without_svmc=pipeline[str(c)]["yardstick_without_svmc"],
                               yardstick_all=y["all"]["cost"],
                               pipeline=f"sequential VMC as published (N = 20) + polish, best of {ENSEMBLE_PIPELINE} "
                                        "perturbed starts")
        log(f"case {c} pipeline: " + "; ".join(f"{r['row']} {r['cost_reint']:.1f} in {r['wall']:.2f} s" for r in out)
            + f"; target met {target_met}")
    # ---- 5. Pareto points (case 4) -----------------------------------------------------------------------
    c = PARETO_CASE
    pareto = []
    for cfg in CONFIGURATIONS:
        for n in TABLE_3_3_NODES:
            v = t33[cfg][str(c)][str(n)]
            pareto.append(dict(method=f"VMC {cfg}", N=n, **{k: v[k] for k in ("wall", "solver", "cost_reint",
                                                                            "pos_error", "vel_error", "terminal_ok")}))
    for n in TABLE_3_3_NODES:
        seed = vmc_res[("published", c, n)]
        res, tm = timed(repeats, polish, problems[c], seed, flown=True)
        v = t33["published"][str(c)][str(n)]
        pareto.append(dict(method="VMC published + polish", N=n, wall=v["wall"] + tm["wall"],
                           solver=v["solver"] + tm["solver"], cost_reint=res.cost_reintegrated,
                           pos_error=res.terminal_errors[0], vel_error=res.terminal_errors[1],
                           terminal_ok=res.terminal_ok))
    for m in ("dip", "psm"):
        for n in TABLE_3_3_NODES:
            v = full[(m, c, n)][1]
            pareto.append(dict(method=m.upper(), N=n, **{k: v[k] for k in ("wall", "solver", "cost_reint", "pos_error",
                                                                          "vel_error", "terminal_ok")}))
    for mesh in MESHES:
        opts = replace(YARDSTICK_OPTIONS, n_intervals=mesh)
        res, tm = timed(repeats, solve_reference, problems[c], opts, flown=True)
        pareto.append(dict(method="reference (cold)", N=mesh + 1, n_intervals=mesh, wall=tm["wall"],
                           solver=tm["solver"], build=builds[mesh], cost_reint=res.cost_reintegrated,
                           pos_error=res.terminal_errors[0], vel_error=res.terminal_errors[1],
                           terminal_ok=res.terminal_ok, success=res.success, iterations=res.iterations))
        log(f"reference {mesh} intervals: wall {tm['wall']:.2f} s, flown {res.cost_reintegrated:.1f}, {res.message}")
    # ---- write ------------------------------------------------------------------------------------------
    settings = dict(repeats=repeats, ensemble_table=ENSEMBLE_TABLE, ensemble_dip5=ENSEMBLE_DIP5,
                    ensemble_pipeline=ENSEMBLE_PIPELINE,
                    landing_tol=LANDING_TOL, cases=list(TABLE_3_3_CASES), nodes=list(TABLE_3_3_NODES),
                    seed_nodes=SEED_NODES,
                    pareto_case=PARETO_CASE, meshes=list(MESHES), reference_intervals=YARDSTICK_OPTIONS.n_intervals,
                    to_within=TO_WITHIN, problem=problems[1].label,
                    configurations={k: v.description for k, v in CONFIGURATIONS.items()})
    record = provenance(__file__, settings=settings)
    timing = dict(table33=t33, subspace_solve=subspace_solve,
                  full_space={f"{m}/{c}/{n}": r for (m, c, n), (_, r) in full.items()},
                  reference_build=builds, pipeline=pipeline, pareto=pareto,
                  constraints=[list(r) for r in constraint_table()],
                  run_time=time.perf_counter() - tic_all)
    write_json(ROOT / "data" / "methods_timing.json", timing, record)
    write_json(ROOT / "data" / "reference_multistart.json", dict(cases=ms), record)
    write_json(ROOT / "data" / "flyable_guidance.json", dict(cases=flyable), record)
    c = PARETO_CASE
    hist = {"svmc": vmc_res[("published", c, SEED_NODES)], "svmc_tightened": vmc_res[("tightened", c, SEED_NODES)],
            "dip": full[("dip", c, SEED_NODES)][0], "psm": full[("psm", c, SEED_NODES)][0],
            "flyable": timed_starts[c][1][f"sequential VMC, published, N={SEED_NODES}"], "yardstick": best_res[c]}
    write_json(ROOT / "data" / "methods_n20.json",
               {k: dict(nodal=series(r.nodal), reint=series(r.reintegration.flight, 20), start=r.info.get("start", ""))
                for k, r in hist.items()}, record)
    log(f"wrote data/methods_timing.json, reference_multistart.json, flyable_guidance.json, methods_n20.json "
        f"in {time.perf_counter() - tic_all:.0f} s")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 3)
