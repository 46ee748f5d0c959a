"""The compiled simulation loop (42's SimStep), one pass per flight-software sample, as in Fig. 3:

    environment -> sense -> flight software (estimate, decide, law, modulate) -> record -> actuate -> integrate

At tick k (t = k * Tc, never accumulated) a pass takes the truth environment (orbit, Sun, shadow,
engine/core/environment.py), the sensors (engine/core/sensors.py), the commands due and the flight
software (engine/core/fsw/), which sees only the measurements, ground uplinks and its own memory and
sets the thruster commands; then a telemetry sample when k is a sample tick (engine/core/record.py;
the run's last tick is processed up to here), the valves (engine/core/actuators.py), which turn
commands into on-windows honouring the minimum pulse, and RK4 over the next step with the torque
held, split exactly where a valve closes inside it (engine/core/integrators.py).

The step is one tick while a valve is open, else back onto the grid of ``coarse`` ticks. With the
loops open the flight software samples at that rate (arming and zero-crossing checks only). With the
loops closed it samples every tick: inside such a dense step (no valve open, the gravity gradient the
only torque) the environment, sensors and flight software run at each tick on the step's interpolant,
and a tick that needs the truth itself (a valve opens, an interval edge, a sample, the loops open)
cuts the step there (docs/paper-notes.md, "Dense steps").

All mutable state lives in arrays, so a run can be split into chunks (progress, cancellation). The
values carried from pass to pass travel in registers as named tuples (:class:`Clock`,
:class:`DenseStep`); S gets them at every pass too (a chunk can end at any pass), but is not read
back: a store and a load per value sat on the step-to-step dependency chain.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from engine.core.actuators import couple_torque_B, valve_update
from engine.core.dynamics import Principal3, principal_coefficients
from engine.core.environment import (
    half_step_rotation,
    nadir_from_trig,
    nadir_I,
    orbit_trig,
    rotate,
    shadow,
    sun_I,
)
from engine.core.events import emit
from engine.core.frames import Inertia9
from engine.core.fsw.commands import apply_command
from engine.core.fsw.step import fsw_step
from engine.core.integrators import (
    REANCHOR_STEPS,
    State7,
    Trig4,
    Vec3,
    check_state,
    free_rate,
    free_step,
    hermite_state,
    momentum_I,
    rk4_step,
    rk4_step_principal,
)
from engine.core.jit import inline_kernel, loop_kernel
from engine.core.layout import (
    A_SIGN,
    C_CMD,
    C_K,
    C_STATUS,
    CMD_A,
    CMD_GROUND,
    CMD_TICK,
    CMD_TYPE,
    EV_ECLIPSE_IN,
    EV_ECLIPSE_OUT,
    F_ACTIVE,
    F_INTERVAL,
    F_RELAY,
    ORB_GAMMA,
    ORB_THETA0,
    ORB_THETA_RATE,
    P_MAX_RATE,
    P_TC,
    PI_COARSE_TICKS,
    PI_DENSE,
    PI_K_TOTAL,
    PI_NOISE,
    PI_REC_MASK,
    PI_SAMPLE_TICKS,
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
    STATUS_OK,
)
from engine.core.noise import tick_normals
from engine.core.record import interval_edge, record
from engine.core.sensors import Measurement, sense, star_tracker_uplink


class Constants(NamedTuple):
    """What a run's loop derives once from P, PI, the orbit and the inertia."""

    tick_s: float  # [s] Tc
    coarse: int  # ticks per step while the loops are open
    sample_ticks: int  # ticks per telemetry sample
    rec_rows: int  # bit mask of the REC rows written
    noisy: bool  # any noise source on
    dense_steps: bool  # dense steps while the loops are closed
    k_total: int  # the run's last tick
    anchor_ticks: int  # ticks between exact evaluations of the orbit and Sun trig
    rot_coarse: Trig4  # half_step_rotation of a coarse step, ...
    rot_fine: Trig4  # ... of a tick, ...
    rot_tick: Trig4  # ... of two ticks: cos/sin of a whole tick's orbit angles
    cos_g: float  # cos/sin of the obliquity
    sin_g: float
    sun_coarse: tuple[float, float]  # cos/sin of the Sun's motion over a coarse step ...
    sun_fine: tuple[float, float]  # ... and over a tick
    principal: bool  # no products of inertia: Eq. 6 with Eq. A8, half the arithmetic of the full tensor
    I_diag: Principal3  # [kg·m²]
    coef: Principal3  # engine.core.dynamics.principal_coefficients
    I_B: Inertia9  # [kg·m²]
    Iinv_B: Inertia9


