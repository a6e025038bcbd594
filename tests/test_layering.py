"""The package layering of README.md ("Layout"): every import points downward, checked by import-linter.

The contracts live in ``[tool.importlinter]`` of ``pyproject.toml``; this test runs them so that a
change that makes a lower layer import a higher one (or a solver import matplotlib) fails CI.
"""

import subprocess
import sys

import importlinter  # noqa: F401  (a test dependency: the check must run, never skip)
from pathlib import Path


ROOT = Path(__file__).resolve().parents[1]


def test_import_contracts_hold():
    run = subprocess.run(
        [sys.executable, "-c", "import sys; from importlinter.cli import lint_imports_command; sys.exit(lint_imports_command())"],
        cwd=ROOT, capture_output=True, text=True, env={"PYTHONPATH": str(ROOT / "src"), "PATH": ""},
    )
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-2000:]
    assert "0 broken" in run.stdout
