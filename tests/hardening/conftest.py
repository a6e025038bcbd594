"""Make ``tests/`` importable so the hardening tests can use ``validation_registry``; report the fuzz counts."""

from __future__ import annotations

import sys
from pathlib import Path

TESTS_DIR = Path(__file__).resolve().parents[1]
if str(TESTS_DIR) not in sys.path:
    sys.path.insert(0, str(TESTS_DIR))


def pytest_terminal_summary(terminalreporter):
    """Print how many inputs the fuzzers of this run tried (the issue asks for the count)."""
    from fuzz_counts import summary_lines

    for line in summary_lines():
        terminalreporter.write_line(line)
