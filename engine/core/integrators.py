"""Classical fixed-step RK4 over the attitude state, torques held over the step (zero-order hold).

The orbit enters only through the nadir direction (engine/core/environment.py) at the RK4 stage times.
"""

from __future__ import annotations

import math

import numpy as np

from engine.core.dynamics import (
    Inertia9,
    Principal3,
    rotate_to_inertial,
    state_derivative,
    state_derivative_principal,
)
from engine.core.environment import half_step_rotation, nadir_from_trig, orbit_trig, rotate
from engine.core.jit import inline_kernel, loop_kernel
from engine.core.layout import ORB_K, STATUS_DIVERGED, STATUS_NONFINITE, STATUS_OK

# Orbit cos/sin advance by angle addition between exact evaluations from the integer tick; the
# rounding drift over 64 steps is ~1e-15 (tests/engine/core/test_integrators.py).
REANCHOR_STEPS = 64

# |q|² - 1 beyond which a step renormalises the attitude quaternion: its DCM is then orthonormal to
# 1e-12. RK4 shrinks |q|² by about (|w| h / 2)^6 / 72 a step, 1e-17 at 0.1 rpm and 0.5 s, so a slow
# spin goes thousands of steps between renormalisations; a sqrt and a division at every step sat on
# the state's step-to-step dependency chain.
QUAT_NORM_TOL = 2.0**-40

State7 = tuple[float, float, float, float, float, float, float]
Trig4 = tuple[float, float, float, float]
Vec3 = tuple[float, float, float]
Quat4 = tuple[float, float, float, float]


@inline_kernel
def stage_nadirs(
    trig0: Trig4, rot: Trig4, orb: np.ndarray
) -> tuple[float, float, float, float, float, float, float, float, float, Trig4]:
    """The nadir in frame I at an RK4 step's start, middle and end, and the orbit trig at its end."""
    ca, sa, cb, sb = trig0
    cda, sda, cdb, sdb = rot
    na0, na1, na2 = nadir_from_trig(ca, sa, cb, sb, orb)
    ca, sa = rotate(ca, sa, cda, sda)
    cb, sb = rotate(cb, sb, cdb, sdb)
    nb0, nb1, nb2 = nadir_from_trig(ca, sa, cb, sb, orb)
    ca, sa = rotate(ca, sa, cda, sda)
    cb, sb = rotate(cb, sb, cdb, sdb)
    nc0, nc1, nc2 = nadir_from_trig(ca, sa, cb, sb, orb)
    return na0, na1, na2, nb0, nb1, nb2, nc0, nc1, nc2, (ca, sa, cb, sb)


@inline_kernel
def impulse_quadrature(
    qa: Quat4, va: Vec3, qb: Quat4, vb: Vec3, qc: Quat4, vc: Vec3, qd: Quat4, vd: Vec3, s: float
) -> Vec3:
    """RK4's quadrature of a body torque written in frame I [N·m·s]: stage attitudes q, stage
    torques v [N·m] in body axes, s = h / 6 [s]."""
    a = rotate_to_inertial(qa[0], qa[1], qa[2], qa[3], va[0], va[1], va[2])
    b = rotate_to_inertial(qb[0], qb[1], qb[2], qb[3], vb[0], vb[1], vb[2])
    c = rotate_to_inertial(qc[0], qc[1], qc[2], qc[3], vc[0], vc[1], vc[2])
    d = rotate_to_inertial(qd[0], qd[1], qd[2], qd[3], vd[0], vd[1], vd[2])
    return (
        s * (a[0] + 2.0 * b[0] + 2.0 * c[0] + d[0]),
        s * (a[1] + 2.0 * b[1] + 2.0 * c[1] + d[1]),
        s * (a[2] + 2.0 * b[2] + 2.0 * c[2] + d[2]),
    )