class Clock(NamedTuple):
    """The tick and the caches that ride along it.

    Counters instead of a modulo per pass: no step jumps a multiple of coarse (a coarse step ends on
    one, a step cut short by k_stop before it), and anchors and sample ticks are such multiples (the
    scenario's rule), so k meets each of them exactly.
    """

    k: int  # the tick of the pass
    phase: int  # k mod coarse
    next_anchor: int  # next tick at which the orbit and Sun trig are evaluated exactly
    next_sample: int  # next telemetry sample tick
    trig_k: int  # tick of the cached orbit trig (-1: none)
    trig_c: Trig4  # the cached cos/sin alpha, cos/sin beta
    sun_k: int  # tick of the cached Sun cos/sin (-1: none)
    sun_c: float
    sun_s: float


class DenseStep(NamedTuple):
    """One RK4 step back onto the coarse grid with the loops closed and no valve open, its ticks
    sampled on its interpolant. While k < end, tick k lies inside the step that started at tick k0
    in the loop's state x (not advanced until the step is taken) and ends in x1."""

    end: int  # the tick it ends at (-1: none open)
    k0: int
    nt: int  # its ticks
    h: float  # [s]
    f0: State7  # the state's derivative at the start, ...
    x1: State7  # ... the state at the end ...
    f1: State7  # ... and its derivative there
    trig0: Trig4  # orbit trig at the start, ...
    trig1: Trig4  # ... at the end, ...
    trig_i: Trig4  # ... and at the tick sampled
    H1: Vec3  # principal-axes momentum at the end [N·m·s]
    hg: Vec3  # gravity-gradient impulse over the step [N·m·s]
    ct0: float  # cos/sin of the Sun angle at the start
    st0: float


@inline_kernel
def constants(P: np.ndarray, PI: np.ndarray, orb: np.ndarray, I_B: Inertia9, Iinv_B: Inertia9) -> Constants:
    """The run's :class:`Constants`."""
    Tc = P[P_TC]
    coarse = PI[PI_COARSE_TICKS]
    return Constants(
        Tc, coarse, PI[PI_SAMPLE_TICKS], PI[PI_REC_MASK], PI[PI_NOISE] == 1, PI[PI_DENSE] == 1, PI[PI_K_TOTAL],
        REANCHOR_STEPS * coarse, half_step_rotation(coarse * Tc, orb), half_step_rotation(Tc, orb),
        half_step_rotation(2.0 * Tc, orb), math.cos(orb[ORB_GAMMA]), math.sin(orb[ORB_GAMMA]),
        (math.cos(orb[ORB_THETA_RATE] * coarse * Tc), math.sin(orb[ORB_THETA_RATE] * coarse * Tc)),
        (math.cos(orb[ORB_THETA_RATE] * Tc), math.sin(orb[ORB_THETA_RATE] * Tc)),
        I_B[1] == 0.0 and I_B[2] == 0.0 and I_B[5] == 0.0, (I_B[0], I_B[4], I_B[8]),
        principal_coefficients(I_B[0], I_B[4], I_B[8]), I_B, Iinv_B,
    )  # fmt: skip


@inline_kernel
def start_clock(k: int, S: np.ndarray, K: Constants) -> Clock:
    """The :class:`Clock` at tick k, its caches as S left them."""
    anchor, sample = K.anchor_ticks, K.sample_ticks
    return Clock(
        k, k % K.coarse, k + (anchor - k % anchor) % anchor, k + (sample - k % sample) % sample, int(S[S_TRIG_K]),
        (S[S_TRIG], S[S_TRIG + 1], S[S_TRIG + 2], S[S_TRIG + 3]), int(S[S_SUN_K]), S[S_SUN], S[S_SUN + 1],
    )  # fmt: skip


@inline_kernel
def advance(c: Clock, nt: int, K: Constants) -> Clock:
    """The clock nt ticks on (nt never jumps past the coarse grid)."""
    phase = c.phase + nt
    if phase >= K.coarse:
        phase -= K.coarse
    return Clock(c.k + nt, phase, c.next_anchor, c.next_sample, c.trig_k, c.trig_c, c.sun_k, c.sun_c, c.sun_s)


