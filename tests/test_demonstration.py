"""Demonstration: validation, CSV/NPZ round trips (bit for bit), and clear
errors for truncated or malformed files with nothing left behind."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import segreplay as sr
import segreplay.demonstration as demo_mod


def make_demo(rng: np.random.Generator, n: int = 50, joints: bool = True) -> sr.Demonstration:
    t = np.arange(n) * 1e-3
    q = rng.standard_normal((n, 2)) if joints else None
    tau = rng.standard_normal((n, 2)) if joints else None
    truth = {"contact_intervals": [[0.01, 0.03]], "surface_normal": np.array([0.0, 0.0, 1.0])}
    return sr.Demonstration(t, rng.standard_normal((n, 3)), rng.standard_normal((n, 3)), q, tau, truth)


@pytest.mark.parametrize("suffix", [".csv", ".npz"])
def test_round_trip_is_exact(tmp_path: Path, rng: np.random.Generator, suffix: str) -> None:
    d = make_demo(rng)
    path = tmp_path / f"demo{suffix}"
    d.save(path)
    back = sr.Demonstration.load(path)
    for name in ("t", "p", "f", "q", "tau"):
        np.testing.assert_array_equal(getattr(back, name), getattr(d, name))
    assert back.truth == {"contact_intervals": [[0.01, 0.03]], "surface_normal": [0.0, 0.0, 1.0]}
    if suffix == ".csv":
        assert (tmp_path / "demo.truth.json").exists()
        assert path.read_text().splitlines()[0] == "t,x,y,z,fx,fy,fz,q1,q2,tau1,tau2"


def test_csv_without_joints_or_truth(tmp_path: Path, rng: np.random.Generator) -> None:
    d = sr.Demonstration(np.arange(5.0), np.zeros((5, 3)), np.ones((5, 3)))
    d.save(tmp_path / "a.csv")
    back = sr.Demonstration.load(tmp_path / "a.csv")
    assert back.q is None and back.tau is None and back.truth == {}
    assert not (tmp_path / "a.truth.json").exists()


def test_validation_names_field_and_index() -> None:
    t = np.arange(10.0)
    with pytest.raises(sr.DataError, match="not strictly increasing at index 4") as e:
        sr.Demonstration(np.array([0, 1, 2, 3, 3, 5.0]), np.zeros((6, 3)), np.zeros((6, 3)))
    assert e.value.field == "t" and e.value.index == 4
    p = np.zeros((10, 3))
    p[7, 2] = np.nan
    with pytest.raises(sr.DataError, match="row 7") as e:
        sr.Demonstration(t, p, np.zeros((10, 3)))
    assert e.value.field == "p" and e.value.index == 7
    with pytest.raises(sr.DataError, match=r"f: expected \(10,3\)"):
        sr.Demonstration(t, np.zeros((10, 3)), np.zeros((10, 2)))


def test_truncated_and_malformed_csv(tmp_path: Path, rng: np.random.Generator) -> None:
    path = tmp_path / "d.csv"
    make_demo(rng, joints=False).save(path)
    text = path.read_text()
    path.write_text(text[: len(text) - 15])  # cut inside the last row
    with pytest.raises(sr.DataError, match="truncated") as e:
        sr.Demonstration.load(path)
    assert e.value.index is not None
    lines = text.splitlines()
    lines[3] = lines[3].replace(lines[3].split(",")[5], "abc", 1)
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(sr.DataError, match="column 'fy', row 2: not a number") as e:
        sr.Demonstration.load(path)
    assert e.value.field == "fy" and e.value.index == 2
    path.write_text("a,b,c\n1,2,3\n")
    with pytest.raises(sr.DataError, match="header must start with t,x,y,z,fx,fy,fz"):
        sr.Demonstration.load(path)
    path.write_text("")
    with pytest.raises(sr.DataError, match="empty file"):
        sr.Demonstration.load(path)
    bad_npz = tmp_path / "x.npz"
    bad_npz.write_bytes(b"not a zip")
    with pytest.raises(sr.DataError, match=r"not a readable \.npz"):
        sr.Demonstration.load(bad_npz)
    with pytest.raises(sr.DataError, match="unknown demonstration format"):
        sr.Demonstration.load(tmp_path / "x.txt")


def test_failed_save_leaves_nothing(
    tmp_path: Path, rng: np.random.Generator, monkeypatch: pytest.MonkeyPatch
) -> None:
    def boom(*args: object) -> None:
        raise OSError("disk full")

    monkeypatch.setattr(demo_mod, "write_csv_table", boom)
    with pytest.raises(OSError, match="disk full"):
        make_demo(rng).save(tmp_path / "d.csv")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("suffix", [".csv", ".npz"])
def test_meta_round_trips(tmp_path: Path, suffix: str) -> None:
    meta = {
        "source": {"format": "rosbag2", "t0_ns": 1_700_000_000_000_000_123},
        "preprocessing": {"rate": 500.0},
    }
    d = sr.Demonstration(np.arange(5.0), np.zeros((5, 3)), np.ones((5, 3)), meta=meta)
    d.save(tmp_path / f"m{suffix}")
    assert sr.Demonstration.load(tmp_path / f"m{suffix}").meta == meta
    if suffix == ".csv":
        assert (tmp_path / "m.meta.json").exists()