@inline_kernel
def rk4_combine(x: State7, a: State7, b: State7, c: State7, d: State7, s: float) -> State7:
    """x + s (a + 2 b + 2 c + d), s = h / 6, the quaternion renormalised once |q|² strays more than
    QUAT_NORM_TOL from 1 (RK4 does not preserve |q| = 1)."""
    q0 = x[0] + s * (a[0] + 2.0 * b[0] + 2.0 * c[0] + d[0])
    q1 = x[1] + s * (a[1] + 2.0 * b[1] + 2.0 * c[1] + d[1])
    q2 = x[2] + s * (a[2] + 2.0 * b[2] + 2.0 * c[2] + d[2])
    q3 = x[3] + s * (a[3] + 2.0 * b[3] + 2.0 * c[3] + d[3])
    n2 = q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3
    if abs(n2 - 1.0) > QUAT_NORM_TOL:
        nq = 1.0 / math.sqrt(n2)
        q0, q1, q2, q3 = q0 * nq, q1 * nq, q2 * nq, q3 * nq
    return (
        q0, q1, q2, q3,
        x[4] + s * (a[4] + 2.0 * b[4] + 2.0 * c[4] + d[4]),
        x[5] + s * (a[5] + 2.0 * b[5] + 2.0 * c[5] + d[5]),
        x[6] + s * (a[6] + 2.0 * b[6] + 2.0 * c[6] + d[6]),
    )  # fmt: skip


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
    Returns the new state (quaternion kept unit, :func:`rk4_combine`), the orbit trig at the step end
    (so a loop of equal steps pays trig calls only when it re-anchors) and, when ``impulses`` is set,
    the gravity-gradient and the other angular impulse over the step in frame I [N·m·s] by the same
    RK4 quadrature (as if H were integrated as extra states); zeros otherwise.
    """
    K = orb[ORB_K]
    na0, na1, na2, nb0, nb1, nb2, nc0, nc1, nc2, trig1 = stage_nadirs(trig0, rot, orb)
    q0, q1, q2, q3, w0, w1, w2 = x
    a0, a1, a2, a3, a4, a5, a6, ag0, ag1, ag2 = state_derivative(
        q0, q1, q2, q3, w0, w1, w2, na0, na1, na2, K, I_B, Iinv_B, tx, ty, tz
    )
    g = 0.5 * h
    qb = (q0 + g * a0, q1 + g * a1, q2 + g * a2, q3 + g * a3)
    b0, b1, b2, b3, b4, b5, b6, bg0, bg1, bg2 = state_derivative(
        qb[0], qb[1], qb[2], qb[3], w0 + g * a4, w1 + g * a5, w2 + g * a6, nb0, nb1, nb2, K, I_B, Iinv_B, tx, ty, tz
    )
    qc = (q0 + g * b0, q1 + g * b1, q2 + g * b2, q3 + g * b3)
    c0, c1, c2, c3, c4, c5, c6, cg0, cg1, cg2 = state_derivative(
        qc[0], qc[1], qc[2], qc[3], w0 + g * b4, w1 + g * b5, w2 + g * b6, nb0, nb1, nb2, K, I_B, Iinv_B, tx, ty, tz
    )
    qd = (q0 + h * c0, q1 + h * c1, q2 + h * c2, q3 + h * c3)
    d0, d1, d2, d3, d4, d5, d6, dg0, dg1, dg2 = state_derivative(
        qd[0], qd[1], qd[2], qd[3], w0 + h * c4, w1 + h * c5, w2 + h * c6, nc0, nc1, nc2, K, I_B, Iinv_B, tx, ty, tz
    )
    s = h / 6.0
    qa = (q0, q1, q2, q3)
    hg = (0.0, 0.0, 0.0)
    ht = (0.0, 0.0, 0.0)
    if impulses:
        hg = impulse_quadrature(qa, (ag0, ag1, ag2), qb, (bg0, bg1, bg2), qc, (cg0, cg1, cg2), qd, (dg0, dg1, dg2), s)
        if tx != 0.0 or ty != 0.0 or tz != 0.0:
            t = (tx, ty, tz)
            ht = impulse_quadrature(qa, t, qb, t, qc, t, qd, t, s)
    xn = rk4_combine(
        x, (a0, a1, a2, a3, a4, a5, a6), (b0, b1, b2, b3, b4, b5, b6), (c0, c1, c2, c3, c4, c5, c6),
        (d0, d1, d2, d3, d4, d5, d6), s,
    )  # fmt: skip
    return xn, trig1, hg, ht


@inline_kernel
def momentum_I(x: State7, I_diag: Principal3) -> Vec3:
    """Inertial angular momentum C_IB (I w) [N·m·s] for principal axes (Eq. 5's H)."""
    return rotate_to_inertial(x[0], x[1], x[2], x[3], I_diag[0] * x[4], I_diag[1] * x[5], I_diag[2] * x[6])


@inline_kernel
def rk4_step_principal(
    x: State7,
    h: float,
    trig0: Trig4,
    rot: Trig4,
    orb: np.ndarray,
    I_diag: Principal3,
    coef: Principal3,
    H0: Vec3,
    tx: float,
    ty: float,
    tz: float,
) -> tuple[State7, Trig4, Vec3, Vec3, Vec3]:
    """:func:`rk4_step` for principal body axes (Eq. 6 with Eq. A8), impulses always reported.

    ``coef`` is engine.core.dynamics.principal_coefficients and ``H0`` the :func:`momentum_I` of ``x``.
    The gravity-gradient impulse is not a quadrature: it is what Eq. 5 leaves of the momentum change,
    H(x_end) - H0 minus the other torque's impulse (the RK4 quadrature, as in :func:`rk4_step`).
    Returns the new state, the step-end orbit trig, the two impulses [N·m·s] and H(x_end).
    """
    K = orb[ORB_K]
    e0, e1, e2 = tx / I_diag[0], ty / I_diag[1], tz / I_diag[2]
    na0, na1, na2, nb0, nb1, nb2, nc0, nc1, nc2, trig1 = stage_nadirs(trig0, rot, orb)
    q0, q1, q2, q3, w0, w1, w2 = x
    a = state_derivative_principal(q0, q1, q2, q3, w0, w1, w2, na0, na1, na2, K, coef, e0, e1, e2)
    g = 0.5 * h
    qb = (q0 + g * a[0], q1 + g * a[1], q2 + g * a[2], q3 + g * a[3])
    b = state_derivative_principal(
        qb[0], qb[1], qb[2], qb[3], w0 + g * a[4], w1 + g * a[5], w2 + g * a[6], nb0, nb1, nb2, K, coef, e0, e1, e2
    )
    qc = (q0 + g * b[0], q1 + g * b[1], q2 + g * b[2], q3 + g * b[3])
    c = state_derivative_principal(
        qc[0], qc[1], qc[2], qc[3], w0 + g * b[4], w1 + g * b[5], w2 + g * b[6], nb0, nb1, nb2, K, coef, e0, e1, e2
    )
    qd = (q0 + h * c[0], q1 + h * c[1], q2 + h * c[2], q3 + h * c[3])
    d = state_derivative_principal(
        qd[0], qd[1], qd[2], qd[3], w0 + h * c[4], w1 + h * c[5], w2 + h * c[6], nc0, nc1, nc2, K, coef, e0, e1, e2
    )
    s = h / 6.0
    ht = (0.0, 0.0, 0.0)
    if tx != 0.0 or ty != 0.0 or tz != 0.0:
        t = (tx, ty, tz)
        ht = impulse_quadrature((q0, q1, q2, q3), t, qb, t, qc, t, qd, t, s)
    xn = rk4_combine(x, a, b, c, d, s)
    H1 = momentum_I(xn, I_diag)
    hg = (H1[0] - H0[0] - ht[0], H1[1] - H0[1] - ht[1], H1[2] - H0[2] - ht[2])
    return xn, trig1, hg, ht, H1


@inline_kernel
def free_step(
    x: State7,
    h: float,
    trig0: Trig4,
    rot: Trig4,
    orb: np.ndarray,
    principal: bool,
    I_diag: Principal3,
    coef: Principal3,
    I_B: Inertia9,
    Iinv_B: Inertia9,
    H0: Vec3,
) -> tuple[State7, Trig4, Vec3, Vec3]:
    """One torque-free RK4 step (gravity gradient only) by :func:`rk4_step_principal` or :func:`rk4_step`.

    Returns the new state, the step-end orbit trig, the gravity-gradient impulse [N·m·s] and the
    principal-axes momentum H(x_end) (``H0`` unchanged for a full tensor, which does not use it).
    """
    if principal:
        xn, trig1, hg, _, H1 = rk4_step_principal(x, h, trig0, rot, orb, I_diag, coef, H0, 0.0, 0.0, 0.0)
        return xn, trig1, hg, H1
    xn, trig1, hg, _ = rk4_step(x, h, trig0, rot, orb, I_B, Iinv_B, 0.0, 0.0, 0.0, True)
    return xn, trig1, hg, H0


@inline_kernel
def free_rate(
    x: State7, trig: Trig4, orb: np.ndarray, principal: bool, coef: Principal3, I_B: Inertia9, Iinv_B: Inertia9
) -> State7:
    """The state's time derivative with the gravity gradient as the only torque (Eq. 5, Eq. 6 with A8)."""
    n0, n1, n2 = nadir_from_trig(trig[0], trig[1], trig[2], trig[3], orb)
    q0, q1, q2, q3, w0, w1, w2 = x
    if principal:
        return state_derivative_principal(q0, q1, q2, q3, w0, w1, w2, n0, n1, n2, orb[ORB_K], coef, 0.0, 0.0, 0.0)
    d = state_derivative(q0, q1, q2, q3, w0, w1, w2, n0, n1, n2, orb[ORB_K], I_B, Iinv_B, 0.0, 0.0, 0.0)
    return d[0], d[1], d[2], d[3], d[4], d[5], d[6]


@inline_kernel
def hermite_state(x0: State7, f0: State7, x1: State7, f1: State7, s: float, h: float) -> State7:
    """The state at fraction ``s`` of a step of ``h`` [s] from its two ends and their derivatives.

    The cubic Hermite interpolant: RK4's continuous extension of order 3, its error inside the step
    O(h^4) against the step's own O(h^5): 3e-13 of the state for a 0.5-s step at 0.67 deg/s
    (tests/engine/core/test_integrators.py). Not renormalised: |q| stays within that of 1.
    """
    s2 = s * s
    s3 = s2 * s
    a = 2.0 * s3 - 3.0 * s2 + 1.0
    b = (s3 - 2.0 * s2 + s) * h
    c = 1.0 - a
    d = (s3 - s2) * h
    return (
        a * x0[0] + b * f0[0] + c * x1[0] + d * f1[0],
        a * x0[1] + b * f0[1] + c * x1[1] + d * f1[1],
        a * x0[2] + b * f0[2] + c * x1[2] + d * f1[2],
        a * x0[3] + b * f0[3] + c * x1[3] + d * f1[3],
        a * x0[4] + b * f0[4] + c * x1[4] + d * f1[4],
        a * x0[5] + b * f0[5] + c * x1[5] + d * f1[5],
        a * x0[6] + b * f0[6] + c * x1[6] + d * f1[6],
    )


@inline_kernel
def check_state(x: State7, max_rate_rad_s: float) -> int:
    """STATUS_OK, STATUS_NONFINITE (NaN/Inf anywhere) or STATUS_DIVERGED (|w| above the limit)."""
    # One test on the sum at every step; the elements only when it fails (a sum can overflow).
    if not math.isfinite(x[0] + x[1] + x[2] + x[3] + x[4] + x[5] + x[6]):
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
