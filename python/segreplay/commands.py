"""The ``segreplay demo``, ``analyze`` and ``replay`` subcommands and the
figure and metrics writing they share."""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
from typing import Any

from .cli_options import add_input_arguments, free_space_setting, layout_note, load_input, output_path
from .demonstration import Demonstration
from .errors import DataError
from .estimation import estimate_impedance
from .execution import replay
from .figures import plot_demonstration, plot_replay, plot_stiffness, plot_timeline, spans_of
from .metrics import evaluate
from .program import StreamDelay, TaskProgram
from .progress import Stages
from .replay_environment import DEFAULT_DAMPING, DEFAULT_FRICTION, DEFAULT_STIFFNESS
from .scoring import segmentation_scores
from .segmentation import load_settings, segment
from .sim import DEFAULTS, Environment
from .trace import ReplayTrace

__all__ = ["register_analyze", "register_demo", "register_replay", "write_figures", "write_json"]


def write_json(path: str | os.PathLike[str], data: Any) -> Path:
    """Write ``data`` as indented JSON, atomically; returns the path."""
    text = json.dumps(data, indent=2, allow_nan=False) + "\n"
    with output_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


def _read_json(path: str, what: str) -> Any:
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as e:
        raise DataError(f"{what}: cannot read {path!r}: {e.strerror}", what) from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise DataError(f"{what}: {path!r} is not valid JSON ({e.msg}, line {e.lineno})", what) from None


def write_figures(
    out: Path,
    demo: Demonstration,
    program: TaskProgram,
    trace: ReplayTrace | None = None,
) -> list[Path]:
    """The figures of an analysis (and a replay) into ``out``: ``demonstration.png``
    (Fig. 5), ``stiffness.png`` (Fig. 6), ``timeline.png`` and ``replay.png`` (Fig. 7)."""
    out.mkdir(parents=True, exist_ok=True)
    spans = spans_of(program)
    a = program.analysis
    est = estimate_impedance(demo, window=a.window, model=a.model)  # type: ignore[arg-type]
    intervals = [(s[0], s[1]) for s in spans if s[2] == "contact"]
    paths = [
        plot_demonstration(demo, out / "demonstration.png", contact_intervals=intervals),
        plot_stiffness(est, spans, out / "stiffness.png"),
        plot_timeline(spans, out / "timeline.png", t_range=(float(demo.t[0]), float(demo.t[-1]))),
    ]
    if trace is not None:
        t0 = program.segments[0].t_start
        shifted = {"t": trace.t + t0, "p": trace.p, "f": trace.f}
        paths.append(plot_replay(demo, shifted, out / "replay.png"))
    return paths


# ------------------------------------------------------------ analyze


def register_analyze(sub: Any) -> None:
    """``segreplay analyze DEMO -o program.json [--plot DIR] [--truth truth.json]``."""
    p = sub.add_parser(
        "analyze",
        help="turn a demonstration into a task program",
        description=(
            "Estimate the environment's impedance along DEMO, find the constrained directions, cut the "
            "demonstration into free and contact segments and write the task program (JSON). With "
            "--truth (or ground truth stored with DEMO), also score the segmentation."
        ),
    )
    add_input_arguments(p)
    p.add_argument("-o", "--output", required=True, metavar="PROGRAM", help="the program to write (.json)")
    p.add_argument("--plot", metavar="DIR", help="write the figures (PNG) to DIR")
    p.add_argument("--truth", metavar="JSON", help="ground truth to score the segmentation against")
    p.add_argument(
        "--config",
        metavar="FILE",
        help="analysis settings (TOML or JSON, any subset; `segreplay schema settings` lists them)",
    )
    p.add_argument("--window", type=float, help="impedance estimation window, s (default 0.3)")
    p.add_argument("--model", choices=("K", "KB", "KBM"), help="impedance model (default K)")
    p.add_argument("--f-on", type=float, help="contact-on force threshold, N (default: from the data)")
    p.add_argument("--f-off", type=float, help="contact-off force threshold, N (default: f_on / 2)")
    p.set_defaults(handler=_analyze)


