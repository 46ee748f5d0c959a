"""The three control modes of the paper end to end: sun acquisition, periodic celestial scan, offset scan.

**Validation Test Description**

Whole runs of the compiled loop (engine.run.simulate on engine.presets scenarios) are checked
against the paper's statements ("System Design", "System Performance", Tables 1-2) and against
truth that does not come from the code under test:

* Mode 1 (Table 1): acquisition from anti-Sun and other attitudes and rate signs; the paper's case
  within 250 s; the yaw rate left inside the 0.4 deg / 61 s = 6.557e-3 deg/s rate deadzone (the
  text's "less than 6.55e-3 deg/sec"); the slew rate of 20 deg (limit) / 20 s (rate gain) = 1 deg/s.
* Mode 2 (Table 2): four 200 s control intervals in 200 min; the error reduced to the 0.4 deg
  deadzone from "almost 7 deg"; spin variation below 1 %; precession "about 10 deg/hr"; every
  interval started at |delta_y| <= 0.5 deg, the first such sample after arming; arming twice per
  orbit, half an orbit apart, referenced to sunrise by the clock (sunrise + arm delay); loops open
  between intervals.
* Mode 3: the same law on gyro-derived errors about a reference 30 deg from the Sun; a gyro bias
  makes the gyro-derived attitude drift at the bias rate unless a ground update corrects it.
* Eq. 19: the flight software's quaternion integration of the gyros against the closed-form solution
  of the small-angle Eq. 19 (constant rates), agreeing to second order in the errors.
* The mission schedule: acquisition -> celestial scan automatically, offset scan by command at 2 h.

The measured values compared with the paper are quoted in the test docstrings.
"""

from __future__ import annotations

import cmath
import math
from typing import Any

import numpy as np
import pytest

from engine.analysis.attitude import dcm_from_euler_pry
from engine.analysis.orbit import dcm_iI, orbit_period
from engine.constants import R_EARTH_M
from engine.core import layout
from engine.core.frames import dcm_from_quat, quat_from_dcm
from engine.core.fsw.estimator import QUAT_RENORM_SAMPLES, quat_propagate
from engine.core.fsw.step import fsw_step
from engine.core.layout import (
    C_SIZE,
    F_ACTIVE,
    F_ARMED,
    F_BIAS_EST,
    F_ERR_X,
    F_ERR_Y,
    F_INTERVAL,
    F_MODE,
    F_NEXT_ARM,
    F_QEST,
    F_QEST_AGE,
    F_REF,
    F_T_PREV,
    S_X,
)
from engine.presets import resolve
from engine.reports import claims as paper
from engine.run import SimResult, advance, simulate
from engine.setup import build, orbit_of
from schemas.units import DEG, RPM_RAD_S

# ------------------------------------------------------------------------------------ helpers


def _events(res: SimResult, kind: str) -> list[dict[str, Any]]:
    return [e for e in res.events if e["type"] == kind]


def _times(res: SimResult, kind: str) -> np.ndarray:
    return np.array([e["t_s"] for e in _events(res, kind)])


def _wrap_deg(a: np.ndarray) -> np.ndarray:
    return (a + 180.0) % 360.0 - 180.0


def _rotation_angle(qa: np.ndarray, qb: np.ndarray) -> float:
    """Angle [rad] of the rotation between two attitudes q_BI: 2 atan2(|vec(qa* qb)|, |scalar(qa* qb)|)
    (well conditioned near zero, unlike acos of the DCM trace)."""
    a0, a1, a2, a3 = (float(v) for v in qa)
    b0, b1, b2, b3 = (float(v) for v in qb)
    d0 = a0 * b0 + a1 * b1 + a2 * b2 + a3 * b3
    d1 = a0 * b1 - a1 * b0 - a2 * b3 + a3 * b2
    d2 = a0 * b2 + a1 * b3 - a2 * b0 - a3 * b1
    d3 = a0 * b3 - a1 * b2 + a2 * b1 - a3 * b0
    return 2.0 * math.atan2(math.sqrt(d1 * d1 + d2 * d2 + d3 * d3), abs(d0))


# ============================================================================ Mode 1: acquisition

YAW_RATE_DEADZONE_DEG_S = 0.4 / 61.0  # [deg/s] Table 1 yaw: deadzone / rate gain = 6.557e-3

