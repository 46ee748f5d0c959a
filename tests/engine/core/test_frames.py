"""Attitude kinematics of engine/core/frames.py against independently built truth.

Truth used here, none of it taken from the code under test:

* the DCM of a quaternion from the axis-angle (Rodrigues) form ``cos a 1 + (1 - cos a) e eᵀ - sin a [e×]``;
* the paper's Eq. 2 matrix as the product of elementary rotations ``R3(psi) R1(phi) R2(theta)``;
* body rates from finite differences of a DCM along a smooth motion, ``[ω×] = -Ċ Cᵀ``;
* Euler-angle, quaternion and sun-pointing-error rates by finite differences of the closed-form angles.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from engine.analysis.attitude import (
    dcm_from_euler_pry,
    dcm_small_angle,
    despun_from_body,
    euler_pry_from_dcm,
    euler_rates_pry,
    pointing_error_total,
    quat_derivative,
    sun_pointing_errors,
    sun_pointing_errors_small,
)
from engine.core.frames import dcm_from_quat, quat_from_dcm

RNG_SEED = 19731102
N_RANDOM = 300


# --- independent helpers ----------------------------------------------------------------------


def _skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def _unskew(m: np.ndarray) -> np.ndarray:
    return np.array([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]]) / 2.0


def _R1(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])


def _R2(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])


def _R3(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


def _dcm_axis_angle(axis: np.ndarray, angle: float) -> np.ndarray:
    """Passive rotation (frame rotated by ``angle`` about ``axis``): maps N components to B components."""
    e = axis / np.linalg.norm(axis)
    return math.cos(angle) * np.eye(3) + (1.0 - math.cos(angle)) * np.outer(e, e) - math.sin(angle) * _skew(e)


def _quat_axis_angle(axis: np.ndarray, angle: float) -> np.ndarray:
    e = axis / np.linalg.norm(axis)
    return np.array([math.cos(angle / 2.0), *(math.sin(angle / 2.0) * e)])


def _d1(f, t: float, h: float) -> np.ndarray:
    """Fourth-order central first derivative of an array-valued f at t."""
    return (-f(t + 2 * h) + 8.0 * f(t + h) - 8.0 * f(t - h) + f(t - 2 * h)) / (12.0 * h)


def _random_unit_quats(rng: np.random.Generator, n: int) -> np.ndarray:
    q = rng.standard_normal((n, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def _shepperd_branch_quats(rng: np.random.Generator) -> list[np.ndarray]:
    """Quaternions with q0 near 0 (and exactly 0) so that each of q1, q2, q3 is the largest component."""
    out = []
    for big in (1, 2, 3):
        for q0 in (0.0, 1e-9, 1e-3, -1e-3, 0.05):
            q = rng.uniform(-0.3, 0.3, 4)
            q[0] = q0
            q[big] = 1.0
            out.append(q / np.linalg.norm(q))
    for axis in np.eye(3):  # 180 deg rotations: q0 exactly 0
        out.append(np.array([0.0, *axis]))
    return out


# --- quaternions and DCMs -------------------------------------------------------------------------


def test_dcm_from_quat_matches_axis_angle_rodrigues() -> None:
    """dcm_from_quat equals the passive axis-angle DCM built from (e, a) for random rotations (1e-14)."""
    rng = np.random.default_rng(RNG_SEED)
    worst = 0.0
    for _ in range(N_RANDOM):
        axis = rng.standard_normal(3)
        angle = rng.uniform(-2.0 * math.pi, 2.0 * math.pi)
        C = dcm_from_quat(_quat_axis_angle(axis, angle))
        worst = max(worst, float(np.abs(C - _dcm_axis_angle(axis, angle)).max()))
    assert worst < 1e-14


def test_dcm_is_orthonormal_with_det_plus_one() -> None:
    """C Cᵀ = 1 and det C = +1 for random unit quaternions (1e-14)."""
    rng = np.random.default_rng(RNG_SEED + 1)
    for q in _random_unit_quats(rng, N_RANDOM):
        C = dcm_from_quat(q)
        assert np.abs(C @ C.T - np.eye(3)).max() < 1e-14
        assert abs(np.linalg.det(C) - 1.0) < 1e-14


def test_dcm_maps_inertial_to_body_components() -> None:
    """A frame turned by +a about N's z axis sees the N x axis at -a: v_B = C v_N (passive, 1e-15)."""
    a = 0.4
    C = dcm_from_quat(_quat_axis_angle(np.array([0.0, 0.0, 1.0]), a))
    v_B = C @ np.array([1.0, 0.0, 0.0])
    assert np.abs(v_B - np.array([math.cos(a), -math.sin(a), 0.0])).max() < 1e-15


