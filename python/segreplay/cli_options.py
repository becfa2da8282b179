"""Options and helpers shared by the ``segreplay`` subcommands: the
demonstration input (a CSV with its column choices, a ROS 2 bag with its
topic/frame choices) and its preprocessing, and atomic output paths."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import Any

from .columns import describe_layout, parse_columns_option
from .demonstration import Demonstration
from .fileio import atomic_path
from .preprocess import Preprocessing, preprocess

__all__ = [
    "Handler",
    "add_bag_arguments",
    "add_csv_arguments",
    "add_input_arguments",
    "bag_options",
    "free_space_setting",
    "layout_note",
    "load_input",
    "load_options",
    "output_path",
]

output_path = atomic_path
"""``with output_path(path) as tmp:`` write ``tmp``; it is renamed onto ``path`` only on success."""

Handler = Callable[[argparse.Namespace], int]


def add_bag_arguments(parser: argparse.ArgumentParser) -> None:
    """Options choosing topics and frames when the input is a ROS 2 bag."""
    g = parser.add_argument_group("ROS 2 bags")
    g.add_argument("--wrench-topic", metavar="TOPIC", help="WrenchStamped topic (when the bag has several)")
    g.add_argument(
        "--pose-topic",
        metavar="TOPIC",
        help="PoseStamped/TransformStamped topic (when several), or /tf: the pose composed along the tf tree",
    )
    g.add_argument(
        "--wrench-frame",
        choices=("auto", "base", "tool"),
        default="auto",
        help="frame of the wrench (default auto: from its header frame_id)",
    )
    g.add_argument(
        "--tool-frame",
        metavar="FRAME",
        help=(
            "the tool's frame: a PoseStamped's tool, or the end of the /tf chain (default: the wrench's "
            "frame if a leaf of the tree, else the one leaf below it, else the tree's one leaf)"
        ),
    )
    g.add_argument(
        "--base-frame",
        metavar="FRAME",
        help="where the /tf chain starts (default: the root of the tf tree); implies the pose from /tf",
    )
    g.add_argument(
        "--time-source",
        choices=("header", "bag"),
        default="header",
        help="header stamps or bag receive times",
    )


def bag_options(args: argparse.Namespace) -> dict[str, Any]:
    """The keyword arguments of :func:`segreplay.rosbag.load_bag` set on the command line."""
    names = ("wrench_topic", "pose_topic", "tool_frame", "base_frame")
    opts: dict[str, Any] = {n: getattr(args, n) for n in names if getattr(args, n, None) is not None}
    for n, default in (("wrench_frame", "auto"), ("time_source", "header")):
        if getattr(args, n, default) != default:
            opts[n] = getattr(args, n)
    return opts


def add_csv_arguments(parser: argparse.ArgumentParser) -> None:
    """``--columns``: which CSV column is which (:mod:`segreplay.columns`)."""
    g = parser.add_argument_group("CSV files")
    g.add_argument(
        "--columns",
        metavar="ROLE=NAME,...",
        help=(
            "the column of each role where the header does not say it (recognised: t/time/timestamp, "
            "x/px/pos_x, fx/force_x, q1/joint1, tau1/torque1, units in the name such as t_ms, x_mm, fx_N); "
            "ROLE is t, x, y, z, fx, fy, fz, q1.., tau1..; NAME:UNIT gives a unit, e.g. t=time:ms,x=px:mm"
        ),
    )


def load_options(args: argparse.Namespace) -> dict[str, Any]:
    """The keyword arguments of :meth:`Demonstration.load` set on the command line
    (``columns`` and the bag options)."""
    opts = bag_options(args)
    columns = getattr(args, "columns", None)
    if columns is not None:
        opts["columns"] = parse_columns_option(columns)
    return opts


def layout_note(demo: Demonstration) -> str | None:
    """``columns t=time_ms (ms, ×0.001), x=px, ...`` when a CSV's layout was not DESIGN.md's own."""
    source = demo.meta.get("source")
    if not isinstance(source, dict) or source.get("format") != "csv":
        return None
    return "columns " + describe_layout(source)


def add_input_arguments(parser: argparse.ArgumentParser) -> None:
    """A demonstration argument ``DEMO`` plus the CSV, bag and preprocessing options
    (for :func:`load_input`)."""
    parser.add_argument(
        "demo", metavar="DEMO", help="demonstration: .csv, .npz, ROS 2 bag dir, .mcap or .db3"
    )
    add_csv_arguments(parser)
    add_bag_arguments(parser)
    g = parser.add_argument_group("preprocessing")
    g.add_argument(
        "--force-on",
        choices=("environment", "tool"),
        default="environment",
        help="what the recorded force acts on (default environment; 'tool' negates it)",
    )
    g.add_argument("--rate", type=float, metavar="HZ", help="resample to HZ (default: the median rate)")
    g.add_argument(
        "--keep-bias",
        action="store_true",
        help="use the force as recorded: do not measure and remove the free-space force",
    )
    g.add_argument(
        "--no-drift",
        action="store_true",
        help="remove one constant free-space bias (the first free part's), not its drift between free parts",
    )


def load_input(args: argparse.Namespace) -> tuple[Demonstration, Preprocessing]:
    """Load ``args.demo`` (with the CSV and bag options) and preprocess it (force sign, held
    samples, uniform grid). The free-space force is the analysis's to measure
    (:func:`free_space_setting`)."""
    demo = Demonstration.load(args.demo, **load_options(args))
    return preprocess(demo, force_on=args.force_on, rate=args.rate, remove_bias=False)


def free_space_setting(args: argparse.Namespace) -> str:
    """The analysis's ``free_space`` model chosen by ``--keep-bias`` / ``--no-drift``."""
    if args.keep_bias:
        return "none"
    return "constant" if args.no_drift else "drift"
