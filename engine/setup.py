"""Scenario (units at the edge) -> the SI arrays of the compiled loop, converted once, here."""

from __future__ import annotations

import functools
import math

import numpy as np

from engine.analysis.attitude import dcm_from_euler_pry
from engine.analysis.orbit import CircularOrbit, dcm_iI
from engine.arrays import RunArrays
from engine.constants import G0_M_S2
from engine.core import layout as L
from engine.core.dynamics import inertia9
from engine.core.frames import quat_from_dcm
from engine.core.fsw.modes import enter_mode
from engine.core.layout import (
    A_SIZE,
    C_SIZE,
    EPH_COS_GAMMA,
    EPH_GAMMA,
    EPH_SIN_GAMMA,
    EPH_SIZE,
    EPH_THETA0,
    EPH_THETA_RATE,
    F_ACQ_TIMER,
    F_EY_PREV,
    F_MODE,
    F_OFFSET,
    F_OFFSET_AZ,
    F_QEST,
    F_SIZE,
    F_SUN_PREV,
    F_SUNRISE,
    F_T_PREV,
    S_GBIAS,
    S_SIZE,
    S_SUN_K,
    S_TRIG_K,
    S_X,
)
from engine.core.noise import round_keys
from engine.metrics import computed_channels
from engine.telemetry import record_mask
from schemas.scenario import AxisLaw, GainCommand, GroundUpdateCommand, ModeCommand, OffsetCommand, Scenario
from schemas.units import DEG, RPM_RAD_S


def ticks(value_s: float, tick_s: float) -> int:
    """Whole ticks in a time [s] that the scenario schema has already checked to be a multiple."""
    return round(value_s / tick_s)


def orbit_of(scenario: Scenario) -> CircularOrbit:
    o = scenario.orbit
    return CircularOrbit.from_altitude(
        o.altitude_m,
        o.inclination_deg * DEG,
        o.node_deg * DEG,
        o.arg_latitude_deg * DEG,
        o.sun_angle_deg * DEG,
        j2_regression=o.j2_regression,
        sun_motion=o.sun_motion,
        gamma_rad=o.obliquity_deg * DEG,
    )


def orbit_vector(orbit: CircularOrbit) -> np.ndarray:
    orb = np.zeros(L.ORB_SIZE)
    orb[L.ORB_RADIUS] = orbit.radius_m
    orb[L.ORB_N] = orbit.mean_motion_rad_s
    orb[L.ORB_ALPHA0] = orbit.alpha0_rad
    orb[L.ORB_BETA0] = orbit.beta0_rad
    orb[L.ORB_BETA_RATE] = orbit.beta_rate_rad_s
    orb[L.ORB_THETA0] = orbit.theta_s0_rad
    orb[L.ORB_THETA_RATE] = orbit.theta_s_rate_rad_s
    orb[L.ORB_XI] = orbit.inclination_rad
    orb[L.ORB_GAMMA] = orbit.gamma_rad
    orb[L.ORB_K] = orbit.K_rad_s2
    orb[L.ORB_R_BODY] = orbit.r_body_m
    orb[L.ORB_COS_XI] = math.cos(orbit.inclination_rad)
    orb[L.ORB_SIN_XI] = math.sin(orbit.inclination_rad)
    return orb


def inertia_tensor(scenario: Scenario) -> np.ndarray:
    Ixx, Iyy, Izz = scenario.spacecraft.inertia_kg_m2
    Ixy, Ixz, Iyz = scenario.spacecraft.products_kg_m2
    return np.array([[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]], dtype=float)


def initial_state(scenario: Scenario, orbit: CircularOrbit) -> np.ndarray:
    """x0 = [q_BI, omega_BI_B]: the Eq. 2 attitude relative to frame i at t = 0, composed with i from I."""
    ini = scenario.initial
    dcm_Bi = dcm_from_euler_pry(ini.pitch_deg * DEG, ini.roll_deg * DEG, ini.yaw_deg * DEG)
    dcm_BI = dcm_Bi @ dcm_iI(orbit.theta_s0_rad, orbit.gamma_rad)
    q = quat_from_dcm(dcm_BI)
    wx, wy = (v * DEG for v in ini.transverse_rates_deg_s)
    return np.array([*q, wx, wy, ini.spin_rate_rpm * RPM_RAD_S])


@functools.lru_cache(maxsize=256)
def last_sunrise_before_start(orbit: CircularOrbit) -> float:
    """The ground-loaded sunrise reference [s]: the last shadow exit at or before t = 0.

    Without any eclipse the clock is referenced to t = 0. Cached: the members of a sweep mostly
    share their orbit, and the search is most of a run's set-up time.
    """
    crossings = orbit.shadow_crossings(-1.05 * orbit.period_s, 0.0, step_s=5.0)
    sunrises = [t for t, kind in crossings if kind == "sunrise"]
    return sunrises[-1] if sunrises else 0.0


