"""Regenerate every data file under ``data/`` (``make data``), one generating script after another.

Each script writes its files with a provenance record (:mod:`lvlib.experiments.provenance`); this
driver runs them in a fixed order with a progress bar and a log per script under ``_build/data-logs/``,
then checks that no data file is stale.  Usage::

    python scripts/make_data.py            # everything
    python scripts/make_data.py vmc_cases bench_methods   # only these scripts (names without .py)
"""
from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

from tqdm import tqdm

ROOT = Path(__file__).resolve().parents[1]
#: (script, arguments), in the order they run; a script that reads another's output comes after it
JOBS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("calibration_sensitivity", ()),
    ("vmc_perturbation", ()),
    ("bench_methods", ()),               # writes flyable_guidance.json, which the next three read
    ("pipeline_jitter", ()),             # the pipeline rows again on a second ensemble (reads methods_timing.json)
    ("vmc_cases", ()),
    ("vmc_sweeps", ()),
    ("bench_control", ()),
    ("bench_hinf", ("--precompute",)),
    ("scorecard_sensitivity", ()),
    ("scheduling_vehicle", ()),
    ("scheduling_vertices", ()),
    ("scheduling_checks", ()),
    ("scheduling_discrete", ()),
    ("bench_scheduling", ()),
    ("flight_study", ()),
    ("bench_flight", ()),
    ("bench_campaign", ("--n", "1000")),
    ("campaign_dispersion", ()),
)


def main(only: list[str]) -> int:
    jobs = [j for j in JOBS if not only or j[0] in only]
    unknown = set(only) - {j[0] for j in JOBS}
    if unknown:
        print(f"unknown scripts: {sorted(unknown)}; known: {[j[0] for j in JOBS]}", file=sys.stderr)
        return 2
    logs = ROOT / "_build" / "data-logs"
    logs.mkdir(parents=True, exist_ok=True)
    failed = []
    tic = time.perf_counter()
    bar = tqdm(jobs, unit="script", desc="make data")
    for name, args in bar:
        bar.set_postfix_str(name)
        t0 = time.perf_counter()
        with open(logs / f"{name}.log", "w") as log:
            rc = subprocess.call([sys.executable, str(ROOT / "scripts" / f"{name}.py"), *args], cwd=ROOT,
                                 stdout=log, stderr=subprocess.STDOUT)
        tqdm.write(f"{name}: {'ok' if rc == 0 else f'FAILED (exit {rc})'} in {time.perf_counter() - t0:.0f} s"
                   f" (log: {logs.relative_to(ROOT) / (name + '.log')})")
        if rc:
            failed.append(name)
    print(f"make data: {len(jobs) - len(failed)} of {len(jobs)} scripts ok in {time.perf_counter() - tic:.0f} s")
    from lvlib.experiments.provenance import read_json, stale_modules

    stale = []
    for f in sorted((ROOT / "data").glob("*.json")):
        rec = read_json(f).get("provenance")
        if rec is None or stale_modules(rec):
            stale.append(f.name)
    if stale:
        print(f"stale or unrecorded data files: {stale}", file=sys.stderr)
    return 1 if failed or stale else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
