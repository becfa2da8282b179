"""Seeded synthetic data with known ground truth, for tests, benchmarks and examples.

Every generator takes a ``seed`` and is deterministic for it
(:func:`numpy.random.default_rng`); nothing here touches global random state.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from .errors import DataError
from .validate import SEED_MAX, array, integer, real

if TYPE_CHECKING:
    from .demonstration import Demonstration

__all__ = [
    "SyntheticImpedance",
    "add_free_space_force",
    "compliant_tool",
    "cut_to_contact",
    "delay_force",
    "guide_free_motion",
    "hold_force",
    "model_based_estimate",
    "scale_force",
    "synthetic_contact_task",
    "synthetic_impedance",
    "synthetic_writing",
]

Array = NDArray[np.float64]

#: Default stiffness along the environment's principal directions, N/m: a stiff
#: constraint (a table), a soft one and a free direction.
DEFAULT_PRINCIPAL_STIFFNESS: tuple[float, float, float] = (2e4, 500.0, 0.0)
#: Norm of the axial vector of the default skew-symmetric (circulatory) part of
#: K, N/m: 2 % of the stiff value, so every off-diagonal skew entry is ≤ 400 N/m.
DEFAULT_SKEW: float = 0.02 * DEFAULT_PRINCIPAL_STIFFNESS[0]
#: Standard deviation of each component of the default force at the offset, N.
DEFAULT_BIAS_STD: float = 3.0
#: Random-phase sinusoids summed per motion axis.
N_COMPONENTS: int = 48
#: Most samples a synthetic recording may have (2.8 h at 1 kHz); the Rust
#: contact task has the same bound (``segreplay::datasets::task_validate``).
MAX_SAMPLES: int = 10**7


@dataclass(frozen=True, eq=False)
class SyntheticImpedance:
    """A recording of a tool moving against a linear environment of known impedance.

    The environment is ``f = c + K p + B p' + M p''`` (``f``: force the tool
    exerts on the environment, N; ``p``: tool position, m), evaluated on the
    true motion; the recorded ``p`` and ``f`` carry independent white Gaussian
    noise (errors in variables). All arrays are read-only.

    Attributes
    ----------
    t : ndarray, shape (N,)
        Time, s: ``arange(N) / rate``.
    p : ndarray, shape (N, 3)
        Recorded position, m: ``p_true`` plus position noise.
    f : ndarray, shape (N, 3)
        Recorded force, N: ``f_true`` plus force noise.
    p_true, v_true, a_true : ndarray, shape (N, 3)
        True position (m), velocity (m/s) and acceleration (m/s²), the last two
        analytic derivatives of the first.
    f_true : ndarray, shape (N, 3)
        Noise-free force, ``c + K p_true + B v_true + M a_true`` (to rounding).
    K, B, M : ndarray, shape (3, 3)
        Stiffness (N/m), damping (N·s/m), inertia (kg); ``K[a, b] = ∂f_a/∂p_b``.
    c : ndarray, shape (3,)
        Intercept of the model, N: the force at ``p = 0`` (``f0 - K @ offset``),
        which is what an estimate's ``c`` recovers. It is large (kN) because the
        motion is far from the origin.
    f0 : ndarray, shape (3,)
        Force at rest at ``offset``, N (a few N).
    axes : ndarray, shape (3, 3)
        Orthonormal motion directions as columns (right-handed); ``axes[:, 0]`` is
        the stiff direction, excited with ``stiff_rms``, the others with
        ``soft_rms``.
    stiff_direction : ndarray, shape (3,)
        ``axes[:, 0]``; by default the first right singular vector of ``K``.
    seed, duration, rate, offset, stiff_rms, soft_rms, band, force_noise, position_noise
        The parameters used (``soft_rms`` as a pair, ``offset`` as an array).
    """

    t: Array
    p: Array
    f: Array
    p_true: Array
    v_true: Array
    a_true: Array
    f_true: Array
    K: Array
    B: Array
    M: Array
    c: Array
    f0: Array
    axes: Array
    stiff_direction: Array
    seed: int
    duration: float
    rate: float
    offset: Array
    stiff_rms: float
    soft_rms: tuple[float, float]
    band: tuple[float, float]
    force_noise: float
    position_noise: float


def synthetic_impedance(
    seed: int = 0,
    *,
    duration: float = 3.0,
    rate: float = 1000.0,
    K: ArrayLike | None = None,
    B: ArrayLike | None = None,
    M: ArrayLike | None = None,
    offset: ArrayLike = (0.45, 0.0, 0.25),
    stiff_rms: float = 1e-4,
    soft_rms: float | tuple[float, float] = 1e-3,
    band: tuple[float, float] = (5.0, 20.0),
    force_noise: float = 0.0,
    position_noise: float = 0.0,
    axes: ArrayLike | None = None,
) -> SyntheticImpedance:
    """A tool excited by band-limited random motion against a known linear environment.

    Parameters
    ----------
    seed : int
        Seed of :func:`numpy.random.default_rng`; the result is a function of the
        arguments alone.
    duration : float
        Length of the recording, s (``N = round(duration * rate)`` samples).
    rate : float
        Sample rate, Hz.
    K : array_like, shape (3, 3), optional
        Stiffness, N/m. Default: ``R diag(2e4, 500, 0) Rᵀ + S`` with ``R`` a random
        rotation and ``S`` skew-symmetric, ``S x = s × x`` with ``|s| = 400 N/m``
        (2 % of the stiff value) in a random direction: a circulatory part, as
        friction leaks into a measured K, so K is not symmetric.
    B : array_like, shape (3, 3), optional
        Damping, N·s/m. Default zero.
    M : array_like, shape (3, 3), optional
        Inertia, kg. Default zero.
    offset : array_like, shape (3,)
        Centre of the motion, m. Large against the excursions on purpose: it
        tests the estimator's numerics.
    stiff_rms : float
        RMS displacement along ``axes[:, 0]``, m.
    soft_rms : float or (float, float)
        RMS displacement along ``axes[:, 1]`` and ``axes[:, 2]``, m. ``0`` leaves a
        direction exactly unexcited.
    band : (float, float)
        Frequency band of the motion, Hz, ``0 < low < high < rate / 2``.
    force_noise : float
        Standard deviation of the white noise on each recorded force component, N.
    position_noise : float
        Standard deviation of the white noise on each recorded position component,
        m (on ``p`` only: the force is that of the true motion).
    axes : array_like, shape (3, 3), optional
        Motion directions as orthonormal columns. Default: the right singular
        vectors of ``K`` (so ``axes[:, 0]`` is K's stiffest direction), each
        column's largest component made positive, the last column flipped if
        needed to make the frame right-handed.

    Returns
    -------
    SyntheticImpedance

    Raises
    ------
    DataError
        A parameter out of range or of the wrong shape (``field`` names it).

    Notes
    -----
    Motion. Each axis carries an independent sum of 48 sinusoids of equal
    amplitude with frequencies drawn uniformly in ``band`` and uniform random
    phases, so it is band-limited by construction (apart from the spectral
    leakage of the finite record) and ``v_true``, ``a_true`` are exact analytic
    derivatives. Each axis is shifted by its sample mean (a constant, so the
    derivatives are unchanged) and scaled so that its sample RMS over the
    record is exactly the one requested. The frequencies and phases depend on
    ``seed`` and ``band`` only, so changing ``rate`` samples the same motion.

    Random draws come in a fixed order (rotation, skew, bias, motion, then the
    two noises as unit normals scaled afterwards): for one ``seed`` and
    ``duration``, changing ``K``, ``B``, ``M``, the RMS values or the noise
    levels leaves everything else the same, so noise-free and noisy runs can be
    compared pairwise.

    Examples
    --------
    >>> import numpy as np
    >>> from segreplay.datasets import synthetic_impedance
    >>> d = synthetic_impedance(0, force_noise=0.2)
    >>> d.p.shape, d.f.shape, d.K.shape
    ((3000, 3), (3000, 3), (3, 3))
    >>> x = (d.p_true - d.offset) @ d.stiff_direction
    >>> float(np.sqrt(np.mean(x**2)))  # doctest: +ELLIPSIS
    0.0001...
    """
    duration = real(duration, "duration", positive=True)
    rate = real(rate, "rate", positive=True)
    if not duration * rate <= MAX_SAMPLES:
        raise DataError(
            f"duration: {duration} s at {rate} Hz is more than {MAX_SAMPLES:.0e} samples", "duration"
        )
    n = round(duration * rate)
    if n < 2:
        raise DataError(f"duration: {duration} s at {rate} Hz gives {n} samples, need at least 2", "duration")
    lo, hi = (float(b) for b in band)
    if not (0.0 < lo < hi < rate / 2):
        raise DataError(f"band: need 0 < low < high < rate/2 = {rate / 2} Hz, got ({lo}, {hi})", "band")
    soft = np.broadcast_to(np.asarray(soft_rms, dtype=np.float64), np.shape(soft_rms) or (2,))
    if soft.shape != (2,):
        raise DataError(f"soft_rms: expected a float or a pair, got {soft_rms!r}", "soft_rms")
    rms = np.array([real(stiff_rms, "stiff_rms", lo=0.0), *(real(r, "soft_rms", lo=0.0) for r in soft)])
    force_noise = real(force_noise, "force_noise", lo=0.0)
    position_noise = real(position_noise, "position_noise", lo=0.0)
    off = array(offset, "offset", (3,))

    rng = np.random.default_rng(integer(seed, "seed", lo=0))
    rotation = _random_rotation(rng)
    s = rng.standard_normal(3)
    s *= DEFAULT_SKEW / np.linalg.norm(s)
    f0 = DEFAULT_BIAS_STD * rng.standard_normal(3)

    if K is None:
        k_true = rotation @ np.diag(DEFAULT_PRINCIPAL_STIFFNESS) @ rotation.T + _skew(s)
    else:
        k_true = array(K, "K", (3, 3))
    b_true = np.zeros((3, 3)) if B is None else array(B, "B", (3, 3))
    m_true = np.zeros((3, 3)) if M is None else array(M, "M", (3, 3))
    frame = _principal_axes(k_true) if axes is None else _orthonormal(axes, "axes")

    t = np.arange(n) / rate
    x = np.empty((n, 3))
    v = np.empty((n, 3))
    a = np.empty((n, 3))
    for j in range(3):
        x[:, j], v[:, j], a[:, j] = _band_limited(rng, t, lo, hi, float(rms[j]))
    disp, v_true, a_true = x @ frame.T, v @ frame.T, a @ frame.T
    p_true = off + disp
    f_true = f0 + disp @ k_true.T + v_true @ b_true.T + a_true @ m_true.T

    e_f = rng.standard_normal((n, 3))
    e_p = rng.standard_normal((n, 3))
    f = f_true + force_noise * e_f
    p = p_true + position_noise * e_p

    arrays = {
        "t": t,
        "p": p,
        "f": f,
        "p_true": p_true,
        "v_true": v_true,
        "a_true": a_true,
        "f_true": f_true,
        "K": k_true,
        "B": b_true,
        "M": m_true,
        "c": f0 - k_true @ off,
        "f0": f0,
        "axes": frame,
        "stiff_direction": frame[:, 0].copy(),
        "offset": off,
    }
    for arr in arrays.values():
        arr.setflags(write=False)
    return SyntheticImpedance(
        **arrays,
        seed=seed,
        duration=duration,
        rate=rate,
        stiff_rms=float(rms[0]),
        soft_rms=(float(rms[1]), float(rms[2])),
        band=(lo, hi),
        force_noise=force_noise,
        position_noise=position_noise,
    )


def _band_limited(
    rng: np.random.Generator, t: Array, lo: float, hi: float, rms: float
) -> tuple[Array, Array, Array]:
    """A zero-mean sum of random-phase sinusoids in ``[lo, hi]`` Hz with sample RMS ``rms``,
    and its exact first and second derivatives."""
    omega = 2.0 * np.pi * rng.uniform(lo, hi, N_COMPONENTS)
    phase = rng.uniform(0.0, 2.0 * np.pi, N_COMPONENTS)
    arg = np.outer(t, omega) + phase
    sin, cos = np.sin(arg), np.cos(arg)
    x = sin.sum(axis=1)
    v = cos @ omega
    a = -(sin @ omega**2)
    x -= x.mean()
    scale = rms / np.sqrt(np.mean(x**2))
    return x * scale, v * scale, a * scale


def _random_rotation(rng: np.random.Generator) -> Array:
    """A rotation matrix drawn uniformly (Haar) on SO(3)."""
    q, r = np.linalg.qr(rng.standard_normal((3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 2] = -q[:, 2]
    return q


def _skew(s: Array) -> Array:
    """The matrix of ``x ↦ s × x``."""
    return np.array([[0.0, -s[2], s[1]], [s[2], 0.0, -s[0]], [-s[1], s[0], 0.0]])


def _principal_axes(k: Array) -> Array:
    """Right singular vectors of ``k`` as columns, with a deterministic sign, right-handed."""
    v = np.linalg.svd(k)[2].T.copy()
    for j in range(3):
        if v[np.argmax(np.abs(v[:, j])), j] < 0:
            v[:, j] = -v[:, j]
    if np.linalg.det(v) < 0:
        v[:, 2] = -v[:, 2]
    return v


def _orthonormal(x: ArrayLike, field: str) -> Array:
    arr = array(x, field, (3, 3))
    if np.abs(arr.T @ arr - np.eye(3)).max() > 1e-9:
        raise DataError(f"{field}: the columns must be orthonormal", field)
    return arr


#: Contact parameters of the default synthetic surface (the default table's, from the core).
CONTACT_STIFFNESS: float = _core.defaults()["table"]["stiffness"]
CONTACT_DAMPING: float = _core.defaults()["table"]["damping"]
CONTACT_FRICTION: float = _core.defaults()["table"]["friction"]


def _plane(point: ArrayLike, normal: ArrayLike, stiffness: float = CONTACT_STIFFNESS) -> dict[str, Any]:
    n = array(normal, "normal", (3,))
    return {
        "point": array(point, "point", (3,)).tolist(),
        "normal": (n / np.linalg.norm(n)).tolist(),
        "stiffness": stiffness,
        "damping": CONTACT_DAMPING,
        "friction": CONTACT_FRICTION,
    }


def contact_surfaces(scenario: str = "table", tilt_deg: float = 10.0) -> list[dict[str, Any]]:
    """The planes of a named scenario, as in the environment JSON (``point``, ``normal``, ...).

    ``"table"``: horizontal at z = 0.12 m; ``"tilted"``: the same tilted by
    ``tilt_deg`` about y; ``"wall"``: vertical at x = 0.6 m facing −x;
    ``"edge"``, ``"table_to_edge"``: the table and a wall (1e4 N/m) meeting at x = 0.6 m.
    """
    if scenario == "table":
        return [_plane((0.45, 0.0, 0.12), (0.0, 0.0, 1.0))]
    if scenario == "tilted":
        r = np.radians(real(tilt_deg, "tilt_deg"))
        return [_plane((0.45, 0.0, 0.12), (-np.sin(r), 0.0, np.cos(r)))]
    if scenario == "wall":
        return [_plane((0.6, 0.0, 0.3), (-1.0, 0.0, 0.0))]
    if scenario in ("edge", "table_to_edge"):
        return [_plane((0.45, 0.0, 0.12), (0.0, 0.0, 1.0)), _plane((0.6, 0.0, 0.12), (-1.0, 0.0, 0.0), 1e4)]
    raise DataError(
        f"scenario: expected table, tilted, wall, edge or table_to_edge, got {scenario!r}", "scenario"
    )


def synthetic_contact_task(
    seed: int = 0,
    *,
    scenario: str = "table",
    tilt_deg: float = 10.0,
    surfaces: list[dict[str, Any]] | None = None,
    rate: float = 1000.0,
    force_noise: float = 0.05,
    position_noise: float = 2e-6,
    force_bias: ArrayLike = (0.0, 0.0, 0.0),
    force_range: tuple[float, float] = (5.0, 15.0),
    strokes: int = 4,
    stroke_length: float = 0.1,
    stroke_time: float = 1.0,
    lateral_amplitude: float | None = None,
    stick_velocity: float = 1e-3,
    approach_height: float = 0.08,
    contacts: int = 1,
    slide_into_second: bool | None = None,
) -> Demonstration:
    """An analytic wiping demonstration with known contact, normal and stiffness.

    A tip guided like a person: rest, approach (minimum jerk), press with a
    force varying smoothly within ``force_range``, ``strokes`` wiping strokes
    back and forth, lift, return, rest; ``contacts`` such touches. Each plane
    pushes back with ``max(0, k δ + d δ̇)`` along its normal and drags with
    Coulomb friction ``μ F`` along the sliding velocity (smooth stick below
    ``stick_velocity``); pressing is kinematic, so the force profile becomes
    micro-motion into the surface. Computed in Rust
    (``segreplay::datasets::contact_task``), independent of the estimator.

    Parameters
    ----------
    seed : int
        Seed of the noise and of the force-profile and wobble phases.
    scenario, tilt_deg
        Named surfaces (see :func:`contact_surfaces`) unless ``surfaces`` is
        given: one or two planes as dicts with ``point``, ``normal``,
        ``stiffness`` (N/m), ``damping`` (N·s/m), ``friction`` (μ).
    rate : float
        Sample rate, Hz.
    force_noise, position_noise : float
        White noise σ per axis, N and m.
    force_bias : 3 floats
        Constant force-sensor bias, N.
    lateral_amplitude : float, optional
        Sideways wobble, m (default 2 mm on one plane, 0.1 mm in an edge).
    slide_into_second : bool, optional
        With two surfaces: press on the first only, slide into the second
        after one stroke, wipe along the edge, slide back out one stroke
        before the end (default for ``scenario="table_to_edge"``); otherwise
        the tool is pushed into the edge along the bisector throughout.

    Returns
    -------
    Demonstration
        With ``truth``: ``contact_intervals`` (s, first and last sample with
        penetration > 0, inclusive), ``surface_normal``, ``surface_point``,
        ``stiffness`` (of the first surface), ``surfaces`` (all of them),
        ``edge_intervals`` (s, both surfaces penetrated), ``force_bias``, ``scenario``.
    """
    from .demonstration import Demonstration

    surf = contact_surfaces(scenario, tilt_deg) if surfaces is None else surfaces
    if not isinstance(surf, list) or not 1 <= len(surf) <= 2:
        raise DataError("surfaces: expected a list of one or two planes", "surfaces")
    try:
        points = np.array([s["point"] for s in surf], dtype=np.float64).reshape(-1, 3)
        normals = np.array([s["normal"] for s in surf], dtype=np.float64).reshape(-1, 3)
        params = {k: [float(s[k]) for s in surf] for k in ("stiffness", "damping", "friction")}
    except (KeyError, TypeError, ValueError) as e:
        raise DataError(
            f"surfaces: each plane needs point, normal, stiffness, damping, friction ({e})", "surfaces"
        ) from None
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    bias = array(force_bias, "force_bias", (3,))
    d = _core.synthetic_contact_task(
        points,
        normals,
        params["stiffness"],
        params["damping"],
        params["friction"],
        real(rate, "rate", positive=True),
        integer(seed, "seed", lo=0, hi=SEED_MAX),
        real(force_noise, "force_noise", lo=0.0),
        real(position_noise, "position_noise", lo=0.0),
        tuple(bias.tolist()),
        (float(force_range[0]), float(force_range[1])),
        integer(strokes, "strokes", lo=0),
        real(stroke_length, "stroke_length", positive=True),
        real(stroke_time, "stroke_time", positive=True),
        None if lateral_amplitude is None else real(lateral_amplitude, "lateral_amplitude", lo=0.0),
        real(stick_velocity, "stick_velocity", positive=True),
        real(approach_height, "approach_height", positive=True),
        integer(contacts, "contacts", lo=0),
        bool(scenario == "table_to_edge" if slide_into_second is None else slide_into_second),
    )
    truth = {
        "scenario": scenario if surfaces is None else "custom",
        "contact_intervals": d["contact_intervals"],
        "surface_normal": normals[0].tolist(),
        "surface_point": points[0].tolist(),
        "stiffness": params["stiffness"][0],
        "surfaces": [
            {
                "point": points[i].tolist(),
                "normal": normals[i].tolist(),
                **{k: v[i] for k, v in params.items()},
            }
            for i in range(len(surf))
        ],
        "force_bias": bias.tolist(),
        "edge_intervals": d["edge_intervals"],
    }
    return Demonstration(t=d["t"], p=d["p"], f=d["f"], truth=truth)


from .recording_effects import (  # noqa: E402  (re-exported: the effects of real recordings)
    add_free_space_force,
    compliant_tool,
    cut_to_contact,
    delay_force,
    guide_free_motion,
    hold_force,
    model_based_estimate,
    scale_force,
    synthetic_writing,
)
