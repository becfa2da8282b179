"""ROS 2 bags: a WrenchStamped topic and a pose (PoseStamped/TransformStamped or /tf) → Demonstration.

Needs the optional ``rosbags`` package (``pip install 'segreplay[ros]'``),
imported only when a bag is read.

What is read
------------
- The force is ``wrench.force`` of a ``geometry_msgs/msg/WrenchStamped``
  topic (the torque is not used).
- The tool-tip pose is a ``geometry_msgs/msg/PoseStamped`` (``pose.position``,
  ``pose.orientation``, in the frame ``header.frame_id``) or a
  ``geometry_msgs/msg/TransformStamped`` (``transform.translation``,
  ``transform.rotation``: the pose of ``child_frame_id`` in
  ``header.frame_id``). That parent frame is the base frame.
- Or the pose is composed along the tf tree (``tf2_msgs/msg/TFMessage`` on
  ``/tf``, static transforms on ``/tf_static``): see *Poses from /tf*.
- Time is the message header stamp (``time_source="header"``) or the bag's
  receive time (``"bag"``), in seconds from the first message of the two
  topics (the absolute start is kept in ``demo.meta["source"]["t0_ns"]``).

Frames
------
A wrench whose ``header.frame_id`` is the base frame is used as it is. One in
the tool frame (the transform's ``child_frame_id``, or ``tool_frame`` when
given) is rotated into the base frame with the pose's orientation at the
wrench's own time (spherical interpolation between pose samples):
``f_base = R(q) f_tool``. Any other frame is refused unless
``wrench_frame="base"|"tool"`` says which it is. The force sign is left as
recorded: see :func:`segreplay.preprocess` (``force_on``) for sensors that
report the force on the tool.

Poses from /tf
--------------
Robot drivers (ros2_control, robot_state_publisher) publish the tool pose
only as a chain of frames, ``base_link → link1 → … → flange → tool0``,
several transforms per TFMessage, each edge at its own rate, static edges
once (latched) on ``/tf_static``. The pose is read from there when
``pose_topic`` names a TFMessage topic, when ``base_frame`` is given, or
when the bag has tf and not exactly one PoseStamped/TransformStamped topic.
With ``pose_topic="/tf"`` the static topic is ``/tf_static`` (``NAME_static``
for a topic ``NAME``; else every ``…tf_static`` topic).

- Frames. ``base_frame`` and ``tool_frame`` name them; by default the base is
  the root of the tree (several roots: a DataError), and the tool is the
  wrench's ``header.frame_id`` when that is a leaf, else the one leaf below
  it (an F/T sensor frame mounted between flange and tool), else, when the
  wrench's frame is not in the tree, the tree's one leaf. Anything else (a
  frame not in the tree, frames in different trees, several candidates, a
  frame with two parents, a cycle) is a DataError listing the tree's edges.
- Pose. ``p`` is the tool frame's origin in the base frame, the edges
  composed from base to tool (up to their common ancestor and down when the
  base is not above the tool): ``T_base_tool = T_1 T_2 … T_n``. Each dynamic
  edge is interpolated at the output times (translation linearly, rotation
  by :func:`slerp`), so the tool path follows the joints, not a straight
  line between composed samples; static edges are constant (the last one
  published).
- Wrench. It may be in the base frame, the tool frame or any frame of the
  tree (``wrench_frame="base"|"tool"`` overrides ``header.frame_id``; a
  frame_id not in the tree must be overridden). It is rotated into the base
  frame with that frame's orientation composed along the tree at the
  wrench's own times, ``f_base = R_base_frame(t) f``; the torque is not
  used, so no lever arm enters.
- Time. Dynamic edges use their header stamps (or the bag's receive time);
  the output interval is the one the wrench and every dynamic edge on the
  two chains cover. The pose's sample times (for ``align="pose"``) are the
  union of the stamps of the dynamic edges from base to tool.
- ``meta["source"]`` records the tf topics, ``base_frame``, ``tool_frame``,
  ``wrench_frame_id``, the ``chain`` and ``wrench_chain`` (frame names from
  the base), each edge used (static or its sample count) and why the frames
  were chosen (``frames``).

Alignment
---------
The output samples are the times of one stream (``align="wrench"`` or
``"pose"``; ``"auto"``: the one with more samples) inside the interval both
streams cover; the other stream is interpolated there (linearly for
positions and base-frame forces). Timestamps need not be uniform: resample
with :func:`segreplay.preprocess`.
"""