def test_quat_dcm_round_trip_random() -> None:
    """q -> C -> q gives q back up to sign (q0 >= 0 chosen), and C -> q -> C gives C back (1e-14)."""
    rng = np.random.default_rng(RNG_SEED + 2)
    for q in _random_unit_quats(rng, N_RANDOM):
        C = dcm_from_quat(q)
        q_back = quat_from_dcm(C)
        assert q_back[0] >= 0.0
        assert abs(np.linalg.norm(q_back) - 1.0) < 1e-14
        assert np.abs(q_back - math.copysign(1.0, q[0]) * q).max() < 1e-14
        assert np.abs(dcm_from_quat(q_back) - C).max() < 1e-14


@pytest.mark.parametrize("case", range(18))
def test_quat_dcm_round_trip_shepperd_branches(case: int) -> None:
    """Round trips where q0 is ~0 and q1, q2 or q3 dominates (each of Shepperd's branches; 1e-14)."""
    q = _shepperd_branch_quats(np.random.default_rng(RNG_SEED + 3))[case]
    C = dcm_from_quat(q)
    q_back = quat_from_dcm(C)
    # The same rotation: q_back = ±q; pick the sign that matches (q0 may be 0 and the sign free).
    sign = 1.0 if float(q_back @ q) >= 0.0 else -1.0
    assert np.abs(q_back - sign * q).max() < 1e-14
    assert np.abs(dcm_from_quat(q_back) - C).max() < 1e-14
    assert q_back[0] >= 0.0


# --- the paper's Euler set (Eqs. 1-3) --------------------------------------------------------------


def test_dcm_from_euler_pry_is_R3_R1_R2_product() -> None:
    """Eq. 2 as coded equals R3(psi) R1(phi) R2(theta) from elementary rotations (1e-15)."""
    rng = np.random.default_rng(RNG_SEED + 4)
    worst = 0.0
    for theta, phi, psi in rng.uniform(-math.pi, math.pi, (N_RANDOM, 3)):
        ref = _R3(psi) @ _R1(phi) @ _R2(theta)
        worst = max(worst, float(np.abs(dcm_from_euler_pry(theta, phi, psi) - ref).max()))
    assert worst < 1e-15


def test_euler_pry_from_dcm_inverts_eq2() -> None:
    """[theta, phi, psi] from the Eq. 2 matrix returns the angles, phi in (-90, 90) deg (1e-12 rad)."""
    rng = np.random.default_rng(RNG_SEED + 5)
    n = N_RANDOM
    theta = rng.uniform(-math.pi, math.pi, n)
    phi = rng.uniform(-0.499 * math.pi, 0.499 * math.pi, n)
    psi = rng.uniform(-math.pi, math.pi, n)
    for a, b, c in zip(theta, phi, psi, strict=True):
        out = euler_pry_from_dcm(dcm_from_euler_pry(a, b, c))
        assert np.abs(out - np.array([a, b, c])).max() < 1e-12


def test_euler_pry_from_quaternion_attitude() -> None:
    """The angles extracted from a quaternion's DCM rebuild that DCM through Eq. 2 (1e-13)."""
    rng = np.random.default_rng(RNG_SEED + 6)
    for q in _random_unit_quats(rng, 100):
        C = dcm_from_quat(q)
        theta, phi, psi = euler_pry_from_dcm(C)
        assert np.abs(dcm_from_euler_pry(theta, phi, psi) - C).max() < 1e-13


@pytest.mark.parametrize("psi", [0.3, 1.7, -2.5])
def test_small_angle_eq3_is_second_order(psi: float) -> None:
    """Eq. 3 differs from Eq. 2 by O(angle²): the error quarters (ratio 4 ± 0.1) when pitch and roll halve."""
    errors = []
    for eps in (0.02, 0.01, 0.005):
        theta, phi = 0.7 * eps, -1.1 * eps
        errors.append(float(np.abs(dcm_small_angle(theta, phi, psi) - dcm_from_euler_pry(theta, phi, psi)).max()))
        # first-order agreement: below (|theta| + |phi|)² (the second-order terms' size)
        assert errors[-1] < (abs(theta) + abs(phi)) ** 2
    for coarse, fine in zip(errors, errors[1:], strict=False):
        assert coarse / fine == pytest.approx(4.0, abs=0.1)


def test_despun_frame_eq10_removes_the_spin() -> None:
    """Eq. 10: with zero pitch/roll, the despun axes written in frame i are x_i, y_i, z_i (1e-15)."""
    for psi in (0.0, 0.4, 2.0, -2.9):
        d_in_i = despun_from_body(psi) @ dcm_from_euler_pry(0.0, 0.0, psi)
        assert np.abs(d_in_i - np.eye(3)).max() < 1e-15
        assert np.abs(despun_from_body(psi) @ despun_from_body(psi).T - np.eye(3)).max() < 1e-15


