"""Flight software: mode logic, error derivation, control laws and the pulse modulator (Fig. 3).

It sees only the measurement tuple of engine/sim/sensors.py, ground uplinks (commands, star-tracker
attitude, drift-bias estimate) and its own state F; it returns thruster on/off commands in F_RELAY.

* Rate-plus-position law per axis: e = Kp * limit(delta) + KR * omega (Tables 1-2), the yaw loop a
  rate loop about the spin reference: e_z = KR_z (omega_z - omega_ref).
* Modulator: a Schmitt trigger per axis on e: fire (torque opposing e) when |e| > deadzone, stop
  when |e| falls below deadzone (1 - hysteresis). See docs/paper-notes.md, "Modulator".
* Mode 1, sun acquisition: errors from the coarse sensor, fine sensors below the hand-over angle.
* Mode 2, celestial scan: armed at two clock points 180 deg of orbit apart, referenced to sunrise;
  each control interval starts at the next pitch sun-sensor zero crossing (a sign change of delta_y
  seen within the tolerance) and lasts control_interval_s; loops open otherwise.
* Mode 3, offset scan: the same law on gyro-derived errors about a reference axis offset from the
  Sun ("fictitious sun", Eq. 19, integrated exactly as an attitude quaternion).
"""

from __future__ import annotations

import math

import numpy as np

from engine.jit import inline_kernel, loop_kernel
from engine.series import asin_small, cos_sinc_sq
from engine.sim.layout import (
    CMD_A,
    CMD_GAINS,
    CMD_GROUND,
    CMD_MODE,
    CMD_OFFSET,
    CMD_TYPE,
    EV_ACQ_DONE,
    EV_ARM,
    EV_CTRL_END,
    EV_CTRL_START,
    EV_GROUND,
    EV_MODE,
    EV_OFFSET,
    EV_SUNRISE_SEEN,
    LAW_ACQ,
    LAW_D,
    LAW_H,
    LAW_KP,
    LAW_KR,
    LAW_LIMIT,
    LAW_SCAN,
    MODE_ACQ,
    MODE_FREE,
    MODE_OFFSET,
    MODE_SCAN,
    P_ACQ_DONE_ERR,
    P_ACQ_DONE_HOLD,
    P_ARM_DELAY,
    P_HANDOVER,
    P_INTERVAL,
    P_PERIOD,
    P_SPIN_REF,
    P_ZC_TOL,
    PI_AUTO_SCAN,
    PI_REC_MASK,
    REC_ERR_X,
    REC_ERR_Y,
)
from engine.sim.state import emit

# F: flight-software state
F_MODE = 0
F_ACTIVE = 1  # loops closed (acquisition, or inside a control interval)
F_RELAY = 2  # 3: modulator states = thruster commands (-1, 0, +1)
F_ARMED = 5
F_INTERVAL = 6  # 1 inside a periodic control interval
F_INTERVAL_END = 7  # [s]
F_NEXT_ARM = 8  # [s]
F_SUNRISE = 9  # [s] last sunrise (ground-loaded, then observed)
F_QEST = 10  # 4: gyro-propagated attitude estimate q_BI
F_BIAS_EST = 14  # 3: gyro bias estimate [rad/s]
F_REF = 17  # 3: reference axis in frame I (Mode 3; the Sun line otherwise)
F_ACQ_TIMER = 20  # [s] start of the current below-threshold stretch, -1 if none
F_SUN_PREV = 21  # coarse sensor valid at the previous sample
F_T_PREV = 22  # [s] time of the previous sample, -1 before the first
F_GYRO_PREV = 23  # 3: previous bias-corrected gyro rates [rad/s]
F_ERR_X = 26  # [rad] roll error used by the law (after limiting), at the last sample that needed it
F_ERR_Y = 27  # [rad] pitch error used by the law, likewise
F_OFFSET = 28  # [rad] current Mode 3 offset
F_OFFSET_AZ = 29  # [rad] its azimuth
F_EY_PREV = 30  # [rad] pitch error (or its sine) at the previous sample, NaN when invalid: its sign is read
F_QEST_AGE = 31  # samples propagated since F_QEST was last normalised
F_SIZE = 32

