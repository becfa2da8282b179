"""Shared fixtures: seeded generators only (no hidden state between tests).

Property tests search randomly on a developer's machine (and keep what they
find in ``.hypothesis/``); with ``SEGREPLAY_CI=1`` (set by ``.ci/run``) they
replay a fixed, derandomized set, so a CI run is reproducible.
"""

from __future__ import annotations

import os

import numpy as np
import pytest
from hypothesis import settings

settings.register_profile("ci", derandomize=True, database=None)
if os.environ.get("SEGREPLAY_CI") == "1":
    settings.load_profile("ci")


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20261213)
