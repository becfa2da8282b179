"""The command line with recordings in their own layouts: ``--columns`` on
``analyze`` and ``inspect``, the layout in the summary, and one-line warnings
(a reversed force, millimetres) on stderr that leave the exit code alone."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import segreplay as sr
from segreplay import cli


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def warning_lines(err: str) -> list[str]:
    return [line for line in err.splitlines() if line.startswith("warning: ")]


@pytest.fixture(scope="module")
def wipe() -> sr.Demonstration:
    return sr.simulate_demonstration("wipe", 0)


def write_layout(path: Path, d: sr.Demonstration, force_sign: float = 1.0) -> None:
    """``time_ms;px;py;pz;Fx;Fy;Fz`` with a decimal comma, positions in mm (unnamed)."""
    rows = np.column_stack([d.t * 1e3, d.p * 1e3, force_sign * d.f])
    lines = ["time_ms;px;py;pz;Fx;Fy;Fz"] + [
        ";".join(repr(float(v)).replace(".", ",") for v in r) for r in rows
    ]
    path.write_text("\n".join(lines) + "\n")


def test_analyze_with_columns(
    tmp_path: Path, wipe: sr.Demonstration, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "rec.csv"
    write_layout(path, wipe)
    out_json = tmp_path / "p.json"
    code, out, err = run(capsys, "-q", "analyze", str(path), "-o", str(out_json))
    assert code == 0
    warn = warning_lines(err)
    assert len(warn) == 1 and "millimetres?" in warn[0] and "--columns z=NAME:mm" in warn[0]
    code, out, err = run(
        capsys, "-q", "analyze", str(path), "-o", str(out_json), "--columns", "x=px:mm,y=py:mm,z=pz:mm"
    )
    assert code == 0 and err == ""
    assert (
        "columns t=time_ms (ms, ×0.001), x=px (mm, ×0.001)" in out and "delimiter ';', decimal comma" in out
    )
    program = sr.TaskProgram.load(out_json)
    reference = sr.segment(wipe)
    assert [s.kind for s in program.segments] == [s.kind for s in reference.segments]


def test_reversed_force_warns_in_one_line(
    tmp_path: Path, wipe: sr.Demonstration, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "neg.csv"
    sr.Demonstration(wipe.t, wipe.p, -wipe.f).save(path)
    code, _, err = run(capsys, "-q", "analyze", str(path), "-o", str(tmp_path / "p.json"))
    warn = warning_lines(err)
    assert code == 0 and len(warn) == 1, err
    assert "the force pushes the tool away from where it moves into contact" in warn[0]
    assert "--force-on tool" in warn[0]
    code, _, err = run(
        capsys, "-q", "analyze", str(path), "-o", str(tmp_path / "p.json"), "--force-on", "tool"
    )
    assert code == 0 and warning_lines(err) == []


def test_inspect_and_errors(
    tmp_path: Path, wipe: sr.Demonstration, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "rec.csv"
    write_layout(path, sr.Demonstration(wipe.t[:200], wipe.p[:200], wipe.f[:200]))
    code, out, err = run(capsys, "inspect", "--json", str(path), "--columns", "x=px:mm,y=py:mm,z=pz:mm")
    assert code == 0 and err == ""
    d = json.loads(out)
    assert d["columns"] == ["time_ms", "px", "py", "pz", "Fx", "Fy", "Fz"]
    assert d["source"]["delimiter"] == ";" and d["source"]["scale"]["x"] == 1e-3
    path.write_text("t,x,px,y,z,fx,fy,fz\n0,1,2,3,4,5,6,7\n")
    code, _, err = run(capsys, "inspect", str(path))
    assert code == 1 and len(err.splitlines()) == 1
    assert err.startswith("error: ") and "ambiguous header, candidates 'x', 'px'" in err
    code, _, err = run(capsys, "inspect", str(path), "--columns", "x=nope")
    assert code == 1 and "no column 'nope'" in err and len(err.splitlines()) == 1
