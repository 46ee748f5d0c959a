"""The compiled simulation loop: truth, sensors, flight software, actuators, integration (42's SimStep).

One pass per flight-software sample at tick k (t = k * Tc, never accumulated):

1. truth environment at t (orbit, Sun, shadow) and the sensor measurements (engine/sim/sensors.py);
2. time-tagged commands due, then the flight software (engine/sim/fsw.py), which sees only the
   measurement tuple, ground uplinks and its own state, and sets thruster on/off commands;
3. a telemetry sample (a column of REC) when k is a sample tick (the run's last tick is processed up to here);
4. the valves (engine/sim/actuators.py) turn commands into on-windows, honouring the minimum pulse;
5. RK4 over the next step with the torque held, split exactly where a valve closes inside it.

The step is one tick while a valve is open, else back onto the grid of ``coarse_ticks`` ticks.
With the loops open the flight software samples at that rate (arming and zero-crossing checks
only). With the loops closed it samples every tick: inside such a dense step (no valve open, the
gravity gradient the only torque) stages 1-2 run at each tick on the step's interpolant, and a
tick that needs the truth itself (a valve opens, an interval edge, a sample, the loops open) cuts
the step there (docs/paper-notes.md, "Dense steps").
All mutable state lives in arrays, so a run can be split into chunks (progress, cancellation).
"""

from __future__ import annotations

import math

import numpy as np

from engine.dynamics import Inertia9, principal_coefficients
from engine.integrators import (
    ORB_GAMMA,
    ORB_R_BODY,
    ORB_RADIUS,
    ORB_THETA0,
    ORB_THETA_RATE,
    REANCHOR_STEPS,
    STATUS_OK,
    check_state,
    free_rate,
    free_step,
    half_step_rotation,
    hermite_state,
    momentum_I,
    nadir_from_trig,
    nadir_I,
    orbit_trig,
    rk4_step,
    rk4_step_principal,
    rotate,
)
from engine.jit import inline_kernel, loop_kernel
from engine.series import atan2_nonneg
from engine.sim.actuators import (
    A_IMP_AXIS,
    A_IMPULSE,
    A_ON_ACC,
    A_PROP,
    A_PULSES,
    A_SIGN,
    couple_torque_B,
    valve_update,
)
from engine.sim.fsw import (
    F_ACTIVE,
    F_ERR_X,
    F_ERR_Y,
    F_INTERVAL,
    F_MODE,
    F_REF,
    F_RELAY,
    fsw_apply_command,
    fsw_step,
    psi1,
)
from engine.sim.layout import (
    CMD_A,
    CMD_GROUND,
    CMD_TICK,
    CMD_TYPE,
    EV_ECLIPSE_IN,
    EV_ECLIPSE_OUT,
    IV_END,
    IV_HGG_I,
    IV_HTHR_I,
    IV_IMP_X,
    IV_PULSES_X,
    IV_START,
    IV_X_END,
    IV_X_START,
    MODE_OFFSET,
    P_MAX_RATE,
    P_TC,
    PI_COARSE_TICKS,
    PI_DENSE,
    PI_K_TOTAL,
    PI_NOISE,
    PI_REC_MASK,
    PI_SAMPLE_TICKS,
    REC_ACTIVE,
    REC_ECLIPSE,
    REC_ERR_X,
    REC_ERR_Y,
    REC_GYRO,
    REC_HGG_I,
    REC_HTHR_I,
    REC_IMPULSE,
    REC_MODE,
    REC_MU_X,
    REC_MU_Y,
    REC_PROP,
    REC_PSI1,
    REC_REF_ERR,
    REC_SUN_VALID,
    REC_T,
    REC_THR,
    REC_X,
)
from engine.sim.noise import tick_normals
from engine.sim.sensors import Measurement, sense
from engine.sim.state import (
    C_CMD,
    C_K,
    C_N_IV,
    C_N_REC,
    C_STATUS,
    S_ECL,
    S_GBIAS,
    S_HGG,
    S_HTHR,
    S_SHADOW,
    S_SHADOW_T,
    S_SUN,
    S_SUN_K,
    S_TRIG,
    S_TRIG_K,
    S_X,
    emit,
)