from __future__ import annotations

import errno
import os
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import NDArray

from .demonstration import Demonstration
from .errors import DataError, SegreplayError
from .tftree import TfTree, quat_to_matrix, read_tree, slerp

if TYPE_CHECKING:
    from rosbags.typesys.store import Typestore

__all__ = ["BAG_SUFFIXES", "BagTopic", "bag_topics", "is_bag", "load_bag", "quat_to_matrix", "slerp"]

BAG_SUFFIXES = (".mcap", ".db3")
WRENCH = "geometry_msgs/msg/WrenchStamped"
POSE = "geometry_msgs/msg/PoseStamped"
TRANSFORM = "geometry_msgs/msg/TransformStamped"
POSE_TYPES = (POSE, TRANSFORM)
TF = "tf2_msgs/msg/TFMessage"

Array = NDArray[np.float64]


@dataclass(frozen=True)
class BagTopic:
    """One topic of a bag: name, message type and message count."""

    name: str
    msgtype: str
    count: int


def is_bag(path: str | os.PathLike[str]) -> bool:
    """Whether ``path`` looks like a ROS 2 bag (a directory, ``.mcap`` or ``.db3``)."""
    p = Path(path)
    return p.is_dir() or p.suffix.lower() in BAG_SUFFIXES


def _rosbags() -> tuple[Any, Typestore]:
    """The rosbags Reader class and a ROS 2 type store, or a clear error naming the extra."""
    try:
        from rosbags.rosbag2 import Reader
        from rosbags.typesys import Stores, get_typestore
    except ImportError:
        raise SegreplayError(
            "reading ROS 2 bags needs the 'rosbags' package: pip install 'segreplay[ros]'"
        ) from None
    # geometry_msgs and std_msgs have not changed since Foxy: any ROS 2 store decodes them.
    return Reader, get_typestore(Stores.ROS2_HUMBLE)


def _check_path(path: Path) -> None:
    if not path.exists():
        raise FileNotFoundError(errno.ENOENT, "No such file or directory", str(path))
    if path.is_dir():
        if not (path / "metadata.yaml").exists():
            raise DataError(f"{path}: not a ROS 2 bag directory (no metadata.yaml)", "path")
    elif path.suffix.lower() not in BAG_SUFFIXES:
        raise DataError(f"{path}: not a ROS 2 bag (expected a directory, .mcap or .db3)", "path")
    elif path.stat().st_size == 0:
        raise DataError(f"{path}: empty file", "path")


class _Bag:
    """An open bag with errors of the reader turned into one-line DataErrors."""

    def __init__(self, path: Path) -> None:
        _check_path(path)
        reader_cls, self.typestore = _rosbags()
        self.path = path
        try:
            self.reader = reader_cls(path)
            self.reader.open()
        except OSError:
            raise
        except Exception as e:  # the storage plugins raise ReaderError, apsw/mcap errors, ...
            raise DataError(f"{path}: not a readable ROS 2 bag ({_one_line(e)})", "path") from None

    def topics(self) -> list[BagTopic]:
        counts: dict[tuple[str, str], int] = {}
        for c in self.reader.connections:
            key = (str(c.topic), str(c.msgtype))
            counts[key] = counts.get(key, 0) + int(c.msgcount)
        return [BagTopic(n, m, k) for (n, m), k in sorted(counts.items())]

    def messages(self, topic: str) -> Iterator[tuple[int, Any]]:
        conns = [c for c in self.reader.connections if c.topic == topic]
        try:
            for conn, stamp, raw in self.reader.messages(connections=conns):
                yield int(stamp), self.typestore.deserialize_cdr(raw, conn.msgtype)
        except Exception as e:  # truncated/corrupt storage, undecodable messages
            raise DataError(f"{self.path}: topic {topic!r}: unreadable ({_one_line(e)})", topic) from None

    def close(self) -> None:
        try:
            self.reader.close()
        except Exception:  # closing after a failed read must not mask the first error
            pass


def _one_line(e: BaseException) -> str:
    text = str(e).strip().splitlines()
    return f"{type(e).__name__}: {text[0] if text else ''}".rstrip(": ")


