"""Array forms of the rigid-body model (engine.core.dynamics) for oracles, set-up checks and notebooks."""

from __future__ import annotations

import numpy as np

from engine.core.dynamics import inertia9, state_derivative
from engine.core.frames import dcm_from_quat


def state_derivative_array(
    x: np.ndarray, nadir_I: np.ndarray, K: float, I_B: np.ndarray, torque_B: np.ndarray
) -> np.ndarray:
    """Array form of :func:`state_derivative` for oracles (scipy integrators) and notebooks."""
    return np.array(
        state_derivative(
            x[0], x[1], x[2], x[3], x[4], x[5], x[6],
            nadir_I[0], nadir_I[1], nadir_I[2],
            K, inertia9(I_B), inertia9(np.linalg.inv(I_B)), torque_B[0], torque_B[1], torque_B[2],
        )[:7]
    )  # fmt: skip


def angular_momentum_I(x: np.ndarray, I_B: np.ndarray) -> np.ndarray:
    """Inertial angular momentum H = C_IB I w [N·m·s] (frame I components)."""
    return dcm_from_quat(x[:4]).T @ (I_B @ x[4:7])


def rotational_energy(x: np.ndarray, I_B: np.ndarray) -> float:
    """Rotational kinetic energy 1/2 wᵀ I w [J]."""
    w = x[4:7]
    return 0.5 * float(w @ I_B @ w)
