"""figures: each plot writes a valid PNG atomically and returns its path; the
figures hold the expected axes and shading; bad input raises DataError and
leaves no file."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from matplotlib.image import imread

import segreplay as sr
from segreplay import figures

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
SPANS = [(0.0, 0.5, "free"), (0.5, 1.5, "contact"), (1.5, 2.0, "free")]


@pytest.fixture
def demo(rng: np.random.Generator) -> sr.Demonstration:
    t = np.arange(2000) * 1e-3
    p = 0.4 + 1e-4 * np.cumsum(rng.standard_normal((2000, 3)), axis=0)
    f = (p - 0.4) @ np.diag([100.0, 200.0, 2e4]).T
    return sr.Demonstration(t, p, f, truth={"contact_intervals": [[0.5, 1.5]]})


def assert_png(path: Path) -> None:
    assert path.read_bytes()[:8] == PNG_MAGIC
    img = imread(path)
    assert img.ndim == 3 and img.shape[0] > 100 and img.shape[1] > 300
    assert img[..., :3].std() > 0.05  # not a blank canvas
    assert [p.name for p in path.parent.iterdir() if p.name.startswith(".")] == []  # no temp left


def _shaded(ax: object) -> int:
    from matplotlib.patches import Rectangle

    return sum(isinstance(p, Rectangle) for p in ax.patches)  # type: ignore[attr-defined]


def test_demonstration(tmp_path: Path, demo: sr.Demonstration) -> None:
    out = figures.plot_demonstration(demo, tmp_path / "demo.png")
    assert out == tmp_path / "demo.png"
    assert_png(out)
    fig = figures.figure_demonstration(demo)
    assert len(fig.axes) == 2
    assert all(len(ax.lines) == 3 for ax in fig.axes)
    assert all(_shaded(ax) == 1 for ax in fig.axes)  # the truth's contact interval
    fig = figures.figure_demonstration(demo, contact_intervals=[(0.1, 0.2), (0.3, 0.4)])
    assert _shaded(fig.axes[0]) == 2


def test_stiffness(tmp_path: Path, demo: sr.Demonstration) -> None:
    est = sr.estimate_impedance(demo, window=0.3)
    assert_png(figures.plot_stiffness(est, SPANS, tmp_path / "k.png"))
    fig = figures.figure_stiffness(est, SPANS)
    assert len(fig.axes) == 2 and fig.axes[1].get_yscale() == "log"
    assert _shaded(fig.axes[0]) == 1  # only the contact span
    kzz = fig.axes[0].lines[2].get_ydata()
    assert np.nanmedian(np.asarray(kzz)) == pytest.approx(2e4, rel=0.05)


def test_replay(tmp_path: Path, demo: sr.Demonstration) -> None:
    t = np.arange(0.0, 2.0, 2e-3)
    trace = {"t": t, "p": np.full((len(t), 3), 0.4), "f": np.zeros((len(t), 3))}
    assert_png(figures.plot_replay(demo, trace, tmp_path / "replay.png", spans=SPANS))
    fig = figures.figure_replay(demo, trace)
    assert len(fig.axes) == 6 and all(len(ax.lines) == 2 for ax in fig.axes)


def test_timeline(tmp_path: Path) -> None:
    assert_png(figures.plot_timeline(SPANS, tmp_path / "timeline.png"))
    fig = figures.figure_timeline([*SPANS, (2.0, 2.5, "return")])
    (ax,) = fig.axes
    assert [t.get_text() for t in ax.get_yticklabels()] == ["free", "contact", "return"]
    assert ax.get_xlim() == (0.0, 2.5)


@pytest.mark.parametrize(
    ("spans", "match"),
    [
        ([(1.0, 0.5, "free")], r"spans\[0\]: need finite t_start < t_end"),
        ([(0.0, float("nan"), "free")], r"spans\[0\]"),
        ([(0.0, 1.0)], r"spans\[0\]: expected \(t_start, t_end, kind\)"),
        ([(0.0, 1.0, "free"), ("a", 1.0, "free")], r"spans\[1\]: times must be numbers"),
        ([], "no segments"),
    ],
)
def test_bad_spans(tmp_path: Path, spans: list[tuple[object, ...]], match: str) -> None:
    with pytest.raises(sr.DataError, match=match):
        figures.plot_timeline(spans, tmp_path / "t.png")
    assert list(tmp_path.iterdir()) == []


def test_bad_trace_and_path(tmp_path: Path, demo: sr.Demonstration) -> None:
    t = np.arange(10) * 1e-3
    with pytest.raises(sr.DataError, match=r"trace: missing 'f'") as e:
        figures.plot_replay(demo, {"t": t, "p": np.zeros((10, 3))}, tmp_path / "r.png")
    assert e.value.field == "trace.f"
    with pytest.raises(sr.DataError, match=r"trace\.p: expected \(10,3\)"):
        figures.plot_replay(
            demo, {"t": t, "p": np.zeros((10, 2)), "f": np.zeros((10, 3))}, tmp_path / "r.png"
        )
    bad_t = t.copy()
    bad_t[4] = bad_t[3]
    with pytest.raises(sr.DataError, match=r"trace\.t: not strictly increasing at index 4"):
        figures.figure_replay(demo, {"t": bad_t, "p": np.zeros((10, 3)), "f": np.zeros((10, 3))})
    with pytest.raises(sr.DataError, match=r"figures are written as \.png"):
        figures.plot_demonstration(demo, tmp_path / "demo.jpg")
    assert list(tmp_path.iterdir()) == []


def test_spans_of_program_json_and_objects() -> None:
    doc = {"segments": [{"kind": k, "t_start": a, "t_end": b, "normal": [0, 0, 1]} for a, b, k in SPANS]}
    assert figures.spans_of(doc) == SPANS

    class Seg:
        def __init__(self, a: float, b: float, kind: str) -> None:
            self.t_start, self.t_end, self.kind = a, b, kind

    class Program:
        def __init__(self) -> None:
            self.segments = [Seg(*s) for s in SPANS]

    assert figures.spans_of(Program()) == SPANS
    with pytest.raises(sr.DataError, match="no 'segments'"):
        figures.spans_of({"format": "segreplay.program"})
    with pytest.raises(sr.DataError, match=r"segments\[0\]"):
        figures.spans_of({"segments": [{"kind": "free", "t_start": 0.0}]})
