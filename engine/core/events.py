"""The event recorder: one row of EV per event (layout EV_*), counted beyond the buffer."""

from __future__ import annotations

import numpy as np

from engine.core.jit import inline_kernel
from engine.core.layout import C_EV_DROPPED, C_N_EV, EV_AXIS, EV_SIGN, EV_T, EV_TYPE, EV_VALUE


@inline_kernel
def emit(EV: np.ndarray, C: np.ndarray, kind: int, t: float, axis: int, sign: int, value: float) -> None:
    """Append one event; beyond the buffer it is counted, not stored."""
    n = C[C_N_EV]
    if n >= EV.shape[0]:
        C[C_EV_DROPPED] += 1
        return
    EV[n, EV_TYPE] = kind
    EV[n, EV_T] = t
    EV[n, EV_AXIS] = axis
    EV[n, EV_SIGN] = sign
    EV[n, EV_VALUE] = value
    C[C_N_EV] = n + 1