ACQ_CASES: dict[str, dict[str, Any]] = {
    "paper: pitch 180, rates +1 +1 +1 deg/s": {},
    "pitch 180, rates -1 +1 +1": {"initial.transverse_rates_deg_s": [-1.0, 1.0]},
    "pitch 180, rates +1 -1 +1": {"initial.transverse_rates_deg_s": [1.0, -1.0]},
    "pitch 180, rates -1 -1 -1": {"initial.transverse_rates_deg_s": [-1.0, -1.0], "initial.spin_rate_rpm": -1.0 / 6.0},
    "roll 60 at rest": {
        "initial": {"pitch_deg": 0.0, "roll_deg": 60.0, "spin_rate_rpm": 0.0, "transverse_rates_deg_s": [0.0, 0.0]}
    },
    "pitch 90 yaw 45, rates +0.5 -0.5 +1": {
        "initial": {
            "pitch_deg": 90.0,
            "yaw_deg": 45.0,
            "spin_rate_rpm": 1.0 / 6.0,
            "transverse_rates_deg_s": [0.5, -0.5],
        }
    },
}


@pytest.fixture(scope="module")
def acquisition_runs() -> dict[str, SimResult]:
    return {name: simulate(resolve("sun-acquisition", ov)) for name, ov in ACQ_CASES.items()}


def test_paper_acquisition_within_250_s(acquisition_runs: dict[str, SimResult]) -> None:
    """The paper's case (z axis anti-Sun, 1 deg/s about each axis) "acquired the sun within 250 sec".

    Measured: 225.5 s (the error stays below 1 deg from then on).
    """
    res = acquisition_runs["paper: pitch 180, rates +1 +1 +1 deg/s"]
    assert res.status == "succeeded"
    t_acq = res.metrics["acquisition_time_s"]
    assert t_acq is not None and t_acq <= paper.ACQUISITION_TIME_S


@pytest.mark.parametrize("case", list(ACQ_CASES))
def test_acquisition_converges(acquisition_runs: dict[str, SimResult], case: str) -> None:
    """From each attitude / rate-sign combination: error < 1 deg at the end, acquired within the paper's
    "5 min three-axis acquisition time for this extreme case", z rate inside the Table 1 rate deadzone."""
    res = acquisition_runs[case]
    tel = res.telemetry
    assert res.status == "succeeded"
    assert tel["error"][-1] < 1.0  # [deg]
    t_acq = res.metrics["acquisition_time_s"]
    assert t_acq is not None and t_acq <= 300.0  # [s]
    assert len(_events(res, "acquisition_complete")) == 1
    assert abs(tel["omega_z"][-1]) < paper.Z_RATE_AFTER_ACQUISITION_DEG_S  # [deg/s]
    settled = tel["t"] >= tel["t"][-1] - 100.0
    # Limit cycle between the off and on thresholds of the yaw rate loop: never beyond D/KR (+0.1 %).
    assert float(np.max(np.abs(tel["omega_z"][settled]))) <= YAW_RATE_DEADZONE_DEG_S * 1.001
    for axis in "xy":  # transverse rates inside their rate deadzone 0.4 deg / 20 s
        assert float(np.max(np.abs(tel[f"omega_{axis}"][settled]))) <= 0.4 / 20.0


def test_acquisition_slew_rate_is_limit_over_rate_gain(acquisition_runs: dict[str, SimResult]) -> None:
    """Paper: "A saturation level of 20 deg and a rate gain of 20 deg per deg/sec yields a design slew
    rate of 1 deg/sec": while both error signals sit at their 20 deg limit, each transverse rate holds
    near 1 deg/s (within 5 %)."""
    tel = acquisition_runs["paper: pitch 180, rates +1 +1 +1 deg/s"].telemetry
    saturated = (np.abs(tel["err_x"]) >= 19.999) & (np.abs(tel["err_y"]) >= 19.999) & (tel["t"] > 40.0)
    assert int(saturated.sum()) >= 60  # a minute of saturated slewing
    for axis in "xy":
        rate = np.abs(tel[f"omega_{axis}"][saturated])
        assert float(np.max(np.abs(rate - 1.0))) <= 0.05  # [deg/s]


# ========================================================================= Mode 2: celestial scan


@pytest.fixture(scope="module")
def scan() -> SimResult:
    return simulate(resolve("celestial-scan"))


