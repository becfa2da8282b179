"""ROS 2 bags written with rosbags' own writer (sqlite3 and mcap) with known
content: loaded arrays, tool→base rotation, topic selection, and one-line
errors for empty, ambiguous, truncated and mislabelled bags."""

from __future__ import annotations

import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import segreplay as sr
from segreplay.rosbag import bag_topics, load_bag, quat_to_matrix, slerp

rosbags = pytest.importorskip("rosbags")
from rosbags.rosbag2 import StoragePlugin, Writer  # noqa: E402
from rosbags.typesys import Stores, get_typestore  # noqa: E402

TS = get_typestore(Stores.ROS2_HUMBLE)
T = TS.types
T0_NS = 1_700_000_000_000_000_000  # an epoch-like start: float seconds would lose precision here
PLUGINS = {"db3": StoragePlugin.SQLITE3, "mcap": StoragePlugin.MCAP}

YAW_RATE = 0.8  # rad/s about base z
F_TOOL = np.array([2.0, 0.0, -5.0])  # constant force in the tool frame, N


def position(t: np.ndarray) -> np.ndarray:
    return np.column_stack([0.4 + 0.1 * t, -0.02 * t, 0.3 - 0.05 * t])


def yaw_quat(t: np.ndarray) -> np.ndarray:
    a = 0.5 * YAW_RATE * t
    return np.column_stack([np.zeros_like(t), np.zeros_like(t), np.sin(a), np.cos(a)])


