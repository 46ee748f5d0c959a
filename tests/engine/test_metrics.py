"""Open-loop stretches (the precession metric's input) against a sample-by-sample scan, and the compiled
open-loop statistics against their numpy forms."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from engine.core import layout
from engine.core.open_loop import open_loop_statistics
from engine.metrics import MIN_STRETCH_S
from tests.engine.oracles import open_stretches, uncontrolled_mask


def _scan(t: np.ndarray, open_mask: np.ndarray) -> list[tuple[int, int]]:
    out, i, n = [], 0, len(t)
    while i < n:
        if not open_mask[i]:
            i += 1
            continue
        j = i
        while j + 1 < n and open_mask[j + 1]:
            j += 1
        if t[j] - t[i] >= MIN_STRETCH_S:
            out.append((i, j))
        i = j + 1
    return out


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.floats(0.0, 700.0), st.booleans()), max_size=60))
def test_stretches_equal_a_sample_by_sample_scan(samples: list[tuple[float, bool]]) -> None:
    t = np.cumsum([dt for dt, _ in samples]) if samples else np.zeros(0)
    mask = np.array([m for _, m in samples], dtype=bool)
    assert open_stretches(t, mask) == _scan(t, mask)


def test_a_stretch_exactly_min_long_counts_and_edges_are_inclusive() -> None:
    t = np.arange(0.0, 2000.0, 100.0)  # 20 samples
    mask = np.zeros(20, dtype=bool)
    mask[2:9] = True  # t 200..800: 600 s, kept
    mask[12:18] = True  # t 1200..1700: 500 s, dropped
    mask[19] = True  # a lone last sample
    assert open_stretches(t, mask) == [(2, 8)]


@settings(max_examples=200, deadline=None)
@given(
    st.lists(
        st.tuples(st.floats(0.0, 700.0), st.sampled_from([0.0, 1.0, 2.0, 3.0]), st.booleans(), st.floats(-1.0, 1.0)),
        max_size=60,
    ),
    st.one_of(st.just(math.inf), st.floats(0.0, 20000.0)),
)
def test_open_loop_statistics_equal_the_numpy_forms(samples, first_end: float) -> None:
    """The compiled pass of summary_metrics gives uncontrolled_mask's samples, open_stretches'
    stretches and the mean / max deviation / mean |H| that numpy computes over that mask."""
    n = len(samples)
    t = np.cumsum([s[0] for s in samples]) if samples else np.zeros(0)
    mode = np.array([s[1] for s in samples])
    active = np.array([1.0 if s[2] else 0.0 for s in samples])
    wz = np.array([s[3] for s in samples]) + 0.5
    rng = np.random.default_rng(n)
    hx, hy, hz = rng.normal(size=(3, n))
    tel = {"t": t, "mode": mode, "control_active": active}
    IV = np.full((1, layout.IV_WIDTH), np.nan)
    IV[0, layout.IV_END] = first_end
    mask = uncontrolled_mask(tel, IV if math.isfinite(first_end) else IV[:0])
    stats, stretches = open_loop_statistics(t, mode, active, wz, hx, hy, hz, first_end, MIN_STRETCH_S)
    assert [(int(i), int(j)) for i, j in stretches] == open_stretches(t, mask)
    assert stats[0] == mask.sum()
    if mask.any():
        mean = np.mean(wz[mask])
        assert stats[1] == pytest.approx(mean, rel=1e-14)
        assert stats[2] == pytest.approx(np.max(np.abs(wz[mask] - stats[1])), rel=1e-14, abs=1e-15)
        assert stats[3] == pytest.approx(np.mean(np.sqrt(hx * hx + hy * hy + hz * hz)[mask]), rel=1e-14)
    else:
        assert np.isnan(stats[1:]).all()


@settings(max_examples=100, deadline=None)
@given(
    st.lists(st.tuples(st.floats(0.5, 30.0), st.floats(600.0, 7200.0), st.floats(1.0, 1e3)), min_size=1, max_size=5),
    st.floats(-math.pi, math.pi),
)
def test_precession_rate_is_the_duration_weighted_angle_the_momentum_turns(stretches, azimuth: float) -> None:
    """H turned by a known angle about a known axis over each stretch: the rate is the summed angles
    over the summed durations, whatever H's magnitude (a construction, not the metric's formula).
    From 0.5 deg: acos loses about 1e-16 / angle² [rad] relative (a precession of 9 deg/hr over a
    stretch of 10 minutes turns H by 1.5 deg)."""
    from engine.metrics import precession_rate

    t_list: list[float] = []
    H_list: list[np.ndarray] = []
    rows, t0 = [], 0.0
    axis = np.array([math.cos(azimuth), math.sin(azimuth), 0.0])
    start = np.array([0.0, 0.0, 1.0])
    for angle_deg, duration_s, magnitude in stretches:
        a = math.radians(angle_deg)
        # Rodrigues about an axis normal to the starting direction: the angle between them is a.
        end = start * math.cos(a) + np.cross(axis, start) * math.sin(a)
        rows.append((len(t_list), len(t_list) + 1))
        t_list += [t0, t0 + duration_s]
        H_list += [magnitude * start, 2.0 * magnitude * end]
        t0 += duration_s + 100.0
    H = np.array(H_list).T
    expected = sum(s[0] for s in stretches) / (sum(s[1] for s in stretches) / 3600.0)
    rate = precession_rate(np.array(t_list), (H[0], H[1], H[2]), rows)
    assert rate == pytest.approx(expected, rel=1e-9)
    assert precession_rate(np.array(t_list), (H[0], H[1], H[2]), []) is None
