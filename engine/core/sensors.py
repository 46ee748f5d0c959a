"""Sensor models: truth in, measurements out, each a chain of small stages.

Stages (each tested alone in tests/engine/core/test_sensors.py): true value -> scale -> bias + noise ->
quantization -> limit / validity. The measurement tuple handed to the flight software is

    (mu_x, mu_y, fine_valid, cs_x, cs_y, cs_z, coarse_valid, gyro_x, gyro_y, gyro_z)

* fine two-axis sun sensors (Eqs. 15-16): mu_x = y_b . z_i = sin(delta_x), mu_y = x_b . z_i =
  -sin(delta_y), valid in sunlight within the field of view; errors are applied to the angles;
* coarse sun sensor, 4 pi sr: the unit Sun vector in body axes, valid in sunlight;
* rate gyros [rad/s]: scale-factor error, bias (with random-walk drift), white noise, quantization.
"""

from __future__ import annotations

import math

import numpy as np

from engine.core.dynamics import rotate_to_body
from engine.core.jit import inline_kernel, loop_kernel
from engine.core.layout import (
    NZ_COARSE,
    NZ_DRIFT,
    NZ_FINE_X,
    NZ_FINE_Y,
    NZ_GYRO,
    P_COARSE_NOISE,
    P_FINE_BIAS_X,
    P_FINE_BIAS_Y,
    P_FINE_COS_FOV,
    P_FINE_NOISE,
    P_FINE_QUANT,
    P_GYRO_DRIFT,
    P_GYRO_IDEAL,
    P_GYRO_NOISE,
    P_GYRO_QUANT,
    P_GYRO_SF_X,
    S_GBIAS,
)
from engine.core.series import asin_small, sin_small

Measurement = tuple[float, float, float, float, float, float, float, float, float, float]


@inline_kernel
def stage_scale(value: float, scale_error: float) -> float:
    """Scale-factor stage: value (1 + error)."""
    return value * (1.0 + scale_error)


@inline_kernel
def stage_error(value: float, bias: float, sigma: float, unit_normal: float) -> float:
    """Bias + white-noise stage: value + bias + sigma n."""
    return value + bias + sigma * unit_normal


@inline_kernel
def stage_quantize(value: float, quantum: float) -> float:
    """Quantization stage: nearest multiple of the quantum (none when quantum <= 0)."""
    if quantum <= 0.0:
        return value
    return quantum * math.floor(value / quantum + 0.5)


@inline_kernel
def stage_limit(value: float, limit: float) -> float:
    """Saturation stage: clip to +-limit."""
    return max(-limit, min(limit, value))


@inline_kernel
def sun_in_body(x: tuple, s0: float, s1: float, s2: float) -> tuple[float, float, float]:
    """Sun unit vector in body axes, C_BI(q) z_i (truth)."""
    return rotate_to_body(x[0], x[1], x[2], x[3], s0, s1, s2)


@inline_kernel
def fine_sun_sensor(
    sb0: float, sb1: float, sb2: float, eclipse: bool, P: np.ndarray, nx: float, ny: float
) -> tuple[float, float, float]:
    """(mu_x, mu_y, valid) from the body Sun vector (Eqs. 15-16) through the error stages."""
    if eclipse or sb2 < P[P_FINE_COS_FOV]:
        return 0.0, 0.0, 0.0
    if P[P_FINE_NOISE] == 0.0 and P[P_FINE_BIAS_X] == 0.0 and P[P_FINE_BIAS_Y] == 0.0 and P[P_FINE_QUANT] == 0.0:
        return sb1, sb0, 1.0  # ideal sensor: the error stages are the identity
    dx = asin_small(max(-1.0, min(1.0, sb1)))  # Eq. 15: mu_x = y_b . z_i = sin(delta_x)
    dy = -asin_small(max(-1.0, min(1.0, sb0)))  # mu_y = x_b . z_i = -sin(delta_y)
    dx = stage_quantize(stage_error(dx, P[P_FINE_BIAS_X], P[P_FINE_NOISE], nx), P[P_FINE_QUANT])
    dy = stage_quantize(stage_error(dy, P[P_FINE_BIAS_Y], P[P_FINE_NOISE], ny), P[P_FINE_QUANT])
    return sin_small(dx), -sin_small(dy), 1.0


