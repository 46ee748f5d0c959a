"""Whole-array numpy forms the compiled engine is tested against (references, not used by the engine).

* :func:`truth_channels`: the truth channels, against engine.core.truth.truth_rows.
* :func:`uncontrolled_mask`, :func:`open_stretches`: against engine.core.open_loop.open_loop_statistics.
* :func:`sun_orbit_plane_sine`: the left side of Eq. A19, against engine.analysis.secular.max_condition.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from engine.constants import OBLIQUITY_PAPER_RAD
from engine.core import layout
from engine.core.environment import shadow_distances
from engine.core.frames import dcm_BI
from engine.core.layout import (
    ORB_ALPHA0,
    ORB_BETA0,
    ORB_BETA_RATE,
    ORB_COS_XI,
    ORB_GAMMA,
    ORB_K,
    ORB_N,
    ORB_R_BODY,
    ORB_RADIUS,
    ORB_SIN_XI,
    ORB_THETA0,
    ORB_THETA_RATE,
)
from engine.metrics import MIN_STRETCH_S
from engine.telemetry import dcm_iI_batch, sun_I_batch


def dcm_from_quat_batch(q: np.ndarray) -> np.ndarray:
    """``[n, 3, 3]`` DCMs from ``[n, 4]`` scalar-first quaternions (maps I to B components): the core's
    :func:`engine.core.frames.dcm_BI`, element by element on the columns."""
    dcm: Any = getattr(dcm_BI, "py_func", dcm_BI)  # the Python source: it takes arrays as well as floats
    return np.stack(dcm(q[:, 0], q[:, 1], q[:, 2], q[:, 3]), axis=-1).reshape(q.shape[0], 3, 3)


def nadir_I_batch(t: np.ndarray, orb: np.ndarray) -> np.ndarray:
    """``[n, 3]`` unit position vectors in frame I at times t [s]."""
    a = orb[ORB_ALPHA0] + orb[ORB_N] * t
    b = orb[ORB_BETA0] + orb[ORB_BETA_RATE] * t
    ca, sa, cb, sb = np.cos(a), np.sin(a), np.cos(b), np.sin(b)
    cx, sx = orb[ORB_COS_XI], orb[ORB_SIN_XI]
    return np.stack([ca * sb + sa * cx * cb, sa * sx, ca * cb - sa * cx * sb], axis=1)


def eclipse_batch(t: np.ndarray, orb: np.ndarray, r: np.ndarray | None = None) -> np.ndarray:
    """``[n]`` bool, in the cylindrical shadow (:func:`engine.core.environment.shadow_distance` < 0).

    ``r``: the nadir_I_batch positions at ``t``, when the caller has them already.
    """
    r = nadir_I_batch(t, orb) if r is None else r
    s = sun_I_batch(t, orb)
    d = np.einsum("ni,ni->n", r, s)
    return shadow_distances(d, orb[ORB_RADIUS], orb[ORB_R_BODY]) < 0.0


def truth_channels(t: np.ndarray, X: np.ndarray, orb: np.ndarray, I_B: np.ndarray, spin_ref_rad_s: float) -> dict:
    """Truth telemetry (SI, rad) from times ``[n]`` and states ``[n, 7]``.

    Returns arrays keyed by channel name; angles in rad and rates in rad/s (converted at the edge).
    """
    C_BI = dcm_from_quat_batch(X[:, :4])
    theta_s = orb[ORB_THETA0] + orb[ORB_THETA_RATE] * t
    C_iI = dcm_iI_batch(theta_s, orb[ORB_GAMMA])

    def b(i: int, k: int) -> np.ndarray:
        # One element of dcm_Bi = C_BI C_iI^T, the paper's [b_jk] (Eq. 1); only seven are needed.
        return C_BI[:, i, 0] * C_iI[:, k, 0] + C_BI[:, i, 1] * C_iI[:, k, 1] + C_BI[:, i, 2] * C_iI[:, k, 2]

    b01, b02, b11, b12, b20, b21, b22 = b(0, 1), b(0, 2), b(1, 1), b(1, 2), b(2, 0), b(2, 1), b(2, 2)
    w = X[:, 4:7]
    nadir = nadir_I_batch(t, orb)
    nadir_B = np.einsum("nij,nj->ni", C_BI, nadir)
    Is = nadir_B @ I_B.T
    torque_gg = orb[ORB_K] * np.cross(nadir_B, Is)  # Eq. A1
    H_I = np.einsum("nji,nj->ni", C_BI, w @ I_B.T)
    out = {
        "q0": X[:, 0],
        "q1": X[:, 1],
        "q2": X[:, 2],
        "q3": X[:, 3],
        "theta": np.arctan2(b20, b22),  # inverse of Eq. 2
        "phi": np.arcsin(np.clip(-b21, -1.0, 1.0)),
        "psi": np.arctan2(b01, b11),
        "delta_x": np.arcsin(np.clip(b12, -1.0, 1.0)),  # Eq. 15
        "delta_y": -np.arcsin(np.clip(b02, -1.0, 1.0)),
        "error": np.arctan2(np.hypot(b20, b21), b22),  # well conditioned near 0
        "omega_x": w[:, 0],
        "omega_y": w[:, 1],
        "omega_z": w[:, 2],
        "spin_rate_error": (w[:, 2] - spin_ref_rad_s) / spin_ref_rad_s,
        "torque_gg_x": torque_gg[:, 0],
        "torque_gg_y": torque_gg[:, 1],
        "torque_gg_z": torque_gg[:, 2],
        "h_x": H_I[:, 0],
        "h_y": H_I[:, 1],
        "h_z": H_I[:, 2],
        "in_eclipse": eclipse_batch(t, orb, nadir).astype(float),
    }
    return out


def uncontrolled_mask(tel: dict[str, np.ndarray], IV: np.ndarray) -> np.ndarray:
    """Samples of uncontrolled spin: loops open, and the spin already set up.

    That is: from the start while the run is still in its initial free or scan mode, and after the
    end of the first control interval; not in acquisition, and not between a hand-over to scan and
    the interval that spins the vehicle up.
    """
    t, mode = tel["t"], tel["mode"]
    open_loop = (tel["control_active"] < 0.5) & (mode != layout.MODE_ACQ)
    changed = np.nonzero(mode != mode[0])[0] if len(mode) else np.array([], dtype=int)
    t_first_change = float(t[changed[0]]) if changed.size else math.inf
    initial_ok = (t < t_first_change) & (mode[0] != layout.MODE_ACQ) if len(mode) else open_loop
    ends = IV[:, layout.IV_END] if len(IV) else np.array([])
    ends = ends[np.isfinite(ends)]
    after_interval = t >= float(ends[0]) if ends.size else np.zeros_like(open_loop)
    return open_loop & (initial_ok | after_interval)


def open_stretches(t: np.ndarray, open_mask: np.ndarray) -> list[tuple[int, int]]:
    """Index ranges [i0, i1] of consecutive open-loop samples lasting at least MIN_STRETCH_S."""
    m = np.asarray(open_mask, dtype=bool)
    if m.size == 0:
        return []
    edges = np.diff(m.astype(np.int8), prepend=0, append=0)
    starts = np.flatnonzero(edges == 1)
    ends = np.flatnonzero(edges == -1) - 1
    keep = t[ends] - t[starts] >= MIN_STRETCH_S
    return [(int(i), int(j)) for i, j in zip(starts[keep], ends[keep], strict=True)]


def sun_orbit_plane_sine(theta_s: float, beta: float, xi: float, gamma: float = OBLIQUITY_PAPER_RAD) -> float:
    """sin of the angle between the Sun line and the orbit plane, h . z_i [-]: the left side of Eq. A19."""
    return math.cos(theta_s) * (math.sin(xi) * math.sin(beta)) - math.sin(theta_s) * (
        math.cos(gamma) * math.sin(xi) * math.cos(beta) + math.sin(gamma) * math.cos(xi)
    )
