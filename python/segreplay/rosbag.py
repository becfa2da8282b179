"""ROS 2 bags: a WrenchStamped topic and a PoseStamped/TransformStamped topic → Demonstration.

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

if TYPE_CHECKING:
    from rosbags.typesys.store import Typestore

__all__ = ["BAG_SUFFIXES", "BagTopic", "bag_topics", "is_bag", "load_bag", "quat_to_matrix", "slerp"]

BAG_SUFFIXES = (".mcap", ".db3")
WRENCH = "geometry_msgs/msg/WrenchStamped"
POSE = "geometry_msgs/msg/PoseStamped"
TRANSFORM = "geometry_msgs/msg/TransformStamped"
POSE_TYPES = (POSE, TRANSFORM)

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
    listing = ", ".join(f"{t.name} ({t.msgtype.split('/')[-1]}, {t.count})" for t in candidates) or "none"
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
        kinds = " or ".join(x.split("/")[-1] for x in types)
        raise DataError(f"{path}: no {kinds} topic in the bag (topics: {_all(topics)})", arg)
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


def quat_to_matrix(q: Array) -> Array:
    """Rotation matrices ``(N, 3, 3)`` of quaternions ``(N, 4)`` ordered ``x, y, z, w`` (normalised here)."""
    q = np.asarray(q, dtype=np.float64)
    norm = np.linalg.norm(q, axis=-1, keepdims=True)
    if (norm < 1e-9).any():
        i = int(np.argmax(norm[..., 0] < 1e-9))
        raise DataError(f"orientation: zero quaternion at sample {i}", "orientation", i)
    x, y, z, w = np.moveaxis(q / norm, -1, 0)
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
            np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
            np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


def slerp(t: Array, q: Array, tq: Array) -> Array:
    """Quaternions ``q (N, 4)`` (``x, y, z, w``) at times ``t`` interpolated spherically at ``tq``.

    Outside ``[t[0], t[-1]]`` the end orientations are held.
    """
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    if len(t) == 1:
        return np.repeat(q, len(tq), axis=0)
    i = np.clip(np.searchsorted(t, tq, side="right") - 1, 0, len(t) - 2)
    u = np.clip((tq - t[i]) / (t[i + 1] - t[i]), 0.0, 1.0)[:, None]
    q0, q1 = q[i], q[i + 1]
    dot = np.sum(q0 * q1, axis=1, keepdims=True)
    q1 = np.where(dot < 0, -q1, q1)  # the shorter arc
    dot = np.abs(dot).clip(max=1.0)
    theta = np.arccos(dot)
    small = theta < 1e-6
    sin = np.where(small, 1.0, np.sin(theta))
    w0 = np.where(small, 1 - u, np.sin((1 - u) * theta) / sin)
    w1 = np.where(small, u, np.sin(u * theta) / sin)
    out = w0 * q0 + w1 * q1
    return np.asarray(out / np.linalg.norm(out, axis=1, keepdims=True), dtype=np.float64)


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


def load_bag(
    path: str | os.PathLike[str],
    *,
    wrench_topic: str | None = None,
    pose_topic: str | None = None,
    wrench_frame: Literal["auto", "base", "tool"] = "auto",
    tool_frame: str | None = None,
    align: Literal["auto", "wrench", "pose"] = "auto",
    time_source: Literal["header", "bag"] = "header",
) -> Demonstration:
    """Read a demonstration from a ROS 2 bag (a directory, or its ``.mcap`` / ``.db3`` file).

    Parameters
    ----------
    path : path
        The bag directory (with ``metadata.yaml``) or one storage file.
    wrench_topic, pose_topic : str, optional
        Topic names; needed only when the bag has several candidates.
    wrench_frame : {"auto", "base", "tool"}
        The wrench's frame. ``"auto"`` decides from ``header.frame_id`` (see
        the module notes) and refuses to guess.
    tool_frame : str, optional
        The tool's frame name, for a PoseStamped (which does not name it).
    align : {"auto", "wrench", "pose"}
        Whose timestamps the samples take (``"auto"``: the denser stream).
    time_source : {"header", "bag"}
        Header stamps or the bag's receive times.

    Returns
    -------
    Demonstration
        ``t`` (s from the first message), ``p`` (m), ``f`` (N, base frame, sign
        as recorded); ``meta["source"]`` records topics, frames, rotation and
        alignment.

    Raises
    ------
    DataError
        Not a bag, truncated or unreadable storage, an empty bag, a missing or
        ambiguous topic (the message lists candidates), an unknown wrench
        frame, or streams that do not overlap in time.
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

    lo, hi = max(tw[0], tp[0]), min(tw[-1], tp[-1])
    if hi <= lo:
        raise DataError(
            f"{source}: {wt.name!r} ({tw[0]:.3f}–{tw[-1]:.3f} s) and "
            f"{pt.name!r} ({tp[0]:.3f}–{tp[-1]:.3f} s) do not overlap in time",
            "t",
        )
    on = align if align != "auto" else ("wrench" if len(tw) >= len(tp) else "pose")
    grid = tw if on == "wrench" else tp
    grid = grid[(grid >= lo) & (grid <= hi)]
    if len(grid) < 2:
        raise DataError(f"{source}: fewer than 2 samples where both streams overlap", "t")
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