def test_scan_four_control_intervals_reach_the_deadzone(scan: SimResult) -> None:
    """Fig. 5: four 200 s control periods in 200 min, each reducing the scan-axis error to the 0.4 deg
    deadband from "an initial attitude control error of almost 7 deg" (measured 6.5, 7.1, 7.3, 6.9 ->
    0.16, 0.14, 0.10, 0.17 deg)."""
    ivs = scan.metrics["control_intervals"]
    assert scan.metrics["control_interval_count"] == paper.INTERVALS_IN_200_MIN
    for iv in ivs:
        assert abs(iv["end_s"] - iv["start_s"] - 200.0) <= 1e-9  # [s]
        assert iv["error_end_deg"] <= paper.DEADZONE_DEG
        assert 5.0 <= iv["error_before_deg"] <= 8.0


def test_scan_spin_variation_and_precession_rate(scan: SimResult) -> None:
    """Paper: "uncontrolled variations in spin rate are less than +-1 %" (measured 0.90 %); the secular torque
    "precesses the spacecraft spin axis at a rate of about 10 deg/hr" (measured 9.1 deg/hr)."""
    assert scan.metrics["spin_rate_variation_pct"] < paper.SPIN_RATE_VARIATION_PCT
    assert 7.0 <= scan.metrics["precession_rate_deg_per_hr"] <= 11.0


def test_scan_spin_rate_corrected_within_the_yaw_rate_deadzone(scan: SimResult) -> None:
    """Paper: "During the control interval, the spacecraft spin speed is also corrected to within 0.1 % of the
    reference": at each interval end |omega_z - ref| <= (0.4 deg / 610 s) = 0.1005 % of the reference."""
    tel = scan.telemetry
    ref_deg_s = scan.metrics["spin_rate_reference_rpm"] * 6.0
    bound_pct = (0.4 / 610.0) / ref_deg_s * 100.0
    for iv in scan.metrics["control_intervals"]:
        err = float(np.interp(iv["end_s"], tel["t"], tel["spin_rate_error"]))
        assert abs(err) <= bound_pct


def test_scan_intervals_start_at_the_next_pitch_zero_crossing(scan: SimResult) -> None:
    """Each interval starts "at the next zero crossing of the pitch sun sensor" after arming (delta_y = 0 within
    0.5 deg): delta_y changes sign between the flight-software sample before the start and the start, is
    within 0.5 deg there (interpolated between 1 s samples, curvature error < 1e-4 deg), and the error is then
    "primarily in roll"."""
    tel = scan.telemetry
    t, dy = tel["t"], tel["delta_y"]
    step = scan.scenario.step_s
    arms = _times(scan, "armed")
    starts = _times(scan, "control_start")
    assert len(starts) == 4
    for start in starts:
        assert float(arms[arms <= start].max()) <= start
        at_start = float(np.interp(start, t, dy))
        before = float(np.interp(start - step, t, dy))
        assert abs(at_start) <= 0.5 + 1e-4  # [deg]
        assert (at_start > 0.0) != (before > 0.0) or at_start == 0.0
        assert abs(float(np.interp(start, t, tel["delta_x"]))) >= 4.5  # [deg]


def _fsw_sample(t: float, step: float) -> float:
    """The first flight-software sample at or after t on the open-loop grid (the loop's 1e-9 s slack)."""
    return math.ceil((t - 1e-9) / step) * step


def test_scan_arming_twice_per_orbit_referenced_to_sunrise(scan: SimResult) -> None:
    """Paper: "Armed at two points 180 deg apart in the orbit ... referenced to sunrise in each orbit": each arming
    is at sunrise + arm_delay (10/360 of the period) or half an orbit later, on the next flight-software
    sample; before the first sunrise of the run the clock runs from the ground-loaded sunrise (the last
    shadow exit before t = 0, found here from the orbit geometry)."""
    sc = scan.scenario
    orbit = orbit_of(sc)
    period = orbit_period(R_EARTH_M + sc.orbit.altitude_m)
    step = sc.step_s
    delay = sc.control.scan.arm_delay_deg / 360.0 * period
    exits = _times(scan, "eclipse_exit")
    seen = _times(scan, "sunrise_detected")
    arms = _times(scan, "armed")
    assert len(seen) == len(exits) == 2
    for te, ts in zip(exits, seen, strict=True):
        assert 0.0 <= ts - te <= step  # the coarse sensor regains the Sun at the next sample
    ground = [t for t, kind in orbit.shadow_crossings(-1.05 * period, 0.0, step_s=5.0) if kind == "sunrise"][-1]
    assert -period < ground < 0.0
    references = [ground, *seen]
    for ta in arms:
        ref = max(r for r in references if r < ta)
        candidates = [_fsw_sample(ref + delay + j * 0.5 * period, step) for j in range(2)]
        assert min(abs(ta - c) for c in candidates) <= 1e-6, f"arming at {ta} s, expected one of {candidates}"
    # Two per orbit, half an orbit apart (to within one sample).
    for ref_a, ref_b in zip(references, [*references[1:], math.inf], strict=True):
        in_orbit = arms[(arms > ref_a) & (arms < ref_b)]
        if ref_b == math.inf or ref_a == ground:
            continue
        assert len(in_orbit) == 2
        assert abs(in_orbit[1] - in_orbit[0] - 0.5 * period) <= step
    assert len(arms) == 4