def _law_row(law: AxisLaw) -> list[float]:
    limit = math.inf if law.error_limit_deg is None else law.error_limit_deg * DEG
    return [law.deadzone_deg * DEG, law.position_gain, law.rate_gain_s, law.hysteresis_pct / 100.0, limit]


def buffer_rows(k_total: int, sample_ticks: int) -> tuple[int, int]:
    """Rows of the telemetry and event buffers of a run of ``k_total`` ticks."""
    return k_total // sample_ticks + 1, min(2_000_000, k_total // 2 + 10_000)


def buffer_bytes(scenario: Scenario) -> int:
    """Memory of a run's telemetry and event buffers [bytes]."""
    s = scenario
    return buffer_bytes_for(s.duration_s, s.control.control_period_s, s.telemetry.sample_interval_s)


def buffer_bytes_for(duration_s: float, control_period_s: float, sample_interval_s: float) -> int:
    """:func:`buffer_bytes` from the three numbers it depends on [bytes]."""
    n_rec, n_ev = buffer_rows(ticks(duration_s, control_period_s), ticks(sample_interval_s, control_period_s))
    return 8 * (n_rec * L.REC_WIDTH + n_ev * L.EV_WIDTH)


def build(scenario: Scenario, spare: dict[str, np.ndarray] | None = None) -> RunArrays:
    """All arrays of a run, ready for engine.core.loop.run_chunk.

    ``spare``: output buffers of an earlier run (``REC``, ``EV``); one of the right shape is taken
    (removed from the dict) instead of a new one.
    """
    tick_s = scenario.control.control_period_s
    k_total = ticks(scenario.duration_s, tick_s)
    sample = ticks(scenario.telemetry.sample_interval_s, tick_s)
    orbit = orbit_of(scenario)
    I_B = inertia_tensor(scenario)
    spin_ref = scenario.control.scan.revs_per_orbit * orbit.mean_motion_rad_s
    P = parameters(scenario, orbit, tick_s, spin_ref)
    PI = integer_parameters(scenario, k_total, ticks(scenario.step_s, tick_s), sample)
    eph = ephemeris(orbit)
    x0 = initial_state(scenario, orbit)
    C = np.zeros(C_SIZE, dtype=np.int64)
    n_rec, n_ev = buffer_rows(k_total, sample)
    # Not zeroed: the loop writes each sample before anything reads it (REC[:, :C_N_REC], EV[:C_N_EV]),
    # and zeroing a run's megabytes costs about as much as the loop's own first touch of them.
    REC = _buffer(spare, "REC", (L.REC_WIDTH, n_rec))
    EV = _buffer(spare, "EV", (n_ev, L.EV_WIDTH))
    IV = np.full((int(scenario.duration_s / (0.5 * orbit.period_s)) * 2 + 16, L.IV_WIDTH), np.nan)
    F = flight_software_memory(x0, P, PI, eph, EV, C)
    return RunArrays(
        scenario=scenario, orbit=orbit, I_B=I_B, I9=inertia9(I_B), Iinv9=inertia9(np.linalg.inv(I_B)),
        orb=orbit_vector(orbit), eph=eph, P=P, PI=PI, LAW=laws(scenario), CMD=command_table(scenario, tick_s),
        S=truth_state(x0, P), F=F, A=np.zeros(A_SIZE), C=C, REC=REC, EV=EV, IV=IV, NK=round_keys(scenario.seed),
        Z=np.zeros(L.NZ_WIDTH), tick_s=tick_s, k_total=k_total, spin_ref_rad_s=spin_ref,
    )  # fmt: skip


def set_misalignment(P: np.ndarray, j: int, angle_rad: float) -> None:
    """Tilt couple j by angle_rad [rad] (x toward y, y toward z, z toward x), with its cos and sin."""
    P[L.P_MIS_X + j] = angle_rad
    P[L.P_MIS_COS_X + j] = math.cos(angle_rad)
    P[L.P_MIS_SIN_X + j] = math.sin(angle_rad)


