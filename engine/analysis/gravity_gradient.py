"""Gravity-gradient torque: the full form (Eqs. A1, A8; the scalar kernel is engine.core.environment.gg_torque)
and the paper's closed forms (A10, A13-A16)."""

from __future__ import annotations

import math

import numpy as np

from engine.core.dynamics import inertia9
from engine.core.environment import gg_torque
from engine.core.jit import kernel


@kernel
def gg_torque_B(K: float, I_B: np.ndarray, nadir_B: np.ndarray) -> np.ndarray:
    """Gravity-gradient torque [N·m] in body axes for a full inertia tensor ``I_B`` [kg·m²] (Eq. A1,
    :func:`gg_torque`): T = (3 g0 / S_M³) S_M x (I . S_M) = K s x (I s)."""
    I9 = inertia9(I_B)
    t0, t1, t2 = gg_torque(K, I9, nadir_B[0], nadir_B[1], nadir_B[2])
    out = np.empty(3)
    out[0] = t0
    out[1] = t1
    out[2] = t2
    return out


def gg_torque_principal_A8(K: float, Ixx: float, Iyy: float, Izz: float, A: float, B: float, C: float) -> np.ndarray:
    """Eq. A8 for principal axes [N·m]: (A, B, C) are the body components of the nadir unit vector (Eq. A6)."""
    return K * np.array([(Izz - Iyy) * B * C, (Ixx - Izz) * A * C, (Iyy - Ixx) * A * B])


def gg_torque_zero_errors_A10(K: float, Ixx: float, Iyy: float, Izz: float, y3: np.ndarray, psi: float) -> np.ndarray:
    """Eq. A10: body-axis torque [N·m] when pitch and roll errors are zero and the spin angle is psi [rad].

    The printed T_gz has a misplaced bracket; this is the form derived from Eq. A8
    (docs/paper-notes.md, "Eq. A10").
    """
    y31, y32, y33 = y3
    c, s = math.cos(psi), math.sin(psi)
    return K * np.array(
        [
            (Izz - Iyy) * y33 * (y32 * c - y31 * s),
            (Ixx - Izz) * y33 * (y31 * c + y32 * s),
            (Iyy - Ixx) * (y31 * y32 * math.cos(2 * psi) + 0.5 * (y32**2 - y31**2) * math.sin(2 * psi)),
        ]
    )


def gg_torque_quasi_inertial_A13(
    K: float, Ixx: float, Iyy: float, Izz: float, y3: np.ndarray, psi: float
) -> np.ndarray:
    """Eq. A13: the same torque in the quasi-inertial frame i [N·m] (zero pitch and roll errors)."""
    y31, y32, y33 = y3
    c2, s2 = math.cos(2 * psi), math.sin(2 * psi)
    Tix = K * y33 * (y32 * Izz - 0.5 * y32 * (Ixx + Iyy) + 0.5 * y32 * (Ixx - Iyy) * c2 + 0.5 * y31 * (Iyy - Ixx) * s2)
    Tiy = K * y33 * (0.5 * y31 * (Ixx + Iyy) - y31 * Izz + 0.5 * y32 * (Ixx - Iyy) * s2 + 0.5 * y31 * (Ixx - Iyy) * c2)
    Tiz = gg_torque_zero_errors_A10(K, Ixx, Iyy, Izz, y3, psi)[2]
    return np.array([Tix, Tiy, Tiz])


def spin_axis_inertia_excess(Ixx: float, Iyy: float, Izz: float) -> float:
    """I = Izz - (Ixx + Iyy)/2 [kg·m²] (Eq. A16)."""
    return Izz - 0.5 * (Ixx + Iyy)


def gg_torque_spin_averaged_A15(K: float, I_excess: float, y3: np.ndarray) -> np.ndarray:
    """Spin-averaged torque in frame i [N·m] (Eqs. A14-A15).

    The printed A15 gives T_ay = +K I y33 y31; averaging A13 over psi gives -K I y33 y31, the sign that
    A17 then uses (docs/paper-notes.md, "Eq. A15").
    """
    y31, y32, y33 = y3
    return np.array([K * I_excess * y33 * y32, -K * I_excess * y33 * y31, 0.0])
