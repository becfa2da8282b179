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
    with pytest.raises(sr.DataError, match="t: no column for t in the header"):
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


# ------------------------------------------------------------ CSV layouts


def _write(path: Path, header: list[str], rows: np.ndarray, sep: str = ",", comma: bool = False) -> None:
    """A table written independently of segreplay's writer (Python's repr of each float)."""

    def cell(v: float) -> str:
        text = repr(float(v))
        return text.replace(".", ",") if comma else text

    lines = [sep.join(header)] + [sep.join(cell(v) for v in r) for r in rows]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


def test_fast_reader_matches_numpy_loadtxt(tmp_path: Path, rng: np.random.Generator) -> None:
    d = make_demo(rng, n=500)
    path = tmp_path / "d.csv"
    d.save(path)
    ref = np.loadtxt(path, delimiter=",", skiprows=1)
    back = sr.Demonstration.load(path)
    got = np.column_stack([back.t, back.p, back.f, back.q, back.tau])
    np.testing.assert_array_equal(got, ref)
    assert "source" not in back.meta  # DESIGN.md's own layout: nothing to report


@pytest.mark.parametrize(
    ("header", "sep", "comma", "scale"),
    [
        (["time", "px", "py", "pz", "Fx", "Fy", "Fz"], ",", False, [1, 1, 1, 1, 1, 1, 1]),
        (["timestamp", "pos_x", "pos_y", "pos_z", "force_x", "force_y", "force_z"], ";", True, [1] * 7),
        (
            ["t_ms", "x_mm", "y_mm", "z_mm", "fx_N", "fy_N", "fz_N"],
            "\t",
            False,
            [1e-3, 1e-3, 1e-3, 1e-3, 1, 1, 1],
        ),
        (
            ["time[us]", "X(cm)", "Y(cm)", "Z(cm)", "Fx[kN]", "Fy[kN]", "Fz[kN]"],
            " ",
            False,
            [1e-6] + [1e-2] * 3 + [1e3] * 3,
        ),
        (
            ["stamp", "tcp.x", "tcp.y", "tcp.z", "wrench.force.x", "wrench.force.y", "wrench.force.z"],
            ";",
            False,
            [1] * 7,
        ),
    ],
)
def test_common_layouts_are_recognised(
    tmp_path: Path, rng: np.random.Generator, header: list[str], sep: str, comma: bool, scale: list[float]
) -> None:
    d = make_demo(rng, n=60, joints=False)
    raw = np.column_stack([d.t, d.p, d.f]) / np.asarray(scale, dtype=float)
    path = tmp_path / "rec.csv"
    _write(path, header, raw, sep, comma)
    back = sr.Demonstration.load(path)
    np.testing.assert_allclose(
        np.column_stack([back.t, back.p, back.f]), np.column_stack([d.t, d.p, d.f]), rtol=1e-14, atol=0
    )
    src = back.meta["source"]
    assert src["format"] == "csv" and src["delimiter"] == sep and src["decimal"] == ("," if comma else ".")
    assert list(src["columns"]) == ["t", "x", "y", "z", "fx", "fy", "fz"]
    assert list(src["columns"].values()) == header
    assert src["scale"] == {r: s for r, s in zip(src["columns"], scale, strict=True) if s != 1}


def test_joint_columns_units_and_numbering(tmp_path: Path, rng: np.random.Generator) -> None:
    d = make_demo(rng, n=40)
    assert d.q is not None and d.tau is not None
    header = [
        "t",
        "x",
        "y",
        "z",
        "fx",
        "fy",
        "fz",
        "joint2_deg",
        "joint1_deg",
        "effort1 [Nmm]",
        "effort2 [Nmm]",
        "note",
    ]
    rows = np.column_stack([d.t, d.p, d.f, np.degrees(d.q[:, ::-1]), d.tau * 1e3, np.zeros(40)])
    path = tmp_path / "j.csv"
    _write(path, header, rows)
    back = sr.Demonstration.load(path)
    assert back.q is not None and back.tau is not None
    np.testing.assert_allclose(back.q, d.q, rtol=1e-14)
    np.testing.assert_allclose(back.tau, d.tau, rtol=1e-14)
    assert back.meta["source"]["ignored"] == ["note"]
    _write(path, ["t", "x", "y", "z", "fx", "fy", "fz", "q1", "q3"], rows[:, :9])
    with pytest.raises(sr.DataError, match=r"q: joint columns q1, q3: expected q1\.\.q2") as e:
        sr.Demonstration.load(path)
    assert e.value.field == "q"