def bag_topics(path: str | os.PathLike[str]) -> list[BagTopic]:
    """The topics of a ROS 2 bag (directory, ``.mcap`` or ``.db3``), sorted by name.

    Raises
    ------
    DataError
        Not a bag, or an unreadable/truncated one.
    SegreplayError
        ``rosbags`` is not installed.
    """
    bag = _Bag(Path(path))
    try:
        return bag.topics()
    finally:
        bag.close()


def _pick(
    topics: list[BagTopic], types: tuple[str, ...], name: str | None, what: str, path: Path
) -> BagTopic:
    """The one topic of ``types`` (or the one named ``name``), else a DataError listing candidates."""
    candidates = [t for t in topics if t.msgtype in types]
    listed = [t for t in topics if t.msgtype in types or (what == "pose" and t.msgtype == TF)]
    listing = ", ".join(f"{t.name} ({t.msgtype.split('/')[-1]}, {t.count})" for t in listed) or "none"
    arg = "wrench_topic" if what == "wrench" else "pose_topic"
    if name is not None:
        named = [t for t in candidates if t.name == name]
        if not named:
            other = next((t for t in topics if t.name == name), None)
            why = f"has type {other.msgtype}" if other else "is not in the bag"
            raise DataError(f"{path}: {arg} {name!r} {why}; {what} topics: {listing}", arg)
        chosen = named[0]
    elif len(candidates) == 1:
        chosen = candidates[0]
    elif not candidates:
        kinds = " or ".join(x.split("/")[-1] for x in types) + " topic"
        if what == "pose":
            kinds += " and no TFMessage (/tf) topic"
        raise DataError(f"{path}: no {kinds} in the bag (topics: {_all(topics)})", arg)
    else:
        raise DataError(f"{path}: several {what} topics, choose one with {arg}=...: {listing}", arg)
    if chosen.count == 0:
        raise DataError(f"{path}: topic {chosen.name!r} has no messages", arg)
    return chosen


def _all(topics: list[BagTopic]) -> str:
    return ", ".join(f"{t.name} ({t.msgtype})" for t in topics) or "none"


def _stamp_ns(msg: Any) -> int:
    return int(msg.header.stamp.sec) * 1_000_000_000 + int(msg.header.stamp.nanosec)


def _frame(name: str) -> str:
    return name.strip().lstrip("/")


@dataclass
class _Stream:
    ns: NDArray[np.int64]
    data: Array
    frames: set[str]
    child_frames: set[str]
    dropped: int


def _read_stream(bag: _Bag, topic: BagTopic, time_source: str) -> _Stream:
    stamps: list[int] = []
    rows: list[list[float]] = []
    frames: set[str] = set()
    children: set[str] = set()
    for bag_ns, msg in bag.messages(topic.name):
        stamps.append(_stamp_ns(msg) if time_source == "header" else bag_ns)
        frames.add(_frame(msg.header.frame_id))
        if topic.msgtype == WRENCH:
            v = msg.wrench.force
            rows.append([v.x, v.y, v.z])
        elif topic.msgtype == POSE:
            a, o = msg.pose.position, msg.pose.orientation
            rows.append([a.x, a.y, a.z, o.x, o.y, o.z, o.w])
        else:
            a, o = msg.transform.translation, msg.transform.rotation
            children.add(_frame(msg.child_frame_id))
            rows.append([a.x, a.y, a.z, o.x, o.y, o.z, o.w])
    if not rows:
        raise DataError(f"{bag.path}: topic {topic.name!r} has no messages", topic.name)
    ns = np.asarray(stamps, dtype=np.int64)
    data = np.asarray(rows, dtype=np.float64)
    bad = ~np.isfinite(data)
    if bad.any():
        i = int(np.argmax(bad.any(axis=1)))
        raise DataError(f"{bag.path}: topic {topic.name!r}: non-finite value in message {i}", topic.name, i)
    if time_source == "header" and (ns == 0).any():
        i = int(np.argmax(ns == 0))
        raise DataError(
            f"{bag.path}: topic {topic.name!r}: message {i} has no header stamp (use time_source='bag')",
            topic.name,
            i,
        )
    # Sort by time; drop repeated stamps (a republished message), keeping the first.
    order = np.argsort(ns, kind="stable")
    ns, data = ns[order], data[order]
    keep = np.concatenate([[True], np.diff(ns) > 0])
    return _Stream(ns[keep], data[keep], frames, children, int((~keep).sum()))


