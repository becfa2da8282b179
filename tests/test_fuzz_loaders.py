"""Fuzz targets of every loader: demonstration CSV (raw bytes and
table-shaped text in every dialect), NPZ (raw bytes and archives of odd
arrays), ROS 2 bags (raw and damaged storage files) and the program and
environment JSON. Each input loads or raises inside the error tree
(tests/fuzz_budget.py); a CSV that loads holds what Python's own float()
reads from its cells."""

from __future__ import annotations

import io
import json
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import segreplay as sr
from fuzz_budget import budget, tolerated

NAMES = [
    "t",
    "time",
    "t_ms",
    "timestamp",
    "x",
    "px",
    "pos_x",
    "x_mm",
    "y",
    "py",
    "z",
    "pz",
    "fx",
    "Fx",
    "force_x",
]
NAMES += [
    "fy",
    "Fy",
    "fz",
    "Fz",
    "fz_N",
    "q1",
    "q2",
    "joint1",
    "tau1",
    "tau2",
    "effort1",
    "",
    "a",
    "t [s]",
    '"x"',
]

cells = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(-(10**20), 10**20).map(str),
    st.sampled_from(
        ["", " ", "nan", "-inf", "1e400", "1,5", "1.5.5", "0x10", "1_0", '"2"', "abc", "\t3 ", "+.5"]
    ),
    st.text(max_size=6),
)


def _load_bytes(data: bytes, suffix: str, **options: Any) -> sr.Demonstration | None:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"demo{suffix}"
        path.write_bytes(data)
        return tolerated(f"load {suffix} bytes", lambda: sr.Demonstration.load(path, **options))


@budget(ci=300, weight=1.0)
@given(st.binary(max_size=600))
def test_csv_bytes(data: bytes) -> None:
    _load_bytes(data, ".csv")


@budget(ci=300, weight=1.0)
@given(
    header=st.lists(st.sampled_from(NAMES), min_size=1, max_size=12),
    rows=st.lists(st.lists(cells, min_size=0, max_size=13), max_size=8),
    sep=st.sampled_from([",", ";", "\t", "  "]),
    end=st.sampled_from(["\n", "\r\n", "\r", ""]),
    columns=st.one_of(
        st.none(),
        st.dictionaries(
            st.sampled_from(["t", "x", "fz", "q1", "w"]),
            st.sampled_from([*NAMES, "px:mm", "t:ms", "a:b"]),
            max_size=3,
        ),
    ),
)
def test_csv_tables(
    header: list[str], rows: list[list[str]], sep: str, end: str, columns: dict[str, str] | None
) -> None:
    text = sep.join(header) + "\n" + "\n".join(sep.join(r) for r in rows) + end
    _load_bytes(text.encode("utf-8", "surrogatepass"), ".csv", columns=columns)


@budget(ci=300, weight=1.0)
@given(
    values=st.lists(
        st.lists(st.floats(allow_nan=False, allow_infinity=False), min_size=7, max_size=7),
        min_size=1,
        max_size=20,
    ),
    sep=st.sampled_from([",", ";", "\t", " "]),
)
def test_csv_numbers_are_pythons_floats(values: list[list[float]], sep: str) -> None:
    t = np.arange(len(values), dtype=float)
    rows = [[repr(float(ti)), *(repr(v) for v in r[1:])] for ti, r in zip(t, values, strict=True)]
    text = (
        sep.join(["t", "x", "y", "z", "fx", "fy", "fz"]) + "\n" + "\n".join(sep.join(r) for r in rows) + "\n"
    )
    demo = _load_bytes(text.encode(), ".csv")
    assert demo is not None  # finite, increasing: always loads
    want = np.array([[float(c) for c in r] for r in rows])
    np.testing.assert_array_equal(np.column_stack([demo.t, demo.p, demo.f]), want)


@budget(ci=150, weight=0.5)
@given(st.binary(max_size=400))
def test_npz_bytes(data: bytes) -> None:
    _load_bytes(data, ".npz")


arrays_ = st.one_of(
    st.builds(np.zeros, st.sampled_from([(0,), (3,), (3, 3), (2, 3), (3, 2), (), (3, 3, 1)])),
    st.builds(lambda n: np.arange(n, dtype=np.float64), st.integers(0, 5)),
    st.sampled_from(
        [
            np.array(["a", "b"]),
            np.array([1 + 2j]),
            np.array([True, False]),
            np.array(5),
            np.array("{}"),
            np.array('{"contact_intervals": 3}'),
            np.array("[1]"),
            np.array([np.nan, 1.0, 2.0]),
        ]
    ),
)


