"""Mode logic: the sunrise clock, arming, control intervals and acquisition completion (System Design).

* Mode 1, sun acquisition: complete once the coarse error stays below a threshold for a hold time;
  then, when the scenario asks, the hand-over to celestial scan.
* Modes 2 and 3, periodic scan: armed at two clock points 180 deg of orbit apart, referenced to
  sunrise; each control interval starts at the next pitch sun-sensor zero crossing (a sign change of
  delta_y seen within the tolerance) and lasts control_interval_s; loops open otherwise.
"""

from __future__ import annotations

import math

import numpy as np

from engine.core.events import emit
from engine.core.fsw.estimator import ephemeris_frame
from engine.core.fsw.modulator import relays_off
from engine.core.jit import inline_kernel, loop_kernel
from engine.core.layout import (
    EV_ACQ_DONE,
    EV_ARM,
    EV_CTRL_END,
    EV_CTRL_START,
    EV_MODE,
    EV_SUNRISE_SEEN,
    F_ACQ_TIMER,
    F_ACTIVE,
    F_ARMED,
    F_EY_PREV,
    F_INTERVAL,
    F_INTERVAL_END,
    F_MODE,
    F_NEXT_ARM,
    F_OFFSET,
    F_OFFSET_AZ,
    F_REF,
    F_SUN_PREV,
    F_SUNRISE,
    MEAS_COARSE,
    MEAS_COARSE_VALID,
    MODE_ACQ,
    MODE_OFFSET,
    MODE_SCAN,
    P_ACQ_DONE_ERR,
    P_ACQ_DONE_HOLD,
    P_ARM_DELAY,
    P_INTERVAL,
    P_PERIOD,
    P_ZC_TOL,
    PI_AUTO_SCAN,
)
from engine.core.series import asin_small


@loop_kernel
def set_offset_reference(t: float, F: np.ndarray, eph: np.ndarray) -> None:
    """Fix the Mode 3 reference axis in frame I: offset from the current Sun line toward azimuth."""
    x0, x1, x2, y0, y1, y2, z0, z1, z2 = ephemeris_frame(t, eph)
    o, a = F[F_OFFSET], F[F_OFFSET_AZ]
    ri0, ri1, ri2 = math.sin(o) * math.cos(a), math.sin(o) * math.sin(a), math.cos(o)
    F[F_REF] = ri0 * x0 + ri1 * y0 + ri2 * z0
    F[F_REF + 1] = ri0 * x1 + ri1 * y1 + ri2 * z1
    F[F_REF + 2] = ri0 * x2 + ri1 * y2 + ri2 * z2


@loop_kernel
def next_arm_time(t: float, F: np.ndarray, P: np.ndarray) -> float:
    """First arming point after t: sunrise + delay + j * period / 2 (clock referenced to sunrise)."""
    half = 0.5 * P[P_PERIOD]
    first = F[F_SUNRISE] + P[P_ARM_DELAY]
    if first > t:
        return first
    j = math.floor((t - first) / half) + 1.0
    return first + j * half


@loop_kernel
def enter_mode(
    mode: int, t: float, arm_now: bool, F: np.ndarray, P: np.ndarray, eph: np.ndarray, EV: np.ndarray, C: np.ndarray
) -> None:
    """Switch mode: loops open, modulators reset, arming restarted from the sunrise clock.

    A scan mode entered by command (``arm_now``) is armed at once, so its first control interval
    sets the spin reference and nulls the hand-over error without waiting half an orbit.
    """
    if int(F[F_MODE]) != mode:
        emit(EV, C, EV_MODE, t, -1, 0, float(mode))
    if F[F_INTERVAL] > 0.5:
        emit(EV, C, EV_CTRL_END, t, -1, 0, 0.0)
    F[F_MODE] = mode
    F[F_INTERVAL] = 0.0
    F[F_ARMED] = 1.0 if arm_now and (mode == MODE_SCAN or mode == MODE_OFFSET) else 0.0
    if F[F_ARMED] > 0.5:
        emit(EV, C, EV_ARM, t, -1, 0, 0.0)
    F[F_ACQ_TIMER] = -1.0
    relays_off(F)
    F[F_NEXT_ARM] = next_arm_time(t, F, P)
    if mode == MODE_OFFSET:
        set_offset_reference(t, F, eph)
    F[F_ACTIVE] = 1.0 if mode == MODE_ACQ else 0.0


@inline_kernel
def sunrise_clock(t: float, coarse_ok: bool, F: np.ndarray, P: np.ndarray, EV: np.ndarray, C: np.ndarray) -> None:
    """Sunrise: the coarse sensor (4 pi sr) regains the Sun; the arming clock restarts from it."""
    if coarse_ok and F[F_SUN_PREV] < 0.5 and t > 0.0:
        F[F_SUNRISE] = t
        emit(EV, C, EV_SUNRISE_SEEN, t, -1, 0, 0.0)
        F[F_NEXT_ARM] = next_arm_time(t, F, P)
    F[F_SUN_PREV] = 1.0 if coarse_ok else 0.0


