"""The dispersion campaign of the 6-DOF closed loop (case 4, scheduled H-infinity): summary to data/.

Flies ``--n`` flights (default 10^4) with :func:`lvlib.campaign.default_spec` (Table 4.1 on the 6-DOF
model, wind, thrust and specific impulse) on a LocalCluster of ``--workers`` processes (or on the
scheduler ``--address``) and writes ``data/campaign_dispersion.json``: percentiles and worst flights
(with their parameter rows) of the tracking figures, failure counts by cause, the terminal miss, and
the campaign's timing.  The per-flight table (Parquet, one file per batch, with a manifest) stays in
``_build/campaign/`` under a name that holds the hash of the sources the script imports: a run
stopped part-way (``--max-batches``, an interruption) resumes there, and a change of the sources
starts afresh.  If the run is incomplete, the summary says so and covers the flights that were flown.

Usage::

    .venv/bin/python scripts/campaign_dispersion.py [--n 10000] [--workers 2] [--batch-size 10]
                                                    [--address tcp://host:8786] [--max-batches K]
"""
from __future__ import annotations

import argparse
import hashlib
import json
import os
import time

import numpy as np

from lvlib.campaign import DEFAULT_BATCH_SIZE, TRACKING, FlightBatch, default_spec, run_campaign
from lvlib.experiments.flight_study import case4_simulator
from lvlib.experiments.provenance import ROOT, inputs_read, provenance, read_json, write_json
from lvlib.flight import PARAM_NAMES

SEED = 16


def _histograms(res, bins: int = 40) -> dict:
    """Histogram of each tracking figure over the flights that did not fail (counts and bin edges)."""
    ok = res.columns["fail_code"] == 0
    out = {}
    for f in TRACKING:
        x = res.quantity(f)[ok]
        x = x[np.isfinite(x)]
        if x.size:
            counts, edges = np.histogram(x, bins=bins)
            out[f] = {"counts": counts.tolist(), "edges": edges.tolist()}
    return out


def _miss_sample(res, n_max: int = 2000) -> dict:
    """Thrust and specific-impulse factors, wind speed and terminal miss of up to n_max completed flights."""
    ok = np.nonzero(res.columns["fail_code"] == 0)[0][:n_max]
    col = {n: res.params[ok, j] for j, n in enumerate(PARAM_NAMES)}
    return {"index": res.index[ok].tolist(), "thrust_scale": col["thrust_scale"].tolist(),
            "isp_scale": col["isp_scale"].tolist(),
            "wind_speed": np.hypot(col["wind_peak_y"], col["wind_peak_z"]).tolist(),
            "miss_position": res.columns["miss_position"][ok].tolist(),
            "miss_velocity": res.columns["miss_velocity"][ok].tolist()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=10_000)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--batch-size", type=int, default=DEFAULT_BATCH_SIZE)
    ap.add_argument("--address", default=None)
    ap.add_argument("--max-batches", type=int, default=None)
    args = ap.parse_args()
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    tic = time.perf_counter()
    settings = {"n": args.n, "workers": args.workers, "batch_size": args.batch_size, "controller": "hinf",
                "address": args.address is not None, "max_batches": args.max_batches}
    record = provenance(__file__, seeds={"campaign": SEED}, settings=settings)
    t_build = time.perf_counter()
    sim = case4_simulator("hinf")
    build_time = time.perf_counter() - t_build
    # the store's name: the sources, the data files the simulator was built from, and the campaign's size
    key = hashlib.sha256(json.dumps([record["closure"], record["script_hash"], inputs_read(), args.n,
                                     args.batch_size, SEED]).encode()).hexdigest()[:12]
    out_dir = ROOT / "_build" / "campaign" / f"dispersion-{key}"
    spec = default_spec(sim.model.scenario)
    res = run_campaign(FlightBatch(sim), args.n, spec, seed=SEED, batch_size=args.batch_size, address=args.address,
                       n_workers=args.workers, out_dir=out_dir, progress=True, max_batches=args.max_batches)
    payload = {
        "description": res.description,
        "spec": [{"name": n, "unit": u, "law": law, "provenance": p} for n, u, law, p in spec.rows()],
        "n_requested": args.n,
        "summary": res.summary(q=(50.0, 90.0, 99.0, 100.0), k=5),
        "timing": {"simulator_build_s": build_time, "wall_s": res.wall_time, "cluster_start_s": res.start_time,
                   "run_s": res.run_time, "compute_s": res.compute_time, "overhead": res.overhead,
                   "batches_this_run": res.n_computed, "batches": res.n_batches, "workers": res.n_workers,
                   "script_s": time.perf_counter() - tic},
        "per_flight_table": str(out_dir.relative_to(ROOT)),
        "histograms": _histograms(res),
        "miss_vs_propulsion": _miss_sample(res),
    }
    target = ROOT / "data" / "campaign_dispersion.json"
    if res.n_computed < res.n_batches and target.is_file():
        # resumed: this run's clock covers only the batches it flew; keep the timing of the run that flew the
        # rest when it came from the same store, and say so
        old = read_json(target)
        if old.get("per_flight_table") == payload["per_flight_table"]:
            payload["timing"] = {**old["timing"], "resumed_batches_this_run": res.n_computed}
            print(f"resumed a store with {res.n_batches - res.n_computed} batches flown before: timing kept from "
                  "the run that flew them", flush=True)
    write_json(target, payload, record)
    s = payload["summary"]
    print(f"{s['n_flights']} of {args.n} flights (complete: {s['complete']}), passed {s['passed']}")
    print(json.dumps(s["failures"], indent=1))


if __name__ == "__main__":
    main()
