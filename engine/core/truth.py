"""Truth rows derived from the recorded states after the loop (the one truth-row writer), in compiled passes."""

from __future__ import annotations

import math

import numpy as np

from engine.core.dynamics import inertia9
from engine.core.environment import gg_torque, nadir_from_trig, shadow_distance
from engine.core.frames import Matrix9, dcm_BI, frame_i_rows
from engine.core.jit import inline_kernel, kernel
from engine.core.layout import (
    ORB_ALPHA0,
    ORB_BETA0,
    ORB_BETA_RATE,
    ORB_GAMMA,
    ORB_K,
    ORB_N,
    ORB_R_BODY,
    ORB_RADIUS,
    ORB_THETA0,
    ORB_THETA_RATE,
    TR_DELTA_X,
    TR_DELTA_Y,
    TR_ECLIPSE,
    TR_ERROR,
    TR_H,
    TR_PHI,
    TR_PSI,
    TR_SPIN_RATE_ERROR,
    TR_THETA,
    TR_TORQUE_GG,
    TR_WIDTH,
)
from engine.core.series import (
    ASIN_SERIES_MAX,
    COS_SINC_SERIES_MAX_SQ,
    asin_series,
    asin_small,
    cos_sinc_series,
    cos_sinc_sq,
)

# truth_rows' ref_err when there is no ref_error row to complete.
NO_ROW = np.empty(0)


@kernel
def truth_rows(
    t: np.ndarray,
    X: np.ndarray,
    orb: np.ndarray,
    I_B: np.ndarray,
    spin_ref_rad_s: float,
    want: np.ndarray,
    ref_err: np.ndarray,
) -> np.ndarray:
    """``[sum(want), n]``: the truth channels asked for, sample by sample in compiled passes (SI, rad).

    ``X`` is ``[7, n]``, the state one component per row (the loop's record layout); ``want[j]``
    (0 or 1) asks for column j of TRUTH_ROW_NAMES, and the rows returned are those asked for, in that
    order. The same formulas as the numpy reference (tests/engine/oracles.py: truth_channels),
    without its n x 3 x 3 temporaries; a group of columns not asked for costs nothing.

    ``ref_err``: the record's ``ref_error`` row (or an empty array), completed in place where the loop
    left NaN, every sample outside Mode 3: there the reference axis is the Sun line, and the angle
    [rad] is ``error``'s, asin(|(b20, b21)|) below 7 deg (relative error up to |q|² - 1, at most
    QUAT_NORM_TOL, as the other DCM-derived rows). Inside the loop it cost ~25 ns a sample, here ~8.

    Two passes: the rows that take only polynomials (delta_x, delta_y, the ref_error completion,
    spin_rate_error, h) go first, with no branch and no call in a sample, which the compiler
    vectorises (a celestial-scan member's six rows: 488 -> 150 us); a sample where one of their
    series does not hold is marked and done in the second pass, the scalar one that also gives the
    rows that need libm (the angles, the Sun error, the torque, the eclipse flag). Both passes take
    the same formulas (the series where they hold), so a sample's values do not depend on its pass.
    """
    n = t.shape[0]
    row = np.full(TR_WIDTH, -1, dtype=np.int64)
    m = 0
    for j in range(TR_WIDTH):
        if want[j]:
            row[j] = m
            m += 1
    out = np.empty((m, n))
    angles = want[TR_THETA] or want[TR_PHI] or want[TR_PSI]
    sun = want[TR_DELTA_X] or want[TR_DELTA_Y]
    sun_err = want[TR_ERROR]
    fill = ref_err.shape[0] > 0
    momentum = want[TR_H] or want[TR_H + 1] or want[TR_H + 2]
    nadir = want[TR_TORQUE_GG] or want[TR_TORQUE_GG + 1] or want[TR_TORQUE_GG + 2] or want[TR_ECLIPSE]
    I9 = inertia9(I_B)
    fast = sun or want[TR_SPIN_RATE_ERROR] or momentum or fill
    redo = np.ones(n, dtype=np.uint8)
    if fast:
        # Without a row to complete, a row of zeros: a load that depends on a flag keeps the
        # compiler from vectorising (328 against 127 us).
        ref_row = ref_err if fill else np.zeros(n)
        _polynomial_rows(t, X, orb, I9, spin_ref_rad_s, want, row, out, ref_row, redo)
    _general_rows(t, X, orb, I9, spin_ref_rad_s, want, row, out, ref_err, redo, angles or sun_err or nadir)
    return out