def _header(ns: int, frame: str) -> Any:
    return T["std_msgs/msg/Header"](
        stamp=T["builtin_interfaces/msg/Time"](sec=ns // 10**9, nanosec=ns % 10**9), frame_id=frame
    )


def _vec(cls: str, v: Sequence[float]) -> Any:
    return T[cls](x=float(v[0]), y=float(v[1]), z=float(v[2]))


def wrench_msg(ns: int, frame: str, f: Sequence[float]) -> Any:
    w = T["geometry_msgs/msg/Wrench"](
        force=_vec("geometry_msgs/msg/Vector3", f), torque=_vec("geometry_msgs/msg/Vector3", [0, 0, 0])
    )
    return T["geometry_msgs/msg/WrenchStamped"](header=_header(ns, frame), wrench=w)


def pose_msg(ns: int, frame: str, p: Sequence[float], q: Sequence[float], child: str | None) -> Any:
    quat = T["geometry_msgs/msg/Quaternion"](x=q[0], y=q[1], z=q[2], w=q[3])
    if child is None:
        pose = T["geometry_msgs/msg/Pose"](position=_vec("geometry_msgs/msg/Point", p), orientation=quat)
        return T["geometry_msgs/msg/PoseStamped"](header=_header(ns, frame), pose=pose)
    tf = T["geometry_msgs/msg/Transform"](translation=_vec("geometry_msgs/msg/Vector3", p), rotation=quat)
    return T["geometry_msgs/msg/TransformStamped"](
        header=_header(ns, frame), child_frame_id=child, transform=tf
    )


def write_bag(path: Path, storage: str, topics: dict[str, list[tuple[int, Any]]]) -> Path:
    """A bag with ``topics`` (name → [(stamp_ns, message)]); messages written in time order."""
    with Writer(path, version=9, storage_plugin=PLUGINS[storage]) as w:
        conns = {}
        for name, msgs in topics.items():
            msgtype = msgs[0][1].__msgtype__ if msgs else "geometry_msgs/msg/WrenchStamped"
            conns[name] = w.add_connection(name, msgtype, typestore=TS)
        stream = sorted((ns, name, m) for name, msgs in topics.items() for ns, m in msgs)
        for ns, name, m in stream:
            w.write(conns[name], ns, TS.serialize_cdr(m, m.__msgtype__))
    return path


def standard_topics(
    wrench_frame: str = "tool", child: str | None = "tool", f_rate: float = 1000.0, p_rate: float = 500.0
) -> dict[str, list[tuple[int, Any]]]:
    """1 s of wrench (tool frame, constant F_TOOL) and pose (yawing, moving linearly)."""
    tw = np.arange(int(f_rate)) / f_rate
    tp = np.arange(int(p_rate) + 1) / p_rate
    wr = [(T0_NS + round(t * 1e9), wrench_msg(T0_NS + round(t * 1e9), wrench_frame, F_TOOL)) for t in tw]
    ps = [
        (T0_NS + round(t * 1e9), pose_msg(T0_NS + round(t * 1e9), "base", p, q, child))
        for t, p, q in zip(tp, position(tp), yaw_quat(tp), strict=True)
    ]
    return {"/ft_sensor/wrench": wr, "/tool_pose": ps}


def expected_force(t: np.ndarray) -> np.ndarray:
    return np.einsum("nij,j->ni", quat_to_matrix(yaw_quat(t)), F_TOOL)


@pytest.mark.parametrize("storage", ["db3", "mcap"])
@pytest.mark.parametrize("target", ["dir", "file"])
def test_transform_bag_rotates_tool_wrench_into_base(tmp_path: Path, storage: str, target: str) -> None:
    bag = write_bag(tmp_path / "bag", storage, standard_topics())
    path = bag if target == "dir" else next(bag.glob(f"*.{storage}"))
    d = sr.Demonstration.load(path)
    # Aligned on the denser wrench stream (1 kHz): 1000 samples from t = 0.
    assert len(d) == 1000
    np.testing.assert_allclose(d.t, np.arange(1000) * 1e-3, atol=1e-12)
    np.testing.assert_allclose(d.p, position(d.t), atol=1e-12)  # linear in t: interpolation is exact
    np.testing.assert_allclose(d.f, expected_force(d.t), atol=1e-9)
    src = d.meta["source"]
    assert src["wrench_rotated_to_base"] is True
    assert (src["wrench_topic"], src["pose_topic"]) == ("/ft_sensor/wrench", "/tool_pose")
    assert src["t0_ns"] == T0_NS
    # the rotation is real: far from the unrotated force at the end of the yaw
    assert np.linalg.norm(d.f[-1] - F_TOOL) > 1.0


def test_pose_stamped_needs_the_tool_frame_named(tmp_path: Path) -> None:
    bag = write_bag(tmp_path / "bag", "mcap", standard_topics(child=None))
    with pytest.raises(sr.DataError, match=r"wrench frame_id 'tool' is neither.*wrench_frame="):
        load_bag(bag)
    d = load_bag(bag, tool_frame="tool")
    np.testing.assert_allclose(d.f, expected_force(d.t), atol=1e-9)
    d2 = load_bag(bag, wrench_frame="tool")
    np.testing.assert_array_equal(d2.f, d.f)
    d3 = load_bag(bag, wrench_frame="base")  # explicit override: not rotated
    np.testing.assert_allclose(d3.f, np.broadcast_to(F_TOOL, d3.f.shape), atol=1e-12)


def test_wrench_in_base_frame_is_not_rotated(tmp_path: Path) -> None:
    bag = write_bag(tmp_path / "bag", "db3", standard_topics(wrench_frame="/base"))
    d = load_bag(bag)
    assert d.meta["source"]["wrench_rotated_to_base"] is False
    np.testing.assert_allclose(d.f, np.broadcast_to(F_TOOL, d.f.shape), atol=1e-12)


def test_align_on_pose_and_slower_force(tmp_path: Path) -> None:
    # The force at 100 Hz, the pose at 500 Hz: the samples take the pose's times.
    bag = write_bag(tmp_path / "bag", "mcap", standard_topics(f_rate=100.0))
    d = load_bag(bag)
    assert d.meta["source"]["aligned_on"] == "pose"
    assert d.t[-1] <= 0.99 + 1e-12  # inside the overlap (the last wrench is at 0.99 s)
    np.testing.assert_allclose(np.diff(d.t), 2e-3, atol=1e-9)
    # Linear interpolation of the rotated force between 10 ms samples: error ≲ |f| (ω Δt)² / 8.
    np.testing.assert_allclose(d.f, expected_force(d.t), atol=5.4 * (0.8 * 0.01) ** 2 / 8 * 1.01)
    assert len(load_bag(bag, align="wrench")) == 100


def test_topic_selection_and_ambiguity(tmp_path: Path) -> None:
    topics = standard_topics()
    topics["/other/wrench"] = [
        (ns, wrench_msg(ns, "tool", [0.0, 0.0, 1.0])) for ns, _ in topics["/tool_pose"]
    ]
    bag = write_bag(tmp_path / "bag", "mcap", topics)
    with pytest.raises(sr.DataError, match=r"several wrench topics.*/ft_sensor/wrench.*/other/wrench") as e:
        load_bag(bag)
    assert e.value.field == "wrench_topic"
    assert "\n" not in str(e.value)
    d = load_bag(bag, wrench_topic="/other/wrench")
    np.testing.assert_allclose(
        d.f, np.einsum("nij,j->ni", quat_to_matrix(yaw_quat(d.t)), [0, 0, 1.0]), atol=1e-9
    )
    with pytest.raises(sr.DataError, match=r"pose_topic '/ft_sensor/wrench' has type .*WrenchStamped"):
        load_bag(bag, wrench_topic="/other/wrench", pose_topic="/ft_sensor/wrench")
    with pytest.raises(sr.DataError, match=r"wrench_topic '/nope' is not in the bag"):
        load_bag(bag, wrench_topic="/nope")
    names = [t.name for t in bag_topics(bag)]
    assert names == ["/ft_sensor/wrench", "/other/wrench", "/tool_pose"]


def test_missing_pose_topic(tmp_path: Path) -> None:
    bag = write_bag(tmp_path / "bag", "db3", {"/wrench": standard_topics()["/ft_sensor/wrench"]})
    with pytest.raises(sr.DataError, match=r"no PoseStamped or TransformStamped topic .*/wrench"):
        load_bag(bag)


def test_empty_bag(tmp_path: Path) -> None:
    bag = write_bag(tmp_path / "bag", "mcap", {"/wrench": []})
    with pytest.raises(sr.DataError, match="empty bag"):
        load_bag(bag)
    (tmp_path / "zero.mcap").write_bytes(b"")
    with pytest.raises(sr.DataError, match="empty file"):
        load_bag(tmp_path / "zero.mcap")


@pytest.mark.parametrize("storage", ["db3", "mcap"])
@pytest.mark.parametrize("keep", [0.3, 0.9])
def test_truncated_storage_is_a_one_line_data_error(tmp_path: Path, storage: str, keep: float) -> None:
    bag = write_bag(tmp_path / "bag", storage, standard_topics())
    data = next(bag.glob(f"*.{storage}")).read_bytes()
    cut = tmp_path / f"cut.{storage}"
    cut.write_bytes(data[: int(len(data) * keep)])
    with pytest.raises(sr.DataError) as e:
        sr.Demonstration.load(cut)
    assert "\n" not in str(e.value) and str(cut) in str(e.value)


def test_not_a_bag(tmp_path: Path) -> None:
    (tmp_path / "d").mkdir()
    with pytest.raises(sr.DataError, match=r"no metadata\.yaml"):
        sr.Demonstration.load(tmp_path / "d")
    with pytest.raises(FileNotFoundError):
        load_bag(tmp_path / "missing.mcap")
    with pytest.raises(sr.DataError, match="only ROS 2 bags take wrench_topic="):
        sr.Demonstration.load(tmp_path / "x.csv", wrench_topic="/w")
    with pytest.raises(sr.DataError, match="align: expected"):
        load_bag(tmp_path / "d", align="middle")  # type: ignore[arg-type]


def test_missing_rosbags_names_the_extra(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    bag = write_bag(tmp_path / "bag", "mcap", standard_topics())
    monkeypatch.setitem(sys.modules, "rosbags.rosbag2", None)
    with pytest.raises(sr.SegreplayError, match=r"pip install 'segreplay\[ros\]'"):
        load_bag(bag)


def test_slerp_matches_constant_rate_rotation() -> None:
    t = np.linspace(0.0, 2.0, 11)
    tq = np.linspace(-0.1, 2.1, 57)
    got = slerp(t, yaw_quat(t), tq)
    want = yaw_quat(np.clip(tq, 0.0, 2.0))
    np.testing.assert_allclose(got, want, atol=1e-12)
    # the shorter arc: a sign-flipped sample interpolates the same rotation
    flipped = yaw_quat(t) * np.where(np.arange(11) % 2, -1.0, 1.0)[:, None]
    r = quat_to_matrix(slerp(t, flipped, tq))
    np.testing.assert_allclose(r, quat_to_matrix(want), atol=1e-12)


def test_unstamped_headers_and_bag_time(tmp_path: Path) -> None:
    topics = standard_topics()
    # zero header stamps (a driver that never sets them): the bag's receive time still works
    topics["/ft_sensor/wrench"] = [
        (ns, wrench_msg(0, "tool", F_TOOL)) for ns, _ in topics["/ft_sensor/wrench"]
    ]
    bag = write_bag(tmp_path / "bag", "mcap", topics)
    with pytest.raises(sr.DataError, match=r"message 0 has no header stamp \(use time_source='bag'\)"):
        load_bag(bag)
    d = load_bag(bag, time_source="bag")
    assert len(d) == 1000 and d.meta["source"]["time_source"] == "bag"
    np.testing.assert_allclose(d.f, expected_force(d.t), atol=1e-9)


def test_streams_that_do_not_overlap(tmp_path: Path) -> None:
    topics = standard_topics()
    late = [(ns + 5 * 10**9, m) for ns, m in topics["/tool_pose"]]
    topics["/tool_pose"] = [(ns, pose_msg(ns, "base", [0, 0, 0], [0, 0, 0, 1], "tool")) for ns, _ in late]
    bag = write_bag(tmp_path / "bag", "db3", topics)
    with pytest.raises(sr.DataError, match="do not overlap in time"):
        load_bag(bag)


@settings(max_examples=50, deadline=None)
@given(
    q=arrays(np.float64, (6, 4), elements=st.floats(-1, 1)).filter(
        lambda a: bool((np.linalg.norm(a, axis=1) > 0.1).all())
    ),
    u=st.floats(0.0, 5.0),
)
def test_slerp_is_a_unit_rotation_through_the_samples(q: np.ndarray, u: float) -> None:
    t = np.arange(6.0)
    out = slerp(t, q, np.array([u, *t]))
    np.testing.assert_allclose(np.linalg.norm(out, axis=1), 1.0, atol=1e-12)
    r = quat_to_matrix(out)
    np.testing.assert_allclose(r @ np.swapaxes(r, 1, 2), np.broadcast_to(np.eye(3), r.shape), atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(r), 1.0, atol=1e-12)
    # at the sample times it reproduces the samples' rotations
    np.testing.assert_allclose(r[1:], quat_to_matrix(q), atol=1e-12)


def test_real_recording_pipeline_bag_to_stiffness(tmp_path: Path, rng: np.random.Generator) -> None:
    """A table (k = 5000 N/m at z = 0.30) probed through a tool-frame F/T sensor that reports the
    force on the tool with a bias, at 250 Hz, beside a jittered 1 kHz pose: load → preprocess →
    estimate_impedance recovers k within 5 % and the free-space force within 0.1 N."""
    k, z0 = 5000.0, 0.30
    flip = np.array([1.0, 0.0, 0.0, 0.0])  # 180° about x: the tool's z points down
    r = quat_to_matrix(flip[None])[0]
    sensor_bias = np.array([0.3, -0.2, 2.0])

    def z_of(t: np.ndarray) -> np.ndarray:
        approach = 0.31 - 0.0115 * np.clip((t - 0.5) / 0.7, 0.0, 1.0)  # down to 0.2985 by 1.2 s
        return approach + 0.0005 * np.sin(2 * np.pi * 3.0 * t) * (t > 1.2)

    def f_env(t: np.ndarray) -> np.ndarray:
        z = z_of(t)
        return np.column_stack([np.zeros_like(t), np.zeros_like(t), -k * np.clip(z0 - z, 0.0, None)])

    tp = (np.arange(3000) + rng.uniform(-0.2, 0.2, 3000)) * 1e-3
    tw = np.arange(750) * 4e-3 + 1e-4
    p = np.column_stack([0.4 + 0.02 * tp, np.zeros_like(tp), z_of(tp)])
    f_sensor = (-f_env(tw)) @ r + sensor_bias + 0.05 * rng.standard_normal((750, 3))  # = Rᵀ(−f) + b
    stamp = [T0_NS + round(x * 1e9) for x in tw]
    poses = [T0_NS + round(x * 1e9) for x in tp]
    topics = {
        "/wrench": [(ns, wrench_msg(ns, "tool", f)) for ns, f in zip(stamp, f_sensor, strict=True)],
        "/pose": [(ns, pose_msg(ns, "base", q, flip, "tool")) for ns, q in zip(poses, p, strict=True)],
    }
    demo = load_bag(write_bag(tmp_path / "bag", "mcap", topics))
    assert demo.meta["source"]["aligned_on"] == "pose"
    clean, rep = sr.preprocess(demo, force_on="tool")
    assert rep.resampled and rep.rate == pytest.approx(1000.0, rel=0.01)
    # contact begins at 1.109 s; the quiet part may reach one rolling window (50 ms) past it
    assert rep.bias is not None and rep.bias_interval is not None and rep.bias_interval[1] < 1.109 + 0.05
    np.testing.assert_allclose(rep.bias, -r @ sensor_bias, atol=0.02)  # the sensor bias, in base, negated
    truth_f = f_env(clean.t)
    free = clean.t < 1.0
    assert np.abs(clean.f[free] - truth_f[free]).mean(axis=0).max() < 0.1
    est = sr.estimate_impedance(clean, window=0.3)
    contact = (clean.t > 1.5) & (clean.t < 2.7) & est.identifiable
    assert contact.sum() > 500
    assert np.median(est.K[contact, 2, 2]) == pytest.approx(k, rel=0.05)


# ---------------------------------------------------------------- poses from /tf
# A synthetic arm: three revolute joints on /tf (two in one TFMessage at 250 Hz, one at 100 Hz, the
# slower one starting 3 ms later), an F/T sensor flange→ft_sensor_link and the tool sensor→tool0 on
# /tf_static, and a camera on a branch (so the tree has two leaves). The ground truth below composes
# 4×4 matrices from axis-angle (Rodrigues), independent of the code under test.

AX, AY, AZ = np.eye(3)
SENSOR_AXIS = np.array([1.0, 1.0, 0.0]) / np.sqrt(2.0)
# child: (parent, translation, rotation axis, angle(t) or a constant angle for a static edge)
ROBOT: dict[str, tuple[str, list[float], np.ndarray, Any]] = {
    "link1": ("base_link", [0.0, 0.0, 0.33], AZ, lambda t: 0.3 * np.sin(np.pi * t)),
    "link2": ("link1", [0.05, 0.0, 0.10], AY, lambda t: 0.4 + 0.2 * t),
    "flange": ("link2", [0.0, 0.0, 0.45], AY, lambda t: -0.5 + 0.3 * np.sin(0.6 * np.pi * t)),
    "ft_sensor_link": ("flange", [0.0, 0.0, 0.04], SENSOR_AXIS, 0.7),
    "tool0": ("ft_sensor_link", [0.01, 0.0, 0.12], AZ, 0.4),
    "camera_link": ("link2", [0.05, 0.0, 0.20], AX, 0.0),
}
FAST, SLOW, SLOW_START = 250.0, 100.0, 0.003  # /tf rates (Hz) and the 100 Hz edge's first stamp (s)
TF_LATENCY_NS = 2_000_000  # bag receive time = header stamp + 2 ms


def rodrigues(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    a = np.asarray(angle, dtype=np.float64)[:, None, None]
    return np.eye(3) + np.sin(a) * k + (1 - np.cos(a)) * (k @ k)


def edge_matrix(child: str, t: np.ndarray) -> np.ndarray:
    _, offset, axis, angle = ROBOT[child]
    h = np.zeros((len(t), 4, 4))
    h[:, :3, :3] = rodrigues(axis, angle(t) if callable(angle) else np.full(len(t), angle))
    h[:, :3, 3] = offset
    h[:, 3, 3] = 1.0
    return h


def truth_pose(frame: str, t: np.ndarray, base: str = "base_link") -> np.ndarray:
    """T_base_frame (N,4,4), multiplying the edges from ``base`` down to ``frame``."""
    chain = [frame]
    while chain[-1] != base:
        chain.append(ROBOT[chain[-1]][0])
    h = np.broadcast_to(np.eye(4), (len(t), 4, 4))
    for child in reversed(chain[:-1]):
        h = h @ edge_matrix(child, t)
    return h


def f_base_truth(t: np.ndarray) -> np.ndarray:
    return np.column_stack([3.0 * np.sin(np.pi * t), -2.0 + t, -8.0 + 2.0 * np.cos(2 * np.pi * t)])


def _tf_stamped(child: str, ns: int, t: float) -> Any:
    parent, offset, axis, angle = ROBOT[child]
    a = angle(t) if callable(angle) else angle
    q = [*(axis * np.sin(a / 2)), np.cos(a / 2)]
    return pose_msg(ns, parent, offset, q, child)


def tf_msg(transforms: list[Any]) -> Any:
    return T["tf2_msgs/msg/TFMessage"](transforms=transforms)


def tf_topics(
    duration: float = 2.0,
    wrench_frame: str = "ft_sensor_link",
    force: Callable[[np.ndarray], np.ndarray] | None = None,
) -> dict[str, list[tuple[int, Any]]]:
    """/tf (250 Hz: link1 + flange in one message; 100 Hz: link2), /tf_static (two latched messages),
    and a 1 kHz wrench in ``wrench_frame`` (= Rᵀ f_base for the sensor frame's R); f_base is
    :func:`f_base_truth` of t, or ``force`` of the tool's true position."""
    tf: list[tuple[int, Any]] = []
    for k in range(round(duration * FAST) + 1):
        t, ns = k / FAST, T0_NS + round(k / FAST * 1e9)
        tf.append((ns + TF_LATENCY_NS, tf_msg([_tf_stamped(c, ns, t) for c in ("link1", "flange")])))
    for k in range(round((duration - SLOW_START) * SLOW)):
        t = SLOW_START + k / SLOW
        ns = T0_NS + round(t * 1e9)
        tf.append((ns + TF_LATENCY_NS, tf_msg([_tf_stamped("link2", ns, t)])))
    static = [
        (T0_NS, tf_msg([_tf_stamped("ft_sensor_link", T0_NS, 0.0), _tf_stamped("tool0", T0_NS, 0.0)])),
        (T0_NS + 1, tf_msg([_tf_stamped("camera_link", T0_NS, 0.0)])),
    ]
    tw = 4e-4 + np.arange(round(duration * 1000)) * 1e-3
    r = truth_pose("ft_sensor_link", tw)[:, :3, :3]
    f_base = f_base_truth(tw) if force is None else force(truth_pose("tool0", tw)[:, :3, 3])
    f_sensor = np.einsum("nji,nj->ni", r, f_base)  # Rᵀ f
    wrench = [
        (T0_NS + round(t * 1e9) + TF_LATENCY_NS, wrench_msg(T0_NS + round(t * 1e9), wrench_frame, f))
        for t, f in zip(tw, f_sensor, strict=True)
    ]
    return {"/tf": sorted(tf, key=lambda m: m[0]), "/tf_static": static, "/ft/wrench": wrench}


# Linear interpolation of a joint angle between samples Δt apart errs by ≤ Δt² max|q''| / 8 (the slerp
# of a rotation about a fixed axis is linear in the angle; q2 is linear in t: exact). A rotation error δ
# at a joint moves the tool by ≤ δ × (distance to the tool ≤ the sum of the offsets below the joint)
# and turns the force by ≤ δ |f|.
D1 = (1 / FAST) ** 2 * 0.3 * np.pi**2 / 8
D3 = (1 / FAST) ** 2 * 0.3 * (0.6 * np.pi) ** 2 / 8
P_BOUND = D1 * (0.05 + 0.10 + 0.45 + 0.04 + 0.12 + 0.01) + D3 * (0.04 + 0.12 + 0.01)
F_BOUND = (D1 + D3) * np.sqrt(3.0**2 + 2.0**2 + 10.0**2)


@pytest.mark.parametrize("storage", ["db3", "mcap"])
def test_tf_chain_gives_tool_pose_and_base_force(tmp_path: Path, storage: str) -> None:
    bag = write_bag(tmp_path / "bag", storage, tf_topics())
    d = sr.Demonstration.load(bag)
    src = d.meta["source"]
    assert (src["base_frame"], src["tool_frame"], src["wrench_frame_id"]) == (
        "base_link",
        "tool0",
        "ft_sensor_link",
    )
    assert src["chain"] == ["base_link", "link1", "link2", "flange", "ft_sensor_link", "tool0"]
    assert src["pose_topic"] == "/tf" and src["tf_static_topics"] == ["/tf_static"]
    assert src["tf_edges"]["flange→ft_sensor_link"] == "static"
    assert src["tf_edges"]["link1→link2"] == "200 samples"
    assert src["wrench_rotated_to_base"] is True and src["aligned_on"] == "wrench"
    # Cut to what every stream covers: the 100 Hz edge runs 3 ms … 1.993 s; wrench samples at 0.4 ms + k ms.
    assert d.t[0] == pytest.approx(0.0034, abs=1e-9) and d.t[-1] == pytest.approx(1.9924, abs=1e-9)
    assert len(d) == 1990
    truth = truth_pose("tool0", d.t)
    p_err = np.linalg.norm(d.p - truth[:, :3, 3], axis=1).max()
    f_err = np.linalg.norm(d.f - f_base_truth(d.t), axis=1).max()
    assert p_err <= P_BOUND and f_err <= F_BOUND
    # the chain matters: the sensor is 12 cm from the tool, and its frame is rotated away from the base's
    sensor = truth_pose("ft_sensor_link", d.t)
    assert np.linalg.norm(d.p - sensor[:, :3, 3], axis=1).min() > 0.1
    assert np.linalg.norm(d.f - np.column_stack([0 * d.t, -2 + d.t, 0 * d.t]), axis=1).min() > 1.0


def test_tf_frames_chosen_by_name(tmp_path: Path) -> None:
    bag = write_bag(tmp_path / "bag", "mcap", tf_topics(duration=1.0))
    d = load_bag(bag, base_frame="/link1", tool_frame="ft_sensor_link")
    src = d.meta["source"]
    assert src["chain"] == ["link1", "link2", "flange", "ft_sensor_link"]
    # the sensor's pose in link1, and the force in link1's axes
    h = np.linalg.inv(truth_pose("link1", d.t)) @ truth_pose("ft_sensor_link", d.t)
    np.testing.assert_allclose(d.p, h[:, :3, 3], atol=P_BOUND)
    r_l1 = truth_pose("link1", d.t)[:, :3, :3]
    f_l1 = np.einsum("nji,nj->ni", r_l1, f_base_truth(d.t))
    np.testing.assert_allclose(d.f, f_l1, atol=F_BOUND)
    # wrench_frame="tool" says the same thing as the header here
    d2 = load_bag(bag, base_frame="link1", tool_frame="ft_sensor_link", wrench_frame="tool")
    np.testing.assert_allclose(d2.f, d.f, atol=1e-12)
    # a tool above the wrench's frame: the wrench chain goes on past the tool
    d3 = load_bag(bag, tool_frame="flange")
    np.testing.assert_allclose(d3.p, truth_pose("flange", d3.t)[:, :3, 3], atol=P_BOUND)
    np.testing.assert_allclose(d3.f, f_base_truth(d3.t), atol=F_BOUND)


def test_tf_or_pose_topic(tmp_path: Path) -> None:
    topics = tf_topics(duration=0.5)
    topics["/tool_pose"] = [
        (ns, pose_msg(ns - TF_LATENCY_NS, "base_link", [1, 2, 3], [0, 0, 0, 1], None))
        for ns, _ in topics["/tf"]
    ]
    bag = write_bag(tmp_path / "bag", "mcap", topics)
    d = load_bag(bag, wrench_frame="base")  # one PoseStamped topic: it is the pose
    assert d.meta["source"]["pose_topic"] == "/tool_pose"
    np.testing.assert_allclose(d.p, np.broadcast_to([1.0, 2.0, 3.0], d.p.shape))
    for opts in ({"pose_topic": "/tf"}, {"base_frame": "base_link"}):
        d = load_bag(bag, **opts)
        assert d.meta["source"]["pose_type"] == "tf2_msgs/msg/TFMessage"
        np.testing.assert_allclose(d.p, truth_pose("tool0", d.t)[:, :3, 3], atol=P_BOUND)


def _one_line_error(match: str, bag: Path, **opts: Any) -> sr.DataError:
    with pytest.raises(sr.DataError, match=match) as e:
        load_bag(bag, **opts)
    assert "\n" not in str(e.value)
    return e.value


def test_tf_two_roots_and_disconnected_frames(tmp_path: Path) -> None:
    topics = tf_topics(duration=0.5)
    odom = pose_msg(T0_NS, "map", [1.0, 0.0, 0.0], [0, 0, 0, 1], "odom")
    topics["/tf_static"].append((T0_NS + 2, tf_msg([odom])))
    bag = write_bag(tmp_path / "bag", "db3", topics)
    e = _one_line_error(r"tf tree has 2 roots \(base_link, map\): choose base_frame=", bag)
    assert e.field == "base_frame"
    for frame in ("base_link→link1", "flange→ft_sensor_link (static)", "map→odom (static)"):
        assert frame in str(e)
    d = load_bag(bag, base_frame="base_link")
    np.testing.assert_allclose(d.p, truth_pose("tool0", d.t)[:, :3, 3], atol=P_BOUND)
    _one_line_error(
        r"frames 'map' and 'tool0' are not connected \(roots 'map' and 'base_link'\)", bag, base_frame="map"
    )


def test_tf_tool_frame_missing_or_ambiguous(tmp_path: Path) -> None:
    bag = write_bag(tmp_path / "bag", "mcap", tf_topics(duration=0.5))
    e = _one_line_error(
        r"tool_frame 'gripper' is not in the tf tree \(tf tree: .*link2→camera_link",
        bag,
        tool_frame="gripper",
    )
    assert e.field == "tool_frame"
    bag2 = write_bag(tmp_path / "bag2", "mcap", tf_topics(duration=0.5, wrench_frame="netft"))
    _one_line_error(r"frame_id 'netft' is not in the tf tree; say which it is with wrench_frame=", bag2)
    _one_line_error(
        r"'netft' is not in the tf tree and it has 2 leaves \(camera_link, tool0\)", bag2, wrench_frame="base"
    )
    d = load_bag(bag2, wrench_frame="base", tool_frame="tool0")  # taken as it is: not rotated
    assert d.meta["source"]["wrench_rotated_to_base"] is False


def test_tf_inconsistent_or_missing(tmp_path: Path) -> None:
    topics = tf_topics(duration=0.5)
    twice = pose_msg(T0_NS, "base_link", [0.0, 0.0, 0.0], [0, 0, 0, 1], "link2")
    topics["/tf_static"].append((T0_NS + 2, tf_msg([twice])))
    bag = write_bag(tmp_path / "bag", "mcap", topics)
    _one_line_error(r"frame 'link2' has two parents, 'link1' \(/tf\) and 'base_link'", bag)
    # no pose topic and no /tf
    only = write_bag(tmp_path / "only", "db3", {"/ft/wrench": tf_topics(duration=0.2)["/ft/wrench"]})
    _one_line_error(r"no PoseStamped or TransformStamped topic and no TFMessage \(/tf\) topic", only)
    _one_line_error(r"base_frame= needs a tf2_msgs/msg/TFMessage \(/tf\) topic", only, base_frame="base_link")
    # /tf recorded after the wrench: nothing to align
    late = tf_topics(duration=0.5)
    late["/tf"] = [(ns + 10**9, m) for ns, m in tf_topics(duration=0.5)["/tf"]]
    for _, m in late["/tf"]:
        for tr in m.transforms:
            tr.header.stamp.sec += 1
    bag3 = write_bag(tmp_path / "late", "mcap", late)
    _one_line_error(
        r"'/ft/wrench' \(0\.000–0\.499 s\) and '/tf base_link→link1' \(1\.000–1\.500 s\) .*do not overlap",
        bag3,
    )