def test_scan_loops_open_between_intervals(scan: SimResult) -> None:
    """Upon completion of the control maneuver, the attitude control loops are opened: no thruster
    activity and control_active 0 outside the intervals; both active inside every interval."""
    tel = scan.telemetry
    t = tel["t"]
    sample = scan.scenario.telemetry.sample_interval_s
    min_pulse = scan.scenario.spacecraft.thrusters.min_pulse_s
    inside = np.zeros_like(t, dtype=bool)
    strictly_inside = np.zeros_like(t, dtype=bool)
    for iv in scan.metrics["control_intervals"]:
        # thr_* at t is the on-fraction over (t - sample, t]: a valve may close up to min_pulse after the end.
        inside |= (t > iv["start_s"]) & (t <= iv["end_s"] + sample + min_pulse)
        strictly_inside |= (t > iv["start_s"]) & (t < iv["end_s"])
        window = (t > iv["start_s"]) & (t < iv["end_s"])
        for axis in "xyz":
            assert float(np.max(np.abs(tel[f"thr_{axis}"][window]))) > 0.0
    for axis in "xyz":
        assert float(np.max(np.abs(tel[f"thr_{axis}"][~inside]))) == 0.0
    boundary = np.zeros_like(t, dtype=bool)
    for iv in scan.metrics["control_intervals"]:
        boundary |= np.isclose(t, iv["start_s"]) | np.isclose(t, iv["end_s"])
    assert bool(np.all(tel["control_active"][strictly_inside] == 1.0))
    assert bool(np.all(tel["control_active"][~strictly_inside & ~boundary] == 0.0))
    pulses = _events(scan, "thruster_pulse")
    for p in pulses:
        assert any(iv["start_s"] - 1e-9 <= p["t_s"] <= iv["end_s"] for iv in scan.metrics["control_intervals"])


def test_scan_pulse_counts_and_efficiency_are_sane(scan: SimResult) -> None:
    """Few firings per interval ("only 5 thruster pulses are required in pitch and 6 in roll"; measured
    roll 5-6, pitch 6-10, yaw 12-14): at most 3x the paper's counts on the transverse axes. Efficiency
    (secular momentum removed / thruster impulse) is a fraction; measured 0.45-0.71 against the paper's
    "better than 75 %" (see the report)."""
    for iv in scan.metrics["control_intervals"]:
        assert 1 <= iv["pulses"]["x"] <= 18
        assert 1 <= iv["pulses"]["y"] <= 15
        assert 0.3 <= iv["efficiency"] <= 1.0


def test_fsw_telemetry_is_time_aligned_with_truth(scan: SimResult) -> None:
    """With an ideal fine sensor and no pitch limit, the scan-mode pitch error is delta_y itself: the
    telemetered err_y at t equals the true delta_y at the same t (1e-6 deg).

    Regression: the record used to precede the flight software at each tick, so err_x/err_y/psi1/mode
    trailed the truth by one FSW sample (0.04 deg of err_y, 0.33 deg of psi1 in open loop; fixed in
    720b69a)."""
    tel = scan.telemetry
    use = (tel["sun_valid"] > 0.5) & (tel["mode"] == 2) & (tel["t"] > 1.0)
    assert float(np.max(np.abs(tel["err_y"][use] - tel["delta_y"][use]))) <= 1e-6


# =========================================================================== Mode 3: offset scan


@pytest.fixture(scope="module")
def offset() -> SimResult:
    return simulate(resolve("offset-scan"))