def _analyze(args: argparse.Namespace) -> int:
    stages = ("loading", "segmenting", *(("plotting",) if args.plot else ()))
    with Stages(stages, enabled=not args.quiet) as bar:
        with bar.stage("loading"):
            demo, report = load_input(args)
        settings = load_settings(args.config) if args.config else {}
        if args.keep_bias or args.no_drift:
            settings["free_space"] = free_space_setting(args)
        with bar.stage("segmenting"):
            program = segment(
                demo,
                settings=settings,
                window=args.window,
                model=args.model,
                f_on=args.f_on,
                f_off=args.f_off,
                source=args.demo,
            )
        truth = _read_json(args.truth, "truth") if args.truth else demo.truth
        scores = segmentation_scores(program, truth) if truth.get("contact_intervals") is not None else None
        program.save(args.output)
        if scores is not None:
            write_json(Path(args.output).with_name("metrics.json"), {"segmentation": scores})
        if args.plot:
            with bar.stage("plotting"):
                write_figures(Path(args.plot), demo, program)
    kinds = [s.kind for s in program.segments]
    done = [f"{report.n_out} samples at {report.rate:.0f} Hz"]
    if (note := layout_note(demo)) is not None:
        done.append(note)
    if report.resampled:
        done.append(f"resampled from {report.rate_in:.0f} Hz")
    done.append(f"free-space force: {program.analysis.bias_source}")
    if (delay := program.analysis.stream_delay) is not None:
        done.append(f"force delay: {_delay_note(delay)}")
    print(f"{args.output}: {len(kinds)} segments ({kinds.count('contact')} contact); " + "; ".join(done))
    if scores is not None:
        print(_table({"segmentation": scores}))
    return 0


def _delay_note(d: StreamDelay) -> str:
    """``+12.3 ± 0.4 ms, corrected`` (the stream delay of a program's analysis)."""
    se = "" if d.std_err is None else f" ± {1e3 * d.std_err:.1f}"
    what = "given" if d.given else ("corrected" if d.corrected else "not corrected")
    return f"{1e3 * d.delay:+.1f}{se} ms, {what}"


# ------------------------------------------------------------ replay


def register_replay(sub: Any) -> None:
    """``segreplay replay PROGRAM [--env env.json] [--arm …] [--place auto|X,Y,Z[,YAW_DEG]]
    [--baseline playback] -o trace.npz``."""
    p = sub.add_parser(
        "replay",
        help="run a task program on the simulated arm",
        description=(
            "Replay PROGRAM on the simulated arm (guarded approach, force control along the constrained "
            "directions, hysteresis lift-off), or play the recorded path back (--baseline playback); "
            "write the trace (.npz) and, with --metrics, the replay metrics (JSON)."
        ),
    )
    p.add_argument("program", metavar="PROGRAM", help="a task program (.json)")
    p.add_argument(
        "--env",
        metavar="JSON",
        help=(
            "the replay environment ('segreplay schema environment'; a surface's stiffness, damping "
            f"and friction default to {DEFAULT_STIFFNESS:g} N/m, {DEFAULT_DAMPING:g} N·s/m, "
            f"μ {DEFAULT_FRICTION:g}). Default: the demonstrated one, from the program (a plane per "
            "constrained direction, or the sphere or cylinder a curved contact slid on, with the "
            f"estimated stiffness, {DEFAULT_STIFFNESS:g} N/m where "
            f"not identified, {DEFAULT_DAMPING:g} N·s/m and μ {DEFAULT_FRICTION:g})"
        ),
    )
    presets = tuple(DEFAULTS["arms"])
    p.add_argument(
        "--arm",
        choices=("auto", *presets),
        default="auto",
        help=f"the arm (default auto: {presets[0]} for a demo in the X-Z plane, else {presets[-1]})",
    )
    p.add_argument(
        "--place",
        default="auto",
        metavar="auto|X,Y,Z[,YAW_DEG]",
        help=(
            "where the program (and its environment) sits on the arm: its origin in the arm's base "
            "frame, m, and a yaw about z, degrees (spatial3 only). Default auto: the identity when the "
            "whole path is inside the arm's well-conditioned workspace (Jacobian singular values >= "
            "0.10 m/rad, joints >= 5 deg from their limits), else the translation keeping it deepest "
            "inside. The trace stays in the program's frame"
        ),
    )
    p.add_argument("--baseline", choices=("playback",), help="plain playback of the recorded path instead")
    p.add_argument("-o", "--output", required=True, metavar="TRACE", help="the trace to write (.npz)")
    p.add_argument("--metrics", metavar="JSON", help="write the replay metrics here")
    p.add_argument("--seed", type=int, default=0, help="sensor noise seed (default 0)")
    p.set_defaults(handler=_replay)


