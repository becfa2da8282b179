"""Warnings for data that look like a common mistake: a reversed force
(checked on simulated demonstrations, whose sign is right by construction,
and on the same ones negated) and millimetres taken for metres."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

import segreplay as sr
from segreplay.plausibility import approach_checks, force_looks_reversed, warn_if_force_reversed


def _negated(d: sr.Demonstration) -> sr.Demonstration:
    return sr.Demonstration(d.t, d.p, -d.f, d.q, d.tau, d.truth)


def _teacher_demos() -> list[tuple[str, sr.Demonstration]]:
    return [
        (f"{s}-{seed}", sr.simulate_demonstration(s, seed))
        for s in ("wipe", "tilted", "wall", "edge")
        for seed in (0, 1)
    ]


def _dataset_demos() -> list[tuple[str, sr.Demonstration]]:
    out = []
    for scenario in ("table", "tilted", "wall", "edge", "table_to_edge"):
        for seed, extra in ((0, {}), (1, {"contacts": 2}), (2, {"contacts": 3, "force_noise": 0.5})):
            d = sr.datasets.synthetic_contact_task(seed, scenario=scenario, **extra)  # type: ignore[arg-type]
            out.append((f"{scenario}-{seed}", d))
    return out


@pytest.fixture(scope="module")
def demos() -> list[tuple[str, sr.Demonstration]]:
    return _teacher_demos() + _dataset_demos()


def test_right_sign_never_warns_reversed_sign_always_does(demos: list[tuple[str, sr.Demonstration]]) -> None:
    for name, d in demos:
        checks = approach_checks(d)
        assert checks, name  # every simulated contact has a judged approach
        assert not force_looks_reversed(checks), (name, [c.alignment for c in checks])
        # The first contact comes after free motion along the force (truth: into the surface).
        first = checks[0]
        assert first.alignment > 0.5, (name, first)
        t0, t1 = d.truth["contact_intervals"][0]
        assert t0 - 0.05 <= first.onset <= t1, (name, first.onset, t0)
        flipped = approach_checks(_negated(d))
        assert force_looks_reversed(flipped), (name, [c.alignment for c in flipped])
        np.testing.assert_allclose([c.alignment for c in flipped], [-c.alignment for c in checks], atol=1e-12)


def test_preprocess_warns_once_and_names_the_fix(demos: list[tuple[str, sr.Demonstration]]) -> None:
    _, d = demos[0]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sr.preprocess(d)  # right sign: silent
        sr.preprocess(_negated(d), force_on="tool")  # reversed and said so: silent
    with pytest.warns(sr.SegreplayWarning, match=r"use --force-on tool \(force_on='tool'\)") as rec:
        sr.preprocess(_negated(d))
    assert len(rec) == 1 and "\n" not in str(rec[0].message)
    with pytest.warns(sr.SegreplayWarning, match="use --force-on environment"):
        sr.preprocess(d, force_on="tool")


def test_undecidable_recordings_are_silent() -> None:
    n = 3000
    t = np.arange(n) * 1e-3
    rng = np.random.default_rng(5)
    still = sr.Demonstration(t, np.full((n, 3), 0.4), rng.normal(0, 0.05, (n, 3)))  # no contact
    assert approach_checks(still) == []
    # Pressing from the first sample on: no onset to judge.
    pressing = sr.Demonstration(t, np.full((n, 3), 0.4), np.tile([0.0, 0.0, -10.0], (n, 1)))
    assert approach_checks(pressing) == []
    # A contact reached without moving (the surface came to the tool): no approach.
    f = np.zeros((n, 3))
    f[1500:, 2] = -10.0
    assert approach_checks(sr.Demonstration(t, np.full((n, 3), 0.4), f)) == []
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert not warn_if_force_reversed(still)


def test_millimetres_warn_on_load(tmp_path: Path) -> None:
    d = sr.simulate_demonstration("wipe", 0)
    mm = sr.Demonstration(d.t, d.p * 1e3, d.f)
    mm.save(tmp_path / "mm.csv")
    with pytest.warns(
        sr.SegreplayWarning, match=r"mm\.csv: p: positions span \d+(\.\d+)? m along z: millimetres\?"
    ):
        sr.Demonstration.load(tmp_path / "mm.csv")
    mm.save(tmp_path / "mm.npz")
    with pytest.warns(sr.SegreplayWarning, match="millimetres"):
        sr.Demonstration.load(tmp_path / "mm.npz")
    # The unit named in the header: scaled, no warning.
    text = (tmp_path / "mm.csv").read_text().splitlines()
    text[0] = "t,x_mm,y_mm,z_mm,fx,fy,fz"
    (tmp_path / "named.csv").write_text("\n".join(text) + "\n")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        back = sr.Demonstration.load(tmp_path / "named.csv")
        d.save(tmp_path / "m.csv")
        sr.Demonstration.load(tmp_path / "m.csv")  # metres: silent
    np.testing.assert_allclose(back.p, d.p, rtol=1e-13)
