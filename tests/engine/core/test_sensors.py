"""Sensor models (engine.core.sensors): each pipeline stage alone, then each sensor against geometry.

**Validation Test Description**

The measurement chain is true value -> scale -> bias + noise -> quantization -> limit / validity
(Basilisk's coarseSunSensor / imuSensor habit). Each stage is checked alone against its definition
with hand-picked numbers (binary fractions, so the expected values are exact). The fine sun sensors
are checked against Eq. 15 for attitudes built from the paper's Euler angles (engine.core.frames, Eq. 2):
mu_x = y_b . z_i = sin(delta_x) and mu_y = x_b . z_i = -sin(delta_y), with closed forms for pure roll
(delta_x = phi) and pure pitch (delta_y = theta). The coarse sensor must return a unit vector. The
gyro bias random walk is checked statistically: Var[b(t)] = drift^2 t, independent of the step.

**Test Parameters**

Fixed attitudes and a fixed RNG seed (RNG_SEED); tolerances are stated per assert.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from engine.analysis.attitude import dcm_from_euler_pry
from engine.analysis.orbit import dcm_iI
from engine.core import layout
from engine.core.frames import quat_from_dcm
from engine.core.layout import S_GBIAS, S_SIZE
from engine.core.sensors import (
    coarse_sun_sensor,
    fine_sun_sensor,
    rate_gyros,
    sense,
    stage_error,
    stage_limit,
    stage_quantize,
    stage_scale,
    sun_in_body,
)
from schemas.units import DEG

RNG_SEED = 19730246  # AIAA paper 73-246
THETA_S = 1.2  # [rad] Sun ecliptic angle used to place frame i in frame I
GAMMA = 23.45 * DEG  # [rad]
ROUNDOFF = 1e-14  # [-] unit-vector arithmetic


def _gyro_scale(x: float, y: float, z: float) -> np.ndarray:
    """A parameter vector with the three gyro scale-factor errors set."""
    P = _P()
    P[layout.P_GYRO_SF_X : layout.P_GYRO_SF_X + 3] = (x, y, z)
    return P


def _P(**fields: float) -> np.ndarray:
    """A parameter vector with the fine-sensor field of view at 32 deg and the given P_* fields set."""
    P = np.zeros(layout.P_SIZE)
    P[layout.P_FINE_COS_FOV] = math.cos(32.0 * DEG)
    for name, value in fields.items():
        P[getattr(layout, name)] = value
    return P


def _state(theta: float, phi: float, psi: float, w: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> tuple:
    """x = (q_BI, omega) for the Eq. 2 attitude (pitch, roll, yaw) [rad] relative to frame i."""
    dcm_Bi = dcm_from_euler_pry(theta, phi, psi)
    q = quat_from_dcm(dcm_Bi @ dcm_iI(THETA_S, GAMMA))
    return (float(q[0]), float(q[1]), float(q[2]), float(q[3]), *w)


def _sun_I() -> tuple[float, float, float]:
    z_i = dcm_iI(THETA_S, GAMMA)[2]
    return float(z_i[0]), float(z_i[1]), float(z_i[2])


# ------------------------------------------------------------------------------------- stages


def test_stage_scale() -> None:
    """value (1 + error): 2 x 1.25 = 2.5; zero error is the identity."""
    assert stage_scale(2.0, 0.25) == 2.5
    assert stage_scale(-0.75, 0.0) == -0.75
    assert stage_scale(4.0, -0.5) == 2.0


def test_stage_error_bias_plus_scaled_unit_normal() -> None:
    """value + bias + sigma n for a given unit normal n."""
    assert stage_error(1.0, 0.25, 0.5, 1.5) == 2.0  # 1 + 0.25 + 0.75
    assert stage_error(1.0, 0.0, 0.5, -2.0) == 0.0
    assert stage_error(-3.0, 0.125, 0.0, 7.0) == -2.875  # sigma 0: the normal has no effect


@pytest.mark.parametrize(
    ("value", "quantum", "expected"),
    [
        (0.3, 0.25, 0.25),  # nearest multiple below
        (0.4, 0.25, 0.5),  # nearest multiple above
        (0.375, 0.25, 0.5),  # exactly half a quantum: rounds half up
        (-0.375, 0.25, -0.25),  # half up is toward +inf for negatives too
        (-0.4, 0.25, -0.5),
        (1.0, 0.25, 1.0),  # on the grid: unchanged
    ],
)
def test_stage_quantize(value: float, quantum: float, expected: float) -> None:
    """Nearest multiple of the quantum, halves rounded up (floor(v/q + 1/2) q)."""
    assert stage_quantize(value, quantum) == expected


@pytest.mark.parametrize("value", [0.123456789, -7.5e-9, 1e6])
def test_stage_quantize_zero_quantum_is_identity(value: float) -> None:
    """q <= 0 disables the stage."""
    assert stage_quantize(value, 0.0) == value
    assert stage_quantize(value, -1.0) == value


def test_stage_limit() -> None:
    """Clip to +-limit; values inside pass unchanged."""
    assert stage_limit(2.5, 1.0) == 1.0
    assert stage_limit(-2.5, 1.0) == -1.0
    assert stage_limit(0.75, 1.0) == 0.75
    assert stage_limit(-0.75, math.inf) == -0.75


# ------------------------------------------------------------------------------ fine sun sensor


ATTITUDES = [  # (theta, phi, psi) [deg]
    (0.0, 0.0, 0.0),
    (0.0, 5.0, 0.0),  # pure roll
    (-7.0, 0.0, 0.0),  # pure pitch
    (3.0, -4.0, 30.0),
    (10.0, 12.0, -135.0),
    (-20.0, 8.0, 200.0),
]


@pytest.mark.parametrize("angles_deg", ATTITUDES)
def test_fine_sun_sensor_is_eq15_dot_products(angles_deg: tuple[float, float, float]) -> None:
    """mu_x = y_b . z_i and mu_y = x_b . z_i with y_b, x_b the rows of the Eq. 2 matrix (ideal sensor)."""
    theta, phi, psi = (a * DEG for a in angles_deg)
    B = dcm_from_euler_pry(theta, phi, psi)  # rows: body axes in frame i, z_i = (0, 0, 1)
    sb = sun_in_body(_state(theta, phi, psi), *_sun_I())
    mu_x, mu_y, valid = fine_sun_sensor(*sb, False, _P(), 0.0, 0.0)
    assert valid == 1.0
    assert abs(mu_x - B[1, 2]) <= ROUNDOFF
    assert abs(mu_y - B[0, 2]) <= ROUNDOFF
    # The same numbers written out from Eq. 2: b23 and b13.
    b23 = math.sin(theta) * math.sin(psi) + math.cos(psi) * math.sin(phi) * math.cos(theta)
    b13 = -math.cos(psi) * math.sin(theta) + math.sin(psi) * math.sin(phi) * math.cos(theta)
    assert abs(mu_x - b23) <= ROUNDOFF
    assert abs(mu_y - b13) <= ROUNDOFF


def test_fine_sun_sensor_pure_roll_and_pitch_closed_forms() -> None:
    """Pure roll phi: mu_x = sin(phi), delta_x = phi; pure pitch theta: mu_y = -sin(theta), delta_y = theta."""
    phi = 5.0 * DEG
    mu_x, mu_y, _ = fine_sun_sensor(*sun_in_body(_state(0.0, phi, 0.0), *_sun_I()), False, _P(), 0.0, 0.0)
    assert abs(mu_x - math.sin(phi)) <= ROUNDOFF
    assert abs(math.asin(mu_x) - phi) <= ROUNDOFF
    assert abs(mu_y) <= ROUNDOFF
    theta = -7.0 * DEG
    mu_x, mu_y, _ = fine_sun_sensor(*sun_in_body(_state(theta, 0.0, 0.0), *_sun_I()), False, _P(), 0.0, 0.0)
    assert abs(mu_y + math.sin(theta)) <= ROUNDOFF
    assert abs(-math.asin(mu_y) - theta) <= ROUNDOFF
    assert abs(mu_x) <= ROUNDOFF


def test_fine_sun_sensor_small_angle_eq16_17() -> None:
    """Small errors: mu_x = delta_x = phi cos psi + theta sin psi, mu_y = -delta_y (Eqs. 16-17), to O(angle^2)."""
    theta, phi, psi = 0.2 * DEG, -0.3 * DEG, 40.0 * DEG
    mu_x, mu_y, _ = fine_sun_sensor(*sun_in_body(_state(theta, phi, psi), *_sun_I()), False, _P(), 0.0, 0.0)
    dx = phi * math.cos(psi) + theta * math.sin(psi)
    dy = -phi * math.sin(psi) + theta * math.cos(psi)
    second_order = (0.3 * DEG) ** 2  # [rad] bound of the neglected terms
    assert abs(mu_x - dx) <= second_order
    assert abs(mu_y + dy) <= second_order


def test_fine_sun_sensor_invalid_in_eclipse() -> None:
    """In the Earth's shadow the fine sensors see nothing: (0, 0, invalid)."""
    sb = sun_in_body(_state(0.01, 0.02, 0.3), *_sun_I())
    assert fine_sun_sensor(*sb, True, _P(), 0.0, 0.0) == (0.0, 0.0, 0.0)


