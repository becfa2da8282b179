"""A tf2 frame tree read from ``/tf`` and ``/tf_static``: edges, frame choice and composed poses.

Each edge is the pose of a ``child`` frame in its ``parent`` (a
``geometry_msgs/TransformStamped`` of a ``tf2_msgs/TFMessage``): a rotation
``R`` and a translation ``p`` with ``x_parent = R x_child + p``. A frame has at
most one parent, so the frames form a forest. Static edges (``/tf_static``)
hold one value (the last one published); dynamic edges (``/tf``) are sampled
at their own stamps and interpolated at the times asked for: translation
linearly, rotation by spherical interpolation (:func:`slerp`). The pose of a
frame ``b`` in a frame ``a`` composes the edges from ``a`` up to their lowest
common ancestor and down to ``b``.

The quaternion helpers live here (and are re-exported by
:mod:`segreplay.rosbag`) because both pose sources use them.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .errors import DataError

__all__ = ["Edge", "FrameChoice", "TfTree", "quat_to_matrix", "read_tree", "slerp"]

Array = NDArray[np.float64]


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


@dataclass
class Edge:
    """The pose of ``child`` in ``parent``: stamps ``ns`` and rows ``x y z qx qy qz qw``."""

    parent: str
    child: str
    static: bool
    topic: str
    ns: NDArray[np.int64]
    data: Array
    dropped: int = 0

    def at(self, t: Array, t0_ns: int) -> tuple[Array, Array]:
        """``(R (N,3,3), p (N,3))`` at times ``t`` (s from ``t0_ns``); static edges are constant."""
        n = len(t)
        if self.static or len(self.ns) == 1:
            r = quat_to_matrix(self.data[-1:, 3:])
            return np.repeat(r, n, axis=0), np.repeat(self.data[-1:, :3], n, axis=0)
        te = ((self.ns - t0_ns) * 1e-9).astype(np.float64)
        p = np.column_stack([np.interp(t, te, self.data[:, k]) for k in range(3)])
        return quat_to_matrix(slerp(te, self.data[:, 3:], t)), p

    def label(self) -> str:
        """``parent→child``."""
        return f"{self.parent}→{self.child}"


@dataclass
class FrameChoice:
    """The frames a /tf pose uses and why."""

    base: str
    tool: str
    wrench: str  # the frame the wrench is expressed in
    notes: list[str] = field(default_factory=list)


class TfTree:
    """A forest of tf2 edges keyed by child frame.

    Parameters
    ----------
    edges : list of Edge
        At most one edge per child frame.
    where : str
        A prefix for error messages (the bag's path).
    """

    def __init__(self, edges: list[Edge], where: str) -> None:
        self.where = where
        self.edges = {e.child: e for e in edges}
        self.children: dict[str, list[str]] = {}
        for e in edges:
            self.children.setdefault(e.parent, []).append(e.child)
        self.frames = sorted(set(self.edges) | set(self.children))
        self.roots = [f for f in self.frames if f not in self.edges]
        self.leaves = [f for f in self.frames if f not in self.children]
        for f in self.frames:
            self.up(f)  # a cycle is refused here, before anything walks the tree

    def describe(self) -> str:
        """The edges as ``parent→child`` (static ones marked), root first, depth first."""
        out, todo = [], sorted(self.roots, reverse=True)
        while todo:
            f = todo.pop()
            if f in self.edges:
                out.append(self.edges[f].label() + (" (static)" if self.edges[f].static else ""))
            todo.extend(sorted(self.children.get(f, []), reverse=True))
        return ", ".join(out)

    def _fail(self, what: str, field: str) -> DataError:
        return DataError(f"{self.where}: {what} (tf tree: {self.describe()})", field)

    def up(self, frame: str) -> list[str]:
        """``frame``, its parent, … up to its root."""
        chain = [frame]
        while chain[-1] in self.edges:
            chain.append(self.edges[chain[-1]].parent)
            if chain[-1] in chain[:-1]:
                loop = " → ".join(chain[chain.index(chain[-1]) :])
                raise self._fail(f"the tf frames form a cycle ({loop})", "pose_topic")
        return chain

    def below(self, frame: str) -> list[str]:
        """The leaves of the subtree under ``frame`` (``frame`` itself if it is a leaf)."""
        out, todo = [], [frame]
        while todo:
            f = todo.pop()
            kids = self.children.get(f, [])
            if not kids:
                out.append(f)
            todo.extend(kids)
        return sorted(out)

    def path(self, a: str, b: str) -> tuple[list[str], list[Edge]]:
        """The frames from ``a`` to ``b`` (through their lowest common ancestor) and the edges crossed."""
        ua, ub = self.up(a), self.up(b)
        if ua[-1] != ub[-1]:
            raise self._fail(
                f"frames {a!r} and {b!r} are not connected (roots {ua[-1]!r} and {ub[-1]!r})", "base_frame"
            )
        lca = next(f for f in ua if f in ub)
        ups, downs = ua[: ua.index(lca)], ub[: ub.index(lca)]
        frames = [*ua[: ua.index(lca) + 1], *reversed(downs)]
        return frames, [self.edges[f] for f in (*ups, *reversed(downs))]

    def pose(self, a: str, b: str, t: Array, t0_ns: int) -> tuple[Array, Array]:
        """The pose ``(R (N,3,3), p (N,3))`` of frame ``b`` in frame ``a`` at ``t`` (s from ``t0_ns``)."""
        ua, ub = self.up(a), self.up(b)
        lca = next(f for f in ua if f in ub)
        ra, pa = self._down(lca, ua[: ua.index(lca)], t, t0_ns)
        rb, pb = self._down(lca, ub[: ub.index(lca)], t, t0_ns)
        rat = np.swapaxes(ra, 1, 2)  # (lca←a)⁻¹ (lca←b) = a←b
        return rat @ rb, np.einsum("nij,nj->ni", rat, pb - pa)

    def _down(self, top: str, chain_up: list[str], t: Array, t0_ns: int) -> tuple[Array, Array]:
        """The pose in ``top`` of ``chain_up[0]`` (``chain_up``: the frames bottom-up, ``top`` excluded)."""
        r = np.repeat(np.eye(3)[None], len(t), axis=0)
        p = np.zeros((len(t), 3))
        for child in reversed(chain_up):
            re, pe = self.edges[child].at(t, t0_ns)
            p = p + np.einsum("nij,nj->ni", r, pe)
            r = r @ re
        return r, p

    def choose(
        self, base_frame: str | None, tool_frame: str | None, wrench_id: str, wrench_frame: str
    ) -> FrameChoice:
        """The base, tool and wrench frames: named, else chosen when unambiguous (:mod:`segreplay.rosbag`)."""
        notes = []
        if base_frame is not None:
            self._known(base_frame, "base_frame")
            base = base_frame
            notes.append("base_frame given")
        elif len(self.roots) == 1:
            base = self.roots[0]
            notes.append(f"base {base!r} is the root of the tf tree")
        else:
            raise self._fail(
                f"the tf tree has {len(self.roots)} roots ({', '.join(self.roots)}): choose base_frame=...",
                "base_frame",
            )
        in_tree = wrench_id in self.edges or wrench_id in self.children
        if wrench_frame == "auto" and not in_tree:
            raise self._fail(
                f"the wrench's frame_id {wrench_id!r} is not in the tf tree; "
                "say which it is with wrench_frame='base'|'tool'",
                "wrench_frame",
            )
        if tool_frame is not None:
            self._known(tool_frame, "tool_frame")
            tool = tool_frame
            notes.append("tool_frame given")
        elif in_tree and wrench_id in self.leaves:
            tool = wrench_id
            notes.append(f"tool {tool!r} is the wrench's frame")
        elif in_tree and len(self.below(wrench_id)) == 1:
            tool = self.below(wrench_id)[0]
            notes.append(f"tool {tool!r} is the one leaf below the wrench's frame {wrench_id!r}")
        elif in_tree:
            raise self._fail(
                f"several leaves below the wrench's frame {wrench_id!r} "
                f"({', '.join(self.below(wrench_id))}): choose tool_frame=...",
                "tool_frame",
            )
        else:
            leaves = [f for f in self.leaves if self.up(f)[-1] == self.up(base)[-1] and f != base]
            if len(leaves) != 1:
                raise self._fail(
                    f"the wrench's frame {wrench_id!r} is not in the tf tree and it has "
                    f"{len(leaves)} leaves ({', '.join(leaves) or 'none'}): choose tool_frame=...",
                    "tool_frame",
                )
            tool = leaves[0]
            notes.append(f"tool {tool!r} is the one leaf of the tf tree")
        if wrench_frame == "base":
            wrench = base
            notes.append("wrench_frame='base' given")
        elif wrench_frame == "tool":
            wrench = tool
            notes.append("wrench_frame='tool' given")
        else:
            wrench = wrench_id
            notes.append(f"wrench in {wrench_id!r}")
        self.path(base, tool)
        self.path(base, wrench)
        return FrameChoice(base, tool, wrench, notes)

    def _known(self, frame: str, arg: str) -> None:
        if frame not in self.edges and frame not in self.children:
            raise self._fail(f"{arg} {frame!r} is not in the tf tree", arg)


def _stamp(header: Any) -> int:
    stamp = header.stamp
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def _name(frame: str) -> str:
    return frame.strip().lstrip("/")


@dataclass
class _Rows:
    parent: str
    static: bool
    topic: str
    stamps: list[int] = field(default_factory=list)
    rows: list[list[float]] = field(default_factory=list)
    index: list[int] = field(default_factory=list)  # the message each row came from


def read_tree(messages: Iterable[tuple[str, bool, int, int, Any]], time_source: str, where: str) -> TfTree:
    """A :class:`TfTree` from ``(topic, static, message index, bag stamp ns, TFMessage)`` tuples.

    Raises
    ------
    DataError
        No transforms; a transform without frames, with a non-finite value or a
        zero quaternion; a frame with two parents, or on both a static and a
        dynamic topic; a dynamic transform without a header stamp (with
        ``time_source="header"``); a cycle.
    """
    edges: dict[str, _Rows] = {}
    for topic, static, k, bag_ns, msg in messages:
        for tr in msg.transforms:
            parent, child = _name(tr.header.frame_id), _name(tr.child_frame_id)
            at = f"{where}: topic {topic!r}: message {k}"
            if not parent or not child or parent == child:
                raise DataError(f"{at}: a transform from {parent!r} to {child!r}", topic, k)
            e = edges.setdefault(child, _Rows(parent, static, topic))
            if e.parent != parent:
                raise DataError(
                    f"{at}: frame {child!r} has two parents, {e.parent!r} ({e.topic}) and {parent!r}",
                    topic,
                    k,
                )
            if e.static != static:
                raise DataError(
                    f"{at}: {parent}→{child} is published on both {e.topic} and {topic} (static and not)",
                    topic,
                    k,
                )
            a, o = tr.transform.translation, tr.transform.rotation
            e.stamps.append(_stamp(tr.header) if time_source == "header" else bag_ns)
            e.rows.append([a.x, a.y, a.z, o.x, o.y, o.z, o.w])
            e.index.append(k)
    if not edges:
        raise DataError(f"{where}: no transforms on the tf topics", "pose_topic")
    out = []
    for child, e in edges.items():
        ns, data, index = (
            np.asarray(e.stamps, np.int64),
            np.asarray(e.rows, np.float64),
            np.asarray(e.index),
        )
        label = f"{where}: topic {e.topic!r}: {e.parent}→{child}"
        bad = ~np.isfinite(data).all(axis=1) | (np.linalg.norm(data[:, 3:], axis=1) < 1e-9)
        if bad.any():
            i = int(index[np.argmax(bad)])
            raise DataError(f"{label}: non-finite value or zero quaternion in message {i}", e.topic, i)
        dropped = 0
        if not e.static:
            if time_source == "header" and (ns == 0).any():
                i = int(index[np.argmax(ns == 0)])
                raise DataError(
                    f"{label}: message {i} has no header stamp (use time_source='bag')", e.topic, i
                )
            order = np.argsort(ns, kind="stable")
            ns, data = ns[order], data[order]
            keep = np.concatenate([[True], np.diff(ns) > 0])  # a republished stamp: keep the first
            ns, data, dropped = ns[keep], data[keep], int((~keep).sum())
        out.append(Edge(e.parent, child, e.static, e.topic, ns, data, dropped))
    return TfTree(out, where)
