"""Portability harness: the book's chapters re-executed under arithmetic that really differs.

``make test`` executes every chapter with the CPU's own OpenBLAS kernel and NumPy's best SIMD loops.  A reader's
machine may pick another kernel (AVX-512, AVX2, SSE3, ARM NEON) and other loops, which round differently; a
printed number that depends on the last bits then fails nbval on that machine.  This harness runs nbval over
every chapter once per **configuration**:

* ``blas=<kernel>``: OpenBLAS forced to another kernel with ``OPENBLAS_CORETYPE``, for every x86-64 kernel the
  host can execute (Nehalem: SSE4.2; SandyBridge: AVX; Haswell: AVX2 + FMA; SkylakeX: AVX-512; a kernel the CPU
  lacks would die with SIGILL, so it is not tried).  Older kernels (Prescott, Core2) run as OpenBLAS's generic
  'Katmai' kernel in the scipy-openblas builds, several times slower and used by no current machine: not tried.  On
  other architectures (ARM, or macOS with Accelerate) the
  variable does not select a kernel here: the harness says so and skips these configurations.
* ``numpy=<level>``: NumPy's runtime dispatch reduced with ``NPY_DISABLE_CPU_FEATURES``: every dispatch level the
  host has from ``<level>`` up is switched off (only dispatch-level names can be switched off in NumPy 2.x;
  the list is ``numpy._core._multiarray_umath.__cpu_dispatch__`` intersected with the host's features);
* ``blas=<lowest>+numpy=<lowest>``: both at once, the arithmetic furthest from the native one;
* ``jitter=<seed>``: every covered solver start perturbed by 1e-12 relative (:mod:`lvlib.util.jitter`,
  ``LVLIB_JITTER``), which reaches what no environment variable reaches: a solve with several optima within
  reach lands in another one.

The native configuration (own kernel, full dispatch, no jitter) is what ``make test`` runs; it is listed and
skipped here unless asked for with ``--only native``.

Inside every notebook kernel an IPython start-up file checks that the configuration took effect (each
OpenBLAS library loaded reports the forced kernel through :mod:`threadpoolctl`, the switched-off NumPy levels
are off in ``__cpu_features__``, the jitter setting is the one asked for) and records what it saw; the harness
fails a configuration whose kernels did not all record a pass.

Usage::

    python tests/portable/harness.py            # every configuration but the native one
    python tests/portable/harness.py --list     # the configurations this host has, and why
    python tests/portable/harness.py --only jitter=1 --only blas=Nehalem
    python tests/portable/harness.py --jobs 1   # one configuration at a time, nbval's output on the terminal
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
STARTUP = Path(__file__).with_name("kernel_startup.py")

#: x86-64 OpenBLAS kernels tried, oldest first, with the CPU flags (``/proc/cpuinfo``) each needs
X86_KERNELS = (
    ("Nehalem", ("sse4_2",)),
    ("SandyBridge", ("avx",)),
    ("Haswell", ("avx2", "fma")),
    ("SkylakeX", ("avx512f", "avx512cd", "avx512bw", "avx512dq", "avx512vl")),
)
#: jitter seeds run by default
JITTER_SEEDS = (1,)


@dataclass(frozen=True)
class Config:
    """One configuration: a name, the environment it sets and what the kernel must see."""

    name: str
    env: dict = field(default_factory=dict)
    blas: str | None = None                # kernel every OpenBLAS must report (None: the native one)
    numpy_off: tuple[str, ...] = ()        # NumPy dispatch levels that must be off
    jitter: str | None = None              # LVLIB_JITTER value


def cpu_flags() -> set[str]:
    """CPU feature flags of the host (Linux ``/proc/cpuinfo``; empty elsewhere)."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("flags"):
                return set(line.split(":", 1)[1].split())
    except OSError:
        pass
    return set()


def numpy_dispatch() -> tuple[list[str], dict]:
    """NumPy's dispatch levels (ascending) and its runtime features, read in a fresh interpreter."""
    code = ("import json; from numpy._core._multiarray_umath import __cpu_dispatch__ as d, __cpu_features__ as f;"
            "print(json.dumps([list(d), {k: bool(v) for k, v in f.items()}]))")
    env = {k: v for k, v in os.environ.items() if k not in ("NPY_DISABLE_CPU_FEATURES", "NPY_ENABLE_CPU_FEATURES")}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env)
    levels, feats = json.loads(out.stdout)
    return levels, feats