# --- rates (Eq. 8, quaternion kinematics) ----------------------------------------------------------


def _smooth_angles(t: float, p: np.ndarray) -> np.ndarray:
    """[theta, phi, psi](t): offsets + sinusoids, |phi| < 1.2 rad (away from the Eq. 8 singularity)."""
    return np.array(
        [
            p[0] + p[1] * math.sin(p[2] * t + p[3]),
            0.6 * math.sin(p[4] * t + p[5]) + p[6],
            p[7] + p[8] * t + 0.3 * math.sin(p[9] * t),
        ]
    )


def _smooth_angle_rates(t: float, p: np.ndarray) -> np.ndarray:
    return np.array(
        [
            p[1] * p[2] * math.cos(p[2] * t + p[3]),
            0.6 * p[4] * math.cos(p[4] * t + p[5]),
            p[8] + 0.3 * p[9] * math.cos(p[9] * t),
        ]
    )


def _random_motion(rng: np.random.Generator) -> np.ndarray:
    p = rng.uniform(-1.0, 1.0, 10)
    p[6] *= 0.5  # roll offset: |phi| <= 1.1 rad
    return p


def _body_rate_from_dcm(C_of_t, t: float, h: float = 1e-3) -> np.ndarray:
    """omega_B from Ċ = -[ω×] C, with Ċ by fourth-order central differences."""
    C = C_of_t(t)
    return _unskew(-_d1(C_of_t, t, h) @ C.T)


def test_euler_rates_eq8_match_finite_differences() -> None:
    """Eq. 8 applied to FD body rates of a smooth Eq. 2 motion gives the analytic angle rates (1e-9 rad/s)."""
    rng = np.random.default_rng(RNG_SEED + 7)
    worst = 0.0
    for _ in range(50):
        p = _random_motion(rng)
        t = float(rng.uniform(0.0, 10.0))

        def C_of_t(tt: float, p: np.ndarray = p) -> np.ndarray:
            return dcm_from_euler_pry(*_smooth_angles(tt, p))

        w = _body_rate_from_dcm(C_of_t, t)
        theta, phi, psi = _smooth_angles(t, p)
        rates = euler_rates_pry(phi, psi, w)
        worst = max(worst, float(np.abs(rates - _smooth_angle_rates(t, p)).max()))
    assert worst < 1e-9


def _dcm_indep(q: np.ndarray) -> np.ndarray:
    """(q0² - e·e) 1 + 2 e eᵀ - 2 q0 [e×] (Schaub & Junkins), written here independently."""
    q0, e = q[0], q[1:]
    return (q0 * q0 - e @ e) * np.eye(3) + 2.0 * np.outer(e, e) - 2.0 * q0 * _skew(e)


def test_quat_derivative_matches_dcm_kinematics() -> None:
    """Moving q along quat_derivative(q, w) turns its DCM as Ċ = -[w×] C (central FD, 1e-9 relative)."""
    rng = np.random.default_rng(RNG_SEED + 8)
    h = 1e-5
    for q in _random_unit_quats(rng, 100):
        w = rng.uniform(-1.0, 1.0, 3)
        dq = quat_derivative(q, w)
        C_dot = (_dcm_indep(q + h * dq) - _dcm_indep(q - h * dq)) / (2.0 * h)
        expected = -_skew(w) @ _dcm_indep(q)
        assert np.abs(C_dot - expected).max() < 1e-9 * max(1.0, float(np.linalg.norm(w)))
        assert abs(float(q @ dq)) < 1e-15  # |q| stays 1 to first order


def test_quat_derivative_along_a_smooth_motion() -> None:
    """d/dt of the quaternion of a smooth Eq. 2 motion equals quat_derivative(q, w_FD) (1e-9 1/s)."""
    rng = np.random.default_rng(RNG_SEED + 9)
    for _ in range(30):
        p = _random_motion(rng)
        t = float(rng.uniform(0.0, 10.0))

        def C_of_t(tt: float, p: np.ndarray = p) -> np.ndarray:
            return dcm_from_euler_pry(*_smooth_angles(tt, p))

        def q_of_t(tt: float, C_of_t=C_of_t, t0: float = t) -> np.ndarray:
            q = quat_from_dcm(C_of_t(tt))
            q_ref = quat_from_dcm(C_of_t(t0))
            return q if float(q @ q_ref) >= 0.0 else -q  # keep one sign across the stencil

        w = _body_rate_from_dcm(C_of_t, t)
        dq_fd = _d1(q_of_t, t, 1e-3)
        assert np.abs(quat_derivative(q_of_t(t), w) - dq_fd).max() < 1e-9


