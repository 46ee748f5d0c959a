"""Orbit geometry (Eqs. A4-A7) and gravity-gradient torque forms (Eqs. A1, A8, A10, A12, A13, A15).

Every check is against truth built independently of the code under test: the frames from classical
orbital elements, the torque from the gradient of the potential energy, the closed forms from the
full vector form, and the spin average by numerical quadrature.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from engine.analysis.attitude import dcm_from_euler_pry
from engine.analysis.gravity_gradient import (
    gg_torque_B,
    gg_torque_principal_A8,
    gg_torque_quasi_inertial_A13,
    gg_torque_spin_averaged_A15,
    gg_torque_zero_errors_A10,
    spin_axis_inertia_excess,
)
from engine.analysis.orbit import dcm_iI, dcm_rI, gg_constant, orbit_normal_I, rhat_I, y3_row, y_matrix
from engine.analysis.secular import gg_torque_i_A12
from engine.constants import MU_EARTH_M3_S2, OBLIQUITY_PAPER_RAD, R_EARTH_M

RNG_SEED = 19731101
N_RANDOM = 200


def _angles(rng: np.random.Generator, n: int = N_RANDOM) -> np.ndarray:
    return rng.uniform(-2.0 * math.pi, 2.0 * math.pi, size=(n, 5))


def _R1(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])


def _R3(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


# ECI (X to the vernal equinox, Z north) -> frame I components: x_I = -Y, y_I = Z, z_I = -X.
I_FROM_ECI = np.array([[0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]])


def _skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def _rotation(axis_angle: np.ndarray) -> np.ndarray:
    """Rodrigues: the rotation matrix that turns vectors by axis_angle (active)."""
    ang = float(np.linalg.norm(axis_angle))
    if ang == 0.0:
        return np.eye(3)
    k = _skew(axis_angle / ang)
    return np.eye(3) + math.sin(ang) * k + (1.0 - math.cos(ang)) * (k @ k)


def _random_inertia(rng: np.random.Generator) -> np.ndarray:
    """A physical, non-diagonal inertia tensor [kg·m²] (principal values obey the triangle rule)."""
    a, b = rng.uniform(1000.0, 8000.0, 2)
    principal = np.diag([a, b, rng.uniform(abs(a - b) + 10.0, a + b - 10.0)])
    Q = _rotation(rng.normal(size=3))
    return Q @ principal @ Q.T


# ---------------------------------------------------------------- frames and Eq. A7


def test_A7_as_printed_equals_row_3_of_the_frame_built_Y_matrix() -> None:
    rng = np.random.default_rng(RNG_SEED)
    worst = 0.0
    for alpha, beta, xi, theta_s, gamma in _angles(rng):
        worst = max(
            worst,
            float(np.abs(y3_row(alpha, beta, xi, theta_s, gamma) - y_matrix(alpha, beta, xi, theta_s, gamma)[2]).max()),
        )
    assert worst < 1e-12  # measured 2.2e-16


def test_A7_default_obliquity_is_23deg27min() -> None:
    assert OBLIQUITY_PAPER_RAD == pytest.approx(math.radians(23.45), abs=1e-15)
    rng = np.random.default_rng(1)
    a, b, x, t = rng.uniform(0, 6, 4)
    np.testing.assert_allclose(y3_row(a, b, x, t), y3_row(a, b, x, t, math.radians(23.45)), atol=1e-15)


@pytest.mark.parametrize("which", ["i", "r", "Y"])
def test_frames_are_orthonormal_and_right_handed(which: str) -> None:
    rng = np.random.default_rng(RNG_SEED + 1)
    for alpha, beta, xi, theta_s, gamma in _angles(rng, 50):
        if which == "i":
            C = dcm_iI(theta_s, gamma)
        elif which == "r":
            C = dcm_rI(alpha, beta, xi)
        else:
            C = y_matrix(alpha, beta, xi, theta_s, gamma)
        np.testing.assert_allclose(C @ C.T, np.eye(3), atol=1e-13)
        np.testing.assert_allclose(np.cross(C[0], C[1]), C[2], atol=1e-13)  # right-handed
        assert np.linalg.det(C) == pytest.approx(1.0, abs=1e-13)


def test_orbit_position_and_normal_match_classical_elements() -> None:
    """beta = RAAN - 180°, xi = inclination, alpha = argument of latitude (ECI built independently)."""
    rng = np.random.default_rng(RNG_SEED + 2)
    for alpha, beta, xi, _, _ in _angles(rng):
        raan = beta + math.pi
        pqw_to_eci = _R3(raan).T @ _R1(xi).T @ _R3(alpha).T
        r_eci = pqw_to_eci @ np.array([1.0, 0.0, 0.0])
        h_eci = _R3(raan).T @ _R1(xi).T @ np.array([0.0, 0.0, 1.0])
        np.testing.assert_allclose(rhat_I(alpha, beta, xi), I_FROM_ECI @ r_eci, atol=1e-14)
        np.testing.assert_allclose(orbit_normal_I(beta, xi), I_FROM_ECI @ h_eci, atol=1e-14)


def test_sun_direction_z_i_matches_ecliptic_longitude() -> None:
    """z_i is the Sun at ecliptic longitude 180° + theta_s (theta_s = 0 at the autumnal equinox)."""
    eps = OBLIQUITY_PAPER_RAD
    for theta_s in np.linspace(0.0, 2.0 * math.pi, 13):
        lam = math.pi + theta_s
        sun_eci = np.array([math.cos(lam), math.sin(lam) * math.cos(eps), math.sin(lam) * math.sin(eps)])
        np.testing.assert_allclose(dcm_iI(theta_s, eps)[2], I_FROM_ECI @ sun_eci, atol=1e-15)
    # x_i is normal to the ecliptic
    ecl_pole_eci = np.array([0.0, -math.sin(eps), math.cos(eps)])
    assert abs(abs(float(dcm_iI(0.7, eps)[0] @ (I_FROM_ECI @ ecl_pole_eci))) - 1.0) < 1e-15


def test_Y_row_3_is_the_nadir_in_frame_i() -> None:
    rng = np.random.default_rng(RNG_SEED + 3)
    for alpha, beta, xi, theta_s, gamma in _angles(rng, 50):
        nadir_i = -dcm_iI(theta_s, gamma) @ rhat_I(alpha, beta, xi)
        np.testing.assert_allclose(y3_row(alpha, beta, xi, theta_s, gamma), nadir_i, atol=1e-14)


# ---------------------------------------------------------------- Eq. A1 (full form)


def _potential(K: float, I_B: np.ndarray, s_B: np.ndarray) -> float:
    """Attitude-dependent gravity-gradient potential energy U = (3 mu / 2 r³) sᵀ I s [J] (K = 3 mu / r³)."""
    return 0.5 * K * float(s_B @ I_B @ s_B)


def test_gg_torque_B_equals_minus_gradient_of_potential() -> None:
    """T·dθ = -dU for a small body rotation dθ: body components of a fixed s turn by -dθ."""
    rng = np.random.default_rng(RNG_SEED + 4)
    K = gg_constant(R_EARTH_M + 370400.0)
    h = 1e-5  # [rad]
    for _ in range(40):
        I_B = _random_inertia(rng)
        s = rng.normal(size=3)
        s /= np.linalg.norm(s)
        oracle = np.empty(3)
        for k in range(3):
            d = np.zeros(3)
            d[k] = h
            up = _potential(K, I_B, _rotation(-d) @ s)
            dn = _potential(K, I_B, _rotation(d) @ s)
            oracle[k] = -(up - dn) / (2.0 * h)
        T = gg_torque_B(K, I_B, s)
        scale = K * float(np.abs(I_B).max())
        np.testing.assert_allclose(T, oracle, atol=1e-8 * scale)
        np.testing.assert_allclose(T, K * np.cross(s, I_B @ s), rtol=0, atol=1e-14 * scale)
        np.testing.assert_allclose(gg_torque_B(K, I_B, -s), T, atol=1e-14 * scale)  # quadratic in s


def test_A1_coefficient_is_3g0_over_SM_cubed() -> None:
    """Printed "3g0/S_M 3": with the dimensional vector S_M, the factor is 3 g0 / S_M³ (g0 = mu / S_M²)."""
    S_M = R_EARTH_M + 370400.0
    g0 = MU_EARTH_M3_S2 / S_M**2
    rng = np.random.default_rng(RNG_SEED + 5)
    I_B = _random_inertia(rng)
    s = rng.normal(size=3)
    s /= np.linalg.norm(s)
    S = S_M * s
    truth = gg_torque_B(gg_constant(S_M), I_B, s)
    np.testing.assert_allclose(3.0 * g0 / S_M**3 * np.cross(S, I_B @ S), truth, rtol=1e-12)
    # K of Eq. A8 is 3 g0 / S_M (multiplying unit-vector products), the same number as 3 mu / S_M³.
    assert 3.0 * g0 / S_M == pytest.approx(gg_constant(S_M), rel=1e-15)


# ---------------------------------------------------------------- Eqs. A8, A10, A12, A13, A15


def _principal(rng: np.random.Generator) -> tuple[float, float, float]:
    Ixx, Iyy = rng.uniform(1000.0, 80000.0, 2)
    return float(Ixx), float(Iyy), float(rng.uniform(abs(Ixx - Iyy), Ixx + Iyy))


def test_A8_equals_full_form_for_principal_inertia() -> None:
    rng = np.random.default_rng(RNG_SEED + 6)
    K = 3.9e-6
    for _ in range(100):
        Ixx, Iyy, Izz = _principal(rng)
        A, B, C = rng.normal(size=3) / math.sqrt(3.0)
        truth = gg_torque_B(K, np.diag([Ixx, Iyy, Izz]), np.array([A, B, C]))
        np.testing.assert_allclose(gg_torque_principal_A8(K, Ixx, Iyy, Izz, A, B, C), truth, atol=1e-15)


def test_A10_equals_A8_at_zero_pitch_and_roll() -> None:
    """A6 with b = dcm_Bi(theta=phi=0, psi): A10, including the re-bracketed T_gz, is A8."""
    rng = np.random.default_rng(RNG_SEED + 7)
    K = 3.9e-6
    for alpha, beta, xi, theta_s, psi in _angles(rng):
        Ixx, Iyy, Izz = _principal(rng)
        y3 = y3_row(alpha, beta, xi, theta_s)
        A, B, C = dcm_from_euler_pry(0.0, 0.0, psi) @ y3  # Eq. A6
        a8 = gg_torque_principal_A8(K, Ixx, Iyy, Izz, A, B, C)
        np.testing.assert_allclose(gg_torque_zero_errors_A10(K, Ixx, Iyy, Izz, y3, psi), a8, atol=1e-14)


def test_A10_printed_bracket_read_literally_is_wrong() -> None:
    """Printed T_gz "[y31 y32 cos2psi + 1/2 (y32² - y31²] sin2psi]": sin 2psi multiplies the 2nd term only."""
    rng = np.random.default_rng(RNG_SEED + 11)
    K, Ixx, Iyy, Izz = 1.0, 1.0, 2.0, 2.5
    worst = 0.0
    for alpha, beta, xi, theta_s, psi in _angles(rng):
        y3 = y3_row(alpha, beta, xi, theta_s)
        y31, y32, _ = y3
        A, B, _ = dcm_from_euler_pry(0.0, 0.0, psi) @ y3
        truth = K * (Iyy - Ixx) * A * B  # Eq. A8, z component
        literal = K * (Iyy - Ixx) * (y31 * y32 * math.cos(2 * psi) + 0.5 * (y32**2 - y31**2)) * math.sin(2 * psi)
        assert gg_torque_zero_errors_A10(K, Ixx, Iyy, Izz, y3, psi)[2] == pytest.approx(truth, abs=1e-15)
        worst = max(worst, abs(literal - truth))
    assert worst > 0.1  # measured 0.63 (in units of K (Iyy - Ixx))


def test_A13_is_A10_written_in_frame_i() -> None:
    rng = np.random.default_rng(RNG_SEED + 8)
    K = 3.9e-6
    for alpha, beta, xi, theta_s, psi in _angles(rng):
        Ixx, Iyy, Izz = _principal(rng)
        y3 = y3_row(alpha, beta, xi, theta_s)
        T_B = gg_torque_zero_errors_A10(K, Ixx, Iyy, Izz, y3, psi)
        T_i = dcm_from_euler_pry(0.0, 0.0, psi).T @ T_B
        np.testing.assert_allclose(gg_torque_quasi_inertial_A13(K, Ixx, Iyy, Izz, y3, psi), T_i, atol=1e-14)


def _A12_as_printed(K: float, Ixx: float, Iyy: float, Izz: float, nadir_B: np.ndarray, b: np.ndarray) -> np.ndarray:
    A, B, C = nadir_B
    return K * np.array(
        [
            (Izz - Iyy) * B * C * b[0, 0] + (Ixx - Izz) * A * B * b[1, 0] + (Iyy - Ixx) * A * B * b[2, 0],  # "AB b21"
            (Izz - Iyy) * B * C * b[0, 1] + (Ixx - Izz) * A * C * b[1, 1] + (Iyy - Ixx) * A * B * b[2, 1],
            (Izz - Iyy) * B * C * b[0, 2] + (Ixx - Izz) * A * C * b[1, 2] + (Iyy - Ixx) * A * B * b[2, 2],
        ]
    )


def test_A12_is_B_transpose_times_body_torque_and_printed_first_line_is_wrong() -> None:
    rng = np.random.default_rng(RNG_SEED + 9)
    K = 3.9e-6
    worst_printed = 0.0
    for alpha, beta, xi, theta_s, _ in _angles(rng):
        Ixx, Iyy, Izz = _principal(rng)
        theta, phi, psi = rng.uniform(-math.pi, math.pi, 3)
        b = dcm_from_euler_pry(theta, phi, psi)
        nadir_B = b @ y3_row(alpha, beta, xi, theta_s)  # Eq. A6
        T_i = b.T @ gg_torque_B(K, np.diag([Ixx, Iyy, Izz]), nadir_B)
        scale = K * max(Ixx, Iyy, Izz)
        np.testing.assert_allclose(gg_torque_i_A12(K, Ixx, Iyy, Izz, nadir_B, b), T_i, atol=1e-14 * scale)
        printed = _A12_as_printed(K, Ixx, Iyy, Izz, nadir_B, b)
        np.testing.assert_allclose(printed[1:], T_i[1:], atol=1e-14 * scale)  # lines 2 and 3 are right
        worst_printed = max(worst_printed, abs(printed[0] - T_i[0]) / scale)
    assert worst_printed > 0.1  # measured 0.49 of K*Imax: "AB b21" must read "AC b21"


def test_A15_is_the_spin_average_of_A13_with_a_minus_sign_on_T_ay() -> None:
    rng = np.random.default_rng(RNG_SEED + 10)
    K = 3.9e-6
    psis = 2.0 * math.pi * np.arange(64) / 64  # A13 is degree 2 in psi: the periodic trapezoid is exact
    for alpha, beta, xi, theta_s, _ in _angles(rng, 60):
        Ixx, Iyy, Izz = _principal(rng)
        I = spin_axis_inertia_excess(Ixx, Iyy, Izz)
        y3 = y3_row(alpha, beta, xi, theta_s)
        avg = np.mean([gg_torque_quasi_inertial_A13(K, Ixx, Iyy, Izz, y3, p) for p in psis], axis=0)
        scale = K * max(Ixx, Iyy, Izz)
        np.testing.assert_allclose(avg, gg_torque_spin_averaged_A15(K, I, y3), atol=1e-14 * scale)
        y31, y32, y33 = y3
        assert avg[1] == pytest.approx(-K * I * y33 * y31, abs=1e-14 * scale)  # not the printed +K I y33 y31
        assert avg[2] == pytest.approx(0.0, abs=1e-14 * scale)  # T_az = 0: yaw torque averages out


def test_A15_printed_sign_is_wrong_by_twice_the_term() -> None:
    K, (Ixx, Iyy, Izz) = 3.9e-6, (4580.0, 53700.0, 55700.0)
    I = spin_axis_inertia_excess(Ixx, Iyy, Izz)
    y3 = y3_row(0.3, 0.4, math.radians(28.5), 1.1)
    psis = 2.0 * math.pi * np.arange(16) / 16
    avg_y = float(np.mean([gg_torque_quasi_inertial_A13(K, Ixx, Iyy, Izz, y3, p)[1] for p in psis]))
    printed = K * I * y3[2] * y3[0]
    assert avg_y == pytest.approx(-printed, rel=1e-12)
    assert abs(avg_y - printed) == pytest.approx(2.0 * abs(printed), rel=1e-12)