@pytest.mark.parametrize(("off_axis_deg", "valid"), [(31.0, 1.0), (33.0, 0.0), (90.0, 0.0), (180.0, 0.0)])
def test_fine_sun_sensor_field_of_view(off_axis_deg: float, valid: float) -> None:
    """Valid only with the Sun within the 32 deg half-angle of z_b (pitch puts it off axis)."""
    sb = sun_in_body(_state(off_axis_deg * DEG, 0.0, 0.0), *_sun_I())
    assert fine_sun_sensor(*sb, False, _P(), 0.0, 0.0)[2] == valid


def test_fine_sun_sensor_error_path_with_zero_errors_equals_ideal_path() -> None:
    """With every error zero the stage chain (angles -> error -> quantize -> sine) returns the ideal outputs.

    A non-zero noise sigma with zero unit normals forces the error path while adding nothing.
    """
    sb = sun_in_body(_state(4.0 * DEG, -6.0 * DEG, 77.0 * DEG), *_sun_I())
    ideal = fine_sun_sensor(*sb, False, _P(), 0.0, 0.0)
    staged = fine_sun_sensor(*sb, False, _P(P_FINE_NOISE=0.01), 0.0, 0.0)
    for a, b in zip(ideal, staged, strict=True):
        assert abs(a - b) <= ROUNDOFF


