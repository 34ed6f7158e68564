"""``pip install .`` into an empty virtual environment, then the README's campaign example at 10 flights.

What a new user of the library (not of the book) gets: the package and its declared dependencies only
(``pyproject.toml``; no ``requirements.txt``, no editable install), lvlib imported from the new
environment's site-packages, the example run from the repository's folder (where the book's data files
are) on the default LocalCluster.  Usage (``make check-install``)::

    python tests/install/check_install.py [--keep]     # --keep: leave the environment in _build/install-check

Exits non-zero, with the step that failed, if the install or the example fails.
"""
from __future__ import annotations

import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
VENV = ROOT / "_build" / "install-check"
N_FLIGHTS = 10


def example_code(n: int, out_dir: str) -> str:
    """The README's campaign example, with ``n`` flights, a scratch ``out_dir`` and the default cluster."""
    text = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    code = next(b for b in blocks if "run_campaign" in b)
    code = code.replace("10_000", str(n))
    code = re.sub(r'out_dir="[^"]*"', f"out_dir={out_dir!r}", code)
    code = re.sub(r',\s*address="[^"]*"', "", code)
    assert "address" not in code and str(n) in code, code
    return "import lvlib as _l; print('lvlib from', _l.__file__)\n" + code


def run(cmd: list[str], **kw) -> subprocess.CompletedProcess:
    print("$", " ".join(map(str, cmd)), flush=True)
    return subprocess.run(cmd, check=True, text=True, **kw)


def main(keep: bool) -> int:
    tic = time.perf_counter()
    shutil.rmtree(VENV, ignore_errors=True)
    run([sys.executable, "-m", "venv", str(VENV)])
    py = VENV / "bin" / "python"
    run([str(py), "-m", "pip", "install", "--quiet", "--upgrade", "pip"])
    run([str(py), "-m", "pip", "install", "--quiet", str(ROOT)])
    t_install = time.perf_counter() - tic
    with tempfile.TemporaryDirectory() as tmp:
        script = Path(tmp) / "readme_campaign.py"
        script.write_text(example_code(N_FLIGHTS, str(Path(tmp) / "campaign")))
        out = run([str(py), str(script)], cwd=ROOT, capture_output=True,
                  env={"PATH": "/usr/bin:/bin", "OPENBLAS_NUM_THREADS": "1", "HOME": tmp}).stdout
    print(out)
    where = re.search(r"lvlib from (\S+)", out).group(1)
    assert str(VENV) in where, f"lvlib was imported from {where}, not from the new environment"
    assert re.search(r"max Q alpha_T per flight \[Pa rad\].*median \d+", out), "no percentiles printed"
    failed = re.search(r"flights failing, by cause: \{'failed': (\d+)", out)
    assert failed and 0 <= int(failed.group(1)) <= N_FLIGHTS, "no failure counts printed"
    print(f"check-install: ok; pip install {t_install:.0f} s, {N_FLIGHTS}-flight campaign "
          f"{time.perf_counter() - tic - t_install:.0f} s")
    if not keep:
        shutil.rmtree(VENV, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main("--keep" in sys.argv[1:]))