@inline_kernel
def sampled(c: Clock, K: Constants) -> Clock:
    """The clock once the sample at its tick is recorded."""
    next_sample = c.next_sample + K.sample_ticks
    return Clock(c.k, c.phase, c.next_anchor, next_sample, c.trig_k, c.trig_c, c.sun_k, c.sun_c, c.sun_s)


@inline_kernel
def no_dense_step(x: State7, H: Vec3, c: Clock, K: Constants) -> DenseStep:
    """No dense step open (its other fields only fix the types)."""
    return DenseStep(-1, 0, 1, K.tick_s, x, x, x, c.trig_c, c.trig_c, c.trig_c, H, (0.0, 0.0, 0.0), c.sun_c, c.sun_s)


@inline_kernel
def environment(k: int, t: float, c: Clock, orb: np.ndarray) -> tuple[float, float, float, float, float]:
    """The nadir in frame I and cos/sin of the Sun angle at tick k, from the caches when they hold it."""
    if c.trig_k == k:
        n0, n1, n2 = nadir_from_trig(c.trig_c[0], c.trig_c[1], c.trig_c[2], c.trig_c[3], orb)
    else:
        n0, n1, n2 = nadir_I(t, orb)
    if c.sun_k == k and k != c.next_anchor:
        ct, st = c.sun_c, c.sun_s
    else:
        th = orb[ORB_THETA0] + orb[ORB_THETA_RATE] * t
        ct, st = math.cos(th), math.sin(th)
    return n0, n1, n2, ct, st


@inline_kernel
def dense_environment(
    d: DenseStep, x: State7, k: int, ct: float, st: float, orb: np.ndarray, K: Constants
) -> tuple[DenseStep, State7, float, float, float, float, float]:
    """:func:`environment` at tick k inside a dense step, each a tick on from the last by angle
    addition, and the state there on the step's interpolant: (the step, x, nadir, cos/sin Sun)."""
    ca, sa = rotate(d.trig_i[0], d.trig_i[1], K.rot_tick[0], K.rot_tick[1])
    cb, sb = rotate(d.trig_i[2], d.trig_i[3], K.rot_tick[2], K.rot_tick[3])
    n0, n1, n2 = nadir_from_trig(ca, sa, cb, sb, orb)
    ct, st = rotate(ct, st, K.sun_fine[0], K.sun_fine[1])
    xs = hermite_state(x, d.f0, d.x1, d.f1, (k - d.k0) / d.nt, d.h)
    d = DenseStep(
        d.end, d.k0, d.nt, d.h, d.f0, d.x1, d.f1, d.trig0, d.trig1, (ca, sa, cb, sb), d.H1, d.hg, d.ct0, d.st0
    )
    return d, xs, n0, n1, n2, ct, st


@inline_kernel
def measure(
    k: int, t: float, x: State7, n: Vec3, ct: float, st: float, K: Constants, S: np.ndarray, P: np.ndarray,
    orb: np.ndarray, NK: np.ndarray, Z: np.ndarray, EV: np.ndarray, C: np.ndarray,
) -> Measurement:  # fmt: skip
    """The Earth shadow (its crossings logged) and every sensor at tick k, on the truth x at t [s]."""
    s0, s1, s2 = sun_I(ct, st, K.cos_g, K.sin_g)
    sh = shadow(n[0], n[1], n[2], s0, s1, s2, orb)
    eclipse = sh < 0.0
    t_prev = S[S_SHADOW_T]
    if k > 0 and eclipse != (S[S_ECL] > 0.5):
        frac = S[S_SHADOW] / (S[S_SHADOW] - sh)  # linear interpolation of the crossing
        emit(EV, C, EV_ECLIPSE_IN if eclipse else EV_ECLIPSE_OUT, t_prev + frac * (t - t_prev), -1, 0, 0.0)
    S[S_ECL] = 1.0 if eclipse else 0.0
    S[S_SHADOW] = sh
    S[S_SHADOW_T] = t
    if K.noisy:
        tick_normals(k, NK, Z)
    return sense(x, s0, s1, s2, eclipse, t - t_prev if k > 0 else 0.0, P, Z, S)