def _wrench_in_tool(
    wrench: _Stream, pose: _Stream, pose_type: str, wrench_frame: str, tool_frame: str | None, path: Path
) -> tuple[bool, str]:
    """Whether the wrench is in the tool frame (to be rotated), and a note saying why."""
    if wrench_frame == "base":
        return False, "wrench_frame='base' given"
    if wrench_frame == "tool":
        return True, "wrench_frame='tool' given"
    if wrench_frame != "auto":
        raise DataError(
            f"wrench_frame: expected 'auto', 'base' or 'tool', got {wrench_frame!r}", "wrench_frame"
        )
    if len(wrench.frames) != 1:
        raise DataError(f"{path}: the wrench frame_id changes ({sorted(wrench.frames)})", "wrench_frame")
    (wf,) = wrench.frames
    tools = set(pose.child_frames) | ({_frame(tool_frame)} if tool_frame else set())
    if wf and wf in pose.frames:
        return False, f"wrench frame {wf!r} is the pose's base frame"
    if wf and wf in tools:
        return True, f"wrench frame {wf!r} is the tool frame"
    kind = pose_type.split("/")[-1]
    known = f"base {sorted(pose.frames)}" + (f", tool {sorted(tools)}" if tools else "")
    raise DataError(
        f"{path}: wrench frame_id {wf!r} is neither of the {kind}'s frames ({known}); "
        "say which with wrench_frame='base'|'tool' (or tool_frame=...)",
        "wrench_frame",
    )


def _tf_topics(
    bag: _Bag, topics: list[BagTopic], pose_topic: str | None
) -> tuple[BagTopic | None, list[BagTopic]]:
    """The dynamic TFMessage topic (None: a static tree) and the static ones that go with it."""
    tf = [t for t in topics if t.msgtype == TF]
    static = [t for t in tf if t.name.endswith("tf_static")]
    dynamic = [t for t in tf if t not in static]
    if pose_topic is not None:
        named = next(t for t in tf if t.name == pose_topic)
        if named in static:
            return None, [named]
        dyn: BagTopic | None = named
    elif len(dynamic) > 1:
        listing = ", ".join(f"{t.name} ({t.count})" for t in dynamic)
        raise DataError(
            f"{bag.path}: several tf topics, choose one with pose_topic=...: {listing}", "pose_topic"
        )
    else:
        dyn = dynamic[0] if dynamic else None
    if dyn is not None:
        pair = [t for t in static if t.name == dyn.name + "_static"]
        static = pair or static
    return dyn, static


def _read_tf(bag: _Bag, dyn: BagTopic | None, static: list[BagTopic], time_source: str) -> TfTree:
    def messages() -> Iterator[tuple[str, bool, int, int, Any]]:
        for topic, is_static in [*([(dyn, False)] if dyn else []), *((s, True) for s in static)]:
            for k, (bag_ns, msg) in enumerate(bag.messages(topic.name)):
                yield topic.name, is_static, k, bag_ns, msg

    return read_tree(messages(), time_source, str(bag.path))


def _use_tf(topics: list[BagTopic], pose_topic: str | None, base_frame: str | None, path: Path) -> bool:
    """Whether the pose comes from /tf: asked for (``pose_topic`` names a TFMessage topic, or
    ``base_frame`` is given), or the bag has tf and no single pose topic."""
    tf = [t for t in topics if t.msgtype == TF]
    if pose_topic is not None:
        return any(t.name == pose_topic for t in tf)
    if base_frame is not None:
        if not tf:
            raise DataError(
                f"{path}: base_frame= needs a {TF} (/tf) topic; the bag has none (topics: {_all(topics)})",
                "base_frame",
            )
        return True
    return bool(tf) and sum(t.msgtype in POSE_TYPES for t in topics) != 1


def _span(name: str, t: Array) -> str:
    return f"{name!r} ({t[0]:.3f}–{t[-1]:.3f} s)"


def _align(
    source: Path, tw: Array, tp: Array, spans: list[tuple[str, Array]], align: str
) -> tuple[Array, str]:
    """The output times: the wrench's or the pose's samples inside the interval every stream covers."""
    lo, hi = max(t[0] for _, t in spans), min(t[-1] for _, t in spans)
    if hi <= lo:
        raise DataError(
            f"{source}: {' and '.join(_span(n, t) for n, t in spans)} do not overlap in time", "t"
        )
    on = align if align != "auto" else ("wrench" if len(tw) >= len(tp) else "pose")
    if on == "pose" and len(tp) == 0:
        raise DataError(f"{source}: align='pose': the tf chain to the tool is static (no samples)", "align")
    grid = tw if on == "wrench" else tp
    grid = grid[(grid >= lo) & (grid <= hi)]
    if len(grid) < 2:
        raise DataError(f"{source}: fewer than 2 samples where both streams overlap", "t")
    return grid, on


