"""Estimator: the gyro-propagated attitude (Eqs. 18-19 generalised) and the position errors of each mode.

* Mode 1, sun acquisition: errors from the coarse sensor, the fine sensors below the hand-over angle.
* Mode 2, celestial scan: the fine sensors' outputs (Eqs. 15-16), as sines until something reads the angles.
* Mode 3, offset scan: the same errors on a "fictitious sun" on the reference axis (Eq. 19), from the
  gyro-propagated attitude, integrated exactly as a quaternion.
"""

from __future__ import annotations

import math

import numpy as np

from engine.core.frames import dcm_BI, frame_i_rows
from engine.core.jit import inline_kernel
from engine.core.layout import (
    EPH_COS_GAMMA,
    EPH_SIN_GAMMA,
    EPH_THETA0,
    EPH_THETA_RATE,
    F_BIAS_EST,
    F_GYRO_PREV,
    F_MODE,
    F_QEST,
    F_QEST_AGE,
    F_REF,
    F_T_PREV,
    MEAS_COARSE,
    MEAS_COARSE_VALID,
    MEAS_FINE_VALID,
    MEAS_GYRO,
    MEAS_MU_X,
    MEAS_MU_Y,
    MODE_ACQ,
    MODE_OFFSET,
    P_HANDOVER,
)
from engine.core.series import asin_small, cos_sinc_sq

# Samples between renormalisations of the gyro-propagated estimate. A product of unit quaternions is
# unit to rounding, ~1e-16 a sample, so |q| stays within 6e-14 of 1 in between. Normalising at every
# sample put a sqrt and a division on the estimate's sample-to-sample dependency chain.
QUAT_RENORM_SAMPLES = 256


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
    c00, c01, c02, c10, c11, c12, c20, c21, c22 = dcm_BI(F[F_QEST], F[F_QEST + 1], F[F_QEST + 2], F[F_QEST + 3])
    return c00 * v0 + c01 * v1 + c02 * v2, c10 * v0 + c11 * v1 + c12 * v2, c20 * v0 + c21 * v1 + c22 * v2


@inline_kernel
def ephemeris_frame(t: float, eph: np.ndarray) -> tuple[float, float, float, float, float, float, float, float, float]:
    """Rows x_i, y_i, z_i of the quasi-inertial frame in frame I, from the onboard Sun ephemeris."""
    th = eph[EPH_THETA0] + eph[EPH_THETA_RATE] * t
    return frame_i_rows(math.cos(th), math.sin(th), eph[EPH_COS_GAMMA], eph[EPH_SIN_GAMMA])


@inline_kernel
def psi1(t: float, F: np.ndarray, eph: np.ndarray) -> float:
    """Gyro-derived yaw psi_1 [rad]: the estimate's yaw relative to the onboard frame i (Eq. 2 inverse)."""
    _, _, _, y0, y1, y2, _, _, _ = ephemeris_frame(t, eph)
    by0, by1, _ = body_from_inertial(F, y0, y1, y2)
    return math.atan2(by0, by1)  # b12 / b22, with b_jk = (body axis j) . (axis k of frame i)


@inline_kernel
def propagate_estimate(t: float, meas: tuple, F: np.ndarray) -> tuple[float, float, float]:
    """Advance the attitude estimate to t [s] on the bias-corrected gyro rates; returns those rates [rad/s].

    Eqs. 18-19 generalised: the trapezoidal rate over the sample interval, integrated as a rotation.
    """
    w0 = meas[MEAS_GYRO] - F[F_BIAS_EST]
    w1 = meas[MEAS_GYRO + 1] - F[F_BIAS_EST + 1]
    w2 = meas[MEAS_GYRO + 2] - F[F_BIAS_EST + 2]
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
    return w0, w1, w2


@inline_kernel
def position_errors(mode: int, meas: tuple, F: np.ndarray, P: np.ndarray) -> tuple[float, float, bool, bool]:
    """(e_x, e_y [rad], valid, still sines) of the mode: the sun pointing errors delta_x, -delta_y (Eq. 16).

    In Mode 2 the fine sensor's sines are returned as they are, and the angles taken only where
    something reads them (the interval start, the law, the err_x/err_y telemetry): an angle and its
    sine have the same sign and zeros, and asin_small is odd.
    """
    mu_x, mu_y, fine_ok = meas[MEAS_MU_X], meas[MEAS_MU_Y], meas[MEAS_FINE_VALID] > 0.5
    cs0, cs1, cs2 = meas[MEAS_COARSE], meas[MEAS_COARSE + 1], meas[MEAS_COARSE + 2]
    coarse_ok = meas[MEAS_COARSE_VALID] > 0.5
    if mode == MODE_OFFSET:
        r0, r1, _ = body_from_inertial(F, F[F_REF], F[F_REF + 1], F[F_REF + 2])
        # fictitious sun on the reference axis (Eq. 19)
        return asin_small(max(-1.0, min(1.0, r1))), -asin_small(max(-1.0, min(1.0, r0))), True, False
    if mode == MODE_ACQ:
        if not coarse_ok:
            return 0.0, 0.0, False, False
        total = math.acos(max(-1.0, min(1.0, cs2)))
        if fine_ok and total < P[P_HANDOVER]:
            return asin_small(mu_x), -asin_small(mu_y), True, False
        return math.atan2(cs1, cs2), -math.atan2(cs0, cs2), True, False
    if fine_ok:
        return mu_x, -mu_y, True, True
    return 0.0, 0.0, False, False


@inline_kernel
def estimate(
    t: float, meas: tuple, F: np.ndarray, P: np.ndarray
) -> tuple[float, float, float, float, float, bool, bool]:
    """The estimator's sample at t [s]: the bias-corrected rates [rad/s] and :func:`position_errors`."""
    w0, w1, w2 = propagate_estimate(t, meas, F)
    ex, ey, pos_ok, sines = position_errors(int(F[F_MODE]), meas, F, P)
    return w0, w1, w2, ex, ey, pos_ok, sines