def _reference_I(res: SimResult) -> np.ndarray:
    """The Mode 3 reference axis in frame I: offset from the t = 0 Sun line toward the azimuth (frame i)."""
    sc = res.scenario
    o, a = sc.control.offset.offset_deg * DEG, sc.control.offset.azimuth_deg * DEG
    orbit = orbit_of(sc)
    ref_i = np.array([math.sin(o) * math.cos(a), math.sin(o) * math.sin(a), math.cos(o)])
    return dcm_iI(orbit.theta_s0_rad, orbit.gamma_rad).T @ ref_i


def test_offset_scan_reference_error_channel_is_true_angle(offset: SimResult) -> None:
    """ref_error is the true angle between z_b (from the recorded quaternion) and the reference axis."""
    tel = offset.telemetry
    ref = _reference_I(offset)
    q = np.stack([tel["q0"], tel["q1"], tel["q2"], tel["q3"]], axis=1)[::500]
    z_b = np.array([dcm_from_quat(qq)[2] for qq in q])  # third row: z_b in frame I
    angle = np.degrees(np.arctan2(np.linalg.norm(np.cross(z_b, ref), axis=1), z_b @ ref))
    # acos (the channel) resolves angles near 0 to sqrt(2 eps) = 1.5e-8 rad = 8.5e-7 deg.
    assert float(np.max(np.abs(angle - tel["ref_error"][::500]))) <= 2e-6  # [deg]


def test_offset_scan_holds_the_offset_reference(offset: SimResult) -> None:
    """Each interval ends with the error relative to the reference within the deadzone, the Sun 30 deg
    away: |sun error - angle(reference, Sun)| <= ref_error (triangle inequality), the reference being
    30 deg from the Sun up to the Sun's motion (< 0.2 deg in 200 min)."""
    tel = offset.telemetry
    ref = _reference_I(offset)
    orbit = orbit_of(offset.scenario)
    ivs = offset.metrics["control_intervals"]
    assert len(ivs) == 4
    for iv in ivs:
        assert iv["error_end_deg"] <= paper.DEADZONE_DEG
        t_end = iv["end_s"]
        sun = dcm_iI(orbit.theta_s0_rad + orbit.theta_s_rate_rad_s * t_end, orbit.gamma_rad)[2]
        offset_now = math.degrees(math.acos(float(sun @ ref)))
        assert abs(offset_now - 30.0) <= 0.2
        sun_err = float(np.interp(t_end, tel["t"], tel["error"]))
        ref_err = float(np.interp(t_end, tel["t"], tel["ref_error"]))
        assert abs(sun_err - offset_now) <= ref_err + 1e-3  # [deg] interpolation between 1 s samples


GYRO_BIAS_DEG_S = (0.0005, 0.0, 0.001)  # [deg/s]
BIAS_RUN_S = 6000.0  # [s] two control intervals
UPDATE_S = 3000.0  # [s]


@pytest.fixture(scope="module")
def bias_runs() -> dict[str, SimResult]:
    """Offset scan with ideal gyros, with a bias and no ground update, and with a ground update at 3000 s
    (with and without the bias correction). The attitude estimate starts at the truth in every run."""
    base = {"duration_s": BIAS_RUN_S, "schedule.commands": []}
    biased = {**base, "sensors.gyros.bias_deg_s": list(GYRO_BIAS_DEG_S)}
    update = [{"t_s": UPDATE_S, "command": "ground_update"}]
    update_no_bias = [{"t_s": UPDATE_S, "command": "ground_update", "bias_correction": False}]
    return {
        "ideal": simulate(resolve("offset-scan", base)),
        "bias": simulate(resolve("offset-scan", biased)),
        "bias+update": simulate(resolve("offset-scan", {**biased, "schedule.commands": update})),
        "bias+update, no bias correction": simulate(
            resolve("offset-scan", {**biased, "schedule.commands": update_no_bias})
        ),
    }


def _yaw_estimate_error(res: SimResult) -> np.ndarray:
    """Gyro-derived yaw psi_1 minus the true psi at the same sample [deg]."""
    return _wrap_deg(res.telemetry["psi1"] - res.telemetry["psi"])


def test_ideal_gyros_keep_the_derived_yaw(bias_runs: dict[str, SimResult]) -> None:
    """Ideal gyros: the telemetered psi_1 equals the true psi to 1e-4 deg for 6000 s (measured 1.1e-5)."""
    assert float(np.max(np.abs(_yaw_estimate_error(bias_runs["ideal"])))) <= 1e-4


