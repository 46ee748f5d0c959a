"""Classical fixed-step RK4 over the attitude state, torques held over the step (zero-order hold).

The orbit enters only through the nadir direction, evaluated analytically at the RK4 stage times.
"""

from __future__ import annotations

import math

import numpy as np

from engine.dynamics import Inertia9, state_derivative
from engine.jit import inline_kernel, loop_kernel

# Layout of the orbit parameter vector handed to the compiled loop (SI, rad).
ORB_RADIUS = 0  # [m]
ORB_N = 1  # [rad/s] mean motion
ORB_ALPHA0 = 2  # [rad] position from the node at t = 0
ORB_BETA0 = 3  # [rad] node angle at t = 0
ORB_BETA_RATE = 4  # [rad/s] nodal regression
ORB_THETA0 = 5  # [rad] Sun ecliptic angle at t = 0
ORB_THETA_RATE = 6  # [rad/s] Sun apparent motion
ORB_XI = 7  # [rad] inclination
ORB_GAMMA = 8  # [rad] obliquity
ORB_K = 9  # [rad/s²] 3 mu / r³
ORB_R_BODY = 10  # [m] Earth radius (shadow)
ORB_COS_XI = 11  # [-] cos(inclination), cached
ORB_SIN_XI = 12  # [-] sin(inclination), cached
ORB_SIZE = 13

# Orbit cos/sin advance by angle addition between exact evaluations from the integer tick; the
# rounding drift over 64 steps is ~1e-15 (tests/engine/test_integrators.py).
REANCHOR_STEPS = 64

STATUS_OK = 0
STATUS_NONFINITE = 1
STATUS_DIVERGED = 2


@inline_kernel
def nadir_I(t: float, orb: np.ndarray) -> tuple[float, float, float]:
    """Unit vector from the Earth's centre to the spacecraft in frame I at time t [s]."""
    a = orb[ORB_ALPHA0] + orb[ORB_N] * t
    b = orb[ORB_BETA0] + orb[ORB_BETA_RATE] * t
    return nadir_from_trig(math.cos(a), math.sin(a), math.cos(b), math.sin(b), orb)


@inline_kernel
def nadir_from_trig(ca: float, sa: float, cb: float, sb: float, orb: np.ndarray) -> tuple[float, float, float]:
    """Unit position vector in frame I from cos/sin of alpha and beta."""
    cx, sx = orb[ORB_COS_XI], orb[ORB_SIN_XI]
    return ca * sb + sa * cx * cb, sa * sx, ca * cb - sa * cx * sb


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


State7 = tuple[float, float, float, float, float, float, float]
Trig4 = tuple[float, float, float, float]
Vec3 = tuple[float, float, float]


@inline_kernel
def to_inertial(
    q0: float, q1: float, q2: float, q3: float, v0: float, v1: float, v2: float
) -> tuple[float, float, float]:
    """C_IB v: a body-axis vector written in frame I (transpose of the DCM of q_BI)."""
    return (
        (q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3) * v0 + 2.0 * (q1 * q2 - q0 * q3) * v1 + 2.0 * (q1 * q3 + q0 * q2) * v2,
        2.0 * (q1 * q2 + q0 * q3) * v0 + (q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3) * v1 + 2.0 * (q2 * q3 - q0 * q1) * v2,
        2.0 * (q1 * q3 - q0 * q2) * v0 + 2.0 * (q2 * q3 + q0 * q1) * v1 + (q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3) * v2,
    )