@inline_kernel
def shadow(r0: float, r1: float, r2: float, s0: float, s1: float, s2: float, orb: np.ndarray) -> float:
    """Signed distance to the shadow cylinder [m] (< 0 in shadow), as engine.orbit.CircularOrbit.shadow_batch."""
    d = r0 * s0 + r1 * s1 + r2 * s2
    R = orb[ORB_RADIUS]
    if d >= 0.0:
        return R - orb[ORB_R_BODY] + R * d
    return R * math.sqrt(max(0.0, 1.0 - d * d)) - orb[ORB_R_BODY]


@loop_kernel
def star_tracker_uplink(x: tuple, sigma: float, n0: float, n1: float, n2: float) -> tuple[float, float, float, float]:
    """Ground attitude estimate: the true q_BI times a small random rotation of sigma rad per axis."""
    e0, e1, e2 = 0.5 * sigma * n0, 0.5 * sigma * n1, 0.5 * sigma * n2
    d0 = math.sqrt(max(0.0, 1.0 - e0 * e0 - e1 * e1 - e2 * e2))
    q0, q1, q2, q3 = x[0], x[1], x[2], x[3]
    return (
        q0 * d0 - q1 * e0 - q2 * e1 - q3 * e2,
        q0 * e0 + q1 * d0 + q2 * e2 - q3 * e1,
        q0 * e1 - q1 * e2 + q2 * d0 + q3 * e0,
        q0 * e2 + q1 * e1 - q2 * e0 + q3 * d0,
    )


@loop_kernel
def offset_reference_error(x: tuple, F: np.ndarray) -> float:
    """True angle [rad] between z_b and Mode 3's reference axis, as atan2(|z x r|, z . r): acos of
    the dot product loses half the digits near zero error. A call: Mode 3 samples only."""
    q0, q1, q2, q3 = x[0], x[1], x[2], x[3]
    zb0, zb1, zb2 = 2.0 * (q1 * q3 + q0 * q2), 2.0 * (q2 * q3 - q0 * q1), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3
    r0, r1, r2 = F[F_REF], F[F_REF + 1], F[F_REF + 2]
    c0, c1, c2 = zb1 * r2 - zb2 * r1, zb2 * r0 - zb0 * r2, zb0 * r1 - zb1 * r0
    return atan2_nonneg(math.sqrt(c0 * c0 + c1 * c1 + c2 * c2), zb0 * r0 + zb1 * r1 + zb2 * r2)


