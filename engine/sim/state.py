"""Layouts of the mutable state arrays of a run, and the event recorder.

S: truth state; F: flight-software state; A: actuator (valve) state; C: int64 counters.
Only the loop touches S and A; only the flight software touches F.
"""

from __future__ import annotations

import numpy as np

from engine.jit import inline_kernel
from engine.sim.layout import EV_AXIS, EV_SIGN, EV_T, EV_TYPE, EV_VALUE

# S: truth
S_X = 0  # 7: q_BI (scalar first), omega_BI_B [rad/s]
S_HGG = 7  # 3: cumulative gravity-gradient angular impulse, frame I [N·m·s]
S_HTHR = 10  # 3: cumulative thruster angular impulse, frame I [N·m·s]
S_ECL = 13  # 1 in shadow at the last sample
S_SHADOW = 14  # shadow function [m] at the last sample
S_SHADOW_T = 15  # [s] time of the last sample
S_GBIAS = 16  # 3: true gyro bias [rad/s] (random walk)
S_TRIG_K = 19  # tick at which the cached orbit trig is valid
S_TRIG = 20  # 4: cached cos/sin alpha, cos/sin beta
S_SUN_K = 24  # tick at which the cached Sun trig is valid
S_SUN = 25  # 2: cached cos/sin of theta_s
S_SIZE = 27

# C: counters
C_K = 0  # current tick
C_N_REC = 1  # telemetry rows written
C_N_EV = 2  # events written
C_N_IV = 3  # control intervals opened
C_CMD = 4  # next command index
C_STATUS = 5  # STATUS_* of engine.integrators
C_EV_DROPPED = 6  # events beyond the buffer
C_SIZE = 7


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