@inline_kernel
def uplink(
    k: int, t: float, x: State7, CMD: np.ndarray, S: np.ndarray, F: np.ndarray, P: np.ndarray, LAW: np.ndarray,
    eph: np.ndarray, EV: np.ndarray, C: np.ndarray,
) -> None:  # fmt: skip
    """The time-tagged commands due at tick k, a ground update with the star tracker's attitude."""
    while C[C_CMD] < CMD.shape[0] and CMD[C[C_CMD], CMD_TICK] <= k:
        cmd = CMD[C[C_CMD]]
        uq = (x[0], x[1], x[2], x[3])
        if int(cmd[CMD_TYPE]) == CMD_GROUND:
            uq = star_tracker_uplink(x, cmd[CMD_A], cmd[CMD_A + 2], cmd[CMD_A + 3], cmd[CMD_A + 4])
        apply_command(cmd, t, uq, (S[S_GBIAS], S[S_GBIAS + 1], S[S_GBIAS + 2]), F, P, LAW, eph, EV, C)
        C[C_CMD] += 1


@inline_kernel
def flight_software(
    t: float, meas: Measurement, F: np.ndarray, P: np.ndarray, PI: np.ndarray, LAW: np.ndarray, eph: np.ndarray,
    EV: np.ndarray, C: np.ndarray,
) -> bool:  # fmt: skip
    """The flight software's sample (estimate, decide, law, modulate); whether it opened or closed an interval."""
    was_in_interval = F[F_INTERVAL] > 0.5
    fsw_step(t, meas, F, P, PI, LAW, eph, EV, C)
    return (F[F_INTERVAL] > 0.5) != was_in_interval


@inline_kernel
def end_step(
    S: np.ndarray, c: Clock, k: int, nt: int, h: float, x: State7, trig: Trig4, ct: float, st: float,
    orb: np.ndarray, K: Constants,
) -> Clock:  # fmt: skip
    """The clock's caches after a step of nt ticks (h [s]) from tick k that ended in state x, orbit trig
    ``trig``, the Sun's cos/sin at k being (ct, st); S gets them and the state. The tick is not advanced."""
    next_anchor, trig_k, trig_c = c.next_anchor, c.trig_k, c.trig_c
    # Re-anchor the cached orbit trig from the integer tick now and then (rounding drift).
    if k + nt > next_anchor:
        next_anchor += K.anchor_ticks
    if k + nt != next_anchor:
        trig_k = k + nt
        trig_c = trig
        S[S_TRIG_K] = trig_k
        for j in range(4):
            S[S_TRIG + j] = trig[j]
    for j in range(7):
        S[S_X + j] = x[j]
    # The Sun's angle at the next sample by angle addition (it moves ~1e-7 rad/s).
    if nt == K.coarse:
        cdt, sdt = K.sun_coarse
    elif nt == 1:
        cdt, sdt = K.sun_fine
    else:
        dth = orb[ORB_THETA_RATE] * h
        cdt, sdt = math.cos(dth), math.sin(dth)
    sun_c, sun_s = ct * cdt - st * sdt, st * cdt + ct * sdt
    S[S_SUN], S[S_SUN + 1] = sun_c, sun_s
    S[S_SUN_K] = k + nt
    return Clock(c.k, c.phase, next_anchor, c.next_sample, trig_k, trig_c, k + nt, sun_c, sun_s)


@inline_kernel
def checked(x: State7, k: int, P: np.ndarray, C: np.ndarray) -> int:
    """The state's status at tick k (engine.core.integrators.check_state), stored in C with the tick."""
    C[C_K] = k
    status = check_state(x, P[P_MAX_RATE])
    if status != STATUS_OK:
        C[C_STATUS] = status
    return status


@inline_kernel
def holds(F: np.ndarray, flip: bool, c: Clock) -> bool:
    """Whether the dense step can go on past tick c.k: no valve asked for, the loops still closed,
    no interval edge, no telemetry sample."""
    quiet = F[F_RELAY] == 0.0 and F[F_RELAY + 1] == 0.0 and F[F_RELAY + 2] == 0.0
    return quiet and F[F_ACTIVE] > 0.5 and not flip and c.k != c.next_sample