@inline_kernel
def record(
    REC: np.ndarray, C: np.ndarray, t: float, x: tuple, meas: tuple, S: np.ndarray, F: np.ndarray,
    A: np.ndarray, eph: np.ndarray, sample_s: float, rows: int,
) -> None:  # fmt: skip
    """One telemetry sample (column ``C[C_N_REC]`` of REC) in the rows of bit mask ``rows``: truth
    state, measurements, flight-software signals, actuator totals. Rows left out are not written:
    their pages are never touched, and psi1's trigonometry is skipped."""
    r = C[C_N_REC]
    if r >= REC.shape[1]:
        return
    REC[REC_T, r] = t
    if rows >> REC_X & 1:
        for j in range(7):
            REC[REC_X + j, r] = x[j]
    if rows >> REC_MODE & 1:
        REC[REC_MODE, r] = F[F_MODE]
    if rows >> REC_MU_X & 1:
        REC[REC_MU_X, r] = meas[0]
    if rows >> REC_MU_Y & 1:
        REC[REC_MU_Y, r] = meas[1]
    if rows >> REC_SUN_VALID & 1:
        REC[REC_SUN_VALID, r] = meas[6]
    for j in range(3):
        if rows >> (REC_GYRO + j) & 1:
            REC[REC_GYRO + j, r] = meas[7 + j]
        if rows >> (REC_THR + j) & 1:
            REC[REC_THR + j, r] = A[A_ON_ACC + j] / sample_s if r > 0 else 0.0
        A[A_ON_ACC + j] = 0.0
        if rows >> (REC_HGG_I + j) & 1:
            REC[REC_HGG_I + j, r] = S[S_HGG + j]
        if rows >> (REC_HTHR_I + j) & 1:
            REC[REC_HTHR_I + j, r] = S[S_HTHR + j]
    if rows >> REC_ERR_X & 1:
        REC[REC_ERR_X, r] = F[F_ERR_X]
    if rows >> REC_ERR_Y & 1:
        REC[REC_ERR_Y, r] = F[F_ERR_Y]
    if rows >> REC_PSI1 & 1:
        REC[REC_PSI1, r] = psi1(t, F, eph)
    if rows >> REC_IMPULSE & 1:
        REC[REC_IMPULSE, r] = A[A_IMPULSE]
    if rows >> REC_PROP & 1:
        REC[REC_PROP, r] = A[A_PROP]
    if rows >> REC_ECLIPSE & 1:
        REC[REC_ECLIPSE, r] = S[S_ECL]
    if rows >> REC_ACTIVE & 1:
        REC[REC_ACTIVE, r] = F[F_ACTIVE]
    if rows >> REC_REF_ERR & 1:
        # True angle between z_b and the reference axis. Outside Mode 3 the reference is the Sun
        # line, and truth_rows completes the angle after the loop (NaN here).
        REC[REC_REF_ERR, r] = offset_reference_error(x, F) if int(F[F_MODE]) == MODE_OFFSET else math.nan
    C[C_N_REC] = r + 1


@inline_kernel
def interval_edge(
    IV: np.ndarray, C: np.ndarray, opening: bool, t: float, x: tuple, S: np.ndarray, A: np.ndarray
) -> None:
    """Truth bookkeeping at a control interval's start or end (never seen by the flight software)."""
    if opening:
        n = C[C_N_IV]
        if n >= IV.shape[0]:
            return
        IV[n, IV_START] = t
        IV[n, IV_END] = math.nan
        for j in range(3):
            IV[n, IV_PULSES_X + j] = A[A_PULSES + j]  # snapshots; differenced at the end
            IV[n, IV_IMP_X + j] = A[A_IMP_AXIS + j]
            IV[n, IV_HTHR_I + j] = S[S_HTHR + j]
        for j in range(7):
            IV[n, IV_X_START + j] = x[j]
        C[C_N_IV] = n + 1
        return
    n = C[C_N_IV] - 1
    if n < 0 or n >= IV.shape[0] or not math.isnan(IV[n, IV_END]):
        return
    IV[n, IV_END] = t
    for j in range(3):
        IV[n, IV_PULSES_X + j] = A[A_PULSES + j] - IV[n, IV_PULSES_X + j]
        IV[n, IV_IMP_X + j] = A[A_IMP_AXIS + j] - IV[n, IV_IMP_X + j]
        IV[n, IV_HTHR_I + j] = S[S_HTHR + j] - IV[n, IV_HTHR_I + j]
        IV[n, IV_HGG_I + j] = S[S_HGG + j]  # cumulative; differenced between intervals in Python
    for j in range(7):
        IV[n, IV_X_END + j] = x[j]


