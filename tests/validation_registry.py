"""Registry of the validation, property and edge-case tests listed in ``docs/validation.md``.

A test declares what it checks with the :func:`validation` decorator::

    @validation(kind="edge case", source="closed form: det(K + U^2 K_a) = 0", tolerance="1e-10 relative")
    def test_divergence_closed_form(): ...

The arguments must be string literals: ``tools/make_validation_doc.py`` reads them from the test
files' syntax trees (no test module is imported), so the document is generated from exactly what
the suite contains, and ``tests/hardening/test_validation_doc.py`` fails if the committed
``docs/validation.md`` differs. Tests of ``tests/validation/`` may use the decorator too; those that
do not are listed with their docstring and the module docstring as the source.
"""

from __future__ import annotations

KINDS = ("validation", "regression", "property", "edge case", "fuzz", "reproducibility")

REGISTRY: dict[str, dict] = {}


def validation(*, kind: str, source: str, tolerance: str):
    """Mark a test as a documented check.

    Parameters
    ----------
    kind : str
        One of :data:`KINDS`.
    source : str
        Where the expected value or law comes from (reference, closed form, physics argument).
    tolerance : str
        The tolerance and why it is right.
    """
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")
    if not source or not tolerance:
        raise ValueError("source and tolerance must be non-empty")

    def mark(func):
        REGISTRY[f"{func.__module__}::{func.__name__}"] = {"kind": kind, "source": source, "tolerance": tolerance}
        func.validation = {"kind": kind, "source": source, "tolerance": tolerance}
        return func

    return mark