def parameters(scenario: Scenario, orbit: CircularOrbit, tick_s: float, spin_ref: float) -> np.ndarray:
    """P: the run's fixed parameters (SI) from the scenario's units."""
    sc = scenario.spacecraft
    thr = sc.thrusters
    sens = scenario.sensors
    scan = scenario.control.scan
    acq = scenario.control.acquisition
    P = np.zeros(L.P_SIZE)
    P[L.P_TC] = tick_s
    for j in range(3):
        tau = thr.torque_nm[j] * (1.0 + thr.torque_scale_error[j])
        P[L.P_TAU_X + j] = tau
        set_misalignment(P, j, thr.misalignment_deg[j] * DEG)
        # A couple of two thrusters at arm d: each gives F = tau / d; flow 2 F / (Isp g0).
        P[L.P_MDOT_X + j] = 2.0 * tau / (thr.moment_arm_m[j] * thr.isp_s * G0_M_S2)
    P[L.P_MIN_PULSE] = thr.min_pulse_s
    P[L.P_FINE_COS_FOV] = math.cos(sens.fine_sun.fov_half_angle_deg * DEG)
    P[L.P_FINE_NOISE] = sens.fine_sun.noise_deg * DEG
    P[L.P_FINE_BIAS_X] = sens.fine_sun.bias_deg[0] * DEG
    P[L.P_FINE_BIAS_Y] = sens.fine_sun.bias_deg[1] * DEG
    P[L.P_FINE_QUANT] = sens.fine_sun.quantization_deg * DEG
    P[L.P_COARSE_NOISE] = sens.coarse_sun.noise_deg * DEG
    P[L.P_HANDOVER] = sens.coarse_sun.handover_deg * DEG
    P[L.P_GYRO_NOISE] = sens.gyros.noise_deg_s * DEG
    for j in range(3):
        P[L.P_GYRO_BIAS_X + j] = sens.gyros.bias_deg_s[j] * DEG
        P[L.P_GYRO_SF_X + j] = sens.gyros.scale_factor_error[j]
    P[L.P_GYRO_DRIFT] = sens.gyros.drift_deg_s_per_sqrt_s * DEG
    P[L.P_GYRO_QUANT] = sens.gyros.quantization_deg_s * DEG
    gyro_errors = (L.P_GYRO_NOISE, L.P_GYRO_BIAS_X, L.P_GYRO_BIAS_X + 1, L.P_GYRO_BIAS_X + 2, L.P_GYRO_DRIFT,
                   L.P_GYRO_SF_X, L.P_GYRO_SF_X + 1, L.P_GYRO_SF_X + 2, L.P_GYRO_QUANT)  # fmt: skip
    P[L.P_GYRO_IDEAL] = 1.0 if all(P[i] == 0.0 for i in gyro_errors) else 0.0
    P[L.P_SPIN_REF] = spin_ref
    P[L.P_INTERVAL] = scan.control_interval_s
    P[L.P_ARM_DELAY] = scan.arm_delay_deg * DEG / orbit.mean_motion_rad_s
    P[L.P_ZC_TOL] = scan.zero_crossing_tolerance_deg * DEG
    P[L.P_PERIOD] = orbit.period_s
    P[L.P_ACQ_DONE_ERR] = acq.complete_error_deg * DEG
    P[L.P_ACQ_DONE_HOLD] = acq.complete_hold_s
    P[L.P_OFFSET] = scenario.control.offset.offset_deg * DEG
    P[L.P_OFFSET_AZ] = scenario.control.offset.azimuth_deg * DEG
    P[L.P_MAX_RATE] = scenario.max_rate_deg_s * DEG
    P[L.P_SUNRISE_REF] = last_sunrise_before_start(orbit)

    return P


def integer_parameters(scenario: Scenario, k_total: int, coarse: int, sample: int) -> np.ndarray:
    """PI: ticks per step and per sample, the initial mode, the switches, the record mask."""
    sens = scenario.sensors
    PI = np.zeros(L.PI_SIZE, dtype=np.int64)
    PI[L.PI_COARSE_TICKS] = coarse
    PI[L.PI_SAMPLE_TICKS] = sample
    PI[L.PI_INITIAL_MODE] = L.MODE_CODES[scenario.schedule.initial_mode]
    PI[L.PI_AUTO_SCAN] = 1 if scenario.schedule.auto_scan_after_acquisition else 0
    PI[L.PI_K_TOTAL] = k_total
    PI[L.PI_REC_MASK] = record_mask(computed_channels(scenario.telemetry.channels))
    PI[L.PI_DENSE] = 1
    noisy = any(
        v > 0.0
        for v in (
            sens.fine_sun.noise_deg,
            sens.coarse_sun.noise_deg,
            sens.gyros.noise_deg_s,
            sens.gyros.drift_deg_s_per_sqrt_s,
        )
    )
    PI[L.PI_NOISE] = 1 if noisy else 0

    return PI


def laws(scenario: Scenario) -> np.ndarray:
    """LAW: the rate-plus-position laws of Tables 1 (acquisition) and 2 (scan), per axis."""
    acq, scan = scenario.control.acquisition, scenario.control.scan
    LAW = np.zeros((2, 3, L.LAW_FIELDS))
    for j, name in enumerate(L.LAW_AXES):
        LAW[L.LAW_ACQ, j] = _law_row(getattr(acq, name))
        LAW[L.LAW_SCAN, j] = _law_row(getattr(scan, name))

    return LAW