@inline_kernel
def coarse_sun_sensor(
    sb0: float, sb1: float, sb2: float, eclipse: bool, P: np.ndarray, n0: float, n1: float, n2: float
) -> tuple[float, float, float, float]:
    """(unit Sun vector in body axes, valid): 4 pi sr, direction noise of sigma rad per axis."""
    if eclipse:
        return 0.0, 0.0, 0.0, 0.0
    sig = P[P_COARSE_NOISE]
    if sig == 0.0:
        return sb0, sb1, sb2, 1.0  # already a unit vector
    v0, v1, v2 = sb0 + sig * n0, sb1 + sig * n1, sb2 + sig * n2
    norm = math.sqrt(v0 * v0 + v1 * v1 + v2 * v2)
    return v0 / norm, v1 / norm, v2 / norm, 1.0


@inline_kernel
def rate_gyros(
    w0: float, w1: float, w2: float, dt: float, P: np.ndarray, S: np.ndarray, row: np.ndarray
) -> tuple[float, float, float]:
    """Measured body rates [rad/s]; advances the true bias random walk over dt [s]."""
    if P[P_GYRO_IDEAL] == 1.0:
        return w0, w1, w2  # every stage below is then the identity, and the bias stays zero
    walk = P[P_GYRO_DRIFT] * math.sqrt(max(dt, 0.0)) if P[P_GYRO_DRIFT] > 0.0 else 0.0
    out0 = 0.0
    out1 = 0.0
    out2 = 0.0
    for j in range(3):
        S[S_GBIAS + j] += walk * row[NZ_DRIFT + j]
        w = w0 if j == 0 else (w1 if j == 1 else w2)
        v = stage_scale(w, P[P_GYRO_SF_X + j])
        v = stage_error(v, S[S_GBIAS + j], P[P_GYRO_NOISE], row[NZ_GYRO + j])
        v = stage_quantize(v, P[P_GYRO_QUANT])
        if j == 0:
            out0 = v
        elif j == 1:
            out1 = v
        else:
            out2 = v
    return out0, out1, out2


@inline_kernel
def sense(
    x: tuple, s0: float, s1: float, s2: float, eclipse: bool, dt: float, P: np.ndarray, row: np.ndarray, S: np.ndarray
) -> Measurement:
    """All sensors at one sample: the only path from truth to the flight software (fields MEAS_* of the layout)."""
    sb0, sb1, sb2 = sun_in_body(x, s0, s1, s2)
    mx, my, fv = fine_sun_sensor(sb0, sb1, sb2, eclipse, P, row[NZ_FINE_X], row[NZ_FINE_Y])
    c0, c1, c2, cv = coarse_sun_sensor(
        sb0, sb1, sb2, eclipse, P, row[NZ_COARSE], row[NZ_COARSE + 1], row[NZ_COARSE + 2]
    )
    g0, g1, g2 = rate_gyros(x[4], x[5], x[6], dt, P, S, row)
    return mx, my, fv, c0, c1, c2, cv, g0, g1, g2


@loop_kernel
def star_tracker_uplink(x: tuple, sigma: float, n0: float, n1: float, n2: float) -> tuple[float, float, float, float]:
    """Star-tracker attitude uplinked by the ground: the true q_BI times a small random rotation of
    sigma rad per axis."""
    e0, e1, e2 = 0.5 * sigma * n0, 0.5 * sigma * n1, 0.5 * sigma * n2
    d0 = math.sqrt(max(0.0, 1.0 - e0 * e0 - e1 * e1 - e2 * e2))
    q0, q1, q2, q3 = x[0], x[1], x[2], x[3]
    return (
        q0 * d0 - q1 * e0 - q2 * e1 - q3 * e2,
        q0 * e0 + q1 * d0 + q2 * e2 - q3 * e1,
        q0 * e1 - q1 * e2 + q2 * d0 + q3 * e0,
        q0 * e2 + q1 * e1 - q2 * e0 + q3 * d0,
    )