def test_fine_sun_sensor_errors_act_on_the_angles() -> None:
    """Bias b and noise sigma n add to delta_x, delta_y; quantization rounds the angle, then the sine is output."""
    theta, phi = 2.0 * DEG, 3.0 * DEG  # psi = 0: delta_x = asin(sin phi cos theta), delta_y = theta
    sb = sun_in_body(_state(theta, phi, 0.0), *_sun_I())
    dx = math.asin(sb[1])
    dy = -math.asin(sb[0])
    P = _P(P_FINE_BIAS_X=0.001, P_FINE_BIAS_Y=-0.002, P_FINE_NOISE=0.0005)
    mu_x, mu_y, valid = fine_sun_sensor(*sb, False, P, 1.0, -2.0)
    assert valid == 1.0
    assert abs(mu_x - math.sin(dx + 0.001 + 0.0005)) <= ROUNDOFF
    assert abs(mu_y - -math.sin(dy - 0.002 - 0.001)) <= ROUNDOFF
    q = 0.25 * DEG
    mu_x, mu_y, _ = fine_sun_sensor(*sb, False, _P(P_FINE_QUANT=q), 0.0, 0.0)
    assert abs(mu_x - math.sin(q * math.floor(dx / q + 0.5))) <= ROUNDOFF
    assert abs(mu_y - -math.sin(q * math.floor(dy / q + 0.5))) <= ROUNDOFF


# ---------------------------------------------------------------------------- coarse sun sensor


