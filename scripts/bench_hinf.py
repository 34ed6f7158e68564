"""Benchmark of the H-infinity syntheses of Chapter 4 (<= 0.5 s per design), and the Chapter-4 data.

Usage::

    .venv/bin/python scripts/bench_hinf.py [--repeat 7]
    .venv/bin/python scripts/bench_hinf.py --precompute [data/hinf_robustness.json]

``--precompute`` also runs the slow parts of Chapter 4 that the chapters
(``book/04a_baseline_control.ipynb``, ``book/04b_hinf_control.ipynb``) read instead of recomputing,
and writes three files next to the given path, each with a provenance record
(:func:`lvlib.experiments.provenance.provenance`: commit, seeds, versions and the hashes of the lvlib
sources in this script's import closure), so stale data is detected:

* ``hinf_robustness.json``: for every design of :func:`lvlib.experiments.table42.comparison_designs`,
  the nominal margins, the grid margins of 10^4 seeded samples
  (:func:`lvlib.experiments.table42.sampled_worst`) and the real-mu bounds
  (:func:`lvlib.experiments.table42.mu_summary`), about 4 minutes;
* ``hinf_weight_sweep.json``: the search for the primary H-infinity design,
  :func:`lvlib.experiments.table42.weight_sweep` over :data:`lvlib.experiments.table42.SWEEP_GRID` for
  both weight sets in the role and reciprocal readings of W_u, about 2 minutes;
* ``plant_sensitivity.json``: :func:`lvlib.experiments.table42.plant_variant_study` of the baselines,
  the two-loop design and the primary H-infinity designs over
  :data:`lvlib.experiments.table42.PLANT_VARIANTS` (10^4 samples each; real mu of the H-infinity
  designs), about 8 minutes.

Times, per design, the whole :func:`lvlib.control.hinf.design_2dof_hinf` call (generalized plant,
SB10AD pre-checks, bracketing + bisection of gamma with SB10AD in a forked child, the
suboptimal controller at 1.01 gamma_opt, closed loop and its H-infinity norm) and prints
the median and the minimum over ``--repeat`` runs after one warm-up run.  For comparison
it also times one :func:`control.hinfsyn` call (gamma iteration from 1e100) per design.
"""
from __future__ import annotations

import argparse
import os
import pathlib
import statistics
import time

import control
import numpy as np

from lvlib.control.hinf import design_2dof_hinf, generalized_plant
from lvlib.control.lqg import design_lqg
from lvlib.control.margins import loop_margins
from lvlib.control.plant import PlantParams, pitch_plant
from lvlib.control.twoloop import design_two_loop
from lvlib.control.weights import primary_weight_set, weight_set_1, weight_set_2
from lvlib.experiments.ensemble import perturbed_runs
from lvlib.experiments.provenance import provenance, write_json
from lvlib.experiments.table42 import (
    PLANT_VARIANTS,
    SWEEP_GRID,
    comparison_designs,
    mu_summary,
    plant_variant_study,
    sampled_worst,
    weight_sweep,
)
from lvlib.util.report import print_table
from lvlib.util.threads import single_thread_blas


def _time(fn, repeat: int) -> tuple[float, float, object]:
    out = fn()                      # warm-up
    ts = []
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t)
    return statistics.median(ts), min(ts), out


def _sig(x: float, digits: int = 6) -> float | None:
    x = float(x)
    return None if not np.isfinite(x) else float(f"{x:.{digits}g}")