@inline_kernel
def _h_inertial(
    I9: Matrix9, c00: float, c01: float, c02: float, c10: float, c11: float, c12: float, c20: float, c21: float,
    c22: float, w0: float, w1: float, w2: float,
) -> tuple[float, float, float]:  # fmt: skip
    """Angular momentum in frame I, H_I = C_BI^T (I_B w) [N·m·s]."""
    h0 = I9[0] * w0 + I9[1] * w1 + I9[2] * w2
    h1 = I9[3] * w0 + I9[4] * w1 + I9[5] * w2
    h2 = I9[6] * w0 + I9[7] * w1 + I9[8] * w2
    return c00 * h0 + c10 * h1 + c20 * h2, c01 * h0 + c11 * h1 + c21 * h2, c02 * h0 + c12 * h1 + c22 * h2


@inline_kernel
def _momentum_I(
    I9: Matrix9, c00: float, c01: float, c02: float, c10: float, c11: float, c12: float, c20: float, c21: float,
    c22: float, w0: float, w1: float, w2: float, want: np.ndarray, row: np.ndarray, out: np.ndarray, r: int,
) -> None:  # fmt: skip
    """The rows h_x, h_y, h_z asked for at sample r (:func:`_h_inertial`)."""
    H = _h_inertial(I9, c00, c01, c02, c10, c11, c12, c20, c21, c22, w0, w1, w2)
    for j in range(3):
        if want[TR_H + j]:
            out[row[TR_H + j], r] = H[j]


@inline_kernel
def _row_view(out: np.ndarray, row: np.ndarray, j: int) -> np.ndarray:
    """Row ``row[j]`` of ``out`` (column j of TRUTH_ROW_NAMES); an empty array when not asked for."""
    return out[row[j]] if row[j] >= 0 else np.empty(0)


