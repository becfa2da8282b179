"""The program and environment formats, defined once in the core: the JSON
Schemas ``segreplay schema`` prints (generated from that definition) validate
every program and environment the CLI writes (each teacher scenario's
``segreplay demo``, ``segreplay analyze``), close every object, and refuse
what the core refuses for unknown and missing fields; the CLI refuses a bad
program (unknown field at any depth, missing field, value out of range) in
one ``error:`` line naming the field's path."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import jsonschema
import pytest

import segreplay as sr
from segreplay import _core, sim
from segreplay.cli import main
from segreplay.datasets import synthetic_contact_task
from segreplay.replay_environment import default_environment
from segreplay.segmentation import default_settings
from segreplay.teacher import SCENARIOS


def _schema(capsys: pytest.CaptureFixture[str], which: str) -> dict[str, Any]:
    assert main(["schema", which]) == 0
    out, err = capsys.readouterr()
    assert err == ""
    doc: dict[str, Any] = json.loads(out)
    jsonschema.Draft202012Validator.check_schema(doc)
    return doc


def _objects(node: Any, at: str = "#") -> list[tuple[str, dict[str, Any]]]:
    found: list[tuple[str, dict[str, Any]]] = []
    if isinstance(node, dict):
        if "properties" in node:
            found.append((at, node))
        for k, v in node.items():
            found += _objects(v, f"{at}/{k}")
    elif isinstance(node, list):
        for i, v in enumerate(node):
            found += _objects(v, f"{at}/{i}")
    return found


@pytest.mark.parametrize("which", ["program", "environment", "settings"])
def test_the_schema_is_draft_2020_12_and_closes_every_object(
    capsys: pytest.CaptureFixture[str], which: str
) -> None:
    doc = _schema(capsys, which)
    assert doc["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    objects = _objects(doc)
    assert len(objects) >= {"program": 8, "environment": 2, "settings": 2}[which]
    for at, obj in objects:
        assert obj.get("additionalProperties") is False, at
        for name, prop in obj["properties"].items():
            assert prop.get("description") or "$ref" in prop or "const" in prop, f"{at}/{name}"


def test_the_settings_schema_validates_the_defaults_and_refuses_a_misspelt_setting(
    capsys: pytest.CaptureFixture[str],
) -> None:
    doc = _schema(capsys, "settings")
    defaults = default_settings()
    jsonschema.validate(defaults, doc)
    assert set(doc["properties"]) == set(defaults)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({"onset_sigma": 4.0}, doc)
    demo = synthetic_contact_task(0, rate=200.0, strokes=1)
    with pytest.raises(sr.DataError, match="onset_sigma"):
        sr.segment(demo, settings={"onset_sigma": 4.0})


@pytest.fixture(scope="module")
def written(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """The program and environment files ``segreplay demo`` writes for every teacher scenario,
    and the program ``segreplay analyze`` writes from the first one's demonstration."""
    out: dict[str, Path] = {}
    for scenario in SCENARIOS:
        d = tmp_path_factory.mktemp(scenario)
        assert main(["-q", "demo", "--scenario", scenario, "-o", str(d)]) == 0
        out[f"demo {scenario}"] = d
    analyzed = tmp_path_factory.mktemp("analyze") / "program.json"
    demo_csv = out[f"demo {SCENARIOS[0]}"] / "demonstration.csv"
    assert main(["-q", "analyze", str(demo_csv), "-o", str(analyzed)]) == 0
    out["analyze"] = analyzed.parent
    return out


def test_the_schemas_validate_what_the_cli_writes(
    capsys: pytest.CaptureFixture[str], written: dict[str, Path]
) -> None:
    program = jsonschema.Draft202012Validator(_schema(capsys, "program"))
    environment = jsonschema.Draft202012Validator(_schema(capsys, "environment"))
    for name, d in written.items():
        doc = json.loads((d / "program.json").read_text())
        assert not list(program.iter_errors(doc)), name
        assert any(s["kind"] == "contact" for s in doc["segments"]), name
        if (d / "env.json").exists():
            assert not list(environment.iter_errors(json.loads((d / "env.json").read_text()))), name
    edge = json.loads((written["demo edge"] / "program.json").read_text())
    assert max(len(s.get("constrained_directions", [])) for s in edge["segments"]) == 2