@inline_kernel
def tick_inputs(
    k: int, t: float, x: tuple, n0: float, n1: float, n2: float, ct: float, st: float, cos_g: float,
    sin_g: float, noisy: bool, S: np.ndarray, F: np.ndarray, P: np.ndarray, PI: np.ndarray, LAW: np.ndarray,
    CMD: np.ndarray, orb: np.ndarray, eph: np.ndarray, NK: np.ndarray, Z: np.ndarray, EV: np.ndarray,
    C: np.ndarray,
) -> tuple[Measurement, bool]:  # fmt: skip
    """Stages 1-2 of the pass at tick k: shadow, sensors, commands due, flight software.

    ``x`` is the truth at t (the state, or inside a dense step its interpolant), ``n`` the nadir and
    (ct, st) the cos/sin of the Sun's angle at t. Returns the measurements and whether the flight
    software opened or closed a control interval.
    """
    s0, s1, s2 = st * cos_g, -st * sin_g, ct
    sh = shadow(n0, n1, n2, s0, s1, s2, orb)
    eclipse = sh < 0.0
    t_prev = S[S_SHADOW_T]
    if k > 0 and eclipse != (S[S_ECL] > 0.5):
        frac = S[S_SHADOW] / (S[S_SHADOW] - sh)  # linear interpolation of the crossing
        emit(EV, C, EV_ECLIPSE_IN if eclipse else EV_ECLIPSE_OUT, t_prev + frac * (t - t_prev), -1, 0, 0.0)
    S[S_ECL] = 1.0 if eclipse else 0.0
    S[S_SHADOW] = sh
    S[S_SHADOW_T] = t
    if noisy:
        tick_normals(k, NK, Z)
    meas = sense(x, s0, s1, s2, eclipse, t - t_prev if k > 0 else 0.0, P, Z, S)
    while C[C_CMD] < CMD.shape[0] and CMD[C[C_CMD], CMD_TICK] <= k:
        cmd = CMD[C[C_CMD]]
        uq = (x[0], x[1], x[2], x[3])
        if int(cmd[CMD_TYPE]) == CMD_GROUND:
            uq = star_tracker_uplink(x, cmd[CMD_A], cmd[CMD_A + 2], cmd[CMD_A + 3], cmd[CMD_A + 4])
        fsw_apply_command(cmd, t, uq, (S[S_GBIAS], S[S_GBIAS + 1], S[S_GBIAS + 2]), F, P, LAW, eph, EV, C)
        C[C_CMD] += 1
    was_in_interval = F[F_INTERVAL] > 0.5
    fsw_step(t, meas, F, P, PI, LAW, eph, EV, C)
    return meas, (F[F_INTERVAL] > 0.5) != was_in_interval


@inline_kernel
def end_step(
    S: np.ndarray, k: int, nt: int, h: float, x: tuple, trig: tuple, ct: float, st: float, trig_k: int,
    trig_c: tuple, next_anchor: int, anchor_ticks: int, coarse: int, sun_c_coarse: tuple, sun_c_fine: tuple,
    orb: np.ndarray,
) -> tuple[int, tuple, int, float, float]:  # fmt: skip
    """Bookkeeping of a step of nt ticks (h [s]) from tick k that ended in state x, orbit trig ``trig``.

    Caches the orbit trig and the Sun's cos/sin (from (ct, st) at tick k) for tick k + nt, in
    registers and in S (a chunk can end at any pass), and stores the state. Returns the new trig_k,
    trig_c, next_anchor and the Sun's cos/sin at k + nt.
    """
    # Re-anchor the cached orbit trig from the integer tick now and then (rounding drift).
    if k + nt > next_anchor:
        next_anchor += anchor_ticks
    if k + nt != next_anchor:
        trig_k = k + nt
        trig_c = trig
        S[S_TRIG_K] = trig_k
        for j in range(4):
            S[S_TRIG + j] = trig[j]
    for j in range(7):
        S[S_X + j] = x[j]
    # The Sun's angle at the next sample by angle addition (it moves ~1e-7 rad/s).
    if nt == coarse:
        cdt, sdt = sun_c_coarse
    elif nt == 1:
        cdt, sdt = sun_c_fine
    else:
        dth = orb[ORB_THETA_RATE] * h
        cdt, sdt = math.cos(dth), math.sin(dth)
    sun_c, sun_s = ct * cdt - st * sdt, st * cdt + ct * sdt
    S[S_SUN], S[S_SUN + 1] = sun_c, sun_s
    S[S_SUN_K] = k + nt
    return trig_k, trig_c, next_anchor, sun_c, sun_s