def test_user_named_columns(tmp_path: Path, rng: np.random.Generator) -> None:
    d = make_demo(rng, n=30, joints=False)
    header = ["stamp_s", "a", "b", "c", "x", "fx", "fy", "fz"]
    rows = np.column_stack([d.t, d.p * 1e3, np.zeros(30), d.f])
    path = tmp_path / "u.csv"
    _write(path, header, rows)
    with pytest.raises(sr.DataError, match=r"y: no column for y in the header \(stamp_s, a, b") as e:
        sr.Demonstration.load(path)
    assert e.value.field == "y"
    back = sr.Demonstration.load(path, columns={"x": "a:mm", "y": "b:mm", "z": "c:mm"})
    np.testing.assert_allclose(back.p, d.p, rtol=1e-14)
    assert back.meta["source"]["ignored"] == ["x"]
    same = sr.Demonstration.load(path, columns="x=A:mm, y=b:mm,z=c:mm")  # names match without case
    np.testing.assert_array_equal(same.p, back.p)
    for columns, match in [
        ({"w": "a"}, "unknown role 'w'"),
        ({"x": "nope"}, r"x=nope: no column 'nope' in the header"),
        ({"x": "a", "y": "a"}, "'a' given for both x and y"),
        ("x", "expected ROLE=NAME"),
    ]:
        with pytest.raises(sr.DataError, match=match) as e:
            sr.Demonstration.load(path, columns=columns)
        assert e.value.field == "columns"
    d.save(tmp_path / "n.npz")
    with pytest.raises(sr.DataError, match="only CSV files take columns="):
        sr.Demonstration.load(tmp_path / "n.npz", columns={"x": "a"})


def test_ambiguous_header_lists_the_candidates(tmp_path: Path) -> None:
    path = tmp_path / "a.csv"
    path.write_text("t,x,px,y,z,fx,fy,fz,force_z\n" + "0,1,2,3,4,5,6,7,8\n")
    with pytest.raises(sr.DataError) as e:
        sr.Demonstration.load(path)
    msg = str(e.value)
    assert "\n" not in msg and e.value.field == "x"
    assert "x: ambiguous header, candidates 'x', 'px'" in msg and "--columns x=NAME" in msg
    back = sr.Demonstration.load(path, columns={"x": "px", "fz": "force_z"})
    assert back.p.tolist() == [[2.0, 3.0, 4.0]] and back.f.tolist() == [[5.0, 6.0, 8.0]]
    assert back.meta["source"]["ignored"] == ["x", "fz"]


def test_bad_cells_name_column_and_row_in_every_dialect(tmp_path: Path) -> None:
    path = tmp_path / "b.csv"
    header = "time;px;py;pz;Fx;Fy;Fz"
    path.write_text(header + "\n0,0;1;2;3;4;5;6\n\n0,1;1;2;3;x4;5;6\n")
    with pytest.raises(sr.DataError, match=r"column 'Fx', row 2: not a number \('x4'\)") as e:
        sr.Demonstration.load(path)
    assert (e.value.field, e.value.index) == ("Fx", 2)
    path.write_text("t x y z fx fy fz\n0 1 2 3 4 5 6\n1 1 2 3 4 5\n")
    with pytest.raises(sr.DataError, match="row 1 has 6 values, expected 7") as e:
        sr.Demonstration.load(path)
    assert e.value.index == 1
    # Quoted cells, a byte-order mark, CRLF and trailing delimiters are read.
    path.write_bytes(b'\xef\xbb\xbf"t","x","y","z","fx","fy","fz",\r\n"0",1,2,3,4,5,6,\r\n')
    assert sr.Demonstration.load(path).p.tolist() == [[1.0, 2.0, 3.0]]


def test_a_number_only_python_reads_still_fails_in_one_line(tmp_path: Path) -> None:
    # Python's float() takes "1_0"; the Rust reader does not, so the scanner
    # finds nothing and the reader's own error (column and row) is raised.
    path = tmp_path / "u.csv"
    path.write_text("t,x,y,z,fx,fy,fz\n0,1_0,2,3,4,5,6\n")
    with pytest.raises(sr.DataError, match=r"u\.csv: x: not a number") as e:
        sr.Demonstration.load(path)
    assert (e.value.field, e.value.index) == ("x", 0)


def test_non_utf8_and_unreadable(tmp_path: Path) -> None:
    path = tmp_path / "bin.csv"
    path.write_bytes(b"t,x,y,z,fx,fy,fz\n0,1,2,3,4,5,\xff\n")
    with pytest.raises(sr.DataError, match="not a text CSV file"):
        sr.Demonstration.load(path)
    with pytest.raises(FileNotFoundError):
        sr.Demonstration.load(tmp_path / "missing.csv")
