"""The code passes ruff (check and format, with ruff.toml) and mypy (setup.cfg's [mypy]) at zero errors.

The tools come with the `test` extra, so one that is missing fails here instead of skipping: they run as
`python -m` of this interpreter, so the virtual environment need not be activated.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RUFF_PATHS = ("oceanplan", "sim", "policies", "tests", "benchmarks")


def _run(*args: str) -> None:
    result = subprocess.run([sys.executable, "-m", *args], cwd=ROOT, capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


def test_ruff_check_passes():
    _run("ruff", "check", *RUFF_PATHS)


def test_ruff_format_leaves_the_code_as_it_is():
    _run("ruff", "format", "--check", *RUFF_PATHS)


def test_mypy_passes():
    _run("mypy")  # on the files that setup.cfg's [mypy] names
