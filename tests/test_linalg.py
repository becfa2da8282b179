"""segreplay.svd3 against LAPACK (numpy.linalg.svd): accuracy on hard inputs,
the numpy conventions (shapes, order, strides) and input errors."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import segreplay as sr

TOL = 1e-12


def rotations(rng: np.random.Generator, n: int) -> np.ndarray:
    q, r = np.linalg.qr(rng.standard_normal((n, 3, 3)))
    return q * np.sign(np.diagonal(r, axis1=1, axis2=2))[:, None, :]


def with_singular_values(rng: np.random.Generator, s: np.ndarray) -> np.ndarray:
    n = len(s)
    return rotations(rng, n) @ (s[:, :, None] * np.eye(3)) @ rotations(rng, n).transpose(0, 2, 1)


def assert_valid_svd(a: np.ndarray, known_s: np.ndarray | None = None) -> None:
    u, s, vt = sr.svd3(a)
    assert u.shape == a.shape and vt.shape == a.shape and s.shape == a.shape[:-1]
    amax = np.abs(a).max(axis=(-1, -2))
    rec = np.einsum("...ik,...k,...kj->...ij", u, s, vt)
    err = np.abs(rec - a).max(axis=(-1, -2))
    scale = np.where(amax > 0, amax, 1.0)
    assert np.all(err <= TOL * scale), f"reconstruction {np.max(err / scale):.2e}"
    eye = np.eye(3)
    assert np.abs(np.swapaxes(u, -1, -2) @ u - eye).max() <= TOL
    assert np.abs(vt @ np.swapaxes(vt, -1, -2) - eye).max() <= TOL
    assert np.all(s[..., 0] >= s[..., 1]) and np.all(s[..., 1] >= s[..., 2]) and np.all(s >= 0)
    # LAPACK of the normalised matrices (it underflows near 1e-200 otherwise).
    ref = np.linalg.svd(a / scale[..., None, None], compute_uv=False) * scale[..., None]
    if known_s is not None:
        ref = np.sort(known_s, axis=-1)[..., ::-1]
    smax = np.maximum(ref[..., :1], np.finfo(float).tiny)
    assert np.all(np.abs(s - ref) <= TOL * smax), f"sigma {np.max(np.abs(s - ref) / smax):.2e}"


def test_random(rng: np.random.Generator) -> None:
    assert_valid_svd(rng.standard_normal((50_003, 3, 3)))


@pytest.mark.parametrize(
    "sv",
    [
        [0, 0, 0],
        [1, 0, 0],
        [2, 0.5, 0],
        [1, 1e-9, 0],
        [3, 3, 0],
        [1, 1, 1],
        [2, 1, 1],
        [2, 2, 1],
        [1, 1, 1e-12],
    ],
)
def test_rank_deficient_and_repeated(rng: np.random.Generator, sv: list[float]) -> None:
    s = np.tile(np.asarray(sv, dtype=float), (2001, 1))
    assert_valid_svd(with_singular_values(rng, s), known_s=s)


def test_outer_products_diagonals_and_sign(rng: np.random.Generator) -> None:
    x, y = rng.standard_normal((2, 5000, 3))
    assert_valid_svd(x[:, :, None] * y[:, None, :])
    d = rng.standard_normal((5000, 3))
    assert_valid_svd(d[:, :, None] * np.eye(3), known_s=np.abs(d))
    a = rng.standard_normal((5000, 3, 3))
    a[np.linalg.det(a) > 0] *= -1
    assert_valid_svd(a)


@pytest.mark.parametrize("exponent", [-200, -100, -20, 0, 20, 100, 200])
def test_scaled(rng: np.random.Generator, exponent: int) -> None:
    assert_valid_svd(rng.standard_normal((3001, 3, 3)) * 10.0**exponent)


def test_matches_numpy_conventions(rng: np.random.Generator) -> None:
    a = rng.standard_normal((2, 5, 3, 3))
    u, s, vt = sr.svd3(a)
    _, s_np, _ = np.linalg.svd(a)
    assert u.shape == (2, 5, 3, 3) and s.shape == (2, 5, 3) and vt.shape == (2, 5, 3, 3)
    np.testing.assert_allclose(s, s_np, rtol=0, atol=1e-12 * np.abs(a).max())
    u1, s1, _ = sr.svd3(a[0, 0])
    assert u1.shape == (3, 3) and s1.shape == (3,)
    empty = sr.svd3(np.zeros((0, 3, 3)))
    assert empty[0].shape == (0, 3, 3) and empty[1].shape == (0, 3)


def test_any_strides_and_dtypes(rng: np.random.Generator) -> None:
    big = rng.standard_normal((40, 6, 6))
    view = big[::3, 1:4, ::2]  # non-contiguous (14, 3, 3)
    assert not view.flags.c_contiguous
    _, s, _ = sr.svd3(view)
    np.testing.assert_allclose(
        s, np.linalg.svd(view, compute_uv=False), rtol=0, atol=1e-12 * np.abs(view).max()
    )
    assert_valid_svd(np.asfortranarray(rng.standard_normal((7, 3, 3))))
    _, s_int, _ = sr.svd3(np.arange(9).reshape(3, 3))
    np.testing.assert_allclose(
        s_int, np.linalg.svd(np.arange(9.0).reshape(3, 3), compute_uv=False), atol=1e-12
    )
    _, s_list, _ = sr.svd3([[1, 0, 0], [0, 2, 0], [0, 0, 3]])
    np.testing.assert_allclose(s_list, [3, 2, 1])


# Subnormal entries are excluded: when max|A| is itself subnormal, the check's
# own float arithmetic (forming U Σ Vᵀ) rounds to multiples of 5e-324, an
# error as large as |A|, whatever the SVD. Tiny but normal entries next to
# large ones (the hard case for the angles) stay in.
@settings(max_examples=300, deadline=None)
@given(
    arrays(
        np.float64,
        (5, 3, 3),
        elements=st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False, allow_subnormal=False),
    ),
)
def test_property_invariants(a: np.ndarray) -> None:
    assert_valid_svd(a)


def test_tiny_block_next_to_a_large_entry() -> None:
    # Found by the property test above: 3.5e-76 entries are normal, but the
    # rotation angles form their fourth powers.
    t = 3.4919246e-76
    assert_valid_svd(np.array([[[1024.0, t, t], [t, t, t], [t, t, t]]]))


def test_errors_name_the_input() -> None:
    bad = np.zeros((4, 3, 3))
    bad[2, 1, 1] = np.nan
    with pytest.raises(sr.DataError, match="non-finite") as e:
        sr.svd3(bad)
    assert e.value.field == "a" and e.value.index == 2
    with pytest.raises(sr.DataError, match=r"expected \(\.\.\.,3,3\) float64, got \(4,3\)"):
        sr.svd3(np.zeros((4, 3)))
    with pytest.raises(sr.DataError, match="complex"):
        sr.svd3(np.zeros((3, 3), dtype=complex))
    with pytest.raises(ValueError):  # DataError is a ValueError too
        sr.svd3(np.full((3, 3), np.inf))
    with pytest.raises(sr.SegreplayError):
        sr.svd3("not an array")