def _wrench_frame_id(wrench: _Stream, path: Path) -> str:
    if len(wrench.frames) != 1:
        raise DataError(f"{path}: the wrench frame_id changes ({sorted(wrench.frames)})", "wrench_frame")
    return next(iter(wrench.frames))


def _from_tf(
    bag: _Bag,
    topics: list[BagTopic],
    wt: BagTopic,
    wrench: _Stream,
    pose_topic: str | None,
    frames: tuple[str | None, str | None, str],
    align: str,
    time_source: str,
) -> Demonstration:
    """The demonstration with the tool pose composed along the tf chain (see the module notes)."""
    source = bag.path
    dyn, static = _tf_topics(bag, topics, pose_topic)
    tree = _read_tf(bag, dyn, static, time_source)
    base_frame, tool_frame, wrench_frame = frames
    choice = tree.choose(base_frame, tool_frame, _wrench_frame_id(wrench, source), wrench_frame)
    chain, tool_edges = tree.path(choice.base, choice.tool)
    wchain, wrench_edges = tree.path(choice.base, choice.wrench)
    moving = {e.child: e for e in (*tool_edges, *wrench_edges) if not e.static}
    t0 = int(min([wrench.ns[0], *(e.ns[0] for e in moving.values())]))
    tw = ((wrench.ns - t0) * 1e-9).astype(np.float64)
    tool_ns = [e.ns for e in tool_edges if not e.static]
    tp = np.asarray((np.unique(np.concatenate(tool_ns)) - t0) * 1e-9 if tool_ns else [], dtype=np.float64)
    spans = [(wt.name, tw)] + [
        (f"{e.topic} {e.label()}", ((e.ns - t0) * 1e-9).astype(np.float64)) for e in moving.values()
    ]
    rotate = choice.wrench != choice.base
    f_w = wrench.data
    if rotate:
        f_w = np.einsum("nij,nj->ni", tree.pose(choice.base, choice.wrench, tw, t0)[0], f_w)
    grid, on = _align(source, tw, tp, spans, align)
    p = tree.pose(choice.base, choice.tool, grid, t0)[1]
    f = np.column_stack([np.interp(grid, tw, f_w[:, k]) for k in range(3)])
    edges = [*tool_edges, *(e for e in wrench_edges if e not in tool_edges)]
    meta = {
        "source": {
            "format": "rosbag2",
            "path": str(source),
            "wrench_topic": wt.name,
            "pose_topic": dyn.name if dyn else None,
            "pose_type": TF,
            "tf_static_topics": [t.name for t in static],
            "time_source": time_source,
            "t0_ns": t0,
            "aligned_on": on,
            "base_frame": choice.base,
            "tool_frame": choice.tool,
            "wrench_frame_id": choice.wrench,
            "chain": chain,
            "wrench_chain": wchain,
            "tf_edges": {e.label(): "static" if e.static else f"{len(e.ns)} samples" for e in edges},
            "wrench_rotated_to_base": rotate,
            "frames": "; ".join(choice.notes),
            "wrench_samples": len(tw),
            "pose_samples": len(tp),
            "duplicate_stamps_dropped": wrench.dropped + sum(e.dropped for e in moving.values()),
        }
    }
    return Demonstration(t=grid, p=p, f=f, meta=meta)