def native_blas(coretype: str | None = None) -> list[str]:
    """Kernels the OpenBLAS libraries (NumPy's, SciPy's, slycot's) report, unforced or forced to ``coretype``."""
    code = ("import json, numpy, scipy.linalg, threadpoolctl\n"
            "try:\n    import slycot\nexcept ImportError:\n    pass\n"
            "print(json.dumps(sorted({i.get('architecture') or '?' for i in threadpoolctl.threadpool_info()"
            " if i.get('internal_api') == 'openblas'})))")
    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_CORETYPE"}
    if coretype:
        env["OPENBLAS_CORETYPE"] = coretype
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env)
    return json.loads(out.stdout)


def configurations(jitter_seeds=JITTER_SEEDS) -> tuple[list[Config], list[str]]:
    """The configurations this host can run, and notes on what was skipped and why."""
    notes: list[str] = []
    configs = [Config("native")]
    machine = platform.machine().lower()
    kernels: list[str] = []
    if machine in ("x86_64", "amd64") and sys.platform.startswith("linux"):
        flags = cpu_flags()
        native = {k.lower() for k in native_blas()}
        reported = set()
        for name, need in X86_KERNELS:
            if all(f in flags for f in need):
                # the kernel OpenBLAS really runs when asked for this one (e.g. Prescott runs as 'Katmai'
                # in the scipy-openblas builds); a request that falls back to the native kernel adds nothing
                got = native_blas(name)
                if len(got) != 1:
                    notes.append(f"blas={name}: skipped, the OpenBLAS libraries disagree ({got})")
                elif got[0].lower() in native:
                    notes.append(f"blas={name}: OpenBLAS runs its native kernel {got[0]} (make test runs it)")
                elif got[0].lower() in reported:
                    notes.append(f"blas={name}: OpenBLAS runs {got[0]}, already covered")
                else:
                    reported.add(got[0].lower())
                    kernels.append(name)
                    configs.append(Config(f"blas={name}", {"OPENBLAS_CORETYPE": name}, blas=got[0]))
                    if got[0].lower() != name.lower():
                        notes.append(f"blas={name}: OpenBLAS runs this request as its kernel {got[0]}")
            else:
                notes.append(f"blas={name}: skipped, the CPU lacks {', '.join(f for f in need if f not in flags)}")
    else:
        notes.append(f"OpenBLAS kernels: skipped on {machine} / {sys.platform} (OPENBLAS_CORETYPE is not used to "
                     "vary the kernel here: ARM builds or macOS Accelerate); NumPy dispatch and jitter still run")
    levels, feats = numpy_dispatch()
    host_levels = [lv for lv in levels if feats.get(lv)]
    for lv in levels:
        if lv not in host_levels:
            notes.append(f"numpy={lv}: skipped, the CPU lacks it")
    for i, lv in enumerate(host_levels):
        off = tuple(host_levels[i:])
        configs.append(Config(f"numpy=-{lv}", {"NPY_DISABLE_CPU_FEATURES": " ".join(off)}, numpy_off=off))
    if kernels and host_levels:
        low, off = kernels[0], tuple(host_levels)
        blas_low = next(c.blas for c in configs if c.name == f"blas={low}")
        configs.append(Config(f"blas={low}+numpy=-{host_levels[0]}",
                              {"OPENBLAS_CORETYPE": low, "NPY_DISABLE_CPU_FEATURES": " ".join(off)},
                              blas=blas_low, numpy_off=off))
    for seed in jitter_seeds:
        configs.append(Config(f"jitter={seed}", {"LVLIB_JITTER": str(seed)}, jitter=str(seed)))
    return configs, notes


def chapters() -> list[str]:
    """The chapter notebooks of ``_toc.yml`` (index and glossary are not notebooks)."""
    out = []
    for line in (ROOT / "_toc.yml").read_text().splitlines():
        line = line.strip()
        if "file:" in line:
            f = line.split("file:", 1)[1].strip()
            if (ROOT / f"{f}.ipynb").is_file():
                out.append(f"{f}.ipynb")
    return out


