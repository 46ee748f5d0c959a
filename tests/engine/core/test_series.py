"""engine/core/series.py: the small-angle polynomials against libm, in units in the last place."""

from __future__ import annotations

import math

import numpy as np
import pytest

from engine.core.series import ASIN_SERIES_MAX, COS_SINC_SERIES_MAX_SQ, asin_small, atan2_nonneg, cos_sinc_sq, sin_small


def _ulps(got: np.ndarray, want: np.ndarray) -> float:
    return float(np.max(np.abs(got - want) / np.spacing(np.abs(want))))


def _grid(limit: float, n: int = 20_001) -> np.ndarray:
    """Uniform over [-limit, limit], plus tiny and edge values."""
    x = np.linspace(-limit, limit, n)
    edge = np.array([0.0, 1e-300, -1e-300, 1e-12, -3e-9, 2e-5, limit, -limit, np.nextafter(limit, 0.0)])
    return np.concatenate([x, edge, np.random.default_rng(3).uniform(-limit, limit, 20_000)])


@pytest.mark.parametrize("fn", [asin_small, asin_small.py_func] if hasattr(asin_small, "py_func") else [asin_small])
def test_asin_small_within_one_ulp_of_libm(fn) -> None:
    x = _grid(ASIN_SERIES_MAX)
    got = np.array([fn(v) for v in x])
    want = np.array([math.asin(v) for v in x])
    nz = want != 0.0
    assert _ulps(got[nz], want[nz]) <= 1.0
    assert np.all(got[~nz] == 0.0)
    # beyond the series: libm itself
    wide = np.linspace(-1.0, 1.0, 2001)
    far = np.abs(wide) > ASIN_SERIES_MAX
    assert np.array_equal([fn(v) for v in wide[far]], [math.asin(v) for v in wide[far]])


def test_cos_sinc_within_one_ulp_of_libm() -> None:
    x = _grid(math.sqrt(COS_SINC_SERIES_MAX_SQ))
    x = x[x != 0.0]
    got = np.array([cos_sinc_sq(v * v) for v in x])
    assert _ulps(got[:, 0], np.cos(x)) <= 1.0
    # sin x / x against libm's sin(x) / x: the quotient itself is rounded once more
    assert _ulps(got[:, 1], np.array([math.sin(v) / v for v in x])) <= 2.0
    assert cos_sinc_sq(0.0) == (1.0, 1.0)
    big = np.array([0.2, 1.0, 3.0])
    for v in big:
        c, s = cos_sinc_sq(v * v)
        assert c == math.cos(math.sqrt(v * v)) and s == math.sin(math.sqrt(v * v)) / math.sqrt(v * v)


def test_sin_small_within_one_ulp_of_libm() -> None:
    x = _grid(math.sqrt(COS_SINC_SERIES_MAX_SQ))
    got = np.array([sin_small(v) for v in x])
    want = np.sin(x)
    nz = want != 0.0
    assert _ulps(got[nz], want[nz]) <= 1.0
    assert sin_small(0.5) == math.sin(0.5)


def test_atan2_nonneg_matches_libm_atan2() -> None:
    """The angle between two directions from |a x b| >= 0 and a . b: within 2 ulp of math.atan2 for
    small angles (the series path, through the division by the norm) and equal to it beyond, on both
    sides of 90 deg and for unnormalised inputs."""
    rng = np.random.default_rng(19)
    angle = np.concatenate([rng.uniform(0.0, 0.12, 20_000), rng.uniform(0.0, math.pi, 2_000), [0.0, 1e-300, 1e-9]])
    scale = rng.uniform(0.5, 2.0, angle.size)
    s, c = scale * np.sin(angle), scale * np.cos(angle)
    got = np.array([atan2_nonneg(a, b) for a, b in zip(s, c, strict=True)])
    want = np.array([math.atan2(a, b) for a, b in zip(s, c, strict=True)])
    nz = want != 0.0
    assert _ulps(got[nz], want[nz]) <= 2.0
    assert np.all(got[~nz] == 0.0)
    series = (c > 0.0) & (s / np.sqrt(s * s + c * c) <= ASIN_SERIES_MAX)
    assert 0 < series.sum() < series.size
    assert np.array_equal(got[~series], want[~series])
