"""The ``segreplay`` command line.

``main(argv)`` parses the arguments, runs one subcommand and maps failures
to exit codes: 0 success; 1 an error on purpose (``SegreplayError``, a bad
file, bad data: ``OSError``, ``ValueError``) reported as one ``error: …``
line on stderr without a traceback; 2 a usage error (argparse); 130 Ctrl-C.
Commands write every output file through :func:`output_path` (atomic: on an
error no partial file is left behind) and report long runs with
:func:`segreplay.progress.stage` / :class:`segreplay.progress.Progress`
(silenced by ``--quiet``).

Adding a subcommand
-------------------
Write ``_register_NAME(sub)``: it adds its parser with
``sub.add_parser(NAME, help=..., description=...)`` and sets
``handler=`` (a function ``(args) -> int``) with ``set_defaults``; then
list it in :data:`COMMANDS`. Shared options: :func:`add_input_arguments`
(a demonstration file, bag topic/frame choices, ``--force-on``, ``--rate``,
``--keep-bias``) with :func:`load_input`, and the global ``--quiet``.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Sequence
from typing import Any

from . import __version__
from .demonstration import Demonstration
from .errors import SegreplayError
from .fileio import atomic_path
from .inspection import describe, format_description
from .preprocess import Preprocessing, preprocess

__all__ = ["COMMANDS", "add_input_arguments", "build_parser", "load_input", "main", "output_path"]

output_path = atomic_path
"""``with output_path(path) as tmp:`` write ``tmp``; it is renamed onto ``path`` only on success."""

Handler = Callable[[argparse.Namespace], int]


# ------------------------------------------------------------ shared options


def add_bag_arguments(parser: argparse.ArgumentParser) -> None:
    """Options choosing topics and frames when the input is a ROS 2 bag."""
    g = parser.add_argument_group("ROS 2 bags")
    g.add_argument("--wrench-topic", metavar="TOPIC", help="WrenchStamped topic (when the bag has several)")
    g.add_argument("--pose-topic", metavar="TOPIC", help="PoseStamped/TransformStamped topic (when several)")
    g.add_argument(
        "--wrench-frame",
        choices=("auto", "base", "tool"),
        default="auto",
        help="frame of the wrench (default auto: from its header frame_id)",
    )
    g.add_argument("--tool-frame", metavar="FRAME", help="the tool's frame name, for a PoseStamped topic")
    g.add_argument(
        "--time-source",
        choices=("header", "bag"),
        default="header",
        help="header stamps or bag receive times",
    )


def bag_options(args: argparse.Namespace) -> dict[str, Any]:
    """The keyword arguments of :func:`segreplay.rosbag.load_bag` set on the command line."""
    names = ("wrench_topic", "pose_topic", "tool_frame")
    opts: dict[str, Any] = {n: getattr(args, n) for n in names if getattr(args, n, None) is not None}
    for n, default in (("wrench_frame", "auto"), ("time_source", "header")):
        if getattr(args, n, default) != default:
            opts[n] = getattr(args, n)
    return opts


def add_input_arguments(parser: argparse.ArgumentParser) -> None:
    """A demonstration argument ``DEMO`` plus the bag and preprocessing options (for :func:`load_input`)."""
    parser.add_argument(
        "demo", metavar="DEMO", help="demonstration: .csv, .npz, ROS 2 bag dir, .mcap or .db3"
    )
    add_bag_arguments(parser)
    g = parser.add_argument_group("preprocessing")
    g.add_argument(
        "--force-on",
        choices=("environment", "tool"),
        default="environment",
        help="what the recorded force acts on (default environment; 'tool' negates it)",
    )
    g.add_argument("--rate", type=float, metavar="HZ", help="resample to HZ (default: the median rate)")
    g.add_argument("--keep-bias", action="store_true", help="do not remove the free-space force bias")


def load_input(args: argparse.Namespace) -> tuple[Demonstration, Preprocessing]:
    """Load ``args.demo`` (with the bag options) and preprocess it (with the preprocessing options)."""
    demo = Demonstration.load(args.demo, **bag_options(args))
    return preprocess(demo, force_on=args.force_on, rate=args.rate, remove_bias=not args.keep_bias)


# ------------------------------------------------------------ subcommands


def _register_inspect(sub: Any) -> None:
    p = sub.add_parser(
        "inspect",
        help="show what a demonstration, program or environment file holds",
        description=(
            "Summarise FILE: a demonstration (.csv, .npz, ROS 2 bag directory, .mcap, .db3: samples, "
            "duration, rate, columns, position and force ranges, ground-truth keys, bag topics) or a "
            "program / environment JSON (segments, kinds, times, normals)."
        ),
    )
    p.add_argument("file", metavar="FILE")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    add_bag_arguments(p)
    p.set_defaults(handler=_inspect)


def _inspect(args: argparse.Namespace) -> int:
    d = describe(args.file, **bag_options(args))
    print(json.dumps(d, indent=2) if args.json else format_description(d))
    return 0


# Subcommands in the order ``--help`` lists them. DESIGN.md § CLI also has
# ``demo``, ``analyze`` and ``replay``: the lead registers them here once the
# teacher, segmentation and replay are merged (``analyze`` takes
# add_input_arguments/load_input; all write through output_path).
COMMANDS: tuple[Callable[[Any], None], ...] = (_register_inspect,)


# ------------------------------------------------------------ entry point


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every registered subcommand."""
    parser = argparse.ArgumentParser(
        prog="segreplay",
        description="Program robot contact tasks by demonstration (DESIGN.md).",
    )
    parser.add_argument("--version", action="version", version=f"segreplay {__version__}")
    parser.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for register in COMMANDS:
        register(sub)
    return parser


def error_line(e: BaseException) -> str:
    """One line describing ``e`` (no traceback, no embedded newlines)."""
    if isinstance(e, OSError) and e.strerror and e.filename is not None:
        text = f"{e.filename}: {e.strerror}"
    else:
        text = str(e) or type(e).__name__
    return " ".join(text.split())


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``segreplay`` with ``argv`` (default ``sys.argv[1:]``); returns the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # --help, --version (0) or a usage error (2)
        return int(e.code) if isinstance(e.code, int) else 2
    handler: Handler = args.handler
    try:
        return handler(args)
    except (SegreplayError, OSError, ValueError) as e:
        sys.stdout.flush()
        print(f"error: {error_line(e)}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("error: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
