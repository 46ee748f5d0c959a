"""The environment of the truth model: orbit position, Sun direction, Earth shadow, gravity gradient.

Frames as in engine/analysis/orbit.py (the paper's Appendix, Fig. 1). The orbit enters only through
the nadir direction, evaluated analytically; its cos/sin advance by angle addition between exact
evaluations from the integer tick.
"""

from __future__ import annotations

import math

import numpy as np

from engine.core.frames import Inertia9, frame_i_rows
from engine.core.jit import inline_kernel, kernel
from engine.core.layout import (
    ORB_ALPHA0,
    ORB_BETA0,
    ORB_BETA_RATE,
    ORB_COS_XI,
    ORB_N,
    ORB_R_BODY,
    ORB_RADIUS,
    ORB_SIN_XI,
)


@inline_kernel
def gg_torque(K: float, I_B: Inertia9, s0: float, s1: float, s2: float) -> tuple[float, float, float]:
    """Eq. A1: K s x (I s) [N·m], the one scalar form: the loop (dynamics.state_derivative), the truth
    rows (truth.truth_rows) and engine.analysis.gravity_gradient.gg_torque_B inline it.

    ``I_B`` is the row-major 9-tuple of the inertia tensor [kg·m²] and ``s`` the unit vector from the
    Earth's centre in body axes (either sign: the torque is quadratic in s); K = 3 mu / r³ [rad/s²].
    """
    I00, I01, I02, I10, I11, I12, I20, I21, I22 = I_B
    Is0 = I00 * s0 + I01 * s1 + I02 * s2
    Is1 = I10 * s0 + I11 * s1 + I12 * s2
    Is2 = I20 * s0 + I21 * s1 + I22 * s2
    return K * (s1 * Is2 - s2 * Is1), K * (s2 * Is0 - s0 * Is2), K * (s0 * Is1 - s1 * Is0)


@inline_kernel
def nadir_from_trig(ca: float, sa: float, cb: float, sb: float, orb: np.ndarray) -> tuple[float, float, float]:
    """Unit position vector in frame I from cos/sin of alpha and beta (engine.analysis.orbit.rhat_I)."""
    cx, sx = orb[ORB_COS_XI], orb[ORB_SIN_XI]
    return ca * sb + sa * cx * cb, sa * sx, ca * cb - sa * cx * sb


@inline_kernel
def nadir_I(t: float, orb: np.ndarray) -> tuple[float, float, float]:
    """Unit vector from the Earth's centre to the spacecraft in frame I at time t [s]."""
    a = orb[ORB_ALPHA0] + orb[ORB_N] * t
    b = orb[ORB_BETA0] + orb[ORB_BETA_RATE] * t
    return nadir_from_trig(math.cos(a), math.sin(a), math.cos(b), math.sin(b), orb)


@inline_kernel
def orbit_trig(t: float, orb: np.ndarray) -> tuple[float, float, float, float]:
    """``(cos a, sin a, cos b, sin b)`` of the orbit angles alpha, beta at time t [s], exactly."""
    a = orb[ORB_ALPHA0] + orb[ORB_N] * t
    b = orb[ORB_BETA0] + orb[ORB_BETA_RATE] * t
    return math.cos(a), math.sin(a), math.cos(b), math.sin(b)


@inline_kernel
def half_step_rotation(h: float, orb: np.ndarray) -> tuple[float, float, float, float]:
    """cos/sin of the alpha and beta increments over h/2 [s] (constant for a fixed step)."""
    da = orb[ORB_N] * 0.5 * h
    db = orb[ORB_BETA_RATE] * 0.5 * h
    return math.cos(da), math.sin(da), math.cos(db), math.sin(db)


@inline_kernel
def rotate(c: float, s: float, cd: float, sd: float) -> tuple[float, float]:
    """Angle addition: cos/sin of (x + d) from cos/sin of x and d."""
    return c * cd - s * sd, s * cd + c * sd


@inline_kernel
def sun_I(ct: float, st: float, cos_g: float, sin_g: float) -> tuple[float, float, float]:
    """The Sun direction z_i in frame I from cos/sin of its ecliptic angle theta_s and the obliquity."""
    _, _, _, _, _, _, z0, z1, z2 = frame_i_rows(ct, st, cos_g, sin_g)
    return z0, z1, z2


@inline_kernel
def shadow_distance(d: float, radius_m: float, r_body_m: float) -> float:
    """Signed distance [m] to the cylindrical Earth shadow (< 0 in shadow), d = r_hat . sun_hat.

    The one shadow test: the loop (:func:`shadow`), the truth rows and, through
    :func:`shadow_distances`, engine.analysis.orbit's shadow crossings and the eclipse check.
    """
    if d >= 0.0:
        return radius_m - r_body_m + radius_m * d
    return radius_m * math.sqrt(max(0.0, 1.0 - d * d)) - r_body_m


@inline_kernel
def shadow(r0: float, r1: float, r2: float, s0: float, s1: float, s2: float, orb: np.ndarray) -> float:
    """:func:`shadow_distance` [m] of the position r_hat and the Sun s_hat (frame I)."""
    return shadow_distance(r0 * s0 + r1 * s1 + r2 * s2, orb[ORB_RADIUS], orb[ORB_R_BODY])


@kernel
def shadow_distances(d: np.ndarray, radius_m: float, r_body_m: float) -> np.ndarray:
    """:func:`shadow_distance` [m] of every element of a 1-D ``d``."""
    out = np.empty(d.shape[0])
    for i in range(d.shape[0]):
        out[i] = shadow_distance(d[i], radius_m, r_body_m)
    return out