def _replay(args: argparse.Namespace) -> int:
    program = TaskProgram.load(args.program)
    env = Environment.load(args.env) if args.env else None
    with Stages(("replaying", "scoring"), enabled=not args.quiet) as bar:
        with bar.stage("replaying"):
            trace = replay(
                program, env=env, arm=args.arm, place=args.place, baseline=args.baseline, seed=args.seed
            )
        with bar.stage("scoring"):
            metrics = evaluate(trace, program)
            trace.save(args.output)
    if args.metrics:
        write_json(args.metrics, {"replay": metrics})
    print(f"{args.output}: {trace.t.size} samples, {trace.end}")
    x, y, z, yaw = trace.place
    print(f"  placed on {trace.arm} at ({x:.3f}, {y:.3f}, {z:.3f}) m, yaw {yaw:.1f} deg")
    print(_table({"replay": metrics}))
    return 0


def _table(sections: dict[str, dict[str, Any]]) -> str:
    """A two-column summary of metric sections."""
    rows: list[tuple[str, str]] = []
    for name, values in sections.items():
        for k, v in values.items():
            text = f"{v:.4g}" if isinstance(v, float) else "-" if v is None else str(v)
            rows.append((f"{name}.{k}", text))
    width = max(len(r[0]) for r in rows) if rows else 0
    return "\n".join(f"  {k:<{width}}  {v}" for k, v in rows)


# ------------------------------------------------------------ demo


def register_demo(sub: Any) -> None:
    """``segreplay demo [-o DIR] [--scenario …] [--seed N]``: the main job."""
    p = sub.add_parser(
        "demo",
        help="the main job: simulated demonstration -> analysis -> replay, with figures",
        description=(
            "Simulate a person demonstrating a wiping task on the simulated arm, analyse it into a task "
            "program, replay the program in the same environment and score both against the ground "
            "truth. Writes demonstration.csv (+ .truth.json), program.json, trace.npz, metrics.json and "
            "the figures (PNG) to DIR, and prints a summary."
        ),
    )
    p.add_argument("-o", "--output", default="segreplay-demo", metavar="DIR", help="output directory")
    p.add_argument(
        "--scenario",
        choices=("wipe", "tilted", "wall", "edge", "curved"),
        default="wipe",
        help="the demonstrated task (default wipe: planar2 on a table)",
    )
    p.add_argument("--seed", type=int, default=0, help="the teacher's seed (default 0)")
    p.set_defaults(handler=_demo)


def _demo(args: argparse.Namespace) -> int:
    from .teacher import simulate_demonstration

    out = Path(args.output)
    if out.exists() and not out.is_dir():
        raise DataError(f"{out}: exists and is not a directory", "output")
    with Stages(("simulating", "analysing", "replaying", "plotting"), enabled=not args.quiet) as bar:
        with bar.stage("simulating"):
            demo = simulate_demonstration(args.scenario, args.seed)
            out.mkdir(parents=True, exist_ok=True)
            demo_path = out / "demonstration.csv"
            demo.save(demo_path)
        with bar.stage("analysing"):
            program = segment(demo, source=demo_path)
            scores = segmentation_scores(program, demo.truth)
            program.save(out / "program.json")
        env = Environment.from_dict(
            {
                "surfaces": [
                    {k: v for k, v in s.items() if k not in _TRUTH_ONLY} for s in demo.truth["surfaces"]
                ]
            }
        ).to_dict()
        arm = str(demo.truth.get("arm", "planar2"))
        with bar.stage("replaying"):
            trace = replay(program, env=env, arm=arm)  # type: ignore[arg-type]
            metrics = evaluate(trace, program)
            trace.save(out / "trace.npz")
            write_json(out / "env.json", env)
            write_json(out / "metrics.json", {"segmentation": scores, "replay": metrics})
        with bar.stage("plotting"):
            figures = write_figures(out, demo, program, trace)
    kinds = [s.kind for s in program.segments]
    print(f"segreplay demo: {args.scenario}, seed {args.seed}, arm {arm}; output in {out}/")
    print(f"  program: {len(kinds)} segments ({kinds.count('contact')} contact)")
    print(_table({"segmentation": scores, "replay": metrics}))
    print("  figures: " + ", ".join(f.name for f in figures))
    return 0


#: The keys of a truth surface that are not environment-JSON keys.
_TRUTH_ONLY = ("pressed", "contact_intervals")
