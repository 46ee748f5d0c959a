"""Attitude kinematics: quaternions, direction-cosine matrices and the paper's Euler set.

Conventions
-----------
* ``q_BN = [q0, q1, q2, q3]`` is scalar-first (Euler parameters, Schaub & Junkins) and maps
  frame-N components to frame-B components through ``dcm_BN = dcm_from_quat(q_BN)``:
  ``v_B = dcm_BN @ v_N``.
* The paper's attitude (Eq. 1) is the same kind of matrix: rows are the body unit vectors written in
  the quasi-inertial frame i, ``dcm_Bi = [b_jk]``.
* Euler set of the paper: pitch theta about y_i, then roll phi about the intermediate x_i', then yaw
  psi about z_b, i.e. ``dcm_Bi = R3(psi) R1(phi) R2(theta)`` (Eq. 2, verified term by term in
  docs/paper-notes.md).
"""

from __future__ import annotations

import math

import numpy as np

from engine.core.jit import inline_kernel, kernel

Matrix9 = tuple[float, float, float, float, float, float, float, float, float]  # any 3x3 matrix, row-major
Inertia9 = Matrix9  # an inertia tensor [kg·m²] (the compiled loop takes scalars, not arrays)


@inline_kernel
def dcm_BI(q0: float, q1: float, q2: float, q3: float) -> Matrix9:
    """Row-major dcm_BI of the unit quaternion q_BI (rows: the body axes in frame I) [-]."""
    return (
        q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3,
        2.0 * (q1 * q2 + q0 * q3),
        2.0 * (q1 * q3 - q0 * q2),
        2.0 * (q1 * q2 - q0 * q3),
        q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3,
        2.0 * (q2 * q3 + q0 * q1),
        2.0 * (q1 * q3 + q0 * q2),
        2.0 * (q2 * q3 - q0 * q1),
        q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3,
    )


@inline_kernel
def frame_i_rows(ct: float, st: float, cg: float, sg: float) -> Matrix9:
    """Rows x_i, y_i, z_i of frame i written in frame I [-] (Fig. 1), from cos/sin of the Sun's
    ecliptic angle theta_s and of the obliquity gamma; z_i is the Sun direction."""
    return -sg, -cg, 0.0, ct * cg, -ct * sg, -st, st * cg, -st * sg, ct


@kernel
def dcm_from_quat(q: np.ndarray) -> np.ndarray:
    """DCM ``[3,3]`` from a unit scalar-first quaternion ``[4]`` (maps N to B components)."""
    m = dcm_BI(q[0], q[1], q[2], q[3])
    C = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            C[i, j] = m[3 * i + j]
    return C


@kernel
def quat_from_dcm(C: np.ndarray) -> np.ndarray:
    """Scalar-first unit quaternion ``[4]`` from a DCM (Shepperd's method, q0 >= 0)."""
    tr = C[0, 0] + C[1, 1] + C[2, 2]
    b = np.empty(4)
    b[0] = 0.25 * (1.0 + tr)
    b[1] = 0.25 * (1.0 + 2.0 * C[0, 0] - tr)
    b[2] = 0.25 * (1.0 + 2.0 * C[1, 1] - tr)
    b[3] = 0.25 * (1.0 + 2.0 * C[2, 2] - tr)
    i = 0
    for k in range(1, 4):
        if b[k] > b[i]:
            i = k
    q = np.empty(4)
    if i == 0:
        q[0] = math.sqrt(b[0])
        q[1] = (C[1, 2] - C[2, 1]) / (4.0 * q[0])
        q[2] = (C[2, 0] - C[0, 2]) / (4.0 * q[0])
        q[3] = (C[0, 1] - C[1, 0]) / (4.0 * q[0])
    elif i == 1:
        q[1] = math.sqrt(b[1])
        q[0] = (C[1, 2] - C[2, 1]) / (4.0 * q[1])
        q[2] = (C[0, 1] + C[1, 0]) / (4.0 * q[1])
        q[3] = (C[2, 0] + C[0, 2]) / (4.0 * q[1])
    elif i == 2:
        q[2] = math.sqrt(b[2])
        q[0] = (C[2, 0] - C[0, 2]) / (4.0 * q[2])
        q[1] = (C[0, 1] + C[1, 0]) / (4.0 * q[2])
        q[3] = (C[1, 2] + C[2, 1]) / (4.0 * q[2])
    else:
        q[3] = math.sqrt(b[3])
        q[0] = (C[0, 1] - C[1, 0]) / (4.0 * q[3])
        q[1] = (C[2, 0] + C[0, 2]) / (4.0 * q[3])
        q[2] = (C[1, 2] + C[2, 1]) / (4.0 * q[3])
    if q[0] < 0.0:
        for k in range(4):
            q[k] = -q[k]
    return q