@kernel
def _polynomial_rows(
    t: np.ndarray, X: np.ndarray, orb: np.ndarray, I9: Matrix9, spin_ref_rad_s: float, want: np.ndarray,
    row: np.ndarray, out: np.ndarray, ref_err: np.ndarray, redo: np.ndarray,
) -> None:  # fmt: skip
    """truth_rows' first pass: its rows delta_x, delta_y, spin_rate_error and h, and the ref_error
    completion, at every sample where their series hold (redo[r] = 0); at the others (redo[r] = 1)
    ref_error is left as it was and the rows are to be written again. The Sun angle takes
    cos_sinc_sq's series, the deltas and ref_error asin_small's. ``ref_err``: n values, NaN where
    ref_error is to be completed.

    The flags are read and the rows taken as 1-D views before the loop: indexed through ``want``
    and ``row`` inside it, each store could alias them for the compiler, which then neither hoists
    the loads nor vectorises (410 against 150 us).
    """
    cg, sg = math.cos(orb[ORB_GAMMA]), math.sin(orb[ORB_GAMMA])
    c_th0, s_th0 = math.cos(orb[ORB_THETA0]), math.sin(orb[ORB_THETA0])
    rate = orb[ORB_THETA_RATE]
    w_dx, w_dy, w_spin = want[TR_DELTA_X] != 0, want[TR_DELTA_Y] != 0, want[TR_SPIN_RATE_ERROR] != 0
    no_dx, no_dy = not w_dx, not w_dy
    w_h = want[TR_H] != 0 or want[TR_H + 1] != 0 or want[TR_H + 2] != 0
    dx, dy = _row_view(out, row, TR_DELTA_X), _row_view(out, row, TR_DELTA_Y)
    spin = _row_view(out, row, TR_SPIN_RATE_ERROR)
    hx, hy, hz = _row_view(out, row, TR_H), _row_view(out, row, TR_H + 1), _row_view(out, row, TR_H + 2)
    w_hx, w_hy, w_hz = want[TR_H] != 0, want[TR_H + 1] != 0, want[TR_H + 2] != 0
    for r in range(t.shape[0]):
        c00, c01, c02, c10, c11, c12, c20, c21, c22 = dcm_BI(X[0, r], X[1, r], X[2, r], X[3, r])
        d = rate * t[r]
        cd, sinc_d = cos_sinc_series(d * d)
        sd = d * sinc_d
        ct, st = c_th0 * cd - s_th0 * sd, s_th0 * cd + c_th0 * sd
        x0, x1, _, y0, y1, y2, z0, z1, z2 = frame_i_rows(ct, st, cg, sg)
        b02 = c00 * z0 + c01 * z1 + c02 * z2
        b12 = c10 * z0 + c11 * z1 + c12 * z2
        b20 = c20 * x0 + c21 * x1
        b21 = c20 * y0 + c21 * y1 + c22 * y2
        b22 = c20 * z0 + c21 * z1 + c22 * z2
        a12, a02 = min(1.0, max(-1.0, b12)), min(1.0, max(-1.0, b02))
        s_err = math.sqrt(b20 * b20 + b21 * b21)
        e = ref_err[r]
        # & and |, not and and or: each short circuit is a branch in the sample.
        ok = (
            (d * d < COS_SINC_SERIES_MAX_SQ)
            & (no_dx | (abs(a12) <= ASIN_SERIES_MAX))
            & (no_dy | (abs(a02) <= ASIN_SERIES_MAX))
            & ((e == e) | ((b22 > 0.0) & (s_err <= ASIN_SERIES_MAX)))
        )
        redo[r] = 0 if ok else 1
        # Written whether or not the series hold (the second pass writes those samples again), so
        # that a sample has no branch; ref_error only where it is to be completed, and can be here.
        if w_dx:
            dx[r] = asin_series(a12)  # Eq. 15
        if w_dy:
            dy[r] = -asin_series(a02)
        if w_spin:
            spin[r] = (X[6, r] - spin_ref_rad_s) / spin_ref_rad_s
        ref_err[r] = asin_series(s_err) if ok & (e != e) else e
        if w_h:
            H0, H1, H2 = _h_inertial(I9, c00, c01, c02, c10, c11, c12, c20, c21, c22, X[4, r], X[5, r], X[6, r])
            if w_hx:
                hx[r] = H0
            if w_hy:
                hy[r] = H1
            if w_hz:
                hz[r] = H2


