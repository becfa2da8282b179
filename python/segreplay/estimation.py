"""Rolling weighted least squares and impedance estimation."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from .demonstration import check_rows, check_time
from .errors import DataError
from .linalg import as_float64
from .validate import integer

__all__ = [
    "ImpedanceEstimate",
    "WlsDiagnostics",
    "estimate_impedance",
    "rolling_wls",
    "rolling_wls_diagnostics",
]

Model = Literal["K", "KB", "KBM"]


class _HasTPF(Protocol):
    @property
    def t(self) -> NDArray[np.float64]: ...
    @property
    def p(self) -> NDArray[np.float64]: ...
    @property
    def f(self) -> NDArray[np.float64]: ...


@dataclass(frozen=True, eq=False)
class WlsDiagnostics:
    """Per-window diagnostics of :func:`rolling_wls` (index i = window of sample i).

    Attributes
    ----------
    n_samples : (N,) int array
        Samples inside the (clipped) window.
    rank : (N,) int array
        Numerical rank of the unridged normal matrix (k when identifiable).
    cond : (N,) float array
        Condition estimate (max/min LDLᵀ pivot of the equilibrated normal
        matrix); ``inf`` when rank deficient.
    edge : (N,) bool array
        The window was clipped by the start or end of the data.
    """

    n_samples: NDArray[np.int64]
    rank: NDArray[np.int64]
    cond: NDArray[np.float64]
    edge: NDArray[np.bool_]


def _wls_inputs(
    phi: ArrayLike, y: ArrayLike, weights: ArrayLike | None, ridge: float | ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64] | None, NDArray[np.float64]]:
    # The core checks finiteness (naming the first bad row): not twice.
    phi_a = check_rows(phi, "phi", None, None, finite=False)
    y_a = check_rows(y, "y", len(phi_a), None, finite=False)
    w = (
        None
        if weights is None
        else check_rows(np.asarray(weights).reshape(-1, 1), "weights", len(phi_a), 1, finite=False)[:, 0]
    )
    r = np.atleast_1d(as_float64(ridge, "ridge")).ravel()
    return phi_a, y_a, None if w is None else np.ascontiguousarray(w), np.ascontiguousarray(r)


def rolling_wls(
    phi: ArrayLike,
    y: ArrayLike,
    window: int,
    weights: ArrayLike | None = None,
    ridge: float | ArrayLike = 0.0,
) -> NDArray[np.float64]:
    """Weighted least squares over a sliding window, for every sample.

    For sample i the window holds samples ``j ∈ [i − W//2, i − W//2 + W)``
    (clipped at the ends), and ``theta[i]`` minimises
    ``Σ_j w_j ‖y_j − theta[i]ᵀ φ_j‖² + Σ_c ridge_c theta[i, c]²``.

    Parameters
    ----------
    phi : (N, k) array
        Regressors (one row per sample). A constant column is treated as the
        intercept: the other columns are centred about a local reference, so
        large offsets cost no accuracy.
    y : (N, m) array
        Outputs.
    window : int
        Window length W in samples, ``k <= W <= N``.
    weights : (N,) array, optional
        Non-negative sample weights (default: ones).
    ridge : float or (k,) array
        Ridge penalty, the same for every column or one per column (give 0
        for the intercept to leave it unpenalised).

    Returns
    -------
    theta : (N, k, m) array
        ``y_j ≈ Σ_c theta[i, c, j] φ_c``. Windows with fewer than k usable
        samples, and rank-deficient windows when ``ridge`` is 0, are NaN (see
        :func:`rolling_wls_diagnostics`, which also returns the rank and
        condition of every window; this call skips them, and with a ridge
        factors each window once instead of twice; ``theta`` is the same).

    Raises
    ------
    DataError
        Shapes, NaN/inf (with the first bad row), negative weights, a window
        outside ``[k, N]``, a bad ridge.

    Examples
    --------
    >>> import numpy as np, segreplay as sr
    >>> x = np.linspace(0, 1, 200)
    >>> phi = np.column_stack([np.ones_like(x), x])
    >>> theta = sr.rolling_wls(phi, (3 + 2 * x)[:, None], window=20)
    >>> np.round(theta[100, :, 0], 12)
    array([3., 2.])
    """
    phi_a, y_a, w, r = _wls_inputs(phi, y, weights, ridge)
    theta, _ = _core.rolling_wls(phi_a, y_a, _window(window), w, r, diagnostics=False)
    return theta


def _window(window: int) -> int:
    return integer(window, "window", lo=1)


def rolling_wls_diagnostics(
    phi: ArrayLike,
    y: ArrayLike,
    window: int,
    weights: ArrayLike | None = None,
    ridge: float | ArrayLike = 0.0,
) -> tuple[NDArray[np.float64], WlsDiagnostics]:
    """:func:`rolling_wls` and its per-window :class:`WlsDiagnostics`."""
    phi_a, y_a, w, r = _wls_inputs(phi, y, weights, ridge)
    theta, d = _core.rolling_wls(phi_a, y_a, _window(window), w, r)
    assert d is not None
    diag = WlsDiagnostics(n_samples=d["n_samples"], rank=d["rank"], cond=d["cond"], edge=d["edge"])
    return theta, diag


@dataclass(frozen=True, eq=False)
class ImpedanceEstimate:
    """The environment impedance fitted around every sample.

    ``f ≈ c + K p + B p' + M p''`` over the window around sample i.

    Attributes
    ----------
    t : (N,) array
        Sample times, s.
    c : (N, 3) array
        Force offset, N.
    K : (N, 3, 3) array
        Stiffness ``K[i, a, b] = ∂f_a/∂p_b``, N/m. Along unexcited directions
        (see ``unexcited``) ``K d = 0``: not estimated, not claimed.
    B, M : (N, 3, 3) arrays
        Damping (N·s/m) and mass (kg); NaN when ``model`` does not fit them.
    model : str
        ``"K"``, ``"KB"`` or ``"KBM"``.
    window : float
        Window, s; ``window_samples`` the same in samples.
    identifiable : (N,) bool array
        The window was full rank, well conditioned and moved clearly more
        than the position noise along every fitted direction.
    cond, rank, edge :
        Solver diagnostics per window (see :class:`WlsDiagnostics`).
    excitation : (N, 3) array
        RMS displacement along the window's principal directions, m, descending.
    excitation_directions : (N, 3, 3) array
        Those directions as rows.
    noise_std : (3,) array
        Estimated position noise per base axis, m.
    excited, unexcited : (r, 3), (3 − r, 3) arrays
        Principal directions of the recording that were fitted / never moved
        clearly above the noise (a planar arm's y axis).
    """

    t: NDArray[np.float64]
    c: NDArray[np.float64]
    K: NDArray[np.float64]
    B: NDArray[np.float64]
    M: NDArray[np.float64]
    model: str
    window: float
    window_samples: int
    identifiable: NDArray[np.bool_]
    cond: NDArray[np.float64]
    rank: NDArray[np.int64]
    edge: NDArray[np.bool_]
    excitation: NDArray[np.float64]
    excitation_directions: NDArray[np.float64]
    noise_std: NDArray[np.float64]
    excited: NDArray[np.float64]
    unexcited: NDArray[np.float64]


def estimate_impedance(
    demo: _HasTPF | None = None,
    *,
    t: ArrayLike | None = None,
    p: ArrayLike | None = None,
    f: ArrayLike | None = None,
    window: float = 0.3,
    model: Model = "K",
    weights: ArrayLike | None = None,
    ridge: float = 0.0,
    derivative_window: float = 0.031,
    derivative_order: int = 5,
    position_noise: float | None = None,
) -> ImpedanceEstimate:
    """Estimate the environment's impedance over a sliding window.

    Fits ``f = c + K p + B p' + M p''`` (or the reduced ``"K"``/``"KB"``
    models) by rolling weighted least squares around every sample, with
    Savitzky–Golay derivatives (DESIGN.md § Method).

    Parameters
    ----------
    demo : Demonstration or any object with ``t``, ``p``, ``f``, optional
        The recording; or give ``t``, ``p``, ``f`` as arrays.
    window : float
        Window length, s (so 100 Hz and 1 kHz recordings use the same value).
    model : {"K", "KB", "KBM"}
        Which terms to fit.
    weights : (N,) array, optional
        Non-negative sample weights.
    ridge : float
        Ridge penalty on every coefficient but the intercept. 0 (default)
        leaves unidentifiable windows NaN rather than biased.
    derivative_window : float
        Savitzky–Golay window, s (widened to at least ``order + 2`` samples).
        The same filter smooths the force, so the model holds exactly between
        the filtered signals, and it reduces the errors-in-variables bias
        from position noise.
    derivative_order : int
        Savitzky–Golay polynomial order (5: second derivatives within ~3 % up
        to 20 Hz at 1 kHz with the default window).
    position_noise : float, optional
        Position sensor noise (m, standard deviation). Default: estimated
        from third differences of ``p`` (an upper bound when the motion has
        content near the Nyquist frequency). Used to flag windows that did
        not move clearly more than the noise.

    Returns
    -------
    ImpedanceEstimate

    Raises
    ------
    DataError
        Missing or mis-shaped arrays, NaN/inf, non-increasing or non-uniform
        ``t`` (resample first), a window shorter than the model needs or
        longer than the data, an unknown model.

    Examples
    --------
    >>> import numpy as np, segreplay as sr
    >>> t = np.arange(2000) * 1e-3
    >>> rng = np.random.default_rng(0)
    >>> p = 0.4 + 1e-4 * np.cumsum(rng.standard_normal((2000, 3)), axis=0)
    >>> f = (p - 0.4) @ np.diag([100.0, 200.0, 2e4]).T
    >>> est = sr.estimate_impedance(t=t, p=p, f=f, window=0.3)
    >>> np.round(np.diag(est.K[1000]))
    array([  100.,   200., 20000.])
    """
    if demo is not None:
        if t is not None or p is not None or f is not None:
            raise DataError("give either demo or t, p, f, not both", "demo")
        t, p, f = demo.t, demo.p, demo.f
    for name, value in (("t", t), ("p", p), ("f", f)):
        if value is None:
            raise DataError(f"{name}: missing (pass demo=... or t=, p=, f=)", name)
    t_a = check_time(t)  # type: ignore[arg-type]
    p_a = check_rows(p, "p", len(t_a), 3)  # type: ignore[arg-type]
    f_a = check_rows(f, "f", len(t_a), 3)  # type: ignore[arg-type]
    w = (
        None
        if weights is None
        else check_rows(np.asarray(weights).reshape(-1, 1), "weights", len(t_a), 1)[:, 0]
    )
    if model not in ("K", "KB", "KBM"):
        raise DataError(f'model: expected "K", "KB" or "KBM", got {model!r}', "model")
    d = _core.estimate_impedance(
        t_a,
        p_a,
        f_a,
        None if w is None else np.ascontiguousarray(w),
        float(window),
        model,
        float(ridge),
        float(derivative_window),
        integer(derivative_order, "derivative_order", lo=0),
        None if position_noise is None else float(position_noise),
    )
    return ImpedanceEstimate(
        t=t_a,
        c=d["c"],
        K=d["K"],
        B=d["B"],
        M=d["M"],
        model=model,
        window=float(window),
        window_samples=int(d["window_samples"]),
        identifiable=d["identifiable"],
        cond=d["cond"],
        rank=d["rank"],
        edge=d["edge"],
        excitation=d["excitation"],
        excitation_directions=d["excitation_directions"],
        noise_std=d["noise_std"],
        excited=d["excited"],
        unexcited=d["unexcited"],
    )
