"""How many inputs the fuzzers tried: counted per test, checked per test, reported once per run.

A fuzz module keeps a :class:`collections.Counter` of the inputs it tried, registered here under a
title with :func:`register`; ``tests/hardening/conftest.py`` prints every registered counter at
the end of the run (the issue asks for the count). :func:`tries_every_example` makes a fuzz test
check its own count, so that no test depends on which other tests ran before it.
"""

from __future__ import annotations

import functools
from collections import Counter

REPORTS: dict[str, Counter] = {}


def register(title: str) -> Counter:
    """A new counter of the inputs tried, printed as ``title`` at the end of the run."""
    return REPORTS.setdefault(title, Counter())


def tries_every_example(counts: Counter, key: str):
    """Decorator, outermost (above ``@given`` and its settings): every example goes through ``counts[key]``.

    The wrapped hypothesis test fails unless it added at least its ``max_examples`` to
    ``counts[key]``: a fuzzer that silently tried fewer inputs than its settings say (a strategy
    that filters most draws away, a check that returns before counting) is caught by the test
    itself, whatever ran before it.
    """

    def wrap(test):
        # hypothesis keeps the settings a test was decorated with on the test function.
        wanted = test._hypothesis_internal_use_settings.max_examples

        @functools.wraps(test)
        def run(*args, **kwargs):
            before = counts[key]
            test(*args, **kwargs)
            tried = counts[key] - before
            assert tried >= wanted, f"{test.__name__} tried {tried} inputs, fewer than its {wanted} examples"

        return run

    return wrap


def summary_lines() -> list[str]:
    """One line per registered counter that counted anything: its total and each count."""
    lines = []
    for title, counts in REPORTS.items():
        if counts:
            total = sum(v for k, v in counts.items() if ":" not in k)
            lines.append(f"{title}: {total} inputs tried: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))
    return lines