def precompute(path: pathlib.Path, n: int = 10_000, seed: int = 4) -> None:
    """Write the 10^4-sample worst margins and the mu bounds of every Table 4.2 design."""
    params = PlantParams()
    G = pitch_plant(params)
    record = provenance(__file__, seeds={"samples": seed, "mu": 0}, settings={"n_samples": n})
    out = {"meta": {"n_samples": n, "seed": seed, "mu_seed": 0}, "designs": {}}
    for d in comparison_designs(params):
        t0 = time.perf_counter()
        m = loop_margins(-(G * d.K[0, 1]))
        sw = sampled_worst(params, d.K, n=n, seed=seed)
        t1 = time.perf_counter()
        mus = mu_summary(params, d.K)
        t2 = time.perf_counter()
        out["designs"][d.name] = {
            "nominal": [_sig(m.grm_db), _sig(m.gm_db), _sig(m.pm_deg)],
            "n_unstable": sw.n_unstable,
            "unstable_freq_range": [_sig(v) for v in sw.unstable_freq_range],
            "worst_stable": [_sig(sw.worst_grm_db), _sig(sw.worst_gm_db), _sig(sw.worst_pm_deg)],
            "mu_peak_upper": _sig(mus.peak_upper), "mu_peak_freq": _sig(mus.peak_freq),
            "mu_grid_peak": _sig(mus.grid_peak), "mu_lower": _sig(mus.lower),
            "mu_lower_freq": _sig(mus.lower_freq),
            "mu_lower_delta": [_sig(v, 10) for v in mus.lower_delta],
            "mu_omega": [_sig(v) for v in mus.omega], "mu_upper": [_sig(v) for v in mus.upper],
            "seconds": {"samples": round(t1 - t0, 1), "mu": round(t2 - t1, 1)},
        }
        print(f"{d.name}: {sw.n_unstable}/{n} unstable, mu in [{mus.lower:.3f}, "
              f"{mus.peak_upper:.3f}], {t1 - t0:.1f} s + {t2 - t1:.1f} s", flush=True)
    print(f"wrote {write_json(path, out, record)}", flush=True)


#: members of the perturbed-data ensemble of each weight-grid point (unperturbed + 2)
SWEEP_ENSEMBLE = 3


def seeds_of(m: int) -> list:
    """Seeds of an ensemble of m members: the unperturbed data, then 1 .. m - 1."""
    return [None] + list(range(1, m))


def precompute_sweep(path: pathlib.Path, n: int = 2000, seed: int = 4) -> None:
    """Write the grid search for the primary H-infinity design (both sets, role and reciprocal W_u)."""
    record = provenance(__file__, seeds={"samples": seed}, settings={"n_samples": n, "ensemble": SWEEP_ENSEMBLE,
                                                                    "grid": {
        str(k): {"omega_u": list(v[0]), v[1]: list(v[2])} for k, v in SWEEP_GRID.items()}})
    points = []
    for ws in (1, 2):
        for reading in ("role", "reciprocal"):
            t0 = time.perf_counter()
            # every grid point synthesized from SWEEP_ENSEMBLE perturbed copies of its generalized plant: a point
            # meets the specification only if every member does (a verdict that cannot rest on one landing)
            runs = perturbed_runs(lambda ws=ws, reading=reading: weight_sweep(ws, reading, n=n, seed=seed),
                                  seeds_of(SWEEP_ENSEMBLE))
            pts = runs[0]
            for i, p in enumerate(pts):
                mem = [r[i] for r in runs]
                points.append({"set": p.weight_set, "reading": p.reading, "omega_u": p.omega_u, "param": p.param,
                               "value": p.value, "gamma_opt": _sig(p.gamma_opt), "grm_db": _sig(p.grm_db),
                               "gm_db": _sig(p.gm_db), "pm_deg": _sig(p.pm_deg),
                               "meets_spec": all(q.meets_spec for q in mem),
                               "meets_spec_members": [bool(q.meets_spec) for q in mem], "n": p.n,
                               "n_unstable": max(q.n_unstable for q in mem),
                               "n_unstable_members": [int(q.n_unstable) for q in mem]})
            ok = sum(q["meets_spec"] and q["n_unstable"] == 0 for q in points[-len(pts):])
            print(f"sweep set {ws} {reading}: {len(pts)} points, {ok} meet the spec with no unstable "
                  f"sample, {time.perf_counter() - t0:.0f} s", flush=True)
    primary = {str(k): primary_weight_set(k).name for k in (1, 2)}
    payload = {"meta": {"n_samples": n, "seed": seed, "ensemble": SWEEP_ENSEMBLE, "primary": primary},
               "points": points}
    print(f"wrote {write_json(path, payload, record)}", flush=True)