@inline_kernel
def scan_sequence(
    t: float, ex: float, ey: float, pos_ok: bool, sines: bool, F: np.ndarray, P: np.ndarray, EV: np.ndarray,
    C: np.ndarray,
) -> tuple[float, float, bool]:  # fmt: skip
    """Modes 2-3: end an interval when its time is up; else arm at the clock points, and open an
    interval at the pitch zero crossing once armed. Returns (e_x, e_y, still sines)."""
    if F[F_INTERVAL] > 0.5:
        if t >= F[F_INTERVAL_END] - 1e-9:
            F[F_INTERVAL] = 0.0
            emit(EV, C, EV_CTRL_END, t, -1, 0, 0.0)
        return ex, ey, sines
    if t >= F[F_NEXT_ARM] - 1e-9:
        if F[F_ARMED] < 0.5:
            F[F_ARMED] = 1.0
            emit(EV, C, EV_ARM, t, -1, 0, 0.0)
        F[F_NEXT_ARM] = next_arm_time(t, F, P)
    # The pitch sensor's zero crossing: a sign change since the previous sample, seen within the
    # tolerance; an error already inside the tolerance on both axes has nothing to phase.
    prev = F[F_EY_PREV]
    crossed = math.isfinite(prev) and (ey == 0.0 or (ey > 0.0) != (prev > 0.0))
    if F[F_ARMED] > 0.5 and pos_ok:
        if sines:
            ex, ey = asin_small(ex), asin_small(ey)
            sines = False
        settled = abs(ex) <= P[P_ZC_TOL]
        if abs(ey) <= P[P_ZC_TOL] and (crossed or settled):
            F[F_ARMED] = 0.0
            F[F_INTERVAL] = 1.0
            F[F_INTERVAL_END] = t + P[P_INTERVAL]
            emit(EV, C, EV_CTRL_START, t, -1, 0, 0.0)
    return ex, ey, sines


@inline_kernel
def acquisition_sequence(
    t: float, meas: tuple, F: np.ndarray, P: np.ndarray, PI: np.ndarray, eph: np.ndarray, EV: np.ndarray,
    C: np.ndarray,
) -> int:  # fmt: skip
    """Mode 1: acquisition complete once the measured error stays below its threshold for the hold
    time; then the hand-over to celestial scan when the scenario asks. Returns the mode."""
    coarse_ok, cs2 = meas[MEAS_COARSE_VALID] > 0.5, meas[MEAS_COARSE + 2]
    measured_err = math.acos(max(-1.0, min(1.0, cs2))) if coarse_ok else math.pi
    if measured_err < P[P_ACQ_DONE_ERR]:
        if F[F_ACQ_TIMER] < 0.0:
            F[F_ACQ_TIMER] = t
        if t - F[F_ACQ_TIMER] >= P[P_ACQ_DONE_HOLD]:
            emit(EV, C, EV_ACQ_DONE, t, -1, 0, 0.0)
            F[F_ACQ_TIMER] = -1.0
            if PI[PI_AUTO_SCAN] == 1:
                enter_mode(MODE_SCAN, t, True, F, P, eph, EV, C)
                return MODE_SCAN
            F[F_ACQ_TIMER] = math.inf  # reported once
    elif F[F_ACQ_TIMER] != math.inf:
        F[F_ACQ_TIMER] = -1.0
    return MODE_ACQ


@inline_kernel
def decide(
    t: float, ex: float, ey: float, pos_ok: bool, sines: bool, meas: tuple, F: np.ndarray, P: np.ndarray,
    PI: np.ndarray, eph: np.ndarray, EV: np.ndarray, C: np.ndarray,
) -> tuple[int, float, float, bool, bool]:  # fmt: skip
    """The mode logic's sample at t [s]: (mode, e_x, e_y, still sines, loops closed)."""
    sunrise_clock(t, meas[MEAS_COARSE_VALID] > 0.5, F, P, EV, C)
    mode = int(F[F_MODE])
    if mode == MODE_SCAN or mode == MODE_OFFSET:
        ex, ey, sines = scan_sequence(t, ex, ey, pos_ok, sines, F, P, EV, C)
    elif mode == MODE_ACQ:
        mode = acquisition_sequence(t, meas, F, P, PI, eph, EV, C)
    F[F_EY_PREV] = ey if pos_ok else math.nan  # the angle or its sine: only the sign is read
    active = mode == MODE_ACQ or ((mode == MODE_SCAN or mode == MODE_OFFSET) and F[F_INTERVAL] > 0.5)
    F[F_ACTIVE] = 1.0 if active else 0.0
    return mode, ex, ey, sines, active
