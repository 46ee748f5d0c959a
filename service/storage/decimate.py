"""Min/max decimation that keeps every bucket's extremes, so pulses and error peaks stay visible.

The window is cut into equal buckets of samples. For every channel the sample with the bucket's
minimum and the one with its maximum are kept; the output is the union of those samples (plus the
window's first and last), in time order, with every channel's true value at each kept time. The
bucket count is the largest that keeps the union within ``max_points``.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def bucket_extrema(values: np.ndarray, buckets: int) -> np.ndarray:
    """Indices of each bucket's minimum and maximum (NaN ignored; an all-NaN bucket gives its start)."""
    n = values.shape[0]
    size = bucket_size(n, buckets)
    count = -(-n // size)
    pad = count * size - n
    nan = np.isnan(values)
    lo = np.where(nan, np.inf, values)
    hi = np.where(nan, -np.inf, values)
    if pad:
        lo = np.concatenate([lo, np.full(pad, np.inf)])
        hi = np.concatenate([hi, np.full(pad, -np.inf)])
    offsets = np.arange(count) * size
    arg_min = lo.reshape(count, size).argmin(axis=1) + offsets
    arg_max = hi.reshape(count, size).argmax(axis=1) + offsets
    return np.minimum(np.concatenate([arg_min, arg_max]), n - 1)


def minmax_indices(columns: Sequence[np.ndarray], max_points: int) -> np.ndarray:
    """Sorted sample indices to keep so that at most ``max_points`` remain (see the module doc)."""
    return minmax_decimate(columns, max_points)[0]


def bucket_size(n: int, buckets: int) -> int:
    """Samples per bucket when ``n`` samples are cut into ``buckets`` (the last may be shorter)."""
    return -(-n // buckets)


def minmax_decimate(columns: Sequence[np.ndarray], max_points: int) -> tuple[np.ndarray, int]:
    """``(indices, buckets)``: the kept samples and the number of buckets they came from.

    Without decimation (the window fits) ``buckets`` is 0. Raises ValueError when even one bucket
    needs more than ``max_points`` samples.
    """
    if max_points < 2:
        raise ValueError("max_points must be at least 2")
    n = columns[0].shape[0] if columns else 0
    if n <= max_points:
        return np.arange(n), 0
    buckets = max(1, (max_points - 2) // 2)
    for _ in range(64):
        keep = [np.array([0, n - 1])]
        keep.extend(bucket_extrema(col, buckets) for col in columns)
        idx = np.unique(np.concatenate(keep))
        if idx.shape[0] <= max_points:
            return idx, -(-n // bucket_size(n, buckets))
        if buckets == 1:
            break
        buckets = max(1, min(buckets - 1, int(buckets * max_points / idx.shape[0])))
    raise ValueError(
        f"max_points {max_points} cannot hold the extremes of {len(columns)} channel(s); "
        f"ask for at least {2 * len(columns) + 2} or fewer channels"
    )