def load_bag(
    path: str | os.PathLike[str],
    *,
    wrench_topic: str | None = None,
    pose_topic: str | None = None,
    wrench_frame: Literal["auto", "base", "tool"] = "auto",
    tool_frame: str | None = None,
    base_frame: str | None = None,
    align: Literal["auto", "wrench", "pose"] = "auto",
    time_source: Literal["header", "bag"] = "header",
) -> Demonstration:
    """Read a demonstration from a ROS 2 bag (a directory, or its ``.mcap`` / ``.db3`` file).

    Parameters
    ----------
    path : path
        The bag directory (with ``metadata.yaml``) or one storage file.
    wrench_topic : str, optional
        The WrenchStamped topic; needed only when the bag has several.
    pose_topic : str, optional
        The PoseStamped/TransformStamped topic, or a ``tf2_msgs/msg/TFMessage``
        topic (``"/tf"``) to compose the pose along the tf tree; needed only
        when the bag has several candidates.
    wrench_frame : {"auto", "base", "tool"}
        The wrench's frame. ``"auto"`` decides from ``header.frame_id`` (see
        the module notes) and refuses to guess.
    tool_frame : str, optional
        The tool's frame name: for a PoseStamped (which does not name it), or
        the end of the tf chain (default: chosen when unambiguous).
    base_frame : str, optional
        The start of the tf chain (default: the root of the tf tree); giving
        it reads the pose from /tf.
    align : {"auto", "wrench", "pose"}
        Whose timestamps the samples take (``"auto"``: the denser stream).
    time_source : {"header", "bag"}
        Header stamps or the bag's receive times.

    Returns
    -------
    Demonstration
        ``t`` (s from the first message), ``p`` (m), ``f`` (N, base frame, sign
        as recorded); ``meta["source"]`` records topics, frames (for /tf: the
        base and tool frames, the chain and its edges), rotation and alignment.

    Raises
    ------
    DataError
        Not a bag, truncated or unreadable storage, an empty bag, a missing or
        ambiguous topic (the message lists candidates), an unknown wrench
        frame, an ambiguous, disconnected or inconsistent tf tree (the message
        lists its edges), or streams that do not overlap in time.
    SegreplayError
        ``rosbags`` is not installed (``pip install 'segreplay[ros]'``).
    OSError
        The path does not exist or cannot be read.
    """
    source = Path(path)
    for name, value, allowed in (
        ("align", align, ("auto", "wrench", "pose")),
        ("time_source", time_source, ("header", "bag")),
        ("wrench_frame", wrench_frame, ("auto", "base", "tool")),
    ):
        if value not in allowed:
            raise DataError(f"{name}: expected one of {', '.join(map(repr, allowed))}, got {value!r}", name)
    bag = _Bag(source)
    try:
        topics = bag.topics()
        if not topics or all(t.count == 0 for t in topics):
            raise DataError(f"{source}: empty bag (no messages)", "path")
        wt = _pick(topics, (WRENCH,), wrench_topic, "wrench", source)
        if _use_tf(topics, pose_topic, base_frame, source):
            wrench = _read_stream(bag, wt, time_source)
            frames = (
                _frame(base_frame) if base_frame else None,
                _frame(tool_frame) if tool_frame else None,
                wrench_frame,
            )
            return _from_tf(bag, topics, wt, wrench, pose_topic, frames, align, time_source)
        pt = _pick(topics, POSE_TYPES, pose_topic, "pose", source)
        wrench = _read_stream(bag, wt, time_source)
        pose = _read_stream(bag, pt, time_source)
    finally:
        bag.close()

    rotate, frame_note = _wrench_in_tool(wrench, pose, pt.msgtype, wrench_frame, tool_frame, source)
    t0 = int(min(wrench.ns[0], pose.ns[0]))
    tw = ((wrench.ns - t0) * 1e-9).astype(np.float64)
    tp = ((pose.ns - t0) * 1e-9).astype(np.float64)
    f_w = wrench.data
    if rotate:
        r = quat_to_matrix(slerp(tp, pose.data[:, 3:], tw))
        f_w = np.einsum("nij,nj->ni", r, f_w)
    grid, on = _align(source, tw, tp, [(wt.name, tw), (pt.name, tp)], align)
    p = np.column_stack([np.interp(grid, tp, pose.data[:, k]) for k in range(3)])
    f = np.column_stack([np.interp(grid, tw, f_w[:, k]) for k in range(3)])
    meta = {
        "source": {
            "format": "rosbag2",
            "path": str(source),
            "wrench_topic": wt.name,
            "pose_topic": pt.name,
            "pose_type": pt.msgtype,
            "time_source": time_source,
            "t0_ns": t0,
            "aligned_on": on,
            "wrench_rotated_to_base": rotate,
            "frames": frame_note,
            "wrench_samples": len(tw),
            "pose_samples": len(tp),
            "duplicate_stamps_dropped": wrench.dropped + pose.dropped,
        }
    }
    return Demonstration(t=grid, p=p, f=f, meta=meta)