def test_gyro_bias_without_update_makes_the_derived_attitude_drift(bias_runs: dict[str, SimResult]) -> None:
    """With a z gyro bias b_z and no ground update the gyro-derived yaw drifts as b_z t (6 deg in 6000 s;
    within 5 % plus 0.05 deg for the transverse bias's bounded contribution)."""
    res = bias_runs["bias"]
    t = res.telemetry["t"]
    error = _yaw_estimate_error(res)
    for t_check in (1000.0, 2500.0, 4500.0, 6000.0):
        i = int(np.searchsorted(t, t_check))
        expected = GYRO_BIAS_DEG_S[2] * t[i]
        assert abs(abs(error[i]) - expected) <= 0.05 * expected + 0.05  # [deg]


def test_ground_update_with_bias_correction_stops_the_drift(bias_runs: dict[str, SimResult]) -> None:
    """Identical to the biased run until the update; from the update on, with the drift-bias upload, the
    derived yaw stays on the truth (1e-4 deg, where the uncorrected bias adds 3 deg in 3000 s); without
    the bias correction the error restarts from zero and grows as b_z (t - t_update) again."""
    t = bias_runs["bias"].telemetry["t"]
    before = t < UPDATE_S
    for name in ("bias+update", "bias+update, no bias correction"):
        for ch in ("psi1", "err_x", "err_y", "omega_x", "omega_y", "omega_z"):
            a, b = bias_runs[name].telemetry[ch][before], bias_runs["bias"].telemetry[ch][before]
            assert bool(np.array_equal(a, b)), f"{name}: {ch} differs before the update"
    after = t >= UPDATE_S
    corrected = _yaw_estimate_error(bias_runs["bias+update"])[after]
    assert float(np.max(np.abs(corrected))) <= 1e-4  # [deg]
    uncorrected = _yaw_estimate_error(bias_runs["bias+update, no bias correction"])
    assert abs(float(uncorrected[int(np.searchsorted(t, UPDATE_S))])) <= 1e-4  # [deg] reset at the update
    expected = GYRO_BIAS_DEG_S[2] * (t[-1] - UPDATE_S)
    assert abs(abs(float(uncorrected[-1])) - expected) <= 0.05 * expected + 0.05  # [deg]
    # Pointing stays controlled in every case (the transverse bias effect on a spinning body is bounded,
    # 2 |b_xy| / omega_z = 0.09 deg).
    for res in bias_runs.values():
        for iv in res.metrics["control_intervals"]:
            assert iv["error_end_deg"] <= 0.4 + 0.1


def test_fsw_gyro_attitude_estimate_tracks_truth_with_ideal_gyros() -> None:
    """Ideal gyros: the trapezoidal quaternion propagation (quat_propagate on the mean of successive rates)
    keeps the estimate within 1e-5 rad of the true attitude at the same sample over 200 min (measured
    2.2e-6 rad), through four control intervals."""
    run = build(resolve("offset-scan", {"schedule.commands": []}))
    worst = 0.0
    for k in range(1000, run.k_total, 10000):  # on the open-loop grid
        advance(run, k)
        q_true = run.S[S_X : S_X + 4].copy()  # truth at tick k, before the FSW sample at k
        advance(run, k + 1)
        assert abs(run.F[F_T_PREV] - k * run.tick_s) <= 1e-9
        worst = max(worst, _rotation_angle(run.F[F_QEST : F_QEST + 4], q_true))
    assert worst <= 1e-5


def test_ground_update_sets_the_estimate_to_the_uplinked_attitude() -> None:
    """A noise-free ground update at 3000 s: right after it the estimate equals the true attitude at
    3000 s (1e-9 rad).

    Regression: the uplinked attitude (of that instant) used to be propagated by one more gyro
    interval, leading the truth by omega_z x 0.5 s = 0.326 deg (fixed in 720b69a)."""
    update = [{"t_s": 3000.0, "command": "ground_update"}]
    run = build(resolve("offset-scan", {"duration_s": 6000.0, "schedule.commands": update}))
    k = round(3000.0 / run.tick_s)
    advance(run, k)
    q_true = run.S[S_X : S_X + 4].copy()
    advance(run, k + 1)  # the update and the FSW sample at 3000 s
    assert abs(run.F[F_T_PREV] - 3000.0) <= 1e-9
    assert _rotation_angle(run.F[F_QEST : F_QEST + 4], q_true) <= 1e-9


# ======================================================================= Eq. 19 and quat_propagate