def ephemeris(orbit: CircularOrbit) -> np.ndarray:
    """eph: the Sun ephemeris uploaded to the flight software."""
    eph = np.zeros(EPH_SIZE)
    eph[EPH_THETA0] = orbit.theta_s0_rad
    eph[EPH_THETA_RATE] = orbit.theta_s_rate_rad_s
    eph[EPH_GAMMA] = orbit.gamma_rad
    eph[EPH_COS_GAMMA] = math.cos(orbit.gamma_rad)
    eph[EPH_SIN_GAMMA] = math.sin(orbit.gamma_rad)

    return eph


def truth_state(x0: np.ndarray, P: np.ndarray) -> np.ndarray:
    """S: the truth at t = 0 (state x0, the gyro biases), its caches empty."""
    S = np.zeros(S_SIZE)
    S[S_X : S_X + 7] = x0
    for j in range(3):
        S[S_GBIAS + j] = P[L.P_GYRO_BIAS_X + j]
    S[S_TRIG_K] = -1.0
    S[S_SUN_K] = -1.0
    return S


def flight_software_memory(
    x0: np.ndarray, P: np.ndarray, PI: np.ndarray, eph: np.ndarray, EV: np.ndarray, C: np.ndarray
) -> np.ndarray:
    """F: the flight software at t = 0, attitude known, in the initial mode (logged as a mode change)."""
    F = np.zeros(F_SIZE)
    F[F_MODE] = -1.0  # so that the initial mode is logged as a mode change at t = 0
    F[F_SUNRISE] = P[L.P_SUNRISE_REF]
    F[F_QEST : F_QEST + 4] = x0[:4]  # the flight software starts with the attitude known
    F[F_ACQ_TIMER] = -1.0
    F[F_T_PREV] = -1.0
    F[F_EY_PREV] = np.nan
    F[F_SUN_PREV] = 1.0  # no spurious "sunrise" at t = 0
    F[F_OFFSET] = P[L.P_OFFSET]
    F[F_OFFSET_AZ] = P[L.P_OFFSET_AZ]
    enter_mode(int(PI[L.PI_INITIAL_MODE]), 0.0, False, F, P, eph, EV, C)
    return F


def _buffer(spare: dict[str, np.ndarray] | None, name: str, shape: tuple[int, int]) -> np.ndarray:
    """``spare[name]`` when it has ``shape`` (taken out of ``spare``), else a new uninitialised array."""
    old = spare.pop(name, None) if spare is not None else None
    return old if old is not None and old.shape == shape else np.empty(shape)


def command_table(scenario: Scenario, tick_s: float) -> np.ndarray:
    """The schedule as CMD rows, each taking effect at the first sample at or after its time."""
    rng = None  # made at the first ground update (a generator costs more than a command-free table)
    rows = []
    for cmd in scenario.schedule.commands:
        row = np.zeros(L.CMD_WIDTH)
        row[L.CMD_TICK] = math.ceil(cmd.t_s / tick_s - 1e-9)
        if isinstance(cmd, ModeCommand):
            row[L.CMD_TYPE] = L.CMD_MODE
            row[L.CMD_A] = L.MODE_CODES[cmd.mode]
        elif isinstance(cmd, OffsetCommand):
            row[L.CMD_TYPE] = L.CMD_OFFSET
            row[L.CMD_A] = cmd.offset_deg * DEG
            row[L.CMD_A + 1] = cmd.azimuth_deg * DEG
        elif isinstance(cmd, GainCommand):
            row[L.CMD_TYPE] = L.CMD_GAINS
            row[L.CMD_A] = L.LAW_ACQ if cmd.mode == "acquisition" else L.LAW_SCAN
            row[L.CMD_A + 1] = L.LAW_AXES.index(cmd.axis)
            row[L.CMD_A + 2 : L.CMD_A + 7] = _law_row(cmd.law)
        elif isinstance(cmd, GroundUpdateCommand):
            row[L.CMD_TYPE] = L.CMD_GROUND
            row[L.CMD_A] = cmd.attitude_noise_deg * DEG
            row[L.CMD_A + 1] = 1.0 if cmd.bias_correction else 0.0
            if rng is None:
                rng = np.random.default_rng(np.random.SeedSequence(entropy=scenario.seed, spawn_key=(1,)))
            row[L.CMD_A + 2 : L.CMD_A + 5] = rng.standard_normal(3)
        rows.append(row)
    if not rows:
        return np.zeros((0, L.CMD_WIDTH))
    return np.array(rows)
