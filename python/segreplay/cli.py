"""The ``segreplay`` command line.

``main(argv)`` parses the arguments, runs one subcommand and maps failures
to exit codes: 0 success; 1 an error on purpose (``SegreplayError``, a bad
file, bad data: ``OSError``, ``ValueError``) reported as one ``error: …``
line on stderr without a traceback; 2 a usage error (argparse); 130 Ctrl-C.
Commands write every output file through :func:`output_path` (atomic: on an
error no partial file is left behind) and show a long run's stages with
:class:`segreplay.progress.Stages` (a progress bar on a terminal only;
silenced by ``--quiet``), so that in a pipe stderr carries only warnings
and errors.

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
import warnings
from collections.abc import Callable, Sequence
from typing import Any

from . import __version__, _core
from .cli_options import (
    Handler,
    add_bag_arguments,
    add_csv_arguments,
    add_input_arguments,
    bag_options,
    load_input,
    load_options,
    output_path,
)
from .commands import register_analyze, register_demo, register_replay
from .errors import SegreplayError, SegreplayWarning
from .inspection import describe, format_description

__all__ = [
    "COMMANDS",
    "add_bag_arguments",
    "add_input_arguments",
    "bag_options",
    "build_parser",
    "load_input",
    "main",
    "output_path",
]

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
    add_csv_arguments(p)
    add_bag_arguments(p)
    p.set_defaults(handler=_inspect)


def _inspect(args: argparse.Namespace) -> int:
    d = describe(args.file, **load_options(args))
    print(json.dumps(d, indent=2) if args.json else format_description(d))
    return 0


def _register_schema(sub: Any) -> None:
    p = sub.add_parser(
        "schema",
        help="print the JSON Schema of the program or environment file format",
        description=(
            "Print the JSON Schema (draft 2020-12) of a file format on stdout, generated from the "
            "format's one definition in the core: 'program' (program.json, as analyze writes and "
            "replay reads it), 'environment' (--env) or 'settings' (analyze --config: every analysis "
            "setting with its unit, meaning and default). Other tools can validate files with it."
        ),
    )
    p.add_argument("format", choices=("program", "environment", "settings"), help="which file format")
    p.set_defaults(handler=_schema)


def _schema(args: argparse.Namespace) -> int:
    schemas = {
        "program": _core.program_schema,
        "environment": _core.environment_schema,
        "settings": _core.settings_schema,
    }
    text = schemas[args.format]()
    sys.stdout.write(text)
    return 0


# Subcommands in the order ``--help`` lists them (the main job first; the
# analysis and replay commands live in :mod:`segreplay.commands`).
COMMANDS: tuple[Callable[[Any], None], ...] = (
    register_demo,
    register_analyze,
    register_replay,
    _register_inspect,
    _register_schema,
)


# ------------------------------------------------------------ entry point


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every registered subcommand."""
    parser = argparse.ArgumentParser(
        prog="segreplay",
        description="Program robot contact tasks by demonstration (DESIGN.md).",
    )
    parser.add_argument("--version", action="version", version=f"segreplay {__version__}")
    parser.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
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


def _show_warning(
    message: Warning | str,
    category: type[Warning],
    filename: str,
    lineno: int,
    file: Any = None,
    line: str | None = None,
) -> None:
    """A warning as one ``warning: …`` line on stderr (no source line)."""
    print(f"warning: {' '.join(str(message).split())}", file=sys.stderr)


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``segreplay`` with ``argv`` (default ``sys.argv[1:]``); returns the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # --help, --version (0) or a usage error (2)
        return int(e.code) if isinstance(e.code, int) else 2
    handler: Handler = args.handler
    with warnings.catch_warnings():
        warnings.simplefilter("default", SegreplayWarning)
        warnings.showwarning = _show_warning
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