# --- sun-pointing errors (Eqs. 15-18) -----------------------------------------------------------------


def test_sun_pointing_errors_eq15_geometry() -> None:
    """sin(delta_x) = y_b·z_i and -sin(delta_y) = x_b·z_i with z_i in body axes from R3 R1 R2 (1e-14)."""
    rng = np.random.default_rng(RNG_SEED + 10)
    z_i = np.array([0.0, 0.0, 1.0])
    for theta, phi, psi in rng.uniform(-1.2, 1.2, (100, 3)):
        C = _R3(psi) @ _R1(phi) @ _R2(theta)
        sun_B = C @ z_i
        dx, dy = sun_pointing_errors(dcm_from_euler_pry(theta, phi, psi))
        assert abs(math.sin(dx) - sun_B[1]) < 1e-14
        assert abs(-math.sin(dy) - sun_B[0]) < 1e-14
        assert abs(pointing_error_total(dcm_from_euler_pry(theta, phi, psi)) - math.acos(sun_B[2])) < 1e-12


@pytest.mark.parametrize("psi", [0.3, 1.7, -2.5])
def test_sun_pointing_errors_small_angle_eq17(psi: float) -> None:
    """Eq. 17 matches Eq. 15 for small pitch/roll; the error is third order (ratio 8 ± 0.2 on halving)."""
    errors = []
    for eps in (0.04, 0.02, 0.01):
        theta, phi = 0.7 * eps, -1.1 * eps
        exact = sun_pointing_errors(dcm_from_euler_pry(theta, phi, psi))
        small = np.array(sun_pointing_errors_small(theta, phi, psi))
        errors.append(float(np.abs(exact - small).max()))
    assert errors[-1] < 1e-6
    for coarse, fine in zip(errors, errors[1:], strict=False):
        assert coarse / fine == pytest.approx(8.0, abs=0.2)


def _eq18_residual(eps: float, t: float) -> tuple[float, float]:
    """max |delta_dot - Eq. 18| and max |delta_dot| along a spinning motion with pitch/roll of size eps."""
    ws = 0.0114  # [rad/s] 0.109 rpm, the paper's scan spin
    wn = 0.0033  # [rad/s] a nutation-like frequency

    def angles(tt: float) -> np.ndarray:
        theta = eps * (0.8 * math.sin(wn * tt + 0.3) + 0.2)
        phi = eps * (0.6 * math.cos(1.7 * wn * tt) - 0.4)
        psi = ws * tt + 0.05 * math.sin(wn * tt)
        return np.array([theta, phi, psi])

    def C_of_t(tt: float) -> np.ndarray:
        return dcm_from_euler_pry(*angles(tt))

    def delta(tt: float) -> np.ndarray:
        return sun_pointing_errors(C_of_t(tt))

    h = 0.5  # [s], against time scales of ~100 s
    w = _body_rate_from_dcm(C_of_t, t, h)
    psi_dot = _d1(angles, t, h)[2]
    dx, dy = delta(t)
    eq18 = np.array([w[0] + psi_dot * dy, w[1] - psi_dot * dx])
    delta_dot = _d1(delta, t, h)
    return float(np.abs(delta_dot - eq18).max()), float(np.abs(delta_dot).max())


def test_sun_pointing_error_rates_eq18() -> None:
    """Eq. 18 holds along a motion with small pitch/roll to 0.2 % of delta_dot, the residual third order (ratio 8)."""
    for t in (37.0, 410.0, 1234.0):
        res = [_eq18_residual(eps, t) for eps in (0.04, 0.02, 0.01)]
        for r, scale in res:
            assert r < 2e-3 * scale
        # the residual scales as eps³ (delta_dot as eps): halving eps divides it by ~8
        assert res[0][0] / res[1][0] == pytest.approx(8.0, abs=0.1)
        assert res[1][0] / res[2][0] == pytest.approx(8.0, abs=0.1)


def test_pointing_error_total_is_accurate_for_small_angles() -> None:
    """A pure pitch a (1e-9 to 1e-3 rad) puts z_b exactly a from z_i: the total error is a to 1e-6 relative.

    Regression: acos(b33) read 0 below ~1.5e-8 rad (one ulp of b33 near 1); atan2 keeps every digit.
    """
    for angle in (1e-9, 1e-8, 1e-7, 1e-5, 1e-3):
        B = dcm_from_euler_pry(angle, 0.0, 0.3)
        assert pointing_error_total(B) == pytest.approx(angle, rel=1e-6)
