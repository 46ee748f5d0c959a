"""Rigid-body rotational dynamics: Euler's equations (Eq. 5-6, full inertia tensor) and quaternion kinematics.

The hot-loop form works on scalars so that the compiled loop allocates nothing per step.
State order: ``x = [q0, q1, q2, q3, wx, wy, wz]`` with ``q_BI`` scalar-first and ``omega_BI_B`` [rad/s].
"""

from __future__ import annotations

import numpy as np

from engine.core.environment import gg_torque
from engine.core.frames import Inertia9, dcm_BI
from engine.core.jit import inline_kernel


@inline_kernel
def inertia9(M: np.ndarray) -> Inertia9:
    """Row-major 9-tuple of a 3x3 float array, the form the compiled loop takes [same unit as M]."""
    return M[0, 0], M[0, 1], M[0, 2], M[1, 0], M[1, 1], M[1, 2], M[2, 0], M[2, 1], M[2, 2]


@inline_kernel
def state_derivative(
    q0: float,
    q1: float,
    q2: float,
    q3: float,
    w0: float,
    w1: float,
    w2: float,
    n0: float,
    n1: float,
    n2: float,
    K: float,
    I_B: Inertia9,
    Iinv_B: Inertia9,
    tx: float,
    ty: float,
    tz: float,
) -> tuple[float, float, float, float, float, float, float, float, float, float]:
    """Time derivative of the state, and the gravity-gradient torque [N·m] in body axes.

    ``n`` is the nadir (or zenith) unit vector in frame I; ``K = 3 mu / r³`` [rad/s²];
    ``(tx, ty, tz)`` is every other torque in body axes [N·m], held over the step. ``I_B`` and its
    inverse are row-major 9-tuples [kg·m²] (scalars keep the compiled loop in registers).
    Euler: I w_dot = T - w x (I w) (Eq. 5 with H = I w; Eq. 6 for principal axes).
    """
    I00, I01, I02, I10, I11, I12, I20, I21, I22 = I_B
    J00, J01, J02, J10, J11, J12, J20, J21, J22 = Iinv_B
    c00, c01, c02, c10, c11, c12, c20, c21, c22 = dcm_BI(q0, q1, q2, q3)
    s0 = c00 * n0 + c01 * n1 + c02 * n2
    s1 = c10 * n0 + c11 * n1 + c12 * n2
    s2 = c20 * n0 + c21 * n1 + c22 * n2
    G0, G1, G2 = gg_torque(K, I_B, s0, s1, s2)  # Eq. A1
    T0 = tx + G0
    T1 = ty + G1
    T2 = tz + G2
    # Euler's equations, Eq. 5: T - w x (I w)
    Iw0 = I00 * w0 + I01 * w1 + I02 * w2
    Iw1 = I10 * w0 + I11 * w1 + I12 * w2
    Iw2 = I20 * w0 + I21 * w1 + I22 * w2
    r0 = T0 - (w1 * Iw2 - w2 * Iw1)
    r1 = T1 - (w2 * Iw0 - w0 * Iw2)
    r2 = T2 - (w0 * Iw1 - w1 * Iw0)
    dw0 = J00 * r0 + J01 * r1 + J02 * r2
    dw1 = J10 * r0 + J11 * r1 + J12 * r2
    dw2 = J20 * r0 + J21 * r1 + J22 * r2
    # Quaternion kinematics
    dq0 = 0.5 * (-q1 * w0 - q2 * w1 - q3 * w2)
    dq1 = 0.5 * (q0 * w0 - q3 * w1 + q2 * w2)
    dq2 = 0.5 * (q3 * w0 + q0 * w1 - q1 * w2)
    dq3 = 0.5 * (-q2 * w0 + q1 * w1 + q0 * w2)
    return dq0, dq1, dq2, dq3, dw0, dw1, dw2, G0, G1, G2


@inline_kernel
def rotate_to_body(
    q0: float, q1: float, q2: float, q3: float, v0: float, v1: float, v2: float
) -> tuple[float, float, float]:
    """C_BI(q) v for a unit q_BI [same unit as v]: v - q0 t + u x t with u = (q1, q2, q3), t = 2 u x v.

    18 operations against 30 through :func:`dcm_BI`. Off the unit sphere (an RK4 stage) the two forms
    differ, but both agree on it, so RK4 on either right-hand side converges to the same motion.
    """
    t0 = 2.0 * (q2 * v2 - q3 * v1)
    t1 = 2.0 * (q3 * v0 - q1 * v2)
    t2 = 2.0 * (q1 * v1 - q2 * v0)
    return (
        v0 - q0 * t0 + (q2 * t2 - q3 * t1),
        v1 - q0 * t1 + (q3 * t0 - q1 * t2),
        v2 - q0 * t2 + (q1 * t1 - q2 * t0),
    )


@inline_kernel
def rotate_to_inertial(
    q0: float, q1: float, q2: float, q3: float, v0: float, v1: float, v2: float
) -> tuple[float, float, float]:
    """C_IB(q) v, the transpose of :func:`rotate_to_body`: v + q0 t + u x t, t = 2 u x v."""
    t0 = 2.0 * (q2 * v2 - q3 * v1)
    t1 = 2.0 * (q3 * v0 - q1 * v2)
    t2 = 2.0 * (q1 * v1 - q2 * v0)
    return (
        v0 + q0 * t0 + (q2 * t2 - q3 * t1),
        v1 + q0 * t1 + (q3 * t0 - q1 * t2),
        v2 + q0 * t2 + (q1 * t1 - q2 * t0),
    )


Principal3 = tuple[float, float, float]


@inline_kernel
def principal_coefficients(Ixx: float, Iyy: float, Izz: float) -> Principal3:
    """((Izz - Iyy) / Ixx, (Ixx - Izz) / Iyy, (Iyy - Ixx) / Izz) [-]: Eq. 6 and Eq. A8 divided through."""
    return (Izz - Iyy) / Ixx, (Ixx - Izz) / Iyy, (Iyy - Ixx) / Izz


@inline_kernel
def state_derivative_principal(
    q0: float,
    q1: float,
    q2: float,
    q3: float,
    w0: float,
    w1: float,
    w2: float,
    n0: float,
    n1: float,
    n2: float,
    K: float,
    coef: Principal3,
    e0: float,
    e1: float,
    e2: float,
) -> tuple[float, float, float, float, float, float, float]:
    """:func:`state_derivative` for principal body axes, Eq. 6 with Eq. A8 (the torque itself not returned).

    Ixx wx_dot = (Iyy - Izz) wy wz + K (Izz - Iyy) B C + Tx (cyclic), with (A, B, C) the nadir in
    body axes, so wx_dot = c_x (K B C - wy wz) + Tx / Ixx; ``coef`` is
    :func:`principal_coefficients` and ``e`` = T / I [rad/s²] for every other torque, held.
    """
    s0, s1, s2 = rotate_to_body(q0, q1, q2, q3, n0, n1, n2)
    h0, h1, h2 = 0.5 * w0, 0.5 * w1, 0.5 * w2
    return (
        -(q1 * h0 + q2 * h1 + q3 * h2),
        q0 * h0 - q3 * h1 + q2 * h2,
        q3 * h0 + q0 * h1 - q1 * h2,
        q1 * h1 + q0 * h2 - q2 * h0,
        coef[0] * (K * s1 * s2 - w1 * w2) + e0,
        coef[1] * (K * s2 * s0 - w2 * w0) + e1,
        coef[2] * (K * s0 * s1 - w0 * w1) + e2,
    )
