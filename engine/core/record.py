"""Telemetry and interval bookkeeping of the loop: one column of REC per sample, one row of IV per interval."""

from __future__ import annotations

import math

import numpy as np

from engine.core.frames import dcm_BI
from engine.core.fsw.estimator import psi1
from engine.core.jit import inline_kernel, loop_kernel
from engine.core.layout import (
    A_IMP_AXIS,
    A_IMPULSE,
    A_ON_ACC,
    A_PROP,
    A_PULSES,
    C_N_IV,
    C_N_REC,
    F_ACTIVE,
    F_ERR_X,
    F_ERR_Y,
    F_MODE,
    F_REF,
    IV_END,
    IV_HGG_I,
    IV_HTHR_I,
    IV_IMP_X,
    IV_PULSES_X,
    IV_START,
    IV_X_END,
    IV_X_START,
    MEAS_COARSE_VALID,
    MEAS_GYRO,
    MEAS_MU_X,
    MEAS_MU_Y,
    MODE_OFFSET,
    REC_ACTIVE,
    REC_ECLIPSE,
    REC_ERR_X,
    REC_ERR_Y,
    REC_GYRO,
    REC_HGG_I,
    REC_HTHR_I,
    REC_IMPULSE,
    REC_MODE,
    REC_MU_X,
    REC_MU_Y,
    REC_PROP,
    REC_PSI1,
    REC_REF_ERR,
    REC_SUN_VALID,
    REC_T,
    REC_THR,
    REC_X,
    S_ECL,
    S_HGG,
    S_HTHR,
)
from engine.core.series import atan2_nonneg


@loop_kernel
def offset_reference_error(x: tuple, F: np.ndarray) -> float:
    """True angle [rad] between z_b and Mode 3's reference axis, as atan2(|z x r|, z . r): acos of
    the dot product loses half the digits near zero error. A call: Mode 3 samples only."""
    _, _, _, _, _, _, zb0, zb1, zb2 = dcm_BI(x[0], x[1], x[2], x[3])  # z_b in frame I
    r0, r1, r2 = F[F_REF], F[F_REF + 1], F[F_REF + 2]
    c0, c1, c2 = zb1 * r2 - zb2 * r1, zb2 * r0 - zb0 * r2, zb0 * r1 - zb1 * r0
    return atan2_nonneg(math.sqrt(c0 * c0 + c1 * c1 + c2 * c2), zb0 * r0 + zb1 * r1 + zb2 * r2)


@inline_kernel
def record(
    REC: np.ndarray, C: np.ndarray, t: float, x: tuple, meas: tuple, S: np.ndarray, F: np.ndarray,
    A: np.ndarray, eph: np.ndarray, sample_s: float, rows: int,
) -> None:  # fmt: skip
    """One telemetry sample (column ``C[C_N_REC]`` of REC) in the rows of bit mask ``rows``: truth
    state, measurements, flight-software signals, actuator totals. Rows left out are not written:
    their pages are never touched, and psi1's trigonometry is skipped."""
    r = C[C_N_REC]
    if r >= REC.shape[1]:
        return
    REC[REC_T, r] = t
    if rows >> REC_X & 1:
        for j in range(7):
            REC[REC_X + j, r] = x[j]
    if rows >> REC_MODE & 1:
        REC[REC_MODE, r] = F[F_MODE]
    if rows >> REC_MU_X & 1:
        REC[REC_MU_X, r] = meas[MEAS_MU_X]
    if rows >> REC_MU_Y & 1:
        REC[REC_MU_Y, r] = meas[MEAS_MU_Y]
    if rows >> REC_SUN_VALID & 1:
        REC[REC_SUN_VALID, r] = meas[MEAS_COARSE_VALID]
    for j in range(3):
        if rows >> (REC_GYRO + j) & 1:
            REC[REC_GYRO + j, r] = meas[MEAS_GYRO + j]
        if rows >> (REC_THR + j) & 1:
            REC[REC_THR + j, r] = A[A_ON_ACC + j] / sample_s if r > 0 else 0.0
        A[A_ON_ACC + j] = 0.0
        if rows >> (REC_HGG_I + j) & 1:
            REC[REC_HGG_I + j, r] = S[S_HGG + j]
        if rows >> (REC_HTHR_I + j) & 1:
            REC[REC_HTHR_I + j, r] = S[S_HTHR + j]
    if rows >> REC_ERR_X & 1:
        REC[REC_ERR_X, r] = F[F_ERR_X]
    if rows >> REC_ERR_Y & 1:
        REC[REC_ERR_Y, r] = F[F_ERR_Y]
    if rows >> REC_PSI1 & 1:
        REC[REC_PSI1, r] = psi1(t, F, eph)
    if rows >> REC_IMPULSE & 1:
        REC[REC_IMPULSE, r] = A[A_IMPULSE]
    if rows >> REC_PROP & 1:
        REC[REC_PROP, r] = A[A_PROP]
    if rows >> REC_ECLIPSE & 1:
        REC[REC_ECLIPSE, r] = S[S_ECL]
    if rows >> REC_ACTIVE & 1:
        REC[REC_ACTIVE, r] = F[F_ACTIVE]
    if rows >> REC_REF_ERR & 1:
        # True angle between z_b and the reference axis. Outside Mode 3 the reference is the Sun
        # line, and truth_rows completes the angle after the loop (NaN here).
        REC[REC_REF_ERR, r] = offset_reference_error(x, F) if int(F[F_MODE]) == MODE_OFFSET else math.nan
    C[C_N_REC] = r + 1


@inline_kernel
def interval_edge(
    IV: np.ndarray, C: np.ndarray, opening: bool, t: float, x: tuple, S: np.ndarray, A: np.ndarray
) -> None:
    """Truth bookkeeping at a control interval's start or end (never seen by the flight software)."""
    if opening:
        n = C[C_N_IV]
        if n >= IV.shape[0]:
            return
        IV[n, IV_START] = t
        IV[n, IV_END] = math.nan
        for j in range(3):
            IV[n, IV_PULSES_X + j] = A[A_PULSES + j]  # snapshots; differenced at the end
            IV[n, IV_IMP_X + j] = A[A_IMP_AXIS + j]
            IV[n, IV_HTHR_I + j] = S[S_HTHR + j]
        for j in range(7):
            IV[n, IV_X_START + j] = x[j]
        C[C_N_IV] = n + 1
        return
    n = C[C_N_IV] - 1
    if n < 0 or n >= IV.shape[0] or not math.isnan(IV[n, IV_END]):
        return
    IV[n, IV_END] = t
    for j in range(3):
        IV[n, IV_PULSES_X + j] = A[A_PULSES + j] - IV[n, IV_PULSES_X + j]
        IV[n, IV_IMP_X + j] = A[A_IMP_AXIS + j] - IV[n, IV_IMP_X + j]
        IV[n, IV_HTHR_I + j] = S[S_HTHR + j] - IV[n, IV_HTHR_I + j]
        IV[n, IV_HGG_I + j] = S[S_HGG + j]  # cumulative; differenced between intervals in Python
    for j in range(7):
        IV[n, IV_X_END + j] = x[j]
