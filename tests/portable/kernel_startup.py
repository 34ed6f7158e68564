# IPython start-up file of the portability harness (tests/portable/harness.py): runs in every notebook
# kernel before the first cell, checks that the configuration asked for took effect and records what it saw.
def _lvlib_portable_check():
    import json
    import os

    spec = os.environ.get("LVLIB_PORTABLE_EXPECT")
    if not spec:
        return
    spec = json.loads(spec)
    import numpy
    import scipy.linalg  # noqa: F401  (loads SciPy's OpenBLAS)
    import threadpoolctl
    from numpy._core._multiarray_umath import __cpu_features__ as feats

    try:
        import slycot  # noqa: F401  (loads slycot's OpenBLAS, if it bundles one)
    except ImportError:
        pass
    from lvlib.util.jitter import active

    why = []
    kernels = sorted({i.get("architecture") or "?" for i in threadpoolctl.threadpool_info()
                      if i.get("internal_api") == "openblas"})
    if spec["blas"] and any(k.lower() != spec["blas"].lower() for k in kernels):
        why.append(f"OpenBLAS reports {kernels}, expected {spec['blas']}")
    on = [lv for lv in spec["numpy_off"] if feats.get(lv)]
    if on:
        why.append(f"NumPy levels still on: {on}")
    j = active()
    got = None if j is None else str(j.seed)
    if got != spec["jitter"]:
        why.append(f"jitter {got}, expected {spec['jitter']}")
    saw = {"openblas": kernels, "numpy_on": [k for k in ("X86_V3", "X86_V4", "AVX512_ICL", "AVX512_SPR",
                                                          "ASIMD", "ASIMDHP", "ASIMDDP", "SVE") if feats.get(k)],
           "jitter": got, "numpy": numpy.__version__}
    rec = {"pid": os.getpid(), "ok": not why, "why": "; ".join(why), "saw": saw}
    with open(spec["record"], "a") as fh:
        fh.write(json.dumps(rec) + "\n")
    if why:
        raise RuntimeError("portability configuration not in effect: " + "; ".join(why))


_lvlib_portable_check()
del _lvlib_portable_check
