"""Rate-plus-position control law per axis (Fig. 3; gains of Tables 1-2).

e = Kp limit(delta) + KR omega on roll and pitch; the yaw loop is a rate loop about the spin
reference, e_z = KR_z (omega_z - omega_ref). The position term drops out while no position error is
valid (eclipse in Mode 2).
"""

from __future__ import annotations

import numpy as np

from engine.core.jit import inline_kernel
from engine.core.layout import (
    F_ERR_X,
    F_ERR_Y,
    LAW_ACQ,
    LAW_KP,
    LAW_KR,
    LAW_LIMIT,
    LAW_SCAN,
    MODE_ACQ,
    MODE_FREE,
    P_SPIN_REF,
    PI_REC_MASK,
    REC_ERR_ROWS,
)
from engine.core.series import asin_small


@inline_kernel
def limited_errors(ex: float, ey: float, LAW: np.ndarray, law: int, F: np.ndarray) -> tuple[float, float]:
    """The position errors [rad] clipped at the law's error limits (Mode 2: the 1 deg roll limit), kept in F_ERR."""
    lim_x = LAW[law, 0, LAW_LIMIT]
    lim_y = LAW[law, 1, LAW_LIMIT]
    ex = max(-lim_x, min(lim_x, ex))
    ey = max(-lim_y, min(lim_y, ey))
    F[F_ERR_X] = ex
    F[F_ERR_Y] = ey
    return ex, ey


@inline_kernel
def control_signals(
    ex: float, ey: float, pos_ok: bool, w0: float, w1: float, w2: float, spin_ref: float, LAW: np.ndarray, law: int
) -> tuple[float, float, float]:
    """(e_x, e_y, e_z) [rad]: Kp delta + KR omega per axis, yaw KR (omega_z - spin_ref); rates [rad/s]."""
    kp_x = LAW[law, 0, LAW_KP] if pos_ok else 0.0
    kp_y = LAW[law, 1, LAW_KP] if pos_ok else 0.0
    e_x = kp_x * ex + LAW[law, 0, LAW_KR] * w0
    e_y = kp_y * ey + LAW[law, 1, LAW_KR] * w1
    e_z = LAW[law, 2, LAW_KR] * (w2 - spin_ref)
    return e_x, e_y, e_z


@inline_kernel
def control_law(
    mode: int, active: bool, ex: float, ey: float, pos_ok: bool, sines: bool, w0: float, w1: float, w2: float,
    F: np.ndarray, P: np.ndarray, PI: np.ndarray, LAW: np.ndarray,
) -> tuple[int, float, float, float, bool]:  # fmt: skip
    """The law's sample: (law set, e_x, e_y, e_z [rad], loops closed).

    Table 1 in Mode 1, Table 2 in the scan modes. The errors become angles here when the law or the
    err_x/err_y telemetry reads them; else F_ERR keeps an earlier sample's.
    """
    if sines and (active or PI[PI_REC_MASK] & REC_ERR_ROWS != 0):
        ex, ey = asin_small(ex), asin_small(ey)
        sines = False
    law = LAW_ACQ if mode == MODE_ACQ else LAW_SCAN
    if not sines:
        ex, ey = limited_errors(ex, ey, LAW, law, F)
    if not active or mode == MODE_FREE:
        return law, 0.0, 0.0, 0.0, False
    spin_ref = 0.0 if mode == MODE_ACQ else P[P_SPIN_REF]
    e_x, e_y, e_z = control_signals(ex, ey, pos_ok, w0, w1, w2, spin_ref, LAW, law)
    return law, e_x, e_y, e_z, True