def test_coarse_sun_sensor_unit_vector_and_validity() -> None:
    """4 pi sr: the unit Sun vector in body axes at any attitude (even anti-Sun); unit norm with noise;
    invalid in shadow."""
    rng = np.random.default_rng(RNG_SEED)
    for angles in [(180.0, 0.0, 0.0), (90.0, 45.0, 10.0), (3.0, -2.0, 250.0)]:
        sb = sun_in_body(_state(*(a * DEG for a in angles)), *_sun_I())
        c0, c1, c2, valid = coarse_sun_sensor(*sb, False, _P(), 0.0, 0.0, 0.0)
        assert valid == 1.0
        assert max(abs(c0 - sb[0]), abs(c1 - sb[1]), abs(c2 - sb[2])) <= ROUNDOFF
        n = rng.standard_normal(3)
        c0, c1, c2, valid = coarse_sun_sensor(*sb, False, _P(P_COARSE_NOISE=2.0 * DEG), *n)
        assert abs(math.sqrt(c0 * c0 + c1 * c1 + c2 * c2) - 1.0) <= ROUNDOFF
        # The noisy direction is the normalised sum sb + sigma n.
        v = np.array(sb) + 2.0 * DEG * n
        v /= np.linalg.norm(v)
        assert float(np.max(np.abs(np.array([c0, c1, c2]) - v))) <= ROUNDOFF
        assert coarse_sun_sensor(*sb, True, _P(), 0.0, 0.0, 0.0) == (0.0, 0.0, 0.0, 0.0)


# ------------------------------------------------------------------------------------ rate gyros


def _gyro(w: tuple[float, float, float], P: np.ndarray, bias=(0.0, 0.0, 0.0), row=None, dt: float = 0.05):
    S = np.zeros(S_SIZE)
    S[S_GBIAS : S_GBIAS + 3] = bias
    row = np.zeros(layout.NZ_WIDTH) if row is None else row
    return rate_gyros(w[0], w[1], w[2], dt, P, S, row), S


@pytest.mark.parametrize(
    "errors",
    [
        {},
        {"sensors.gyros.noise_deg_s": 1e-4},
        {"sensors.gyros.bias_deg_s": [0.0, 1e-3, 0.0]},
        {"sensors.gyros.drift_deg_s_per_sqrt_s": 1e-6},
        {"sensors.gyros.scale_factor_error": [0.0, 0.0, 1e-3]},
        {"sensors.gyros.quantization_deg_s": 1e-5},
    ],
)
def test_error_free_gyros_take_the_identity_path(errors) -> None:
    """build() flags the gyros ideal only when every error is zero; the flagged path returns what the
    stages would (the body rate, bit for bit) and leaves the bias alone."""
    from engine.presets import resolve
    from engine.setup import build

    P = build(resolve("celestial-scan", errors)).P
    assert P[layout.P_GYRO_IDEAL] == (0.0 if errors else 1.0)
    rng = np.random.default_rng(RNG_SEED + 9)
    for _ in range(20):
        w = tuple(float(v) for v in rng.uniform(-0.05, 0.05, 3))
        row = rng.standard_normal(layout.NZ_WIDTH)
        staged, S_staged = _gyro(w, _P(), row=row)
        flagged, S_flagged = _gyro(w, _P(P_GYRO_IDEAL=1.0), row=row)
        assert flagged == staged == w
        assert np.array_equal(S_flagged, S_staged)


def test_gyro_ideal_and_scale_factor() -> None:
    """Ideal gyros return the body rate; scale-factor errors multiply each axis by (1 + e)."""
    w = (0.01, -0.02, 0.011)
    out, _ = _gyro(w, _P())
    assert out == w
    out, _ = _gyro(w, _gyro_scale(0.5, -0.25, 0.001))
    expected = (0.015, -0.015, 0.011 * 1.001)
    for a, b in zip(out, expected, strict=True):
        assert abs(a - b) <= 1e-18  # [rad/s]


def test_gyro_bias_noise_quantization_order() -> None:
    """Scale, then the (true, random-walking) bias and sigma n, then quantization:
    q round(((1 + e) w + b + sigma n) / q)."""
    w = (0.3, -0.1, 0.05)
    row = np.zeros(layout.NZ_WIDTH)
    row[layout.NZ_GYRO : layout.NZ_GYRO + 3] = (1.0, -1.0, 0.5)
    P = _P(P_GYRO_SF_X=0.1, P_GYRO_NOISE=0.01)
    out, _ = _gyro(w, P, bias=(0.002, 0.003, -0.001), row=row)
    expected = (0.3 * 1.1 + 0.002 + 0.01, -0.1 + 0.003 - 0.01, 0.05 - 0.001 + 0.005)
    for a, b in zip(out, expected, strict=True):
        assert abs(a - b) <= 1e-17  # [rad/s]
    q = 2.0**-6  # [rad/s] binary quantum: exact arithmetic
    out, _ = _gyro(w, _P(P_GYRO_SF_X=0.1, P_GYRO_NOISE=0.01, P_GYRO_QUANT=q), bias=(0.002, 0.003, -0.001), row=row)
    for a, b in zip(out, expected, strict=True):
        assert a == q * math.floor(b / q + 0.5)