@loop_kernel
def run_chunk(
    S: np.ndarray,
    F: np.ndarray,
    A: np.ndarray,
    C: np.ndarray,
    P: np.ndarray,
    PI: np.ndarray,
    LAW: np.ndarray,
    CMD: np.ndarray,
    orb: np.ndarray,
    eph: np.ndarray,
    I_B: Inertia9,
    Iinv_B: Inertia9,
    NK: np.ndarray,
    Z: np.ndarray,
    k_stop: int,
    REC: np.ndarray,
    EV: np.ndarray,
    IV: np.ndarray,
) -> int:
    """Advance the run from tick ``C[C_K]`` to ``k_stop`` (at most the run's last tick); returns the status.

    ``NK``: the noise's round keys (engine.sim.noise.round_keys); ``Z``: the NZ_WIDTH unit normals of
    the tick being processed, drawn here at each tick visited when ``PI[PI_NOISE]`` (zeros otherwise).
    """
    Tc = P[P_TC]
    coarse = PI[PI_COARSE_TICKS]
    sample_ticks = PI[PI_SAMPLE_TICKS]
    rec_rows = PI[PI_REC_MASK]
    noisy = PI[PI_NOISE] == 1
    dense_steps = PI[PI_DENSE] == 1
    rot_coarse = half_step_rotation(coarse * Tc, orb)
    rot_fine = half_step_rotation(Tc, orb)
    rot_tick = half_step_rotation(2.0 * Tc, orb)  # cos/sin of a whole tick's orbit angles
    cos_g, sin_g = math.cos(orb[ORB_GAMMA]), math.sin(orb[ORB_GAMMA])
    sun_c_coarse = (math.cos(orb[ORB_THETA_RATE] * coarse * Tc), math.sin(orb[ORB_THETA_RATE] * coarse * Tc))
    sun_c_fine = (math.cos(orb[ORB_THETA_RATE] * Tc), math.sin(orb[ORB_THETA_RATE] * Tc))
    k_total = PI[PI_K_TOTAL]
    # Principal body axes (no products of inertia, as the paper's vehicle) take Eq. 6 with Eq. A8:
    # half the arithmetic of the full tensor's step.
    principal = I_B[1] == 0.0 and I_B[2] == 0.0 and I_B[5] == 0.0
    I_diag = (I_B[0], I_B[4], I_B[8])
    coef = principal_coefficients(I_B[0], I_B[4], I_B[8])
    # The state and the cached orbit and Sun trig travel in registers from pass to pass; S gets
    # them at every pass too (a chunk can end at any pass), but is not read back: a store and a
    # load per value sat on the step-to-step dependency chain.
    x = (S[S_X], S[S_X + 1], S[S_X + 2], S[S_X + 3], S[S_X + 4], S[S_X + 5], S[S_X + 6])
    H = momentum_I(x, I_diag)
    trig_k = int(S[S_TRIG_K])  # tick of the cached orbit trig (-1: none)
    trig_c = (S[S_TRIG], S[S_TRIG + 1], S[S_TRIG + 2], S[S_TRIG + 3])
    sun_k = int(S[S_SUN_K])  # tick of the cached Sun cos/sin (-1: none)
    sun_c, sun_s = S[S_SUN], S[S_SUN + 1]
    k = C[C_K]
    # Counters instead of a modulo per pass: no step jumps a multiple of coarse (a coarse step ends
    # on one, a step cut short by k_stop before it), and anchors and sample ticks are such multiples
    # (the scenario's rule), so k meets each of them exactly.
    anchor_ticks = REANCHOR_STEPS * coarse
    next_anchor = k + (anchor_ticks - k % anchor_ticks) % anchor_ticks
    next_sample = k + (sample_ticks - k % sample_ticks) % sample_ticks
    phase = k % coarse
    # A dense step (the loops closed, no valve open): one RK4 step back onto the coarse grid, the
    # ticks inside it sampled on its interpolant. While k < dense_end, tick k lies inside the step
    # that started at tick d_k0 in state x (not advanced until the step is taken) and ends in x1d.
    dense_end = -1
    d_k0, d_nt, d_h = 0, 1, Tc
    f0d, x1d, f1d = x, x, x
    trig0d, trig1d, trig_i, H1d = trig_c, trig_c, trig_c, H
    hgd = (0.0, 0.0, 0.0)
    ct0, st0 = sun_c, sun_s
    ct, st = sun_c, sun_s
    while True:
        if k >= k_stop and k < k_total:
            break  # tick k belongs to the next chunk: every tick is processed exactly once
        t = k * Tc
        inside = k < dense_end
        # 1-2. truth environment, sensors, commands due, flight software
        if inside:
            ca, sa = rotate(trig_i[0], trig_i[1], rot_tick[0], rot_tick[1])
            cb, sb = rotate(trig_i[2], trig_i[3], rot_tick[2], rot_tick[3])
            trig_i = (ca, sa, cb, sb)
            n0, n1, n2 = nadir_from_trig(ca, sa, cb, sb, orb)
            ct, st = rotate(ct, st, sun_c_fine[0], sun_c_fine[1])
            xs = hermite_state(x, f0d, x1d, f1d, (k - d_k0) / d_nt, d_h)
        else:
            if trig_k == k:
                n0, n1, n2 = nadir_from_trig(trig_c[0], trig_c[1], trig_c[2], trig_c[3], orb)
            else:
                n0, n1, n2 = nadir_I(t, orb)
            if sun_k == k and k != next_anchor:
                ct, st = sun_c, sun_s
            else:
                th = orb[ORB_THETA0] + orb[ORB_THETA_RATE] * t
                ct, st = math.cos(th), math.sin(th)
            xs = x
        meas, flip = tick_inputs(
            k, t, xs, n0, n1, n2, ct, st, cos_g, sin_g, noisy, S, F, P, PI, LAW, CMD, orb, eph, NK, Z, EV, C
        )
        if inside:
            quiet = F[F_RELAY] == 0.0 and F[F_RELAY + 1] == 0.0 and F[F_RELAY + 2] == 0.0
            held = quiet and F[F_ACTIVE] > 0.5 and not flip and k != next_sample
            if held:
                k += 1
                phase += 1
                if phase >= coarse:
                    phase -= coarse
                if k < dense_end:
                    continue
                m = d_nt  # the step is taken as integrated
                x, trig, hg, H = x1d, trig1d, hgd, H1d
            else:
                # Tick k needs the truth itself (a valve opens, an interval edge, a sample) or ends
                # the closed loops (the flight software then samples at the coarse rate again): the
                # step is cut here, integrated again from its start to tick k.
                m = k - d_k0
                x, trig, hg, H = free_step(
                    x, m * Tc, trig0d, half_step_rotation(m * Tc, orb), orb, principal, I_diag, coef, I_B, Iinv_B, H
                )
            for j in range(3):
                S[S_HGG + j] += hg[j]
            trig_k, trig_c, next_anchor, sun_c, sun_s = end_step(
                S, d_k0, m, m * Tc, x, trig, ct0, st0, trig_k, trig_c, next_anchor, anchor_ticks, coarse,
                sun_c_coarse, sun_c_fine, orb,
            )  # fmt: skip
            dense_end = -1
            C[C_K] = k
            status = check_state(x, P[P_MAX_RATE])
            if status != STATUS_OK:
                C[C_STATUS] = status
                return status
            if held:
                sun_k = k
                continue
            sun_k = -1  # the pass at tick k goes on with the Sun its sensors saw (ct, st)
        if flip:
            interval_edge(IV, C, F[F_INTERVAL] > 0.5, t, x, S, A)
        # 3. telemetry: truth, measurements and the flight software's outputs of this same sample
        if k == next_sample:
            record(REC, C, t, x, meas, S, F, A, eph, sample_ticks * Tc, rec_rows)
            next_sample += sample_ticks
        if k >= k_total:
            break
        # 4. valves: commands -> on-windows over the next step
        cmd3 = (F[F_RELAY], F[F_RELAY + 1], F[F_RELAY + 2])
        fine = F[F_ACTIVE] > 0.5 or A[A_SIGN] != 0.0 or A[A_SIGN + 1] != 0.0 or A[A_SIGN + 2] != 0.0
        nt = 1 if fine else coarse - phase  # back onto the coarse grid, then coarse steps
        nt = min(nt, k_stop - k)
        h = nt * Tc
        # 5. integrate [t, t + h], split at valve closings
        sg0, sg1, sg2, d0, d1, d2 = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        if fine:
            sg0, sg1, sg2, d0, d1, d2 = valve_update(t, h, cmd3, P, A, EV, C)
        if sg0 != 0.0 or sg1 != 0.0 or sg2 != 0.0:
            t_seg = 0.0
            while t_seg < h:
                t_next = h
                if sg0 != 0.0 and t_seg < d0 < t_next:
                    t_next = d0
                if sg1 != 0.0 and t_seg < d1 < t_next:
                    t_next = d1
                if sg2 != 0.0 and t_seg < d2 < t_next:
                    t_next = d2
                on = (
                    sg0 if d0 > t_seg else 0.0,
                    sg1 if d1 > t_seg else 0.0,
                    sg2 if d2 > t_seg else 0.0,
                )
                tx, ty, tz = couple_torque_B(on, P)
                hs = t_next - t_seg
                if t_seg == 0.0 and trig_k == k:
                    trig = trig_c
                else:
                    trig = orbit_trig(t + t_seg, orb)
                rot = rot_fine if hs == Tc else half_step_rotation(hs, orb)
                if principal:
                    x, trig, hg, ht, H = rk4_step_principal(x, hs, trig, rot, orb, I_diag, coef, H, tx, ty, tz)
                else:
                    x, trig, hg, ht = rk4_step(x, hs, trig, rot, orb, I_B, Iinv_B, tx, ty, tz, True)
                for j in range(3):
                    S[S_HGG + j] += hg[j]
                    S[S_HTHR + j] += ht[j]
                t_seg = t_next
        else:
            # No valve open over the step (a coast, or a control tick that fires nothing): one
            # torque-free step; equal steps reuse the end-of-step orbit trig. With the loops closed
            # it is a dense step: back onto the coarse grid, its ticks sampled on the interpolant.
            if trig_k == k:
                trig0 = trig_c
            else:
                trig0 = orbit_trig(t, orb)
            to_grid = min(coarse - phase, k_stop - k)
            dense = fine and dense_steps and to_grid > 1
            if dense:
                nt = to_grid
                h = nt * Tc
            rot = rot_coarse if nt == coarse else (rot_fine if nt == 1 else half_step_rotation(h, orb))
            xn, trig, hg, Hn = free_step(x, h, trig0, rot, orb, principal, I_diag, coef, I_B, Iinv_B, H)
            if dense:
                d_k0, d_nt, d_h = k, nt, h
                x1d, trig0d, trig1d, trig_i, H1d, hgd = xn, trig0, trig, trig0, Hn, hg
                f0d = free_rate(x, trig0, orb, principal, coef, I_B, Iinv_B)
                f1d = free_rate(xn, trig, orb, principal, coef, I_B, Iinv_B)
                ct0, st0 = ct, st
                dense_end = k + nt
                k += 1
                phase += 1
                if phase >= coarse:
                    phase -= coarse
                continue
            x, H = xn, Hn
            for j in range(3):
                S[S_HGG + j] += hg[j]
        trig_k, trig_c, next_anchor, sun_c, sun_s = end_step(
            S, k, nt, h, x, trig, ct, st, trig_k, trig_c, next_anchor, anchor_ticks, coarse, sun_c_coarse,
            sun_c_fine, orb,
        )  # fmt: skip
        sun_k = k + nt
        k += nt
        phase += nt
        if phase >= coarse:
            phase -= coarse
        C[C_K] = k
        status = check_state(x, P[P_MAX_RATE])
        if status != STATUS_OK:
            C[C_STATUS] = status
            return status
    C[C_K] = k
    return STATUS_OK