def test_quat_propagate_is_the_exact_rotation_for_a_constant_rate() -> None:
    """A constant body rate w for dt turns the body by |w| dt about w: C_BI(t + dt) = R(w, |w| dt)^T C_BI(t),
    with R the active rotation (Rodrigues); composing two half steps gives the full step."""
    rng = np.random.default_rng(1973)
    for _ in range(20):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        w = rng.normal(size=3) * 0.05
        dt = 0.7
        q1 = np.array(quat_propagate(*q, *w, dt))
        ang = float(np.linalg.norm(w)) * dt
        k = w / np.linalg.norm(w)
        K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
        R = np.eye(3) + math.sin(ang) * K + (1.0 - math.cos(ang)) * (K @ K)
        assert float(np.max(np.abs(dcm_from_quat(q1) - R.T @ dcm_from_quat(q)))) <= 1e-14
        half = quat_propagate(*q, *w, 0.5 * dt)
        q2 = np.array(quat_propagate(*half, *w, 0.5 * dt))
        assert _rotation_angle(q1, q2) <= 1e-14  # [rad]
    q0 = np.array(quat_propagate(1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0))
    assert float(np.max(np.abs(q0 - [1.0, 0.0, 0.0, 0.0]))) == 0.0  # zero rate: identity


def test_gyro_estimate_is_renormalised_every_quat_renorm_samples() -> None:
    """The estimate's norm drifts only by rounding between renormalisations, and one every
    QUAT_RENORM_SAMPLES samples puts it back on the unit sphere: an estimate 1e-9 off unit stays
    off (to 1e-13) for QUAT_RENORM_SAMPLES - 1 samples, then is unit to 1e-15."""
    run = build(resolve("celestial-scan", {"duration_s": 2000.0}))
    coarse = int(run.PI[layout.PI_COARSE_TICKS])
    k = 100 * coarse  # loops open here: one sample a coarse step
    advance(run, k)
    assert run.F[F_ACTIVE] == 0.0
    run.F[F_QEST : F_QEST + 4] *= math.sqrt(1.0 + 1e-9)
    run.F[F_QEST_AGE] = 0.0
    for _ in range(QUAT_RENORM_SAMPLES - 1):
        k += coarse
        advance(run, k)
        assert abs(float(np.sum(run.F[F_QEST : F_QEST + 4] ** 2)) - (1.0 + 1e-9)) <= 1e-13
    advance(run, k + coarse)
    assert run.F[F_QEST_AGE] == 0.0
    assert abs(float(np.sum(run.F[F_QEST : F_QEST + 4] ** 2)) - 1.0) <= 1e-15


def _fsw_errors_with_constant_gyros(eps: float) -> tuple[float, float]:
    """Drive fsw_step in Mode 3 with constant gyro rates for 300 s; the largest distance between its
    (err_x, err_y) and the closed-form Eq. 19 solution, and the largest |delta| [rad].

    Eq. 19 with constant rates, z = delta_x1 + i delta_y1, w = omega_x + i omega_y, psi_dot = Omega:
    z' = w - i Omega z, so z(t) = z0 exp(-i Omega t) + w / (i Omega) (1 - exp(-i Omega t)).
    """
    run = build(resolve("offset-scan", {"schedule.commands": []}))
    F, LAW = run.F.copy(), run.LAW.copy()
    LAW[:, :, layout.LAW_LIMIT] = math.inf  # the roll limit of 1 deg would clip the errors
    EV = np.zeros((64, layout.EV_WIDTH))
    C = np.zeros(C_SIZE, dtype=np.int64)
    F[F_MODE] = layout.MODE_OFFSET
    F[F_REF : F_REF + 3] = (0.0, 0.0, 1.0)  # fictitious sun along z_I
    F[F_T_PREV] = -1.0
    F[F_INTERVAL] = 0.0
    F[F_ARMED] = 0.0
    F[F_NEXT_ARM] = math.inf
    F[F_BIAS_EST : F_BIAS_EST + 3] = 0.0
    B = dcm_from_euler_pry(0.6 * eps, -0.8 * eps, 0.7)  # Eq. 2 attitude relative to I; reference = z_I
    F[F_QEST : F_QEST + 4] = quat_from_dcm(B)
    z0 = complex(math.asin(B[1, 2]), -math.asin(B[0, 2]))  # Eq. 15 on the reference axis
    omega = 0.109 * RPM_RAD_S
    wx, wy = 0.5 * eps * omega, -0.3 * eps * omega
    w = complex(wx, wy)
    dt = 0.05
    worst = 0.0
    biggest = 0.0
    for k in range(6001):
        t = k * dt
        fsw_step(t, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, wx, wy, omega), F, run.P, run.PI, LAW, run.eph, EV, C)
        rot = cmath.exp(-1j * omega * t)
        z = z0 * rot + w / (1j * omega) * (1.0 - rot)
        worst = max(worst, abs(complex(F[F_ERR_X], F[F_ERR_Y]) - z))
        biggest = max(biggest, abs(z))
    return worst, biggest


