"""Benchmark of the nine vertex syntheses with weight set 1 and weight set 2 (section 4.4 part 1).

Target (this machine, 2 cores, shared): the nine 2-DOF H-infinity syntheses, cold (each run in a fresh
Python process, nothing cached) and serial, <= 5 s together, for each weight set.  Two timings per run:

* ``with_construction``: :func:`lvlib.control.hinf.design_2dof_hinf` on the nine design plants (the
  plant's state space, the generalized plant of Fig. 4.15, the SB10AD gamma iteration and the
  controller), as the schedule calls it;
* ``solver_only``: :func:`lvlib.control.hinf.hinfsyn_bounded` on the nine generalized plants built
  beforehand (the gamma iteration and the controller only).

Wall clock (``time.perf_counter``), median of ``--repeat`` cold runs; the load average is recorded
because the machine is shared.  Reads ``data/scheduling_vehicle.json`` and writes
``data/vertices_bench.json``.

Usage::

    .venv/bin/python scripts/bench_vertices.py [--repeat 3]
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

from lvlib.control.hinf import design_2dof_hinf, generalized_plant, hinfsyn_bounded  # noqa: F401  (the cold runs'
from lvlib.control.weights import primary_weight_set  # noqa: F401                    code, recorded in the provenance)
from lvlib.experiments import scheduling_study  # noqa: F401
from lvlib.experiments.provenance import ROOT, provenance, read_json, write_json
from lvlib.util.report import print_table

TARGET_S = 5.0

_COLD = r"""
import json, sys, time
t_import = time.perf_counter()
from lvlib.control.hinf import design_2dof_hinf, generalized_plant, hinfsyn_bounded
from lvlib.control.plant import pitch_plant
from lvlib.control.weights import primary_weight_set
from lvlib.experiments import scheduling_study as ss
from lvlib.experiments.provenance import read_json
from lvlib.scheduling.vertices import MU_ALPHA_FLOOR, VERTEX_TIMES
from lvlib.util.threads import single_thread_blas
t_import = time.perf_counter() - t_import
n = int(sys.argv[1])
plant = ss.study_plant(ss.flight_from_payload(read_json("data/scheduling_vehicle.json")["flight"]))
w = primary_weight_set(n)
params = [plant.params(t, MU_ALPHA_FLOOR) for t in VERTEX_TIMES]
with single_thread_blas():
    t0 = time.perf_counter()
    for p in params:
        design_2dof_hinf(pitch_plant(p), w)
    t_with = time.perf_counter() - t0
    P = [generalized_plant(pitch_plant(p), w) for p in params]
    t0 = time.perf_counter()
    for Pk in P:
        hinfsyn_bounded(Pk, nmeas=2, ncon=1)
    t_solver = time.perf_counter() - t0
print(json.dumps({"import_s": t_import, "with_construction_s": t_with, "solver_only_s": t_solver}))
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3, help="cold runs per weight set (median reported)")
    args = ap.parse_args()
    read_json("data/scheduling_vehicle.json")          # the flight the cold runs read (recorded as an input)
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}
    runs: dict[str, list[dict]] = {}
    for n in (1, 2):
        runs[f"set{n}"] = []
        for _ in range(args.repeat):
            out = subprocess.run([sys.executable, "-c", _COLD, str(n)], cwd=ROOT, env=env, capture_output=True,
                                 text=True, check=True)
            runs[f"set{n}"].append(json.loads(out.stdout.strip().splitlines()[-1]))
    med = {k: {q: statistics.median(r[q] for r in v) for q in v[0]} for k, v in runs.items()}
    rows = []
    for k, m in med.items():
        rows.append((f"{k}: nine syntheses with construction", m["with_construction_s"], TARGET_S,
                     m["with_construction_s"] <= TARGET_S))
        rows.append((f"{k}: nine syntheses, solver only", m["solver_only_s"], TARGET_S, m["solver_only_s"] <= TARGET_S))
    print_table(rows, ["item", "time s", "target s", "met"], ["", ".3f", ".1f", ""])
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    payload = {"runs": runs, "median": med, "target_s": TARGET_S, "load_average": load, "repeat": args.repeat}
    out = write_json("data/vertices_bench.json", payload, provenance(__file__, settings={"repeat": args.repeat}))
    print(f"load average {load:.2f}; wrote {Path(out).relative_to(ROOT)}")


if __name__ == "__main__":
    main()