# The record rows of the errors (err_x, err_y telemetry): while they are recorded, the flight
# software works out its errors at every sample.
ERR_ROWS = (1 << REC_ERR_X) | (1 << REC_ERR_Y)

# Samples between renormalisations of the gyro-propagated estimate. A product of unit quaternions is
# unit to rounding, ~1e-16 a sample, so |q| stays within 6e-14 of 1 in between. Normalising at every
# sample put a sqrt and a division on the estimate's sample-to-sample dependency chain.
QUAT_RENORM_SAMPLES = 256

# eph: the flight software's Sun ephemeris (uploaded): theta_s at t = 0, its rate, obliquity
EPH_THETA0 = 0
EPH_THETA_RATE = 1
EPH_GAMMA = 2
EPH_COS_GAMMA = 3  # cached
EPH_SIN_GAMMA = 4
EPH_SIZE = 5


@inline_kernel
def schmitt(e: float, state: float, deadzone: float, hysteresis: float) -> float:
    """Pulse modulator with deadzone and hysteresis: the new thruster command (-1, 0, +1).

    On when |e| > deadzone, with the torque opposing e; off once |e| < deadzone (1 - hysteresis);
    a sign reversal beyond the deadzone switches directly.
    """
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
def quat_propagate(
    q0: float, q1: float, q2: float, q3: float, w0: float, w1: float, w2: float, dt: float
) -> tuple[float, float, float, float]:
    """q_BI advanced by a constant body rate over dt: q (x) [cos(|w|dt/2), w_hat sin(|w|dt/2)].

    Not renormalised: the result is as far from unit as q, plus rounding (see QUAT_RENORM_SAMPLES).
    """
    # half the rotation angle is |w| dt / 2: q_dot = 1/2 q (x) w
    c, sinc = cos_sinc_sq(0.25 * (w0 * w0 + w1 * w1 + w2 * w2) * dt * dt)
    sfac = 0.5 * dt * sinc  # sin(|w| dt / 2) / |w|
    p0, p1, p2, p3 = c, w0 * sfac, w1 * sfac, w2 * sfac
    r0 = q0 * p0 - q1 * p1 - q2 * p2 - q3 * p3
    r1 = q0 * p1 + q1 * p0 + q2 * p3 - q3 * p2
    r2 = q0 * p2 - q1 * p3 + q2 * p0 + q3 * p1
    r3 = q0 * p3 + q1 * p2 - q2 * p1 + q3 * p0
    return r0, r1, r2, r3


@inline_kernel
def normalized(q0: float, q1: float, q2: float, q3: float) -> tuple[float, float, float, float]:
    """q / |q|."""
    n = 1.0 / math.sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
    return q0 * n, q1 * n, q2 * n, q3 * n


@inline_kernel
def body_from_inertial(F: np.ndarray, v0: float, v1: float, v2: float) -> tuple[float, float, float]:
    """A frame-I vector in estimated body axes, C_BI(q_est) v."""
    q0, q1, q2, q3 = F[F_QEST], F[F_QEST + 1], F[F_QEST + 2], F[F_QEST + 3]
    b0 = (q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3) * v0 + 2.0 * (q1 * q2 + q0 * q3) * v1 + 2.0 * (q1 * q3 - q0 * q2) * v2
    b1 = 2.0 * (q1 * q2 - q0 * q3) * v0 + (q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3) * v1 + 2.0 * (q2 * q3 + q0 * q1) * v2
    b2 = 2.0 * (q1 * q3 + q0 * q2) * v0 + 2.0 * (q2 * q3 - q0 * q1) * v1 + (q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3) * v2
    return b0, b1, b2


@inline_kernel
def ephemeris_frame(t: float, eph: np.ndarray) -> tuple[float, float, float, float, float, float, float, float, float]:
    """Rows x_i, y_i, z_i of the quasi-inertial frame in frame I, from the onboard Sun ephemeris."""
    th = eph[EPH_THETA0] + eph[EPH_THETA_RATE] * t
    ct, st = math.cos(th), math.sin(th)
    cg, sg = eph[EPH_COS_GAMMA], eph[EPH_SIN_GAMMA]
    return -sg, -cg, 0.0, ct * cg, -ct * sg, -st, st * cg, -st * sg, ct