def test_gyro_derived_errors_follow_eq19_to_second_order() -> None:
    """The FSW's exact quaternion integration and the small-angle Eq. 19 agree to O(delta^2): the
    difference is below delta_max^2 and falls at least 3.5x when every small quantity is halved
    (measured 8x: the neglected terms are third order)."""
    d1, big1 = _fsw_errors_with_constant_gyros(0.02)
    d2, big2 = _fsw_errors_with_constant_gyros(0.01)
    assert big1 >= 0.02  # the errors really are of order eps (rad)
    assert d1 <= big1**2
    assert d2 <= big2**2
    assert d1 / d2 >= 3.5


# ==================================================================================== mission


@pytest.fixture(scope="module")
def mission() -> SimResult:
    return simulate(resolve("mission"))


def test_mission_mode_schedule(mission: SimResult) -> None:
    """Acquisition at t = 0, celestial scan automatically once acquisition is complete (same sample), offset
    scan by command at 7200 s (with its ground update at the same time); the mode channel agrees."""
    changes = [(e["t_s"], e["mode"]) for e in _events(mission, "mode_change")]
    assert [m for _, m in changes] == ["acquisition", "celestial_scan", "offset_scan"]
    done = _times(mission, "acquisition_complete")
    assert len(done) == 1
    assert changes[0][0] == 0.0
    assert changes[1][0] == done[0]
    hold = mission.scenario.control.acquisition.complete_hold_s
    assert done[0] >= mission.metrics["acquisition_time_s"] + hold - 1.0  # [s] below 1 deg for the hold
    assert abs(changes[2][0] - 7200.0) <= 1e-9
    assert list(_times(mission, "ground_update")) == [7200.0]
    tel = mission.telemetry
    t = tel["t"]
    expected = np.where(t < done[0], 1.0, np.where(t < 7200.0, 2.0, 3.0))
    away = (np.abs(t - done[0]) > 1.5) & (np.abs(t - 7200.0) > 1.5)
    assert bool(np.all(tel["mode"][away] == expected[away]))
    # After the switch the scan intervals keep the error in the deadzone; the offset maneuver of 30 deg
    # takes two intervals (slew limited by the 1 deg roll limit), then the reference is held.
    ivs = mission.metrics["control_intervals"]
    scan_ivs = [iv for iv in ivs if iv["start_s"] < 7200.0]
    offset_ivs = [iv for iv in ivs if iv["start_s"] > 7200.0]
    assert len(scan_ivs) == 3 and len(offset_ivs) == 4
    assert all(iv["error_end_deg"] <= paper.DEADZONE_DEG for iv in scan_ivs)
    assert all(iv["error_end_deg"] <= paper.DEADZONE_DEG for iv in offset_ivs[1:])
    assert offset_ivs[0]["error_before_deg"] >= 25.0


def test_mission_predicted_precession_uses_the_scan_momentum(mission: SimResult, scan: SimResult) -> None:
    """Same vehicle, orbit plane and Sun (presets differ only in the orbit position at t = 0), spin held at the
    same 10 revs/orbit reference: the predicted secular precession rate must agree within 2 %."""
    predicted_mission = mission.metrics["predicted_precession_rate_deg_per_hr"]
    predicted_scan = scan.metrics["predicted_precession_rate_deg_per_hr"]
    assert abs(predicted_mission - predicted_scan) <= 0.02 * predicted_scan


def test_mission_spin_variation_excludes_the_spin_up(mission: SimResult) -> None:
    """Once the scan modes hold the spin at the 10 revs/orbit reference the uncontrolled spin variation is
    of the celestial-scan size (paper: < 1 %; measured 1.78 % over scan and offset scan after the first
    interval): the summary metric stays below 2 %."""
    assert mission.metrics["spin_rate_variation_pct"] <= 2.0
