"""Resolve a planform's defining parameters from any sufficient set of redundant inputs.

Each planform family states its relations (``S = 2 b c``, ``AR = 4 b^2 / S`` ...) as rules
"target from sources". Rules are applied in priority order until nothing new follows, so a
directly given geometric value always wins over one derived from area or aspect ratio; the
values not used are then checked against the resulting planform by the caller.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass

from wingflutter.core.validate import InputError


@dataclass(frozen=True)
class Rule:
    """``target = formula(*sources)``: one way to obtain a quantity from others."""

    target: str
    sources: tuple[str, ...]
    formula: Callable[..., float]


def derivable(known: Iterable[str], rules: Sequence[Rule]) -> set[str]:
    """Return every quantity that follows from the names in ``known`` (values not needed)."""
    have = set(known)
    grew = True
    while grew:
        grew = False
        for rule in rules:
            if rule.target not in have and all(s in have for s in rule.sources):
                have.add(rule.target)
                grew = True
    return have


def _insufficient(
    given: Sequence[str], missing: Sequence[str], inputs: Sequence[str], rules, required, kind
) -> InputError:
    unused = [name for name in inputs if name not in given]
    enough = [
        name for name in unused if set(required) <= derivable([*given, name], rules)
    ]
    got = ", ".join(given) if given else "nothing"
    if enough:
        advice = f"also give one of: {', '.join(enough)}"
    else:
        advice = f"give more of: {', '.join(unused)}"
    return InputError(
        f"insufficient inputs for a {kind} planform: given {got}, which do not determine "
        f"{', '.join(missing)}; {advice}"
    )


def resolve(
    given: Mapping[str, float],
    rules: Sequence[Rule],
    required: Sequence[str],
    *,
    inputs: Sequence[str],
    kind: str,
) -> tuple[dict[str, float], dict[str, frozenset[str]]]:
    """Apply ``rules`` to ``given`` until the ``required`` quantities are known.

    Parameters
    ----------
    given : mapping of str to float
        Validated input values.
    rules : sequence of Rule
        In priority order; the first applicable rule fires, then the scan restarts.
    required : sequence of str
        Defining parameters of the planform.
    inputs : sequence of str
        All user-facing input names (used to suggest what is missing).
    kind : str
        Planform family, for messages.

    Returns
    -------
    values : dict
        Given and derived values.
    origin : dict
        For each value, the given inputs it was computed from.

    Raises
    ------
    InputError
        When ``given`` does not determine every required quantity; the message names what is
        missing and which single extra input would suffice.
    """
    values = dict(given)
    origin = {name: frozenset({name}) for name in given}
    fired = True
    while fired:
        fired = False
        for rule in rules:
            if rule.target in values or not all(s in values for s in rule.sources):
                continue
            values[rule.target] = rule.formula(*(values[s] for s in rule.sources))
            origin[rule.target] = frozenset().union(*(origin[s] for s in rule.sources))
            fired = True
            break
    missing = [name for name in required if name not in values]
    if missing:
        raise _insufficient(list(given), missing, inputs, rules, required, kind)
    return values, origin