@inline_kernel
def close_dense_step(
    d: DenseStep, held: bool, x: State7, H: Vec3, c: Clock, S: np.ndarray, orb: np.ndarray, K: Constants
) -> tuple[State7, Vec3, Clock]:
    """End the dense step at tick c.k: taken as integrated (``held``: it ran to its end), else cut there
    and integrated again from its start. Returns the state, momentum and clock at c.k."""
    m = c.k - d.k0
    if held:
        x, trig, hg, H = d.x1, d.trig1, d.hg, d.H1
    else:
        x, trig, hg, H = free_step(
            x, m * K.tick_s, d.trig0, half_step_rotation(m * K.tick_s, orb), orb, K.principal, K.I_diag, K.coef,
            K.I_B, K.Iinv_B, H,
        )  # fmt: skip
    for j in range(3):
        S[S_HGG + j] += hg[j]
    c = end_step(S, c, d.k0, m, m * K.tick_s, x, trig, d.ct0, d.st0, orb, K)
    if not held:  # the pass at tick k goes on with the Sun its sensors saw (ct, st)
        c = Clock(c.k, c.phase, c.next_anchor, c.next_sample, c.trig_k, c.trig_c, -1, c.sun_c, c.sun_s)
    return x, H, c


@inline_kernel
def coast(
    x: State7, H: Vec3, h: float, nt: int, trig0: Trig4, orb: np.ndarray, K: Constants
) -> tuple[State7, Trig4, Vec3, Vec3]:
    """One torque-free RK4 step of nt ticks (h [s]) from orbit trig ``trig0``: (x, trig, hg, H) at its end."""
    rot = K.rot_coarse if nt == K.coarse else (K.rot_fine if nt == 1 else half_step_rotation(h, orb))
    return free_step(x, h, trig0, rot, orb, K.principal, K.I_diag, K.coef, K.I_B, K.Iinv_B, H)


@inline_kernel
def open_dense_step(
    x: State7, H: Vec3, k: int, nt: int, trig0: Trig4, ct: float, st: float, orb: np.ndarray, K: Constants
) -> DenseStep:
    """Integrate a dense step of nt ticks from tick k (state x, orbit trig trig0, Sun cos/sin ct, st)."""
    h = nt * K.tick_s
    xn, trig, hg, Hn = coast(x, H, h, nt, trig0, orb, K)
    f0 = free_rate(x, trig0, orb, K.principal, K.coef, K.I_B, K.Iinv_B)
    f1 = free_rate(xn, trig, orb, K.principal, K.coef, K.I_B, K.Iinv_B)
    return DenseStep(k + nt, k, nt, h, f0, xn, f1, trig0, trig, trig0, Hn, hg, ct, st)


@inline_kernel
def thrust(
    x: State7, H: Vec3, t: float, h: float, valves: tuple[float, float, float, float, float, float], c: Clock,
    S: np.ndarray, P: np.ndarray, orb: np.ndarray, K: Constants,
) -> tuple[State7, Vec3, Trig4]:  # fmt: skip
    """RK4 over [t, t + h] with the valves open, split where one closes (``valves``: each axis's sign and
    open time from t [s]); the impulses go to S. Returns the state, momentum and orbit trig at t + h."""
    sg0, sg1, sg2, d0, d1, d2 = valves
    trig = c.trig_c
    t_seg = 0.0
    while t_seg < h:
        t_next = h
        if sg0 != 0.0 and t_seg < d0 < t_next:
            t_next = d0
        if sg1 != 0.0 and t_seg < d1 < t_next:
            t_next = d1
        if sg2 != 0.0 and t_seg < d2 < t_next:
            t_next = d2
        on = (sg0 if d0 > t_seg else 0.0, sg1 if d1 > t_seg else 0.0, sg2 if d2 > t_seg else 0.0)
        tx, ty, tz = couple_torque_B(on, P)
        hs = t_next - t_seg
        trig = c.trig_c if t_seg == 0.0 and c.trig_k == c.k else orbit_trig(t + t_seg, orb)
        rot = K.rot_fine if hs == K.tick_s else half_step_rotation(hs, orb)
        if K.principal:
            x, trig, hg, ht, H = rk4_step_principal(x, hs, trig, rot, orb, K.I_diag, K.coef, H, tx, ty, tz)
        else:
            x, trig, hg, ht = rk4_step(x, hs, trig, rot, orb, K.I_B, K.Iinv_B, tx, ty, tz, True)
        for j in range(3):
            S[S_HGG + j] += hg[j]
            S[S_HTHR + j] += ht[j]
        t_seg = t_next
    return x, H, trig