def _bad(doc: dict[str, Any], edit: str) -> str:
    """The field path the edit breaks (the first contact segment's index is ``c``)."""
    c = next(i for i, s in enumerate(doc["segments"]) if s["kind"] == "contact")
    seg = doc["segments"][c]
    if edit == "unknown":
        seg["stifness_estimate"] = seg.pop("stiffness_estimate")
        return f"segments[{c}].stifness_estimate: unknown field"
    if edit == "unknown deep":
        seg["force_profile"]["extra"] = 1.0
        return f"segments[{c}].force_profile.extra: unknown field"
    if edit == "unknown top":
        doc["comment"] = "hello"
        return "comment: unknown field"
    if edit == "missing":
        del seg["identified"]
        return f"segments[{c}].identified: missing field"
    if edit == "missing deep":
        del doc["analysis"]["window"]
        return "analysis.window: missing field"
    if edit == "negative stiffness":
        seg["stiffness_estimate"] = -1.0
        return f"segments[{c}].stiffness_estimate: must be >= 0"
    if edit == "not unit":
        seg["normal"] = [0.0, 0.0, 1.5]
        return f"segments[{c}].normal: must be a unit vector"
    if edit == "t_end <= t_start":
        seg["t_end"] = seg["t_start"]
        return f"segments[{c}].t_end: must be > t_start"
    if edit == "version":
        doc["version"] = 7
        return "version: unsupported version 7"
    raise AssertionError(edit)


EDITS = [
    "unknown",
    "unknown deep",
    "unknown top",
    "missing",
    "missing deep",
    "negative stiffness",
    "not unit",
    "t_end <= t_start",
    "version",
]
# What JSON Schema can say as well (unit length and time order are not expressible in it).
SCHEMA_REFUSES = {"unknown", "unknown deep", "unknown top", "missing", "missing deep", "negative stiffness"}


@pytest.mark.parametrize("edit", EDITS)
def test_the_cli_refuses_a_bad_program_in_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], written: dict[str, Path], edit: str
) -> None:
    doc = json.loads((written["demo wipe"] / "program.json").read_text())
    expected = _bad(doc, edit)
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(doc))
    for argv in (["replay", str(bad), "-o", str(tmp_path / "t.npz")], ["inspect", str(bad)]):
        assert main(argv) == 1
        _, err = capsys.readouterr()
        lines = err.splitlines()
        assert len(lines) == 1 and "Traceback" not in err, err
        assert lines[0].startswith(f"error: {bad}: {expected}"), lines[0]
    assert not (tmp_path / "t.npz").exists()
    validator = jsonschema.Draft202012Validator(json.loads(_core.program_schema()))
    if edit in SCHEMA_REFUSES:
        assert list(validator.iter_errors(doc)), edit


def test_a_bad_environment_is_refused_in_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], written: dict[str, Path]
) -> None:
    env = json.loads((written["demo wipe"] / "env.json").read_text())
    env["surfaces"][0]["dampng"] = env["surfaces"][0].pop("damping")
    bad = tmp_path / "env.json"
    bad.write_text(json.dumps(env))
    program = str(written["demo wipe"] / "program.json")
    assert main(["replay", program, "--env", str(bad), "-o", str(tmp_path / "t.npz")]) == 1
    _, err = capsys.readouterr()
    assert err == f"error: {bad}: surfaces[0].dampng: unknown field (did you mean damping?)\n"
    validator = jsonschema.Draft202012Validator(json.loads(_core.environment_schema()))
    assert list(validator.iter_errors(env))


def test_defaults_are_the_cores(capsys: pytest.CaptureFixture[str]) -> None:
    """One definition site: the Python defaults, the schema's defaults and the CLI's help all read
    the core's values."""
    d = _core.defaults()
    assert sim.Plane().stiffness == d["table"]["stiffness"] and sim.Plane().friction == d["table"]["friction"]
    assert sim.Motor().rotor_inertia == d["motor"]["rotor_inertia"]
    assert sim.Motor().stiffness == d["motor"]["stiffness"]
    assert sim.Arm("spatial3").n == d["arms"]["spatial3"]["joints"] == 3
    plane = json.loads(_core.environment_schema())["$defs"]["Surface"]["oneOf"][0]["properties"]
    assert plane["stiffness"]["default"] == d["table"]["stiffness"]
    assert plane["damping"]["default"] == d["table"]["damping"]
    assert main(["replay", "--help"]) == 0
    out = " ".join(capsys.readouterr().out.split())
    table = d["table"]
    assert f"{table['stiffness']:g} N/m, {table['damping']:g} N·s/m, μ {table['friction']:g}" in out
    env = default_environment()
    assert env["surfaces"][0]["stiffness"] == table["stiffness"]
