"""Budgets and counts of the fuzz tests (``tests/test_fuzz_*.py``).

Inside CI (and by default) every target runs its own small, seeded number
of examples (``SEGREPLAY_CI=1`` derandomises them: tests/conftest.py). A
long run outside CI sets ``SEGREPLAY_FUZZ_EXAMPLES=N``: each target then
runs ``N × weight`` examples (the slow simulation targets have small
weights), and ``SEGREPLAY_FUZZ_REPORT=FILE`` writes the number of inputs each
target actually ran to FILE as JSON (``python benches/fuzz.py`` does both).

A fuzz target passes when every input either succeeds or raises inside the
error tree: :class:`segreplay.SegreplayError` and its subclasses, or
``OSError`` for I/O. Warnings on odd data are expected and ignored here.
"""

from __future__ import annotations

import atexit
import json
import os
import warnings
from collections import Counter
from collections.abc import Callable
from typing import Any, TypeVar

from hypothesis import HealthCheck, settings

import segreplay as sr

__all__ = ["COUNTS", "budget", "tolerated"]

SCALE = int(os.environ.get("SEGREPLAY_FUZZ_EXAMPLES", "0") or 0)
COUNTS: Counter[str] = Counter()
T = TypeVar("T")


def budget(ci: int, weight: float = 1.0) -> settings:
    """Hypothesis settings: ``ci`` examples, or ``SEGREPLAY_FUZZ_EXAMPLES × weight`` when set."""
    n = max(1, round(SCALE * weight)) if SCALE else ci
    return settings(
        max_examples=n,
        deadline=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much, HealthCheck.data_too_large],
    )


def tolerated(target: str, call: Callable[[], T]) -> T | None:
    """Runs ``call``; an error of the tree is a pass (``None``), anything else propagates."""
    COUNTS[target] += 1
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sr.SegreplayWarning)
        try:
            return call()
        except (sr.SegreplayError, OSError):
            return None


def _report(path: str) -> None:
    old: dict[str, Any] = {}
    if os.path.exists(path):
        with open(path, encoding="utf-8") as fh:
            old = json.load(fh)
    merged = Counter(old) + COUNTS
    with open(path, "w", encoding="utf-8") as fh:
        json.dump(dict(sorted(merged.items())), fh, indent=2)


if os.environ.get("SEGREPLAY_FUZZ_REPORT"):
    atexit.register(_report, os.environ["SEGREPLAY_FUZZ_REPORT"])
