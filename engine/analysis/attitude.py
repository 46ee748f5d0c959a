"""The paper's attitude forms (Eqs. 1-3, 8, 10, 15, 17) and quaternion kinematics as arrays, for set-up and analysis.

The Euler set and the conventions are those of engine/core/frames.py; the compiled loop takes the
scalar forms there.
"""

from __future__ import annotations

import math

import numpy as np

from engine.core.jit import kernel


@kernel
def quat_derivative(q: np.ndarray, omega_B: np.ndarray) -> np.ndarray:
    """d(q_BN)/dt ``[4]`` for body rate ``omega_BN_B`` [rad/s] (scalar-first kinematics)."""
    w1, w2, w3 = omega_B[0], omega_B[1], omega_B[2]
    dq = np.empty(4)
    dq[0] = 0.5 * (-q[1] * w1 - q[2] * w2 - q[3] * w3)
    dq[1] = 0.5 * (q[0] * w1 - q[3] * w2 + q[2] * w3)
    dq[2] = 0.5 * (q[3] * w1 + q[0] * w2 - q[1] * w3)
    dq[3] = 0.5 * (-q[2] * w1 + q[1] * w2 + q[0] * w3)
    return dq


@kernel
def dcm_from_euler_pry(theta: float, phi: float, psi: float) -> np.ndarray:
    """The paper's attitude matrix [b_jk] (Eqs. 1-2) for pitch theta, roll phi, yaw psi [rad]."""
    ct, st = math.cos(theta), math.sin(theta)
    cf, sf = math.cos(phi), math.sin(phi)
    cp, sp = math.cos(psi), math.sin(psi)
    B = np.empty((3, 3))
    B[0, 0] = cp * ct + sp * st * sf  # Eq. 2 b11
    B[0, 1] = sp * cf  # b12
    B[0, 2] = -cp * st + sp * sf * ct  # b13
    B[1, 0] = -sp * ct + cp * st * sf  # b21
    B[1, 1] = cf * cp  # b22
    B[1, 2] = st * sp + cp * sf * ct  # b23
    B[2, 0] = st * cf  # b31
    B[2, 1] = -sf  # b32
    B[2, 2] = cf * ct  # b33
    return B


@kernel
def euler_pry_from_dcm(B: np.ndarray) -> np.ndarray:
    """``[theta, phi, psi]`` [rad] from the attitude matrix (inverse of Eq. 2; phi in [-pi/2, pi/2])."""
    out = np.empty(3)
    s = -B[2, 1]
    s = min(1.0, max(-1.0, s))
    out[1] = math.asin(s)  # b32 = -sin(phi)
    out[0] = math.atan2(B[2, 0], B[2, 2])  # b31/b33 = tan(theta)
    out[2] = math.atan2(B[0, 1], B[1, 1])  # b12/b22 = tan(psi)
    return out


def dcm_small_angle(theta: float, phi: float, psi: float) -> np.ndarray:
    """Small pitch/roll form of the attitude matrix (Eq. 3) [-]; angles in rad."""
    cp, sp = math.cos(psi), math.sin(psi)
    return np.array(
        [
            [cp, sp, -theta * cp + phi * sp],
            [-sp, cp, theta * sp + phi * cp],
            [theta, -phi, 1.0],
        ]
    )


def despun_from_body(psi: float) -> np.ndarray:
    """Matrix of Eq. 10 taking body unit vectors to the despun frame d (rows x_d, y_d, z_d) [-]."""
    cp, sp = math.cos(psi), math.sin(psi)
    return np.array([[cp, -sp, 0.0], [sp, cp, 0.0], [0.0, 0.0, 1.0]])


@kernel
def euler_rates_pry(phi: float, psi: float, omega_B: np.ndarray) -> np.ndarray:
    """``[theta_dot, phi_dot, psi_dot]`` [rad/s] from body rates and roll, yaw [rad] (Eq. 8; no theta)."""
    cp, sp = math.cos(psi), math.sin(psi)
    out = np.empty(3)
    out[1] = omega_B[0] * cp - omega_B[1] * sp  # phi_dot
    out[0] = (omega_B[0] * sp + omega_B[1] * cp) / math.cos(phi)  # theta_dot
    out[2] = omega_B[2] + out[0] * math.sin(phi)  # psi_dot
    return out


@kernel
def sun_pointing_errors(B: np.ndarray) -> np.ndarray:
    """``[delta_x, delta_y]`` [rad]: sun-pointing errors in the body frame from ``dcm_Bi`` (Eq. 15).

    mu_x = y_b . z_i = sin(delta_x), mu_y = x_b . z_i = -sin(delta_y); z_i is the Sun line.
    """
    out = np.empty(2)
    out[0] = math.asin(min(1.0, max(-1.0, B[1, 2])))
    out[1] = -math.asin(min(1.0, max(-1.0, B[0, 2])))
    return out


def sun_pointing_errors_small(theta: float, phi: float, psi: float) -> tuple[float, float]:
    """Small-angle ``(delta_x, delta_y)`` [rad] from the inertial errors (Eq. 17)."""
    cp, sp = math.cos(psi), math.sin(psi)
    return phi * cp + theta * sp, -phi * sp + theta * cp


def pointing_error_total(B: np.ndarray) -> float:
    """Angle between the body z axis and the Sun line z_i [rad]."""
    return math.atan2(math.hypot(float(B[2, 0]), float(B[2, 1])), float(B[2, 2]))
