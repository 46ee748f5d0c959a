"""Rigid-body dynamics of engine/core/dynamics.py against an independent numpy model and the paper's Eqs. 12-13.

Truth:

* Euler's equations ``I ω̇ = T - ω × (I ω)`` solved with ``np.cross`` / ``np.linalg.solve`` for a full
  (non-diagonal) inertia tensor;
* quaternion kinematics ``q̇ = ½ q ⊗ (0, ω)`` and the body components of an inertial vector
  ``v_B = q* ⊗ v_N ⊗ q``, with a Hamilton product written here;
* the gravity-gradient torque ``K s × (I s)`` by ``np.cross``;
* the paper's small-angle roll/pitch equations (Eqs. 12-13), rederived in the docstring of
  :func:`_eq12_accelerations`, against the full nonlinear model integrated by DOP853 and
  differentiated numerically.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from engine.analysis.attitude import dcm_from_euler_pry, euler_pry_from_dcm
from engine.analysis.rigid_body import angular_momentum_I, rotational_energy, state_derivative_array
from engine.core.dynamics import (
    inertia9,
    principal_coefficients,
    rotate_to_body,
    rotate_to_inertial,
    state_derivative,
    state_derivative_principal,
)
from engine.core.frames import dcm_from_quat, quat_from_dcm
from schemas.units import slug_ft2_to_kg_m2

RNG_SEED = 19731103

# A non-symmetric, non-diagonal, physical inertia tensor [kg·m²] (eigenvalues ~ 5.6e3, 7.2e4, 7.7e4).
I_FULL = np.array(
    [
        [6210.0, 850.0, -1300.0],
        [850.0, 72800.0, 2400.0],
        [-1300.0, 2400.0, 75500.0],
    ]
)
# The paper's celestial-scan vehicle (principal axes), for Eqs. 12-13.
I_SCAN = np.diag([slug_ft2_to_kg_m2(v) for v in (4580.0, 53700.0, 55700.0)])
SPIN_RAD_S = 0.109 * 2.0 * math.pi / 60.0  # [rad/s] 0.109 rpm


# --- independent model --------------------------------------------------------------------------


def _hamilton(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Hamilton product p ⊗ q of scalar-first quaternions."""
    p0, pv = p[0], p[1:]
    q0, qv = q[0], q[1:]
    return np.array([p0 * q0 - pv @ qv, *(p0 * qv + q0 * pv + np.cross(pv, qv))])


def _conj(q: np.ndarray) -> np.ndarray:
    return np.array([q[0], -q[1], -q[2], -q[3]])


def _to_body(q: np.ndarray, v_N: np.ndarray) -> np.ndarray:
    """Body components of a frame-N vector: q* ⊗ (0, v) ⊗ q (passive rotation by q_BN)."""
    return _hamilton(_hamilton(_conj(q), np.array([0.0, *v_N])), q)[1:]


