"""The open-loop samples of a run's telemetry and their spin statistics, in one compiled pass (engine.metrics)."""

from __future__ import annotations

import math

import numpy as np

from engine.core.jit import kernel
from engine.core.layout import MODE_ACQ


@kernel
def open_loop_statistics(
    t: np.ndarray, mode: np.ndarray, active: np.ndarray, wz: np.ndarray, hx: np.ndarray, hy: np.ndarray,
    hz: np.ndarray, first_end_s: float, min_stretch_s: float,
) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """One compiled pass for engine.metrics: the samples of uncontrolled spin (loops open, spin set up),
    the open-loop stretches of at least ``min_stretch_s`` [s], and the statistics over those samples.

    ``first_end_s``: the end of the first complete control interval (inf without one). Returns
    ``[samples in the mask, mean wz, max |wz - mean|, mean |H|]`` (NaN without samples) and the
    stretches as ``[k, 2]`` sample indices.
    """
    n = t.shape[0]
    stats = np.full(4, np.nan)
    stats[0] = 0.0
    stretches = np.empty((n // 2 + 1, 2), dtype=np.int64)
    if n == 0:
        return stats, stretches[:0]
    m0 = mode[0]
    t_change = math.inf
    for r in range(n):
        if mode[r] != m0:
            t_change = t[r]
            break
    keep = np.empty(n, dtype=np.bool_)
    count = 0
    sum_w = 0.0
    sum_h = 0.0
    k = 0
    start = -1
    for r in range(n):
        on = active[r] < 0.5 and mode[r] != MODE_ACQ and ((t[r] < t_change and m0 != MODE_ACQ) or t[r] >= first_end_s)
        keep[r] = on
        if on:
            count += 1
            sum_w += wz[r]
            sum_h += math.sqrt(hx[r] * hx[r] + hy[r] * hy[r] + hz[r] * hz[r])
            if start < 0:
                start = r
        if start >= 0 and (not on or r == n - 1):
            last = r if on else r - 1
            if t[last] - t[start] >= min_stretch_s:
                stretches[k, 0] = start
                stretches[k, 1] = last
                k += 1
            start = -1
    if count == 0:
        return stats, stretches[:0]
    mean_w = sum_w / count
    dev = 0.0
    for r in range(n):
        if keep[r]:
            dev = max(dev, abs(wz[r] - mean_w))
    stats[0] = count
    stats[1] = mean_w
    stats[2] = dev
    stats[3] = sum_h / count
    return stats, stretches[:k]
