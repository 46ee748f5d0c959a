"""Thruster valves: on/off commands in, on-windows and body torques out, with propellant accounting.

Each axis has one torque couple (two thrusters firing in opposite directions at the couple's arm).
A valve opens at the sample where the flight software asks for thrust and closes at the first sample
where it no longer does, but never before ``min_pulse_s`` after opening; that closing time may fall
inside a step, and the integrator splits the step there so no impulse is lost or smeared.
"""

from __future__ import annotations

import math

import numpy as np

from engine.core.events import emit
from engine.core.jit import inline_kernel
from engine.core.layout import (
    A_CLOSE_T,
    A_IMP_AXIS,
    A_IMPULSE,
    A_ON_ACC,
    A_OPEN_T,
    A_PROP,
    A_PULSES,
    A_SIGN,
    EV_PULSE,
    P_MDOT_X,
    P_MIN_PULSE,
    P_MIS_COS_X,
    P_MIS_SIN_X,
    P_TAU_X,
)

INF = math.inf


@inline_kernel
def valve_axis(
    j: int, t: float, h: float, c: float, P: np.ndarray, A: np.ndarray, EV: np.ndarray, C: np.ndarray
) -> tuple[float, float]:
    """One valve at sample time t [s], command c, for a step of h [s]: (sign, open time from t [s])."""
    v = A[A_SIGN + j]
    if v != 0.0:
        if c == v:
            A[A_CLOSE_T + j] = INF
        elif A[A_CLOSE_T + j] == INF:
            A[A_CLOSE_T + j] = max(t, A[A_OPEN_T + j] + P[P_MIN_PULSE])
        if A[A_CLOSE_T + j] <= t:
            emit(EV, C, EV_PULSE, A[A_OPEN_T + j], j, int(v), A[A_CLOSE_T + j] - A[A_OPEN_T + j])
            A[A_SIGN + j] = 0.0
            v = 0.0
    if v == 0.0 and c != 0.0:
        v = c
        A[A_SIGN + j] = c
        A[A_OPEN_T + j] = t
        A[A_CLOSE_T + j] = INF
        A[A_PULSES + j] += 1.0
    if v == 0.0:
        return 0.0, 0.0
    d = min(A[A_CLOSE_T + j], t + h) - t
    tau = P[P_TAU_X + j]
    A[A_ON_ACC + j] += v * d
    A[A_IMPULSE] += tau * d
    A[A_IMP_AXIS + j] += tau * d
    A[A_PROP] += P[P_MDOT_X + j] * d
    if A[A_CLOSE_T + j] <= t + h:
        emit(EV, C, EV_PULSE, A[A_OPEN_T + j], j, int(v), A[A_CLOSE_T + j] - A[A_OPEN_T + j])
        A[A_SIGN + j] = 0.0
    return v, d


@inline_kernel
def valve_update(
    t: float, h: float, cmd: tuple[float, float, float], P: np.ndarray, A: np.ndarray, EV: np.ndarray, C: np.ndarray
) -> tuple[float, float, float, float, float, float]:
    """Apply the commands at sample time t [s] for a step of h [s].

    Returns the sign of each valve during the step and how long it stays open from t [s]; pulses that
    end inside the step are closed and logged here.
    """
    s0, d0 = valve_axis(0, t, h, cmd[0], P, A, EV, C)
    s1, d1 = valve_axis(1, t, h, cmd[1], P, A, EV, C)
    s2, d2 = valve_axis(2, t, h, cmd[2], P, A, EV, C)
    return s0, s1, s2, d0, d1, d2


@inline_kernel
def couple_torque_B(signs: tuple[float, float, float], P: np.ndarray) -> tuple[float, float, float]:
    """Body torque [N·m] of the couples with the given signs; each axis tilted by its misalignment."""
    # cos/sin of the tilts are set once per run (engine.setup.set_misalignment), not on every step.
    cx, cy, cz = P[P_MIS_COS_X], P[P_MIS_COS_X + 1], P[P_MIS_COS_X + 2]
    sx, sy, sz = P[P_MIS_SIN_X], P[P_MIS_SIN_X + 1], P[P_MIS_SIN_X + 2]
    tx = signs[0] * P[P_TAU_X]
    ty = signs[1] * P[P_TAU_X + 1]
    tz = signs[2] * P[P_TAU_X + 2]
    return (
        tx * cx + tz * sz,
        tx * sx + ty * cy,
        ty * sy + tz * cz,
    )