SENSITIVITY_DESIGNS = ("set-point LQG", "LQI PI1", "LQI PI2", "two-loop", "H-inf set 1", "H-inf set 2")


def precompute_sensitivity(path: pathlib.Path, n: int = 10_000, seed: int = 7) -> None:
    """Write the plant-sensitivity study (every variant, every design; mu of the H-infinity designs)."""
    record = provenance(__file__, seeds={"samples": seed, "mu": 0},
                        settings={"n_samples": n, "variants": [v[0] for v in PLANT_VARIANTS],
                                  "designs": list(SENSITIVITY_DESIGNS)})
    t0 = time.perf_counter()
    rows = list(plant_variant_study(SENSITIVITY_DESIGNS[:4], n=n, seed=seed))
    print(f"sensitivity, baselines and two-loop: {time.perf_counter() - t0:.0f} s", flush=True)
    t0 = time.perf_counter()
    rows += plant_variant_study(SENSITIVITY_DESIGNS[4:], n=n, seed=seed, with_mu=True)
    print(f"sensitivity, H-infinity with mu: {time.perf_counter() - t0:.0f} s", flush=True)
    payload = {"meta": {"n_samples": n, "seed": seed, "variants": [[v[0], {k: list(x) if isinstance(x, tuple)
                                                                           else x for k, x in v[1].items()}]
                                                                  for v in PLANT_VARIANTS]},
               "rows": [{"variant": r.variant, "design": r.design, "designed": r.designed, "stable": r.stable,
                         "grm_db": _sig(r.grm_db), "gm_db": _sig(r.gm_db), "pm_deg": _sig(r.pm_deg),
                         "meets_spec": r.meets_spec, "n": r.n, "n_unstable": r.n_unstable,
                         "mu_upper": _sig(r.mu_upper), "mu_lower": _sig(r.mu_lower)} for r in rows]}
    print(f"wrote {write_json(path, payload, record)}", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--no-hinfsyn", action="store_true", help="skip the control.hinfsyn timing")
    ap.add_argument("--precompute", type=pathlib.Path, nargs="?", default=None,
                    const=pathlib.Path("data/hinf_robustness.json"),
                    help="also write the Chapter-4 data: this file (default data/hinf_robustness.json) and "
                         "hinf_weight_sweep.json, plant_sensitivity.json beside it")
    args = ap.parse_args()
    if args.precompute is not None:
        precompute(args.precompute)
        precompute_sweep(args.precompute.with_name("hinf_weight_sweep.json"))
        precompute_sensitivity(args.precompute.with_name("plant_sensitivity.json"))
    G = pitch_plant()
    K_lqg = -design_lqg().controller[0, 1]
    cases = [(f"2-DOF {ws.name}", (lambda ws=ws: design_2dof_hinf(G, ws)), ws)
             for ws in (primary_weight_set(1), primary_weight_set(2),
                        weight_set_1(reading="role"), weight_set_2(reading="role"))]
    cases.append(("two-loop (outer K_inf)", lambda: design_two_loop(G, K_lqg), None))
    rows = []
    for name, fn, ws in cases:
        med, best, out = _time(fn, args.repeat)
        syn = out.synthesis
        order = out.design.order if hasattr(out, "design") else out.order
        ref = float("nan")
        if ws is not None and not args.no_hinfsyn:
            P = generalized_plant(G, ws)
            with single_thread_blas():
                t = time.perf_counter()
                control.hinfsyn(P, 2, 1)
                ref = time.perf_counter() - t
        rows.append((name, syn.gamma_opt, order, syn.sb10ad_calls, med, best, ref))
    print_table(rows, ["design", "gamma_opt", "order", "SB10AD calls", "median s", "min s",
                       "control.hinfsyn s"],
                ["s", ".4f", "d", "d", ".3f", ".3f", ".3f"],
                title=f"H-infinity synthesis, {args.repeat} runs after a warm-up (target <= 0.5 s); "
                      f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")


if __name__ == "__main__":
    main()