@inline_kernel
def _general_rows(
    t: np.ndarray, X: np.ndarray, orb: np.ndarray, I9: Matrix9, spin_ref_rad_s: float, want: np.ndarray,
    row: np.ndarray, out: np.ndarray, ref_err: np.ndarray, redo: np.ndarray, general: bool,
) -> None:  # fmt: skip
    """truth_rows' second pass: the rows that need libm (the angles, the Sun error, the torque, the
    eclipse flag) at every sample, and the polynomial rows at the samples the first pass left
    (``redo[r] = 1``); ``general``: any libm row asked for. Inlined, so that the caller's ``out`` and
    ``row`` do not alias for the compiler (as a call: 1.08-1.10 against 1.03-1.06 ms, truth_rows_bench)."""
    angles = want[TR_THETA] or want[TR_PHI] or want[TR_PSI]
    sun, sun_err, fill = want[TR_DELTA_X] or want[TR_DELTA_Y], want[TR_ERROR], ref_err.shape[0] > 0
    frame_i = angles or sun or sun_err or fill
    torque = want[TR_TORQUE_GG] or want[TR_TORQUE_GG + 1] or want[TR_TORQUE_GG + 2]
    momentum = want[TR_H] or want[TR_H + 1] or want[TR_H + 2]
    nadir = torque or want[TR_ECLIPSE]
    cg, sg = math.cos(orb[ORB_GAMMA]), math.sin(orb[ORB_GAMMA])
    c_th0, s_th0 = math.cos(orb[ORB_THETA0]), math.sin(orb[ORB_THETA0])
    K, R, Rb = orb[ORB_K], orb[ORB_RADIUS], orb[ORB_R_BODY]
    for r in range(t.shape[0]):
        again = redo[r] == 1  # the polynomial rows of this sample are still to do
        if not general and not again:
            continue
        c00, c01, c02, c10, c11, c12, c20, c21, c22 = dcm_BI(X[0, r], X[1, r], X[2, r], X[3, r])
        w0, w1, w2 = X[4, r], X[5, r], X[6, r]
        if want[TR_SPIN_RATE_ERROR] and again:
            out[row[TR_SPIN_RATE_ERROR], r] = (w2 - spin_ref_rad_s) / spin_ref_rad_s
        if frame_i or want[TR_ECLIPSE]:
            # theta_s = theta0 + rate t by angle addition: the Sun moves ~1e-7 rad/s, so the
            # increment takes the small-angle series (and its sum is never rounded).
            d = orb[ORB_THETA_RATE] * t[r]
            cd, sinc_d = cos_sinc_sq(d * d)
            sd = d * sinc_d
            ct, st = c_th0 * cd - s_th0 * sd, s_th0 * cd + c_th0 * sd
            x0, x1, x2, y0, y1, y2, z0, z1, z2 = frame_i_rows(ct, st, cg, sg)
            if frame_i:
                # [b_jk] = C_BI C_iI^T (Eq. 1): row j of C_BI against row k of C_iI
                b01 = c00 * y0 + c01 * y1 + c02 * y2
                b02 = c00 * z0 + c01 * z1 + c02 * z2
                b11 = c10 * y0 + c11 * y1 + c12 * y2
                b12 = c10 * z0 + c11 * z1 + c12 * z2
                b20 = c20 * x0 + c21 * x1 + c22 * x2
                b21 = c20 * y0 + c21 * y1 + c22 * y2
                b22 = c20 * z0 + c21 * z1 + c22 * z2
                if angles:
                    th, ph, ps = math.atan2(b20, b22), math.asin(min(1.0, max(-1.0, -b21))), math.atan2(b01, b11)
                    if want[TR_THETA]:
                        out[row[TR_THETA], r] = th  # inverse of Eq. 2
                    if want[TR_PHI]:
                        out[row[TR_PHI], r] = ph
                    if want[TR_PSI]:
                        out[row[TR_PSI], r] = ps
                if want[TR_DELTA_X] and again:
                    out[row[TR_DELTA_X], r] = asin_small(min(1.0, max(-1.0, b12)))  # Eq. 15
                if want[TR_DELTA_Y] and again:
                    out[row[TR_DELTA_Y], r] = -asin_small(min(1.0, max(-1.0, b02)))
                if sun_err:
                    out[row[TR_ERROR], r] = math.atan2(math.hypot(b20, b21), b22)
                if fill and again and math.isnan(ref_err[r]):
                    s_err = math.sqrt(b20 * b20 + b21 * b21)
                    ref_err[r] = asin_small(s_err) if b22 > 0.0 and s_err <= ASIN_SERIES_MAX else math.atan2(s_err, b22)
        if nadir:
            a = orb[ORB_ALPHA0] + orb[ORB_N] * t[r]
            b = orb[ORB_BETA0] + orb[ORB_BETA_RATE] * t[r]
            r0, r1, r2 = nadir_from_trig(math.cos(a), math.sin(a), math.cos(b), math.sin(b), orb)
            if torque:
                n0 = c00 * r0 + c01 * r1 + c02 * r2
                n1 = c10 * r0 + c11 * r1 + c12 * r2
                n2 = c20 * r0 + c21 * r1 + c22 * r2
                g = gg_torque(K, I9, n0, n1, n2)  # Eq. A1
                for j in range(3):
                    if want[TR_TORQUE_GG + j]:
                        out[row[TR_TORQUE_GG + j], r] = g[j]
            if want[TR_ECLIPSE]:
                out[row[TR_ECLIPSE], r] = 1.0 if shadow_distance(r0 * z0 + r1 * z1 + r2 * z2, R, Rb) < 0.0 else 0.0
        if momentum and again:
            _momentum_I(I9, c00, c01, c02, c10, c11, c12, c20, c21, c22, w0, w1, w2, want, row, out, r)