@inline_kernel
def psi1(t: float, F: np.ndarray, eph: np.ndarray) -> float:
    """Gyro-derived yaw psi_1 [rad]: the estimate's yaw relative to the onboard frame i (Eq. 2 inverse)."""
    _, _, _, y0, y1, y2, _, _, _ = ephemeris_frame(t, eph)
    by0, by1, _ = body_from_inertial(F, y0, y1, y2)
    return math.atan2(by0, by1)  # b12 / b22, with b_jk = (body axis j) . (axis k of frame i)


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
    for j in range(3):
        F[F_RELAY + j] = 0.0
    F[F_NEXT_ARM] = next_arm_time(t, F, P)
    if mode == MODE_OFFSET:
        set_offset_reference(t, F, eph)
    F[F_ACTIVE] = 1.0 if mode == MODE_ACQ else 0.0


@loop_kernel
def fsw_apply_command(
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
        for f in range(5):
            LAW[law_set, axis, f] = cmd[CMD_A + 2 + f]
    elif kind == CMD_GROUND:
        for j in range(4):
            F[F_QEST + j] = uplink_q[j]
        F[F_T_PREV] = t  # the uplinked attitude is of this instant: no gyro propagation up to t
        if cmd[CMD_A + 1] > 0.5:
            for j in range(3):
                F[F_BIAS_EST + j] = uplink_bias[j]
        emit(EV, C, EV_GROUND, t, -1, 0, 0.0)


@inline_kernel
def fsw_step(
    t: float,
    meas: tuple,
    F: np.ndarray,
    P: np.ndarray,
    PI: np.ndarray,
    LAW: np.ndarray,
    eph: np.ndarray,
    EV: np.ndarray,
    C: np.ndarray,
) -> None:
    """One flight-software sample at time t [s]: estimate, sequence, control; commands in F_RELAY."""
    mu_x, mu_y, fine_ok = meas[0], meas[1], meas[2] > 0.5
    cs0, cs1, cs2, coarse_ok = meas[3], meas[4], meas[5], meas[6] > 0.5
    w0 = meas[7] - F[F_BIAS_EST]
    w1 = meas[8] - F[F_BIAS_EST + 1]
    w2 = meas[9] - F[F_BIAS_EST + 2]
    # Gyro attitude propagation (Eqs. 18-19 generalised): trapezoidal rate over the sample interval.
    if F[F_T_PREV] >= 0.0:
        dt = t - F[F_T_PREV]
        a0 = 0.5 * (w0 + F[F_GYRO_PREV])
        a1 = 0.5 * (w1 + F[F_GYRO_PREV + 1])
        a2 = 0.5 * (w2 + F[F_GYRO_PREV + 2])
        q = quat_propagate(F[F_QEST], F[F_QEST + 1], F[F_QEST + 2], F[F_QEST + 3], a0, a1, a2, dt)
        age = F[F_QEST_AGE] + 1.0
        if age >= QUAT_RENORM_SAMPLES:
            q = normalized(q[0], q[1], q[2], q[3])
            age = 0.0
        F[F_QEST_AGE] = age
        for j in range(4):
            F[F_QEST + j] = q[j]
    F[F_T_PREV] = t
    F[F_GYRO_PREV] = w0
    F[F_GYRO_PREV + 1] = w1
    F[F_GYRO_PREV + 2] = w2
    # Sunrise: the coarse sensor (4 pi sr) regains the Sun.
    if coarse_ok and F[F_SUN_PREV] < 0.5 and t > 0.0:
        F[F_SUNRISE] = t
        emit(EV, C, EV_SUNRISE_SEEN, t, -1, 0, 0.0)
        F[F_NEXT_ARM] = next_arm_time(t, F, P)
    F[F_SUN_PREV] = 1.0 if coarse_ok else 0.0

    mode = int(F[F_MODE])
    # Position errors and whether they are valid.
    ex = 0.0
    ey = 0.0
    pos_ok = False
    sines = False  # ex, ey still the fine sensor's sines
    if mode == MODE_OFFSET:
        r0, r1, r2 = body_from_inertial(F, F[F_REF], F[F_REF + 1], F[F_REF + 2])
        ex = asin_small(max(-1.0, min(1.0, r1)))  # fictitious sun on the reference axis (Eq. 19)
        ey = -asin_small(max(-1.0, min(1.0, r0)))
        pos_ok = True
    elif mode == MODE_ACQ:
        if coarse_ok:
            total = math.acos(max(-1.0, min(1.0, cs2)))
            if fine_ok and total < P[P_HANDOVER]:
                ex = asin_small(mu_x)
                ey = -asin_small(mu_y)
            else:
                ex = math.atan2(cs1, cs2)
                ey = -math.atan2(cs0, cs2)
            pos_ok = True
    elif fine_ok:
        # The sines, and the angles only where something reads them: the interval start, the law or
        # the err_x/err_y telemetry (with the loops open most samples need none). An angle and its
        # sine have the same sign and zeros, and asin_small is odd.
        ex, ey = mu_x, -mu_y
        sines = True
        pos_ok = True

    # Mode sequencing.
    if mode == MODE_SCAN or mode == MODE_OFFSET:
        if F[F_INTERVAL] > 0.5:
            if t >= F[F_INTERVAL_END] - 1e-9:
                F[F_INTERVAL] = 0.0
                emit(EV, C, EV_CTRL_END, t, -1, 0, 0.0)
        else:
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
    elif mode == MODE_ACQ:
        measured_err = math.acos(max(-1.0, min(1.0, cs2))) if coarse_ok else math.pi
        if measured_err < P[P_ACQ_DONE_ERR]:
            if F[F_ACQ_TIMER] < 0.0:
                F[F_ACQ_TIMER] = t
            if t - F[F_ACQ_TIMER] >= P[P_ACQ_DONE_HOLD]:
                emit(EV, C, EV_ACQ_DONE, t, -1, 0, 0.0)
                F[F_ACQ_TIMER] = -1.0
                if PI[PI_AUTO_SCAN] == 1:
                    enter_mode(MODE_SCAN, t, True, F, P, eph, EV, C)
                    mode = MODE_SCAN
                else:
                    F[F_ACQ_TIMER] = math.inf  # reported once
        elif F[F_ACQ_TIMER] != math.inf:
            F[F_ACQ_TIMER] = -1.0

    F[F_EY_PREV] = ey if pos_ok else math.nan  # the angle or its sine: only the sign is read
    active = mode == MODE_ACQ or ((mode == MODE_SCAN or mode == MODE_OFFSET) and F[F_INTERVAL] > 0.5)
    F[F_ACTIVE] = 1.0 if active else 0.0
    if sines and (active or PI[PI_REC_MASK] & ERR_ROWS != 0):
        ex, ey = asin_small(ex), asin_small(ey)
        sines = False
    law = LAW_ACQ if mode == MODE_ACQ else LAW_SCAN
    if not sines:  # else nothing reads them at this sample: F_ERR keeps an earlier sample's
        lim_x = LAW[law, 0, LAW_LIMIT]
        lim_y = LAW[law, 1, LAW_LIMIT]
        ex = max(-lim_x, min(lim_x, ex))
        ey = max(-lim_y, min(lim_y, ey))
        F[F_ERR_X] = ex
        F[F_ERR_Y] = ey
    if not active or mode == MODE_FREE:
        for j in range(3):
            F[F_RELAY + j] = 0.0
        return
    kp_x = LAW[law, 0, LAW_KP] if pos_ok else 0.0
    kp_y = LAW[law, 1, LAW_KP] if pos_ok else 0.0
    e_x = kp_x * ex + LAW[law, 0, LAW_KR] * w0
    e_y = kp_y * ey + LAW[law, 1, LAW_KR] * w1
    spin_ref = 0.0 if mode == MODE_ACQ else P[P_SPIN_REF]
    e_z = LAW[law, 2, LAW_KR] * (w2 - spin_ref)
    F[F_RELAY] = schmitt(e_x, F[F_RELAY], LAW[law, 0, LAW_D], LAW[law, 0, LAW_H])
    F[F_RELAY + 1] = schmitt(e_y, F[F_RELAY + 1], LAW[law, 1, LAW_D], LAW[law, 1, LAW_H])
    F[F_RELAY + 2] = schmitt(e_z, F[F_RELAY + 2], LAW[law, 2, LAW_D], LAW[law, 2, LAW_H])