def run(config: Config, notebooks: list[str], extra: list[str], log: Path | None = None) -> tuple[bool, str]:
    """nbval over the notebooks under one configuration; (passed, summary).  With ``log``, nbval's output goes
    there (its failures are appended to the summary) instead of to the terminal."""
    with tempfile.TemporaryDirectory(prefix="lvlib-portable-") as tmp:
        ipdir = Path(tmp) / "ipython"
        (ipdir / "profile_default" / "startup").mkdir(parents=True)
        shutil.copy(STARTUP, ipdir / "profile_default" / "startup" / "00-lvlib-portable.py")
        record = Path(tmp) / "kernels.jsonl"
        env = {k: v for k, v in os.environ.items()
               if k not in ("OPENBLAS_CORETYPE", "NPY_DISABLE_CPU_FEATURES", "NPY_ENABLE_CPU_FEATURES",
                            "LVLIB_JITTER")}
        env.update(config.env)
        env["IPYTHONDIR"] = str(ipdir)
        env["LVLIB_PORTABLE_EXPECT"] = json.dumps({"name": config.name, "blas": config.blas,
                                                   "numpy_off": list(config.numpy_off), "jitter": config.jitter,
                                                   "record": str(record)})
        cmd = [sys.executable, "-m", "pytest", "--nbval", *notebooks, "--nbval-sanitize-with",
               str(ROOT / "book" / "sanitize.cfg"), "-p", "no:cacheprovider", "-q", *extra]
        tic = time.perf_counter()
        if log is None:
            proc = subprocess.run(cmd, cwd=ROOT, env=env)
        else:
            with open(log, "w") as fh:
                proc = subprocess.run(cmd, cwd=ROOT, env=env, stdout=fh, stderr=subprocess.STDOUT)
        wall = time.perf_counter() - tic
        seen = [json.loads(x) for x in record.read_text().splitlines()] if record.exists() else []
    bad = [s for s in seen if not s.get("ok")]
    checked = len(seen) >= len(notebooks) and not bad
    summary = (f"{config.name}: nbval {'passed' if proc.returncode == 0 else 'FAILED'}; "
               f"{len(seen)} of {len(notebooks)} kernels checked the configuration"
               f"{'' if checked else ' (NOT all passed: ' + '; '.join(s.get('why', '?') for s in bad) + ')'}"
               f"; {wall:.0f} s")
    if seen:
        summary += f"; kernels saw: {seen[0].get('saw')}"
    if log is not None and proc.returncode != 0:
        failed = [ln for ln in log.read_text().splitlines() if ln.startswith("FAILED")]
        summary += "\n        " + "\n        ".join(failed or ["(see " + str(log) + ")"]) + f"\n        log: {log}"
    return proc.returncode == 0 and checked, summary


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--list", action="store_true", help="list the configurations and exit")
    ap.add_argument("--only", action="append", default=[], help="run only this configuration (repeatable)")
    ap.add_argument("--jitter-seeds", type=int, nargs="*", default=list(JITTER_SEEDS))
    ap.add_argument("--notebook", action="append", default=[], help="only this chapter (repeatable)")
    ap.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1),
                    help="configurations run at once (default: 2, or 1 on a 1-core machine); with more than one, "
                         "nbval's output goes to _build/portable/<configuration>.log")
    args, extra = ap.parse_known_args(argv)
    configs, notes = configurations(tuple(args.jitter_seeds))
    if args.list:
        for c in configs:
            print(f"{c.name:32s} {' '.join(f'{k}={v}' for k, v in c.env.items()) or '(make test)'}")
        for n in notes:
            print("note:", n)
        return 0
    for n in notes:
        print("note:", n, flush=True)
    chosen = [c for c in configs if (c.name in args.only if args.only else c.name != "native")]
    unknown = set(args.only) - {c.name for c in configs}
    if unknown:
        print(f"unknown configuration(s) {sorted(unknown)}; this host has {[c.name for c in configs]}")
        return 2
    notebooks = args.notebook or chapters()
    if args.jobs < 1:
        ap.error(f"--jobs must be >= 1, got {args.jobs}")
    results = []
    if args.jobs == 1:
        for c in chosen:
            print(f"=== configuration {c.name}: {' '.join(f'{k}={v}' for k, v in c.env.items()) or 'native'}",
                  flush=True)
            results.append(run(c, notebooks, extra))
            print(results[-1][1], flush=True)
    else:
        from concurrent.futures import ThreadPoolExecutor

        logs = ROOT / "_build" / "portable"
        logs.mkdir(parents=True, exist_ok=True)
        print(f"{len(chosen)} configurations, {args.jobs} at a time; nbval logs in {logs.relative_to(ROOT)}/",
              flush=True)

        def one(c: Config) -> tuple[bool, str]:
            out = run(c, notebooks, extra, logs / f"{c.name.replace('=', '-').replace('+', '_')}.log")
            print(("  ok    " if out[0] else "  FAIL  ") + out[1], flush=True)
            return out

        with ThreadPoolExecutor(args.jobs) as pool:
            results = list(pool.map(one, chosen))
    print("\nportability summary:")
    for ok, s in results:
        print(("  ok    " if ok else "  FAIL  ") + s)
    return 0 if all(ok for ok, _ in results) else 1


if __name__ == "__main__":
    sys.exit(main())