@inline_kernel
def rk4_step(
    x: State7,
    h: float,
    trig0: Trig4,
    rot: Trig4,
    orb: np.ndarray,
    I_B: Inertia9,
    Iinv_B: Inertia9,
    tx: float,
    ty: float,
    tz: float,
    impulses: bool,
) -> tuple[State7, Trig4, Vec3, Vec3]:
    """One RK4 step of length h [s] from state ``x``; body torque (tx, ty, tz) [N·m] held constant.

    ``trig0`` is :func:`orbit_trig` at the step start and ``rot`` is :func:`half_step_rotation` for h.
    Returns the new state (quaternion renormalised), the orbit trig at the step end (so a loop of
    equal steps pays trig calls only when it re-anchors) and, when ``impulses`` is set, the
    gravity-gradient and the other angular impulse over the step in frame I [N·m·s] by the same RK4
    quadrature (as if H were integrated as extra states); zeros otherwise.
    """
    K = orb[ORB_K]
    ca, sa, cb, sb = trig0
    cda, sda, cdb, sdb = rot
    na0, na1, na2 = nadir_from_trig(ca, sa, cb, sb, orb)
    ca, sa = rotate(ca, sa, cda, sda)
    cb, sb = rotate(cb, sb, cdb, sdb)
    nb0, nb1, nb2 = nadir_from_trig(ca, sa, cb, sb, orb)
    ca, sa = rotate(ca, sa, cda, sda)
    cb, sb = rotate(cb, sb, cdb, sdb)
    nc0, nc1, nc2 = nadir_from_trig(ca, sa, cb, sb, orb)
    q0, q1, q2, q3, w0, w1, w2 = x
    a0, a1, a2, a3, a4, a5, a6, ag0, ag1, ag2 = state_derivative(
        q0, q1, q2, q3, w0, w1, w2, na0, na1, na2, K, I_B, Iinv_B, tx, ty, tz
    )
    g = 0.5 * h
    p0, p1, p2, p3 = q0 + g * a0, q1 + g * a1, q2 + g * a2, q3 + g * a3
    b0, b1, b2, b3, b4, b5, b6, bg0, bg1, bg2 = state_derivative(
        p0, p1, p2, p3, w0 + g * a4, w1 + g * a5, w2 + g * a6, nb0, nb1, nb2, K, I_B, Iinv_B, tx, ty, tz
    )
    r0, r1, r2, r3 = q0 + g * b0, q1 + g * b1, q2 + g * b2, q3 + g * b3
    c0, c1, c2, c3, c4, c5, c6, cg0, cg1, cg2 = state_derivative(
        r0, r1, r2, r3, w0 + g * b4, w1 + g * b5, w2 + g * b6, nb0, nb1, nb2, K, I_B, Iinv_B, tx, ty, tz
    )
    u0, u1, u2, u3 = q0 + h * c0, q1 + h * c1, q2 + h * c2, q3 + h * c3
    d0, d1, d2, d3, d4, d5, d6, dg0, dg1, dg2 = state_derivative(
        u0, u1, u2, u3, w0 + h * c4, w1 + h * c5, w2 + h * c6, nc0, nc1, nc2, K, I_B, Iinv_B, tx, ty, tz
    )
    s = h / 6.0
    hg = (0.0, 0.0, 0.0)
    ht = (0.0, 0.0, 0.0)
    if impulses:
        ga = to_inertial(q0, q1, q2, q3, ag0, ag1, ag2)
        gb = to_inertial(p0, p1, p2, p3, bg0, bg1, bg2)
        gc = to_inertial(r0, r1, r2, r3, cg0, cg1, cg2)
        gd = to_inertial(u0, u1, u2, u3, dg0, dg1, dg2)
        hg = (
            s * (ga[0] + 2.0 * gb[0] + 2.0 * gc[0] + gd[0]),
            s * (ga[1] + 2.0 * gb[1] + 2.0 * gc[1] + gd[1]),
            s * (ga[2] + 2.0 * gb[2] + 2.0 * gc[2] + gd[2]),
        )
        if tx != 0.0 or ty != 0.0 or tz != 0.0:
            ta = to_inertial(q0, q1, q2, q3, tx, ty, tz)
            tb = to_inertial(p0, p1, p2, p3, tx, ty, tz)
            tc = to_inertial(r0, r1, r2, r3, tx, ty, tz)
            td = to_inertial(u0, u1, u2, u3, tx, ty, tz)
            ht = (
                s * (ta[0] + 2.0 * tb[0] + 2.0 * tc[0] + td[0]),
                s * (ta[1] + 2.0 * tb[1] + 2.0 * tc[1] + td[1]),
                s * (ta[2] + 2.0 * tb[2] + 2.0 * tc[2] + td[2]),
            )
    q0 += s * (a0 + 2.0 * b0 + 2.0 * c0 + d0)
    q1 += s * (a1 + 2.0 * b1 + 2.0 * c1 + d1)
    q2 += s * (a2 + 2.0 * b2 + 2.0 * c2 + d2)
    q3 += s * (a3 + 2.0 * b3 + 2.0 * c3 + d3)
    # Renormalise: RK4 does not preserve |q| = 1 (the 42/Basilisk post-step fix-up).
    nq = 1.0 / math.sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
    xn = (
        q0 * nq, q1 * nq, q2 * nq, q3 * nq,
        w0 + s * (a4 + 2.0 * b4 + 2.0 * c4 + d4),
        w1 + s * (a5 + 2.0 * b5 + 2.0 * c5 + d5),
        w2 + s * (a6 + 2.0 * b6 + 2.0 * c6 + d6),
    )  # fmt: skip
    return xn, (ca, sa, cb, sb), hg, ht


@inline_kernel
def check_state(x: State7, max_rate_rad_s: float) -> int:
    """STATUS_OK, STATUS_NONFINITE (NaN/Inf anywhere) or STATUS_DIVERGED (|w| above the limit)."""
    for v in x:
        if not math.isfinite(v):
            return STATUS_NONFINITE
    if x[4] * x[4] + x[5] * x[5] + x[6] * x[6] > max_rate_rad_s * max_rate_rad_s:
        return STATUS_DIVERGED
    return STATUS_OK


@loop_kernel
def propagate(
    x0: np.ndarray,
    orb: np.ndarray,
    I_B: Inertia9,
    Iinv_B: Inertia9,
    dt_s: float,
    n_steps: int,
    sample_every: int,
    max_rate_rad_s: float,
    out: np.ndarray,
) -> tuple[int, int]:
    """Uncontrolled propagation over ``n_steps`` ticks of ``dt_s``; records x every ``sample_every`` ticks.

    ``out`` is ``[n_steps // sample_every + 1, 7]``. Time is the integer tick k times dt (never t += dt).
    Returns ``(status, tick)``: the tick reached (n_steps on success).
    """
    x = (x0[0], x0[1], x0[2], x0[3], x0[4], x0[5], x0[6])
    for j in range(7):
        out[0, j] = x0[j]
    rot = half_step_rotation(dt_s, orb)
    trig = orbit_trig(0.0, orb)
    for k in range(n_steps):
        if k % REANCHOR_STEPS == 0:
            trig = orbit_trig(k * dt_s, orb)
        x, trig, _, _ = rk4_step(x, dt_s, trig, rot, orb, I_B, Iinv_B, 0.0, 0.0, 0.0, False)
        status = check_state(x, max_rate_rad_s)
        if status != STATUS_OK:
            return status, k + 1
        if (k + 1) % sample_every == 0:
            row = (k + 1) // sample_every
            for j in range(7):
                out[row, j] = x[j]
    return STATUS_OK, n_steps
