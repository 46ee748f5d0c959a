"""Pulse modulator: a Schmitt trigger per axis on the control signal (Tables 1-2, "modulator hysteresis").

Fire (torque opposing e) when |e| > deadzone, stop once |e| < deadzone (1 - hysteresis); a sign
reversal beyond the deadzone switches directly. See docs/paper-notes.md, "Modulator".
"""

from __future__ import annotations

import numpy as np

from engine.core.jit import inline_kernel
from engine.core.layout import F_RELAY, LAW_D, LAW_H


@inline_kernel
def schmitt(e: float, state: float, deadzone: float, hysteresis: float) -> float:
    """The new thruster command (-1, 0, +1) from the signal e and the current command ``state``."""
    off = deadzone * (1.0 - hysteresis)
    if state == 0.0:
        if e > deadzone:
            return -1.0
        if e < -deadzone:
            return 1.0
        return 0.0
    if state < 0.0:
        if e < -deadzone:
            return 1.0
        return -1.0 if e > off else 0.0
    if e > deadzone:
        return -1.0
    return 1.0 if e < -off else 0.0


@inline_kernel
def modulate(e_x: float, e_y: float, e_z: float, F: np.ndarray, LAW: np.ndarray, law: int) -> None:
    """The three axes' modulators on the signals e [rad]: new commands in F_RELAY."""
    F[F_RELAY] = schmitt(e_x, F[F_RELAY], LAW[law, 0, LAW_D], LAW[law, 0, LAW_H])
    F[F_RELAY + 1] = schmitt(e_y, F[F_RELAY + 1], LAW[law, 1, LAW_D], LAW[law, 1, LAW_H])
    F[F_RELAY + 2] = schmitt(e_z, F[F_RELAY + 2], LAW[law, 2, LAW_D], LAW[law, 2, LAW_H])


@inline_kernel
def relays_off(F: np.ndarray) -> None:
    """Every thruster command 0 (loops open)."""
    for j in range(3):
        F[F_RELAY + j] = 0.0


@inline_kernel
def modulator(closed: bool, e_x: float, e_y: float, e_z: float, F: np.ndarray, LAW: np.ndarray, law: int) -> None:
    """The modulator's sample: :func:`modulate` while the loops are closed, else every command 0."""
    if closed:
        modulate(e_x, e_y, e_z, F, LAW, law)
    else:
        relays_off(F)
