"""Open-loop stretches (the precession metric's input) against a sample-by-sample scan."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from engine.sim.metrics import MIN_STRETCH_S, open_stretches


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
