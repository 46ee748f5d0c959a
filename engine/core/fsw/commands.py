"""Time-tagged commands and ground uplinks (mode, offset, gains, star-tracker attitude and bias)."""

from __future__ import annotations

import numpy as np

from engine.core.events import emit
from engine.core.fsw.modes import enter_mode, set_offset_reference
from engine.core.jit import loop_kernel
from engine.core.layout import (
    CMD_A,
    CMD_GAINS,
    CMD_GROUND,
    CMD_MODE,
    CMD_OFFSET,
    CMD_TYPE,
    EV_GROUND,
    EV_OFFSET,
    F_BIAS_EST,
    F_OFFSET,
    F_OFFSET_AZ,
    F_QEST,
    F_T_PREV,
    LAW_FIELDS,
)


@loop_kernel
def apply_command(
    cmd: np.ndarray,
    t: float,
    uplink_q: tuple[float, float, float, float],
    uplink_bias: tuple[float, float, float],
    F: np.ndarray,
    P: np.ndarray,
    LAW: np.ndarray,
    eph: np.ndarray,
    EV: np.ndarray,
    C: np.ndarray,
) -> None:
    """Execute one time-tagged command. ``uplink_*`` carry the ground's attitude and bias estimates."""
    kind = int(cmd[CMD_TYPE])
    if kind == CMD_MODE:
        enter_mode(int(cmd[CMD_A]), t, True, F, P, eph, EV, C)
    elif kind == CMD_OFFSET:
        F[F_OFFSET] = cmd[CMD_A]
        F[F_OFFSET_AZ] = cmd[CMD_A + 1]
        set_offset_reference(t, F, eph)
        emit(EV, C, EV_OFFSET, t, -1, 0, cmd[CMD_A])
    elif kind == CMD_GAINS:
        law_set, axis = int(cmd[CMD_A]), int(cmd[CMD_A + 1])
        for f in range(LAW_FIELDS):
            LAW[law_set, axis, f] = cmd[CMD_A + 2 + f]
    elif kind == CMD_GROUND:
        for j in range(4):
            F[F_QEST + j] = uplink_q[j]
        F[F_T_PREV] = t  # the uplinked attitude is of this instant: no gyro propagation up to t
        if cmd[CMD_A + 1] > 0.5:
            for j in range(3):
                F[F_BIAS_EST + j] = uplink_bias[j]
        emit(EV, C, EV_GROUND, t, -1, 0, 0.0)