@loop_kernel
def run_chunk(
    S: np.ndarray, F: np.ndarray, A: np.ndarray, C: np.ndarray, P: np.ndarray, PI: np.ndarray, LAW: np.ndarray,
    CMD: np.ndarray, orb: np.ndarray, eph: np.ndarray, I_B: Inertia9, Iinv_B: Inertia9, NK: np.ndarray,
    Z: np.ndarray, k_stop: int, REC: np.ndarray, EV: np.ndarray, IV: np.ndarray,
) -> int:  # fmt: skip
    """Advance the run from tick ``C[C_K]`` to ``k_stop`` (at most the run's last tick); returns the status.

    S truth, F flight-software memory, A valves, C counters (engine/core/layout.py); P, PI, LAW, CMD,
    orb, eph the run's parameters; ``NK``: the noise's round keys (engine.core.noise.round_keys);
    ``Z``: the NZ_WIDTH unit normals of the tick being processed, drawn at each tick visited when
    ``PI[PI_NOISE]`` (zeros otherwise); REC, EV, IV the telemetry, event and interval records.
    """
    K = constants(P, PI, orb, I_B, Iinv_B)
    x = (S[S_X], S[S_X + 1], S[S_X + 2], S[S_X + 3], S[S_X + 4], S[S_X + 5], S[S_X + 6])
    H = momentum_I(x, K.I_diag)
    c = start_clock(C[C_K], S, K)
    d = no_dense_step(x, H, c, K)
    ct, st = c.sun_c, c.sun_s
    while True:
        k = c.k
        if k >= k_stop and k < K.k_total:
            break  # tick k belongs to the next chunk: every tick is processed exactly once
        t = k * K.tick_s
        inside = k < d.end
        if inside:
            d, xs, n0, n1, n2, ct, st = dense_environment(d, x, k, ct, st, orb, K)
        else:
            n0, n1, n2, ct, st = environment(k, t, c, orb)
            xs = x
        meas = measure(k, t, xs, (n0, n1, n2), ct, st, K, S, P, orb, NK, Z, EV, C)
        uplink(k, t, xs, CMD, S, F, P, LAW, eph, EV, C)
        flip = flight_software(t, meas, F, P, PI, LAW, eph, EV, C)
        if inside:
            held = holds(F, flip, c)
            if held:
                c = advance(c, 1, K)
                if c.k < d.end:
                    continue
            x, H, c = close_dense_step(d, held, x, H, c, S, orb, K)
            d = no_dense_step(x, H, c, K)
            status = checked(x, c.k, P, C)
            if status != STATUS_OK:
                return status
            if held:
                continue
        if flip:
            interval_edge(IV, C, F[F_INTERVAL] > 0.5, t, x, S, A)
        if k == c.next_sample:
            record(REC, C, t, x, meas, S, F, A, eph, K.sample_ticks * K.tick_s, K.rec_rows)
            c = sampled(c, K)
        if k >= K.k_total:
            break
        # actuate: the valves turn the commands into on-windows over the next step
        fine = F[F_ACTIVE] > 0.5 or A[A_SIGN] != 0.0 or A[A_SIGN + 1] != 0.0 or A[A_SIGN + 2] != 0.0
        nt = min(1 if fine else K.coarse - c.phase, k_stop - k)  # back onto the coarse grid, then coarse
        h = nt * K.tick_s
        valves = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        if fine:
            valves = valve_update(t, h, (F[F_RELAY], F[F_RELAY + 1], F[F_RELAY + 2]), P, A, EV, C)
        # integrate [t, t + h]
        if valves[0] != 0.0 or valves[1] != 0.0 or valves[2] != 0.0:
            x, H, trig = thrust(x, H, t, h, valves, c, S, P, orb, K)
        else:
            # No valve open: one torque-free step (equal steps reuse the end trig); loops closed: a dense step.
            trig0 = c.trig_c if c.trig_k == k else orbit_trig(t, orb)
            to_grid = min(K.coarse - c.phase, k_stop - k)
            if fine and K.dense_steps and to_grid > 1:
                d = open_dense_step(x, H, k, to_grid, trig0, ct, st, orb, K)
                c = advance(c, 1, K)
                continue
            x, trig, hg, H = coast(x, H, h, nt, trig0, orb, K)
            for j in range(3):
                S[S_HGG + j] += hg[j]
        c = advance(end_step(S, c, k, nt, h, x, trig, ct, st, orb, K), nt, K)
        status = checked(x, c.k, P, C)
        if status != STATUS_OK:
            return status
    C[C_K] = c.k
    return STATUS_OK