def _reference_derivative(
    x: np.ndarray, n_I: np.ndarray, K: float, I_B: np.ndarray, torque_B: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(x_dot [7], gravity-gradient torque [3]) from the independent model."""
    q, w = x[:4], x[4:7]
    s = _to_body(q, n_I)
    gg = K * np.cross(s, I_B @ s)
    w_dot = np.linalg.solve(I_B, torque_B + gg - np.cross(w, I_B @ w))
    q_dot = 0.5 * _hamilton(q, np.array([0.0, *w]))
    return np.concatenate([q_dot, w_dot]), gg


def _random_case(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, float, np.ndarray]:
    q = rng.standard_normal(4)
    q /= np.linalg.norm(q)
    w = rng.uniform(-0.05, 0.05, 3)  # [rad/s]
    n = rng.standard_normal(3)
    n /= np.linalg.norm(n)
    K = float(rng.uniform(1e-6, 1e-5))  # [rad/s²] LEO range
    torque = rng.uniform(-5.0, 5.0, 3)  # [N·m]
    return np.concatenate([q, w]), n, K, torque


def _engine(x: np.ndarray, n: np.ndarray, K: float, I_B: np.ndarray, torque: np.ndarray) -> np.ndarray:
    return np.array(
        state_derivative(
            *x, *n, K, inertia9(I_B), inertia9(np.linalg.inv(I_B)), float(torque[0]), float(torque[1]), float(torque[2])
        )
    )


# --- state_derivative -------------------------------------------------------------------------------


def test_hamilton_helpers_are_consistent_with_dcm() -> None:
    """The test's own q* ⊗ v ⊗ q equals dcm_from_quat(q) @ v (so the two models share a convention; 1e-15)."""
    rng = np.random.default_rng(RNG_SEED)
    for _ in range(50):
        q = rng.standard_normal(4)
        q /= np.linalg.norm(q)
        v = rng.standard_normal(3)
        assert np.abs(_to_body(q, v) - dcm_from_quat(q) @ v).max() < 1e-15 * float(np.linalg.norm(v))


def test_state_derivative_matches_independent_model_full_tensor() -> None:
    """state_derivative equals the np.cross / np.linalg.solve / Hamilton model for a full tensor (1e-12 rel)."""
    rng = np.random.default_rng(RNG_SEED + 1)
    for _ in range(200):
        x, n, K, torque = _random_case(rng)
        got = _engine(x, n, K, I_FULL, torque)
        x_dot, gg = _reference_derivative(x, n, K, I_FULL, torque)
        # quaternion rates: scale |w|/2
        assert np.abs(got[:4] - x_dot[:4]).max() < 1e-15 + 1e-13 * np.abs(x_dot[:4]).max()
        # angular accelerations: compare against the largest term entering them
        w = x[4:7]
        scale = (np.abs(np.linalg.inv(I_FULL)) @ (np.abs(torque) + np.abs(gg) + np.abs(np.cross(w, I_FULL @ w)))).max()
        assert np.abs(got[4:7] - x_dot[4:7]).max() < 1e-12 * scale
        assert np.abs(got[7:10] - gg).max() < 1e-12 * max(1e-30, float(np.abs(gg).max()))


def test_quaternion_rotations_match_the_hamilton_model() -> None:
    """rotate_to_body is q* ⊗ v ⊗ q and rotate_to_inertial its inverse, for unit q (1e-15 of |v|)."""
    rng = np.random.default_rng(RNG_SEED + 5)
    for _ in range(200):
        q = rng.standard_normal(4)
        q /= np.linalg.norm(q)
        v = rng.standard_normal(3) * rng.uniform(1e-3, 1e3)
        body = np.array(rotate_to_body(*q, *v))
        assert np.abs(body - _to_body(q, v)).max() < 1e-15 * 4.0 * float(np.linalg.norm(v))
        back = np.array(rotate_to_inertial(*q, *body))
        assert np.abs(back - v).max() < 1e-15 * 8.0 * float(np.linalg.norm(v))


def test_principal_derivative_matches_independent_model() -> None:
    """Eq. 6 with Eq. A8 (state_derivative_principal) equals the np.cross / solve model for a diagonal
    tensor, torque included (1e-12 of the largest term), over 200 random states at unit q."""
    rng = np.random.default_rng(RNG_SEED + 6)
    for _ in range(200):
        x, n, K, torque = _random_case(rng)
        I_diag = rng.uniform(1e3, 1e5, 3)
        I_B = np.diag(I_diag)
        coef = principal_coefficients(*I_diag)
        e = torque / I_diag
        got = np.array(state_derivative_principal(*x, *n, K, coef, *e))
        x_dot, gg = _reference_derivative(x, n, K, I_B, torque)
        assert np.abs(got[:4] - x_dot[:4]).max() < 1e-15 + 1e-13 * np.abs(x_dot[:4]).max()
        w = x[4:7]
        scale = ((np.abs(torque) + np.abs(gg) + np.abs(np.cross(w, I_B @ w))) / I_diag).max()
        assert np.abs(got[4:7] - x_dot[4:7]).max() < 1e-12 * scale
        # and the full-tensor kernel agrees on the same principal body
        full = _engine(x, n, K, I_B, torque)[:7]
        assert np.abs(got[4:7] - full[4:7]).max() < 1e-12 * scale


def test_state_derivative_array_matches_scalar_form() -> None:
    """The array wrapper returns the first 7 outputs of the scalar kernel (bit for bit)."""
    rng = np.random.default_rng(RNG_SEED + 2)
    x, n, K, torque = _random_case(rng)
    got = state_derivative_array(x, n, K, I_FULL, torque)
    assert got.shape == (7,)
    ref = _engine(x, n, K, I_FULL, torque)[:7]
    assert np.array_equal(got, ref)


def test_gravity_gradient_torque_matches_cross_product_formula() -> None:
    """GG output = K s × (I s), s the nadir in body axes (1e-12 rel), normal to s, and zero on principal axes."""
    rng = np.random.default_rng(RNG_SEED + 3)
    zero_w = np.zeros(3)
    for _ in range(200):
        x, n, K, _ = _random_case(rng)
        x[4:7] = zero_w
        gg = _engine(x, n, K, I_FULL, np.zeros(3))[7:10]
        s = dcm_from_quat(x[:4]) @ n
        ref = K * np.cross(s, I_FULL @ s)
        assert np.abs(gg - ref).max() < 1e-12 * float(np.abs(ref).max())
        assert abs(float(gg @ s)) < 1e-12 * float(np.linalg.norm(gg))
    # Nadir along a principal axis: no torque (to rounding of K·I, 1e-16 relative)
    eigval, eigvec = np.linalg.eigh(I_FULL)
    q_id = np.array([1.0, 0.0, 0.0, 0.0])
    for k in range(3):
        gg = _engine(np.concatenate([q_id, zero_w]), eigvec[:, k], 4e-6, I_FULL, np.zeros(3))[7:10]
        assert np.abs(gg).max() < 1e-14 * 4e-6 * float(eigval.max())


def test_torque_free_invariants_have_zero_rate() -> None:
    """With K = 0 and no torque, dE/dt = w·I ẇ = 0 and dH_I/dt = 0 at the derivative level (1e-12 rel)."""
    rng = np.random.default_rng(RNG_SEED + 4)
    for _ in range(50):
        x, n, _, _ = _random_case(rng)
        d = _engine(x, n, 0.0, I_FULL, np.zeros(3))
        w, w_dot = x[4:7], d[4:7]
        Iw = I_FULL @ w
        assert abs(float(w @ I_FULL @ w_dot)) < 1e-12 * float(np.abs(w).max() * np.abs(np.cross(w, Iw)).max())
        # H_I = C_IB I w; d/dt = C_IB (I ẇ + w × I w) = 0
        assert np.abs(I_FULL @ w_dot + np.cross(w, Iw)).max() < 1e-12 * float(np.abs(np.cross(w, Iw)).max())


def test_energy_and_momentum_helpers() -> None:
    """rotational_energy = ½ wᵀ I w and angular_momentum_I = C_BIᵀ I w, by the test's Hamilton model (1e-12)."""
    rng = np.random.default_rng(RNG_SEED + 5)
    x, _, _, _ = _random_case(rng)
    w = x[4:7]
    assert rotational_energy(x, I_FULL) == pytest.approx(0.5 * float(w @ I_FULL @ w), rel=1e-14)
    H_B = I_FULL @ w
    H_I = _hamilton(_hamilton(x[:4], np.array([0.0, *H_B])), _conj(x[:4]))[1:]
    assert np.abs(angular_momentum_I(x, I_FULL) - H_I).max() < 1e-12 * float(np.abs(H_I).max())


# --- Eqs. 12-13: the paper's small-angle roll/pitch equations -------------------------------------


def _eq12_accelerations(
    phi_dot: float, theta_dot: float, psi: float, tx: float, ty: float, I_B: np.ndarray, ws: float
) -> np.ndarray:
    """[phi_ddot, theta_ddot] by solving Eq. 12 with the Eq. 13 coefficients at spin angle psi.

    Derivation (checks the printed coefficients): with Eq. 9, w_x = phi' c + theta' s, w_y = theta' c - phi' s,
    w_z = psi' = ws, Euler's Eq. 6 projected on the despun axes (Eq. 10: T_x' = T_x c - T_y s,
    T_y' = T_x s + T_y c) gives D phi'' + F theta'' + E phi' + G theta' = T_x' and
    F phi'' + J theta'' + H phi' - E theta' = T_y'.
    """
    Ixx, Iyy, Izz = I_B[0, 0], I_B[1, 1], I_B[2, 2]
    c, s = math.cos(psi), math.sin(psi)
    c2, s2 = math.cos(2.0 * psi), math.sin(2.0 * psi)
    D = Ixx * c * c + Iyy * s * s
    E = (Iyy - Ixx) * ws * s2
    F = 0.5 * (Ixx - Iyy) * s2
    G = (Ixx * c2 - Iyy * c2 + Izz) * ws
    H = (Ixx * c2 - Iyy * c2 - Izz) * ws
    J = Ixx * s * s + Iyy * c * c
    tx_d = tx * c - ty * s
    ty_d = tx * s + ty * c
    M = np.array([[D, F], [F, J]])
    rhs = np.array([tx_d - E * phi_dot - G * theta_dot, ty_d - H * phi_dot + E * theta_dot])
    return np.linalg.solve(M, rhs)


def _full_model_accelerations(
    phi: float, theta: float, phi_dot: float, theta_dot: float, psi: float, tx: float, ty: float, h: float = 0.5
) -> np.ndarray:
    """[phi_ddot, theta_ddot] of the full nonlinear model: DOP853 from the state to ±h, ±2h, 5-point stencil.

    The body rate is the exact inverse of Eq. 8 (w_x = phi' c + theta' cos(phi) s, ...), psi' = the spin.
    """
    c, s = math.cos(psi), math.sin(psi)
    w = np.array(
        [
            phi_dot * c + theta_dot * math.cos(phi) * s,
            -phi_dot * s + theta_dot * math.cos(phi) * c,
            SPIN_RAD_S - theta_dot * math.sin(phi),
        ]
    )
    x0 = np.array([*quat_from_dcm(dcm_from_euler_pry(theta, phi, psi)), *w])
    torque = np.array([tx, ty, 0.0])
    nadir = np.array([0.0, 0.0, 1.0])

    def rhs(_t: float, x: np.ndarray) -> np.ndarray:
        return state_derivative_array(x, nadir, 0.0, I_SCAN, torque)

    def angles(t_end: float) -> np.ndarray:
        if t_end == 0.0:
            q = x0[:4]
        else:
            sol = solve_ivp(rhs, (0.0, t_end), x0, method="DOP853", rtol=1e-13, atol=1e-15)
            assert sol.success
            q = sol.y[:4, -1] / np.linalg.norm(sol.y[:4, -1])
        theta_t, phi_t, _ = euler_pry_from_dcm(dcm_from_quat(q))
        return np.array([phi_t, theta_t])

    a = {k: angles(k * h) for k in (-2, -1, 0, 1, 2)}
    return (-a[2] + 16.0 * a[1] - 30.0 * a[0] + 16.0 * a[-1] - a[-2]) / (12.0 * h * h)


@pytest.mark.parametrize("psi", [0.3, 1.2, 2.6, -0.9])
def test_small_angle_eqs_12_13_match_linearised_full_dynamics(psi: float) -> None:
    """Eq. 12 gives the full model's roll/pitch accelerations to O(eps²) relative.

    Pitch/roll of size eps (and rates eps·ws, body torques eps·Izz·ws²) about pure spin: the residual is
    below eps² of the acceleration and falls by 8 ± 0.2 when eps halves (the expansion is odd in eps).
    """
    residuals = []
    for eps in (0.02, 0.01, 0.005):
        phi, theta = 0.7 * eps, -0.5 * eps
        phi_dot, theta_dot = 0.9 * eps * SPIN_RAD_S, 0.6 * eps * SPIN_RAD_S
        tx, ty = eps * I_SCAN[2, 2] * SPIN_RAD_S**2 * np.array([0.5, -0.8])
        full = _full_model_accelerations(phi, theta, phi_dot, theta_dot, psi, tx, ty)
        lin = _eq12_accelerations(phi_dot, theta_dot, psi, tx, ty, I_SCAN, SPIN_RAD_S)
        residual = float(np.abs(full - lin).max())
        assert residual < eps**2 * float(np.abs(full).max())
        residuals.append(residual)
    assert residuals[0] / residuals[1] == pytest.approx(8.0, abs=0.2)
    assert residuals[1] / residuals[2] == pytest.approx(8.0, abs=0.2)