def test_gyro_bias_walk_is_applied_before_the_measurement() -> None:
    """Over dt the true bias moves by drift sqrt(dt) n_drift, and that new bias is in this sample."""
    row = np.zeros(layout.NZ_WIDTH)
    row[layout.NZ_DRIFT : layout.NZ_DRIFT + 3] = (1.0, -2.0, 0.5)
    drift, dt = 1e-4, 0.25
    out, S = _gyro((0.0, 0.0, 0.0), _P(P_GYRO_DRIFT=drift), bias=(0.001, 0.0, 0.0), row=row, dt=dt)
    step = drift * math.sqrt(dt)
    expected = (0.001 + step, -2.0 * step, 0.5 * step)
    for j in range(3):
        assert abs(S[S_GBIAS + j] - expected[j]) <= 1e-19  # [rad/s]
        assert abs(out[j] - expected[j]) <= 1e-19  # [rad/s]
    _, S0 = _gyro((0.0, 0.0, 0.0), _P(P_GYRO_DRIFT=drift), row=row, dt=0.0)
    assert np.all(S0[S_GBIAS : S_GBIAS + 3] == 0.0)  # dt = 0 (the first sample): no walk


@pytest.mark.parametrize(("dt", "n_steps"), [(0.05, 200), (0.5, 20)])
def test_gyro_bias_random_walk_variance(dt: float, n_steps: int) -> None:
    """Var[b(t)] = drift^2 t whatever the step (t = 10 s here), mean 0, over 3 x 500 independent walks.

    Sample-variance relative standard error is sqrt(2/1500) = 3.7 %; the tolerance of 15 % is four
    standard errors, so a walk scaled by dt instead of sqrt(dt) (a factor 20 or 2.2 off) fails.
    """
    drift = 2e-5  # [rad/s/sqrt(s)]
    n_walks = 500
    rng = np.random.default_rng(RNG_SEED)
    P = _P(P_GYRO_DRIFT=drift)
    finals = np.empty((n_walks, 3))
    halves = np.empty((n_walks, 3))
    for i in range(n_walks):
        S = np.zeros(S_SIZE)
        rows = rng.standard_normal((n_steps, layout.NZ_WIDTH))
        for k in range(n_steps):
            rate_gyros(0.0, 0.0, 0.0, dt, P, S, rows[k])
            if k == n_steps // 2 - 1:
                halves[i] = S[S_GBIAS : S_GBIAS + 3]
        finals[i] = S[S_GBIAS : S_GBIAS + 3]
    t = dt * n_steps
    var_expected = drift**2 * t
    var = float(np.mean(finals**2))  # known zero mean
    assert abs(var / var_expected - 1.0) <= 0.15
    assert abs(float(np.mean(finals))) <= 4.0 * math.sqrt(var_expected / finals.size)
    var_half = float(np.mean(halves**2))
    assert abs(var_half / (drift**2 * t / 2.0) - 1.0) <= 0.15  # linear growth in t


def test_sense_measurement_tuple_order() -> None:
    """sense(): (mu_x, mu_y, fine_valid, cs_x, cs_y, cs_z, coarse_valid, gyro_x, gyro_y, gyro_z)."""
    theta, phi, psi = 3.0 * DEG, -2.0 * DEG, 15.0 * DEG
    w = (1e-3, -2e-3, 0.0114)
    x = _state(theta, phi, psi, w)
    B = dcm_from_euler_pry(theta, phi, psi)
    S = np.zeros(S_SIZE)
    meas = sense(x, *_sun_I(), False, 0.05, _P(), np.zeros(layout.NZ_WIDTH), S)
    expected = (B[1, 2], B[0, 2], 1.0, B[0, 2], B[1, 2], B[2, 2], 1.0, *w)
    assert len(meas) == 10
    for a, b in zip(meas, expected, strict=True):
        assert abs(a - b) <= ROUNDOFF
    dark = sense(x, *_sun_I(), True, 0.05, _P(), np.zeros(layout.NZ_WIDTH), S)
    assert dark[:7] == (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    assert dark[7:] == w  # the gyros work in the dark
