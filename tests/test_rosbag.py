"""ROS 2 bags written with rosbags' own writer (sqlite3 and mcap) with known
content: loaded arrays, tool→base rotation, topic selection, and one-line
errors for empty, ambiguous, truncated and mislabelled bags."""

from __future__ import annotations

import sys
from collections.abc import Sequence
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