@budget(ci=150, weight=0.5)
@given(
    st.dictionaries(
        st.sampled_from(["t", "p", "f", "q", "tau", "truth", "meta", "other"]), arrays_, max_size=8
    )
)
def test_npz_archives(arrays: dict[str, np.ndarray]) -> None:
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    _load_bytes(buf.getvalue(), ".npz")


@pytest.fixture(scope="module")
def bags() -> dict[str, bytes]:
    """The storage file of a small bag (40 wrench and 40 pose messages) per storage plugin."""
    pytest.importorskip("rosbags")
    from test_rosbag import standard_topics, write_bag

    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for storage in ("mcap", "db3"):
            topics = {k: v[:40] for k, v in standard_topics().items()}
            bag = write_bag(Path(tmp) / f"bag_{storage}", storage, topics)
            out[storage] = next(bag.glob(f"*.{storage}")).read_bytes()
    return out


@budget(ci=40, weight=0.05)
@given(
    storage=st.sampled_from(["mcap", "db3"]),
    cut=st.floats(0.0, 1.0),
    flips=st.lists(st.tuples(st.floats(0.0, 1.0), st.integers(0, 255)), max_size=6),
    raw=st.booleans(),
    noise=st.binary(max_size=200),
)
def test_bags(
    bags: dict[str, bytes], storage: str, cut: float, flips: list[tuple[float, int]], raw: bool, noise: bytes
) -> None:
    whole = bags[storage]
    data = bytearray(noise if raw else whole[: max(1, int(len(whole) * cut))] if cut < 0.98 else whole)
    for where, byte in flips if data else []:
        data[min(len(data) - 1, int(where * len(data)))] = byte
    _load_bytes(bytes(data), f".{storage}")


json_values = st.recursive(
    st.none() | st.booleans() | st.floats() | st.integers(-(2**70), 2**70) | st.text(max_size=8),
    lambda children: (
        st.lists(children, max_size=4) | st.dictionaries(st.text(max_size=8), children, max_size=4)
    ),
    max_leaves=20,
)


@st.composite
def programs(draw: st.DrawFn) -> Any:
    """A program JSON damaged in one place, or any JSON value."""
    base = draw(st.sampled_from(list(PROGRAMS)))
    doc = json.loads(PROGRAMS[base])
    if draw(st.booleans()):
        return draw(json_values)
    path: list[Any] = []
    node = doc
    for _ in range(draw(st.integers(0, 4))):
        if isinstance(node, dict) and node:
            key = draw(st.sampled_from(sorted(node)))
        elif isinstance(node, list) and node:
            key = draw(st.integers(0, len(node) - 1))
        else:
            break
        path.append(key)
        node = node[key]
    replacement = draw(json_values)
    if not path:
        return replacement
    holder = doc
    for key in path[:-1]:
        holder = holder[key]
    if draw(st.booleans()):
        holder[path[-1]] = replacement
    elif isinstance(holder, dict):
        del holder[path[-1]]
    else:
        holder.pop(path[-1])
    return doc


PROGRAMS: dict[str, str] = {}


def _programs() -> None:
    if not PROGRAMS:
        demo = sr.datasets.synthetic_contact_task(0, strokes=1)
        PROGRAMS["table"] = (
            sr.segment(demo).to_json() if hasattr(sr.TaskProgram, "to_json") else _program_text(demo)
        )


def _program_text(demo: sr.Demonstration) -> str:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "p.json"
        sr.segment(demo).save(path)
        return path.read_text()


_programs()


@budget(ci=200, weight=0.5)
@given(programs())
def test_program_json(doc: Any) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "p.json"
        path.write_text(json.dumps(doc))
        tolerated("load program json", lambda: sr.TaskProgram.load(path))


@budget(ci=200, weight=0.5)
@given(json_values | st.builds(lambda s: {"surfaces": s}, st.lists(json_values, max_size=3)))
def test_environment_json(doc: Any) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "env.json"
        path.write_text(json.dumps(doc))
        tolerated("load environment json", lambda: sr.sim.Environment.load(path))
