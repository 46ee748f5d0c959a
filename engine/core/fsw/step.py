"""One flight-software sample: the four stages of Fig. 3 in order."""

from __future__ import annotations

import numpy as np

from engine.core.fsw.estimator import estimate
from engine.core.fsw.law import control_law
from engine.core.fsw.modes import decide
from engine.core.fsw.modulator import modulator
from engine.core.jit import inline_kernel


@inline_kernel
def fsw_step(
    t: float, meas: tuple, F: np.ndarray, P: np.ndarray, PI: np.ndarray, LAW: np.ndarray, eph: np.ndarray,
    EV: np.ndarray, C: np.ndarray,
) -> None:  # fmt: skip
    """The sample at t [s]: estimate, decide (mode logic), control law, modulate; commands in F_RELAY."""
    w0, w1, w2, ex, ey, pos_ok, sines = estimate(t, meas, F, P)
    mode, ex, ey, sines, active = decide(t, ex, ey, pos_ok, sines, meas, F, P, PI, eph, EV, C)
    law, e_x, e_y, e_z, closed = control_law(mode, active, ex, ey, pos_ok, sines, w0, w1, w2, F, P, PI, LAW)
    modulator(closed, e_x, e_y, e_z, F, LAW, law)
