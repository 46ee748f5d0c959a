"""Thruster valves and torque couples (engine.core.actuators), alone and through the compiled loop.

**Validation Test Description**

* Valve logic, a hand-derived truth table (thrFiringSchmitt style): a valve opens at the sample where
  the flight software commands thrust, closes at the first sample where it no longer does but never
  before open + min_pulse; a closing time inside a step is returned as the on-duration from the
  sample; a reversal waits for the closure; every completed pulse is logged with its width.
* Impulse per pulse, exact: one commanded pulse about a principal axis of a non-spinning body with
  the gravity gradient switched off (orbit vector K = 0) gives delta omega = tau w / I. The rotation
  stays about one principal axis, so omega x (I omega) = 0 and the torque is constant: RK4 is exact
  and the only error is round-off (1e-9 relative asserted). Widths that are not a multiple of the
  control period (min pulse 0.013 s at a 0.01 s period, 0.137 s at 0.05 s) exercise the loop's step
  split at the valve closing.
* Propellant: a couple of two thrusters at distance d gives F = tau / d each, so
  m = 2 tau w / (d Isp g0).
* Misalignment: each couple axis is tilted by the given angle (x toward y, y toward z, z toward x),
  a rotation of the nominal axis; magnitude preserved.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from engine.constants import G0_M_S2
from engine.core import layout
from engine.core.actuators import couple_torque_B, valve_axis, valve_update
from engine.core.layout import (
    A_CLOSE_T,
    A_IMP_AXIS,
    A_IMPULSE,
    A_ON_ACC,
    A_OPEN_T,
    A_PROP,
    A_PULSES,
    A_SIGN,
    A_SIZE,
    C_N_EV,
    C_SIZE,
    ORB_K,
)
from engine.presets import resolve
from engine.run import advance, collect
from engine.setup import build, set_misalignment
from schemas.units import DEG

TAU = (10.0, 30.0, 25.0)  # [N·m] couple torques of the unit tests
MDOT = (0.004, 0.008, 0.006)  # [kg/s]
EXACT_TIME = 1e-12  # [s] sums of a few binary-ish times


class Valves:
    """One set of valve arrays (P, A, EV, C) for the unit tests."""

    def __init__(self, min_pulse: float) -> None:
        self.P = np.zeros(layout.P_SIZE)
        self.P[layout.P_MIN_PULSE] = min_pulse
        for j in range(3):
            self.P[layout.P_TAU_X + j] = TAU[j]
            self.P[layout.P_MDOT_X + j] = MDOT[j]
        self.A = np.zeros(A_SIZE)
        self.A[A_CLOSE_T : A_CLOSE_T + 3] = math.inf
        self.EV = np.zeros((32, layout.EV_WIDTH))
        self.C = np.zeros(C_SIZE, dtype=np.int64)

    def step(self, t: float, h: float, c: float, j: int = 0) -> tuple[float, float]:
        return valve_axis(j, t, h, c, self.P, self.A, self.EV, self.C)

    def check(self, t: float, h: float, c: float, sign: float, duration: float, j: int = 0) -> None:
        """One sample: the returned sign exactly, the on-duration from t to EXACT_TIME."""
        s, d = self.step(t, h, c, j)
        assert s == sign, f"t={t} c={c}: sign {s}, expected {sign}"
        assert abs(d - duration) <= EXACT_TIME, f"t={t} c={c}: duration {d}, expected {duration}"

    def pulses(self) -> list[tuple[float, int, int, float]]:
        """Logged pulses: (open time, axis, sign, width)."""
        n = int(self.C[C_N_EV])
        assert all(self.EV[i, layout.EV_TYPE] == layout.EV_PULSE for i in range(n))
        return [
            (
                self.EV[i, layout.EV_T],
                int(self.EV[i, layout.EV_AXIS]),
                int(self.EV[i, layout.EV_SIGN]),
                self.EV[i, layout.EV_VALUE],
            )
            for i in range(n)
        ]


# ------------------------------------------------------------------------- valve truth table

H = 0.05  # [s] step


def test_closed_valve_without_command_stays_closed() -> None:
    """Closed, command 0 -> (sign 0, duration 0), nothing counted or logged."""
    v = Valves(0.02)
    v.check(1.0, H, 0.0, 0.0, 0.0)
    assert v.A[A_SIGN] == 0.0 and v.A[A_PULSES] == 0.0 and v.pulses() == []


@pytest.mark.parametrize("c", [1.0, -1.0])
def test_command_opens_for_the_whole_step(c: float) -> None:
    """Closed, command +-1 at t -> open at t for the full step; one pulse counted, none logged yet."""
    v = Valves(0.02)
    v.check(1.0, H, c, c, H)
    assert v.A[A_SIGN] == c and v.A[A_OPEN_T] == 1.0 and v.A[A_CLOSE_T] == math.inf
    assert v.A[A_PULSES] == 1.0 and v.pulses() == []
    v.check(1.05, H, c, c, H)  # still commanded: stays open
    assert v.A[A_PULSES] == 1.0


def test_close_at_the_first_sample_without_command_after_min_pulse() -> None:
    """Open at 1.0, command drops at 1.1 > 1.0 + min pulse: closes at 1.1, width 0.1, nothing in that step."""
    v = Valves(0.02)
    v.step(1.0, H, 1.0)
    v.step(1.05, H, 1.0)
    v.check(1.1, H, 0.0, 0.0, 0.0)
    assert v.A[A_SIGN] == 0.0
    [(t0, axis, sign, width)] = v.pulses()
    assert (t0, axis, sign) == (1.0, 0, 1)
    assert abs(width - 0.1) <= EXACT_TIME


def test_min_pulse_closes_inside_the_step() -> None:
    """min pulse 0.137 s, open at 1.0, command drops at 1.05 and 1.10: open for 0.05 then 0.037 of the step."""
    v = Valves(0.137)
    v.check(1.0, H, 1.0, 1.0, H)
    v.check(1.05, H, 0.0, 1.0, H)  # close scheduled at 1.137, beyond this step
    assert abs(v.A[A_CLOSE_T] - 1.137) <= EXACT_TIME and v.pulses() == []
    v.check(1.10, H, 0.0, 1.0, 0.037)  # the close falls inside [1.10, 1.15]
    assert v.A[A_SIGN] == 0.0
    [(t0, _, _, width)] = v.pulses()
    assert t0 == 1.0 and abs(width - 0.137) <= EXACT_TIME
    v.check(1.15, H, 0.0, 0.0, 0.0)


def test_min_pulse_shorter_than_the_step_gives_one_step() -> None:
    """min pulse 0.013 s < step 0.05 s: a one-sample command is open until the next sample (width 0.05).

    The valve only closes at a sample where the command has dropped, so with the paper's 0.05 s
    control period any min pulse below 0.05 s is never the limit.
    """
    v = Valves(0.013)
    v.step(2.0, H, -1.0)
    v.check(2.05, H, 0.0, 0.0, 0.0)
    [(_, _, sign, width)] = v.pulses()
    assert sign == -1 and abs(width - 0.05) <= EXACT_TIME


def test_min_pulse_inside_a_short_step() -> None:
    """Period 0.01 s, min pulse 0.013 s: the command drops at 0.01, the valve closes 0.003 s into that step."""
    v = Valves(0.013)
    v.check(0.0, 0.01, 1.0, 1.0, 0.01)
    v.check(0.01, 0.01, 0.0, 1.0, 0.003)
    [(_, _, _, width)] = v.pulses()
    assert abs(width - 0.013) <= EXACT_TIME


def test_command_returning_before_the_scheduled_close_extends_the_pulse() -> None:
    """min pulse 0.137: command drops at 1.05 (close scheduled 1.137) and returns at 1.10: no close, one pulse."""
    v = Valves(0.137)
    v.step(1.0, H, 1.0)
    v.step(1.05, H, 0.0)
    v.check(1.10, H, 1.0, 1.0, H)
    assert v.A[A_CLOSE_T] == math.inf and v.A[A_PULSES] == 1.0 and v.pulses() == []


def test_reversal_after_min_pulse_switches_at_the_sample() -> None:
    """Open +1 since 1.0, command -1 at 1.1: the +1 pulse closes at 1.1 and -1 opens at 1.1 (two pulses)."""
    v = Valves(0.02)
    v.step(1.0, H, 1.0)
    v.step(1.05, H, 1.0)
    v.check(1.1, H, -1.0, -1.0, H)
    assert v.A[A_OPEN_T] == 1.1 and v.A[A_PULSES] == 2.0
    [(t0, _, sign, width)] = v.pulses()
    assert (t0, sign) == (1.0, 1) and abs(width - 0.1) <= EXACT_TIME


def test_reversal_before_min_pulse_waits_for_the_closure() -> None:
    """min pulse 0.137: command -1 at 1.10 while +1 must stay open to 1.137: +1 for 0.037 s, then closed;
    the -1 pulse opens only at the next sample, 1.15."""
    v = Valves(0.137)
    v.step(1.0, H, 1.0)
    v.step(1.05, H, 1.0)
    v.check(1.10, H, -1.0, 1.0, 0.037)
    assert v.A[A_SIGN] == 0.0
    v.check(1.15, H, -1.0, -1.0, H)
    assert v.A[A_OPEN_T] == 1.15 and v.A[A_PULSES] == 2.0
    [(_, _, sign, width)] = v.pulses()
    assert sign == 1 and abs(width - 0.137) <= EXACT_TIME


def test_valve_accumulators() -> None:
    """Per step: signed on-time, |torque| x on-time (total and per axis) and propellant flow x on-time."""
    v = Valves(0.137)
    v.step(1.0, H, -1.0, j=1)
    v.step(1.05, H, 0.0, j=1)
    v.step(1.10, H, 0.0, j=1)  # closes at 1.137: width 0.137
    w = 0.137
    assert abs(v.A[A_ON_ACC + 1] - (-w)) <= EXACT_TIME
    assert abs(v.A[A_IMPULSE] - TAU[1] * w) <= 1e-12  # [N·m·s]
    assert abs(v.A[A_IMP_AXIS + 1] - TAU[1] * w) <= 1e-12  # [N·m·s]
    assert v.A[A_IMP_AXIS] == 0.0 and v.A[A_IMP_AXIS + 2] == 0.0
    assert abs(v.A[A_PROP] - MDOT[1] * w) <= 1e-15  # [kg]


def test_valve_update_is_three_independent_axes() -> None:
    """valve_update returns (signs, durations) of the three axes, each following its own command."""
    v = Valves(0.02)
    out = valve_update(0.0, H, (1.0, 0.0, -1.0), v.P, v.A, v.EV, v.C)
    assert np.allclose(out, (1.0, 0.0, -1.0, H, 0.0, H), rtol=0.0, atol=EXACT_TIME)
    out = valve_update(H, H, (0.0, 1.0, -1.0), v.P, v.A, v.EV, v.C)
    assert np.allclose(out, (0.0, 1.0, -1.0, 0.0, H, H), rtol=0.0, atol=EXACT_TIME)
    assert [p[1] for p in v.pulses()] == [0]


# ------------------------------------------------------------------------------ misalignment


def _rot(axis: int, a: float) -> np.ndarray:
    """Active rotation by angle a about body axis 0/1/2 (right-hand rule)."""
    c, s = math.cos(a), math.sin(a)
    if axis == 0:
        return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    if axis == 1:
        return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@pytest.mark.parametrize(
    ("j", "about"),  # x tilts toward y (about z), y toward z (about x), z toward x (about y)
    [(0, 2), (1, 0), (2, 1)],
)
@pytest.mark.parametrize("angle_deg", [0.0, 2.0, -7.5])
def test_misalignment_rotates_the_torque_axis(j: int, about: int, angle_deg: float) -> None:
    """couple j with tilt a gives tau R(a) e_j: the stated rotation of the nominal axis, |tau| preserved."""
    P = np.zeros(layout.P_SIZE)
    for k in range(3):
        P[layout.P_TAU_X + k] = TAU[k]
    set_misalignment(P, j, angle_deg * DEG)
    for sign in (1.0, -1.0):
        signs = tuple(sign if k == j else 0.0 for k in range(3))
        tau = np.array(couple_torque_B(signs, P))
        expected = sign * TAU[j] * (_rot(about, angle_deg * DEG) @ np.eye(3)[j])
        assert float(np.max(np.abs(tau - expected))) <= 1e-13  # [N·m]
        assert abs(float(np.linalg.norm(tau)) - TAU[j]) <= 1e-13  # [N·m]
        cos_angle = float(tau @ np.eye(3)[j]) / (sign * TAU[j])
        assert abs(math.acos(min(1.0, cos_angle)) - abs(angle_deg) * DEG) <= 1e-7  # [rad]


def test_couple_torques_superpose() -> None:
    """All three couples at once: the sum of the single-couple torques."""
    P = np.zeros(layout.P_SIZE)
    for k in range(3):
        P[layout.P_TAU_X + k] = TAU[k]
        set_misalignment(P, k, (1.0 + k) * DEG)
    total = np.array(couple_torque_B((1.0, -1.0, 1.0), P))
    parts = sum(np.array(couple_torque_B(tuple(s if k == j else 0.0 for k in range(3)), P))
                for j, s in enumerate((1.0, -1.0, 1.0)))  # fmt: skip
    assert float(np.max(np.abs(total - parts))) <= 1e-13  # [N·m]


# -------------------------------------------------------------- one pulse through the loop

AXIS_LAW = "roll", "pitch", "yaw"


def _one_pulse_run(axis: int, period_s: float, min_pulse_s: float, misalignment_deg: float = 0.0):
    """Sun acquisition, body at rest except a rate about one axis just above the rate deadzone.

    The position gain is 0 and the hysteresis 0 on that axis, so the modulator fires exactly one
    sample and the width is max(period, min pulse). Gravity gradient off (K = 0), Sun fixed.
    """
    base = resolve("sun-acquisition")
    I_axis = base.spacecraft.inertia_kg_m2[axis]
    tau = base.spacecraft.thrusters.torque_nm[axis]
    law = getattr(base.control.acquisition, AXIS_LAW[axis])
    # Rate giving e = KR w half a firing step above the deadzone (one step lowers e by KR tau T / I).
    de_deg = law.rate_gain_s * tau * period_s / I_axis / DEG
    w0_deg_s = (law.deadzone_deg + 0.5 * de_deg) / law.rate_gain_s
    rates = [0.0, 0.0]
    spin_rpm = 0.0
    if axis < 2:
        rates[axis] = w0_deg_s
    else:
        spin_rpm = w0_deg_s / 6.0
    sc = resolve(
        "sun-acquisition",
        {
            "duration_s": 2.0,
            "control.control_period_s": period_s,
            "spacecraft.thrusters.min_pulse_s": min_pulse_s,
            "spacecraft.thrusters.misalignment_deg": [misalignment_deg if k == axis else 0.0 for k in range(3)],
            f"control.acquisition.{AXIS_LAW[axis]}": {**law.model_dump(), "position_gain": 0.0, "hysteresis_pct": 0.0},
            "orbit.sun_motion": False,
            "initial": {"pitch_deg": 0.0, "spin_rate_rpm": spin_rpm, "transverse_rates_deg_s": rates},
            "telemetry.sample_interval_s": 0.5,
        },
    )
    run = build(sc)
    run.orb[ORB_K] = 0.0  # no gravity gradient: thrusters are the only torque
    status = advance(run, run.k_total)
    assert status == 0
    return sc, run, collect(run, status, 0.0, 0.0)


PULSE_CASES = [  # (period, min pulse, expected width): not a multiple of the period in the last two
    (0.05, 0.013, 0.05),
    (0.01, 0.013, 0.013),
    (0.05, 0.137, 0.137),
]


@pytest.mark.parametrize("axis", [0, 1, 2])
@pytest.mark.parametrize(("period_s", "min_pulse_s", "width_s"), PULSE_CASES)
def test_single_pulse_impulse_is_exact(axis: int, period_s: float, min_pulse_s: float, width_s: float) -> None:
    """One pulse of width w about principal axis j: delta omega_j = -tau w / I_j (1e-9 relative), others 0."""
    sc, run, res = _one_pulse_run(axis, period_s, min_pulse_s)
    pulses = [e for e in res.events if e["type"] == "thruster_pulse"]
    assert len(pulses) == 1
    [p] = pulses
    assert p["axis"] == "xyz"[axis] and p["sign"] == -1  # torque opposing the positive rate
    assert abs(p["width_s"] - width_s) <= 1e-9  # [s] (events are rounded to 1 ns)
    tau = sc.spacecraft.thrusters.torque_nm[axis]
    I_axis = sc.spacecraft.inertia_kg_m2[axis]
    w = res.telemetry[f"omega_{'xyz'[axis]}"] * DEG
    dw_expected = -tau * width_s / I_axis
    assert abs((w[-1] - w[0]) / dw_expected - 1.0) <= 1e-9
    for k in range(3):
        if k != axis:
            assert float(np.max(np.abs(res.telemetry[f"omega_{'xyz'[k]}"]))) <= 1e-15  # [deg/s]
    # The loop's own accounting of the same pulse (telemetry channels: not rounded like the metrics).
    assert abs(res.telemetry["impulse"][-1] - tau * width_s) <= 1e-9 * tau * width_s
    thr = sc.spacecraft.thrusters
    prop = 2.0 * tau * width_s / (thr.moment_arm_m[axis] * thr.isp_s * G0_M_S2)
    assert abs(res.telemetry["propellant"][-1] - prop) <= 1e-9 * prop


def test_propellant_formula_uses_couple_arm_and_isp() -> None:
    """m_dot = 2 tau / (d Isp g0) per axis, including the torque scale error in tau."""
    sc = resolve(
        "celestial-scan",
        {"spacecraft.thrusters.torque_scale_error": [0.05, -0.1, 0.0], "spacecraft.thrusters.isp_s": 180.0},
    )
    run = build(sc)
    thr = sc.spacecraft.thrusters
    for j in range(3):
        tau = thr.torque_nm[j] * (1.0 + thr.torque_scale_error[j])
        assert abs(run.P[layout.P_TAU_X + j] - tau) <= 1e-12 * tau
        mdot = 2.0 * tau / (thr.moment_arm_m[j] * thr.isp_s * G0_M_S2)
        assert abs(run.P[layout.P_MDOT_X + j] - mdot) <= 1e-12 * mdot


def test_misaligned_pulse_momentum_direction() -> None:
    """A 5 deg misaligned roll couple: the inertial momentum change of one pulse lies 5 deg from -x_b,
    tilted toward -y_b (the body barely turns during the 0.137 s pulse)."""
    a = 5.0
    sc, run, res = _one_pulse_run(0, 0.05, 0.137, misalignment_deg=a)
    tel = res.telemetry
    dH = np.array([tel["h_x"][-1] - tel["h_x"][0], tel["h_y"][-1] - tel["h_y"][0], tel["h_z"][-1] - tel["h_z"][0]])
    q = np.array([tel["q0"][0], tel["q1"][0], tel["q2"][0], tel["q3"][0]])
    from engine.core.frames import dcm_from_quat

    C_BI = dcm_from_quat(q)
    dH_B = C_BI @ dH
    [p] = [e for e in res.events if e["type"] == "thruster_pulse"]
    tau = sc.spacecraft.thrusters.torque_nm[0]
    expected = -tau * p["width_s"] * np.array([math.cos(a * DEG), math.sin(a * DEG), 0.0])
    assert float(np.max(np.abs(dH_B - expected))) <= 1e-4 * tau * p["width_s"]  # body rotation < 1e-4 rad
