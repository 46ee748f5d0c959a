"""The fixed-step RK4 of engine/core/integrators.py: conservation, convergence order, an adaptive oracle, orbit trig.

Truth:

* torque-free rigid body: rotational energy and the inertial angular-momentum vector are constants;
* RK4 is fourth order: halving the step divides the global error by 16;
* scipy ``solve_ivp(DOP853, rtol=1e-12, atol=1e-14)`` on a right-hand side written here with numpy
  (Hamilton product, np.cross, np.linalg.solve), the nadir from the same CircularOrbit;
* the orbit angles' cos/sin evaluated directly;
* the inertial momentum balance ΔH_I = ∫ torque_I dt against the step impulses rk4_step reports;
* for principal axes, rk4_step_principal (Eq. 6 with Eq. A8) against the same truths, and its
  gravity-gradient impulse (a momentum difference) against rk4_step's quadrature;
* a dense step's interpolant (hermite_state) against RK4 run through the same interval in ticks,
  and its third order: halving the step divides its error by 16.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from engine.analysis.orbit import CircularOrbit, rhat_I
from engine.analysis.rigid_body import angular_momentum_I, rotational_energy
from engine.core.dynamics import inertia9, principal_coefficients
from engine.core.environment import half_step_rotation, orbit_trig
from engine.core.integrators import (
    QUAT_NORM_TOL,
    REANCHOR_STEPS,
    check_state,
    free_rate,
    free_step,
    hermite_state,
    momentum_I,
    propagate,
    rk4_combine,
    rk4_step,
    rk4_step_principal,
)
from engine.core.layout import ORB_K, PI_DENSE, STATUS_DIVERGED, STATUS_NONFINITE, STATUS_OK
from engine.presets import resolve
from engine.run import advance, collect, simulate
from engine.setup import build, initial_state, orbit_vector

# Non-symmetric, non-diagonal inertia [kg·m²] (eigenvalues ~ 5.6e3, 7.2e4, 7.7e4).
I_FULL = np.array(
    [
        [6210.0, 850.0, -1300.0],
        [850.0, 72800.0, 2400.0],
        [-1300.0, 2400.0, 75500.0],
    ]
)


def _propagate(x0: np.ndarray, orb: np.ndarray, I_B: np.ndarray, h: float, n_steps: int, every: int) -> np.ndarray:
    out = np.zeros((n_steps // every + 1, 7))
    status, tick = propagate(
        np.asarray(x0, dtype=float), orb, inertia9(I_B), inertia9(np.linalg.inv(I_B)), h, n_steps, every, 1.0, out
    )
    assert (status, tick) == (STATUS_OK, n_steps)
    return out


@pytest.fixture(scope="module")
def gg_free_spin():
    """The gg-free-spin preset's arrays (orbit at the peak secular torque, the scan vehicle, 0.109 rpm)."""
    return build(resolve("gg-free-spin", {"duration_s": 2000.0}))


# --- torque-free rigid body --------------------------------------------------------------------------


def test_torque_free_tumbling_body_conserves_energy_and_momentum_vector() -> None:
    """K = 0, full tensor, 0.57 deg/s tumble, one orbit (~5517 s) at 0.5 s: E and H_I constant to 1e-10 rel.

    Measured: energy 1e-12, |ΔH_I|/|H| 1.3e-11.
    """
    orbit = CircularOrbit.from_altitude(370400.0, math.radians(28.5), 0.3, 0.1, 0.2)
    orb = orbit_vector(orbit)
    orb[ORB_K] = 0.0
    w0 = 0.01 * np.array([0.3, -0.6, 0.75]) / np.linalg.norm([0.3, -0.6, 0.75])  # [rad/s]
    q0 = np.array([0.8, 0.1, -0.3, 0.5]) / np.linalg.norm([0.8, 0.1, -0.3, 0.5])
    x0 = np.concatenate([q0, w0])
    n_steps = round(orbit.period_s / 0.5)
    out = _propagate(x0, orb, I_FULL, 0.5, n_steps, 50)
    E0 = rotational_energy(x0, I_FULL)
    H0 = angular_momentum_I(x0, I_FULL)
    dE = max(abs(rotational_energy(x, I_FULL) - E0) / E0 for x in out)
    dH = max(float(np.linalg.norm(angular_momentum_I(x, I_FULL) - H0)) / float(np.linalg.norm(H0)) for x in out)
    assert dE < 1e-10
    assert dH < 1e-10
    # The motion is a genuine tumble: the body rate vector swings by more than half its size.
    swing = float(np.max(np.linalg.norm(out[:, 4:7] - w0, axis=1)))
    assert swing > 0.5 * float(np.linalg.norm(w0))
    # ... and the attitude quaternion stays unit (renormalised past QUAT_NORM_TOL).
    assert np.abs(np.sum(out[:, :4] ** 2, axis=1) - 1.0).max() <= QUAT_NORM_TOL


def test_rk4_combine_renormalises_the_quaternion_only_past_quat_norm_tol() -> None:
    """A zero update returns q as it is while |q|² - 1 is within QUAT_NORM_TOL, and q / |q| beyond."""
    zero = (0.0,) * 7
    q = np.array([0.8, 0.1, -0.3, 0.5]) / np.linalg.norm([0.8, 0.1, -0.3, 0.5])
    for scale2, renormalised in (
        (1.0 + 0.5 * QUAT_NORM_TOL, False),
        (1.0 + 4.0 * QUAT_NORM_TOL, True),
        (1.0 + 1e-6, True),
    ):
        x = (*(q * math.sqrt(scale2)), 0.01, -0.02, 0.03)
        out = np.array(rk4_combine(x, zero, zero, zero, zero, 0.5 / 6.0))
        n2 = float(np.sum(out[:4] ** 2))
        if renormalised:
            assert abs(n2 - 1.0) <= 1e-15
        else:
            assert out[:4].tolist() == list(x[:4])
        assert out[4:].tolist() == [0.01, -0.02, 0.03]


# --- convergence order with gravity gradient -----------------------------------------------------------


def test_rk4_is_fourth_order_with_gravity_gradient(gg_free_spin) -> None:
    """gg-free-spin over 960 s: errors at h = 16, 8, 4 s against h = 0.5 s fall by 16 (within [12, 20]).

    Measured ratios 16.03 and 16.03; the gravity-gradient effect on the state (7.5e-3 over 960 s) is far
    above the h = 4 s error (1e-8), so the torque is part of what converges.
    """
    run = gg_free_spin
    x0 = initial_state(run.scenario, run.orbit)
    T = 960.0

    def final(h: float, orb: np.ndarray = run.orb) -> np.ndarray:
        n = round(T / h)
        return _propagate(x0, orb, run.I_B, h, n, n)[1]

    ref = final(0.5)
    errors = [float(np.abs(final(h) - ref).max()) for h in (16.0, 8.0, 4.0)]
    assert 12.0 <= errors[0] / errors[1] <= 20.0
    assert 12.0 <= errors[1] / errors[2] <= 20.0
    orb_free = run.orb.copy()
    orb_free[ORB_K] = 0.0
    gg_effect = float(np.abs(final(0.5, orb_free) - ref).max())
    assert gg_effect > 1e4 * errors[2]


# --- DOP853 oracle ---------------------------------------------------------------------------------------


def _hamilton(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    return np.array([p[0] * q[0] - p[1:] @ q[1:], *(p[0] * q[1:] + q[0] * p[1:] + np.cross(p[1:], q[1:]))])


def _oracle_rhs(orbit: CircularOrbit, I_B: np.ndarray):
    K = orbit.K_rad_s2

    def rhs(t: float, x: np.ndarray) -> np.ndarray:
        q, w = x[:4], x[4:7]
        qn = q / np.linalg.norm(q)
        alpha, beta, _ = orbit.angles(t)
        n_I = np.asarray(rhat_I(alpha, beta, orbit.inclination_rad))
        s = _hamilton(_hamilton(qn * np.array([1.0, -1.0, -1.0, -1.0]), np.array([0.0, *n_I])), qn)[1:]
        gg = K * np.cross(s, I_B @ s)
        w_dot = np.linalg.solve(I_B, gg - np.cross(w, I_B @ w))
        q_dot = 0.5 * _hamilton(q, np.array([0.0, *w]))
        return np.concatenate([q_dot, w_dot])

    return rhs


def test_rk4_agrees_with_dop853_oracle_on_gg_free_spin(gg_free_spin) -> None:
    """gg-free-spin physics over 2000 s: RK4 at 0.5 s vs DOP853 (rtol 1e-12) within 1e-10 on q, 1e-13 rad/s on w.

    Measured 5.6e-12 (q) and 6e-15 rad/s (w) against a gravity-gradient effect of 3e-2 on q.
    """
    run = gg_free_spin
    T = 2000.0
    x0 = initial_state(run.scenario, run.orbit)
    ts = np.arange(0.0, T + 1.0, 10.0)
    sol = solve_ivp(_oracle_rhs(run.orbit, run.I_B), (0.0, T), x0, method="DOP853", rtol=1e-12, atol=1e-14, t_eval=ts)
    assert sol.success
    out = _propagate(x0, run.orb, run.I_B, 0.5, round(T / 0.5), 20)
    assert out.shape == sol.y.T.shape
    assert np.abs(out[:, :4] - sol.y[:4].T).max() < 1e-10
    assert np.abs(out[:, 4:7] - sol.y[4:7].T).max() < 1e-13
    orb_free = run.orb.copy()
    orb_free[ORB_K] = 0.0
    free = _propagate(x0, orb_free, run.I_B, 0.5, round(T / 0.5), 20)
    assert np.abs(free[:, :4] - out[:, :4]).max() > 1e-3  # the torque matters at this level


# --- angular impulses of a step ------------------------------------------------------------------------


def _impulse_balance(run, h: float, torque: tuple[float, float, float], T: float = 600.0) -> tuple[float, float]:
    """(|ΔH_I - Σ(gravity-gradient + other impulses)|, |ΔH_I|) [N·m·s] over T with rk4_step(impulses=True)."""
    x0 = initial_state(run.scenario, run.orbit)
    rot = half_step_rotation(h, run.orb)
    x = tuple(float(v) for v in x0)
    total = np.zeros(3)
    for k in range(round(T / h)):
        x, _, hg, ht = rk4_step(x, h, orbit_trig(k * h, run.orb), rot, run.orb, run.I9, run.Iinv9, *torque, True)
        total += np.array(hg) + np.array(ht)
    dH = angular_momentum_I(np.array(x), run.I_B) - angular_momentum_I(x0, run.I_B)
    return float(np.abs(dH - total).max()), float(np.linalg.norm(dH))


def test_step_impulses_close_the_inertial_momentum_balance(gg_free_spin) -> None:
    """dH_I/dt = torque in frame I: the impulses rk4_step reports add up to the change of H_I over 600 s.

    Gravity gradient only, h = 0.5 s: closure below 1e-10 of |ΔH| (measured 1.4e-11). With a body torque
    of (0.2, -0.1, 0.05) N·m as well, the closure is RK4's error: it falls by 16 (within [12, 20]) when h
    halves (measured 15.9) and is below 1e-8 of |ΔH| at 0.5 s (measured 7e-10).
    """
    closure, dH = _impulse_balance(gg_free_spin, 0.5, (0.0, 0.0, 0.0))
    assert closure < 1e-10 * dH
    coarse, _ = _impulse_balance(gg_free_spin, 1.0, (0.2, -0.1, 0.05))
    fine, dH = _impulse_balance(gg_free_spin, 0.5, (0.2, -0.1, 0.05))
    assert 12.0 <= coarse / fine <= 20.0
    assert fine < 1e-8 * dH


# --- orbit trig recurrence --------------------------------------------------------------------------------


def test_orbit_trig_recurrence_stays_on_direct_cos_sin(gg_free_spin) -> None:
    """The step-end trig of rk4_step, re-anchored every REANCHOR_STEPS as propagate does, tracks direct
    cos/sin of alpha and beta (J2 regression on) within 2e-14 over one orbit at 0.5 s.

    Measured 3.9e-15 (without re-anchoring the drift reaches 5.6e-13 over the orbit).
    """
    run = gg_free_spin
    orb = run.orb
    h = 0.5
    rot = half_step_rotation(h, orb)
    x = tuple(float(v) for v in initial_state(run.scenario, run.orbit))
    trig = orbit_trig(0.0, orb)
    worst = 0.0
    n_steps = round(run.orbit.period_s / h)
    for k in range(n_steps):
        if k % REANCHOR_STEPS == 0:
            trig = orbit_trig(k * h, orb)
        x, trig, _, _ = rk4_step(x, h, trig, rot, orb, run.I9, run.Iinv9, 0.0, 0.0, 0.0, False)
        alpha, beta, _ = run.orbit.angles((k + 1) * h)
        direct = (math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta))
        worst = max(worst, max(abs(a - b) for a, b in zip(trig, direct, strict=True)))
    assert worst < 2e-14


def test_propagate_with_recurrence_equals_exact_trig_every_step(gg_free_spin) -> None:
    """propagate (trig recurrence) vs exact orbit_trig at every step: 1e-14 apart after 2000 s (measured 4e-16)."""
    run = gg_free_spin
    h, n = 0.5, 4000
    x0 = initial_state(run.scenario, run.orbit)
    fast = _propagate(x0, run.orb, run.I_B, h, n, n)[1]
    rot = half_step_rotation(h, run.orb)
    x = tuple(float(v) for v in x0)
    for k in range(n):
        x, _, _, _ = rk4_step(x, h, orbit_trig(k * h, run.orb), rot, run.orb, run.I9, run.Iinv9, 0.0, 0.0, 0.0, False)
    assert np.abs(fast - np.array(x)).max() < 1e-14


# --- state checks --------------------------------------------------------------------------------------


def test_check_state_flags_nonfinite_and_divergence() -> None:
    """check_state: NaN/Inf anywhere -> NONFINITE; |w| above the limit -> DIVERGED; else OK."""
    good = (1.0, 0.0, 0.0, 0.0, 0.1, 0.2, 0.3)
    assert check_state(good, 1.0) == STATUS_OK
    for j in range(7):
        for bad in (math.nan, math.inf, -math.inf):
            x = list(good)
            x[j] = bad
            assert check_state(tuple(x), 1.0) == STATUS_NONFINITE
    rate = math.sqrt(0.1**2 + 0.2**2 + 0.3**2)
    assert check_state(good, rate * (1.0 - 1e-9)) == STATUS_DIVERGED
    assert check_state(good, rate * (1.0 + 1e-9)) == STATUS_OK
    # finite rates whose sum overflows are a divergence, not a non-finite state
    huge = (1.0, 0.0, 0.0, 0.0, 1.5e308, 1.5e308, 0.0)
    assert check_state(huge, 1.0) == STATUS_DIVERGED
    assert check_state((1.0, 0.0, 0.0, 0.0, 1.5e308, -1.5e308, math.nan), 1.0) == STATUS_NONFINITE


def test_propagate_stops_at_the_first_bad_tick(gg_free_spin) -> None:
    """propagate returns (NONFINITE, 1) for a NaN start and (DIVERGED, 1) when the start already exceeds the limit."""
    run = gg_free_spin
    x0 = initial_state(run.scenario, run.orbit)
    out = np.zeros((11, 7))
    bad = x0.copy()
    bad[5] = math.nan
    assert tuple(propagate(bad, run.orb, run.I9, run.Iinv9, 0.5, 10, 1, 1.0, out)) == (STATUS_NONFINITE, 1)
    spin = float(np.linalg.norm(x0[4:7]))
    assert tuple(propagate(x0, run.orb, run.I9, run.Iinv9, 0.5, 10, 1, 0.5 * spin, out)) == (STATUS_DIVERGED, 1)


def test_simulate_reports_divergence_as_a_failed_run() -> None:
    """A body rate above max_rate_deg_s fails the run with a numerical-divergence error at the first step."""
    result = simulate(resolve("gg-free-spin", {"duration_s": 10.0, "max_rate_deg_s": 0.5}))  # spin 0.654 deg/s
    assert result.status == "failed"
    assert result.error is not None
    assert result.error["type"] == "numerical-divergence"
    assert result.error["t_s"] == pytest.approx(0.5, abs=1e-9)


# --- principal axes: Eq. 6 with Eq. A8 -------------------------------------------------------------------


def _propagate_principal(
    x0: np.ndarray, orb: np.ndarray, I_B: np.ndarray, h: float, n_steps: int,
    torque: tuple[float, float, float] = (0.0, 0.0, 0.0), every: int | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
    """(states every ``every`` steps, Σ gravity-gradient impulse, Σ other impulse) by rk4_step_principal."""
    I_diag = tuple(float(v) for v in np.diag(I_B))
    coef = principal_coefficients(*I_diag)
    rot = half_step_rotation(h, orb)
    x = tuple(float(v) for v in x0)
    H = momentum_I(x, I_diag)
    hg_sum, ht_sum = np.zeros(3), np.zeros(3)
    every = every or n_steps
    out = [np.array(x)]
    for k in range(n_steps):
        x, _, hg, ht, H = rk4_step_principal(x, h, orbit_trig(k * h, orb), rot, orb, I_diag, coef, H, *torque)
        hg_sum += hg
        ht_sum += ht
        if (k + 1) % every == 0:
            out.append(np.array(x))
    return np.array(out), hg_sum, ht_sum


def test_principal_step_is_fourth_order_and_agrees_with_dop853(gg_free_spin) -> None:
    """rk4_step_principal on gg-free-spin: errors at h = 16, 8, 4 s against 0.5 s over 960 s fall by 16
    (within [12, 20]); over 2000 s at 0.5 s it is within 1e-10 (q) and 1e-13 rad/s (w) of DOP853.

    Measured ratios 16.08 and 16.05; against DOP853 5.0e-12 (q) and 7.8e-15 rad/s (w), as rk4_step.
    """
    run = gg_free_spin
    x0 = initial_state(run.scenario, run.orbit)

    def final(h: float, T: float = 960.0) -> np.ndarray:
        return _propagate_principal(x0, run.orb, run.I_B, h, round(T / h))[0][-1]

    ref = final(0.5)
    errors = [float(np.abs(final(h) - ref).max()) for h in (16.0, 8.0, 4.0)]
    assert 12.0 <= errors[0] / errors[1] <= 20.0
    assert 12.0 <= errors[1] / errors[2] <= 20.0
    T = 2000.0
    ts = np.arange(0.0, T + 1.0, 10.0)
    sol = solve_ivp(_oracle_rhs(run.orbit, run.I_B), (0.0, T), x0, method="DOP853", rtol=1e-12, atol=1e-14, t_eval=ts)
    assert sol.success
    out = _propagate_principal(x0, run.orb, run.I_B, 0.5, round(T / 0.5), every=20)[0]
    assert np.abs(out[:, :4] - sol.y[:4].T).max() < 1e-10
    assert np.abs(out[:, 4:7] - sol.y[4:7].T).max() < 1e-13


@pytest.mark.parametrize("torque", [(0.0, 0.0, 0.0), (0.2, -0.1, 0.05)])
def test_principal_impulses_agree_with_the_quadrature(gg_free_spin, torque) -> None:
    """Over 600 s at 0.5 s, the gravity-gradient impulse rk4_step_principal reports (momentum change
    minus the other torque's impulse) and the other impulse agree with rk4_step's RK4 quadratures
    within 1e-9 of |ΔH| (measured: gravity gradient 3.8e-11 without torque and 7.1e-10 with it,
    RK4's own error, see test_step_impulses_close_the_inertial_momentum_balance; the other impulse
    1.6e-11), and the final states within 1e-12 (measured 1.0e-13 and 5.6e-13).
    """
    run = gg_free_spin
    h, n = 0.5, 1200
    x0 = initial_state(run.scenario, run.orbit)
    states, hg_p, ht_p = _propagate_principal(x0, run.orb, run.I_B, h, n, torque)
    rot = half_step_rotation(h, run.orb)
    x = tuple(float(v) for v in x0)
    hg_g, ht_g = np.zeros(3), np.zeros(3)
    for k in range(n):
        x, _, hg, ht = rk4_step(x, h, orbit_trig(k * h, run.orb), rot, run.orb, run.I9, run.Iinv9, *torque, True)
        hg_g += hg
        ht_g += ht
    dH = float(np.linalg.norm(angular_momentum_I(np.array(x), run.I_B) - angular_momentum_I(x0, run.I_B)))
    assert dH > 1.0  # [N·m·s] the impulses are not trivially zero
    assert np.abs(hg_p - hg_g).max() < 1e-9 * dH
    assert np.abs(ht_p - ht_g).max() < 1e-9 * dH
    assert np.abs(states[-1] - np.array(x)).max() < 1e-12


@pytest.mark.parametrize("preset", ["celestial-scan", "mission"])
def test_loop_principal_path_matches_the_full_tensor_path(preset: str) -> None:
    """The loop takes rk4_step_principal when the products of inertia are zero. With a product of
    1e-30 kg·m² (no physical change: 1e-35 of the moments) it takes the full-tensor rk4_step instead:
    the two runs log the same events at the same times, fire the same pulses, and differ in the
    telemetry by RK4's own error (measured: q0 4.8e-11 and 5.0e-11, delta_x 1.2e-9 and 4.9e-9 deg).
    """
    a = simulate(resolve(preset))
    b = simulate(resolve(preset, {"spacecraft.products_kg_m2": [1e-30, 0.0, 0.0]}))
    assert a.status == b.status == "succeeded"
    assert [(e["type"], e["t_s"]) for e in a.events] == [(e["type"], e["t_s"]) for e in b.events]
    assert a.metrics["pulses"] == b.metrics["pulses"]
    assert np.abs(a.telemetry["q0"] - b.telemetry["q0"]).max() < 1e-9
    assert np.abs(a.telemetry["delta_x"] - b.telemetry["delta_x"]).max() < 1e-7
    assert np.abs(a.telemetry["h_z"] - b.telemetry["h_z"]).max() < 1e-10 * np.abs(a.telemetry["h_z"]).max()
    for ia, ib in zip(a.metrics["control_intervals"], b.metrics["control_intervals"], strict=True):
        assert ia["gg_impulse_nms"] == pytest.approx(ib["gg_impulse_nms"], rel=1e-9)


@pytest.mark.parametrize("preset", ["celestial-scan", "offset-scan", "mission"])
def test_dense_steps_match_integrating_every_control_tick(preset: str) -> None:
    """While the loops are closed and no valve is open the loop takes one RK4 step back onto the
    coarse grid, and the flight software samples the ticks inside it on the step's interpolant. With
    PI_DENSE = 0 the loop integrates every tick instead: the same events at the same times, the same
    pulses, and telemetry apart by RK4's and the interpolant's own errors (measured for the three
    presets: q0 7.4e-12, 5.2e-12, 9.3e-11; delta_x 1.8e-10, 6.9e-10, 9.3e-9 deg; h_z 2.3e-12,
    1.5e-11, 1.5e-11 of its size). Not bit for bit: the dense steps ran.
    """
    a = simulate(resolve(preset))
    run = build(resolve(preset))
    run.PI[PI_DENSE] = 0
    b = collect(run, advance(run, run.k_total), 0.0, 0.0)
    assert a.status == b.status == "succeeded"
    assert [(e["type"], e["t_s"]) for e in a.events] == [(e["type"], e["t_s"]) for e in b.events]
    assert a.metrics["pulses"] == b.metrics["pulses"]
    assert 0.0 < np.abs(a.telemetry["q0"] - b.telemetry["q0"]).max() < 1e-9
    assert np.abs(a.telemetry["delta_x"] - b.telemetry["delta_x"]).max() < 1e-7
    assert np.abs(a.telemetry["h_z"] - b.telemetry["h_z"]).max() < 1e-10 * np.abs(a.telemetry["h_z"]).max()
    for ia, ib in zip(a.metrics["control_intervals"], b.metrics["control_intervals"], strict=True):
        assert ia["gg_impulse_nms"] == pytest.approx(ib["gg_impulse_nms"], rel=1e-9)


# --- dense steps: the interpolant inside a step ------------------------------------------------------


def _hermite_error(run, x0: tuple, h: float, ticks: int, principal: bool) -> float:
    """Largest |hermite_state - x| at the ``ticks - 1`` inner ticks of one step of h [s], x by RK4 in ticks."""
    orb, I9, Iinv9 = run.orb, run.I9, run.Iinv9
    I_diag = (I9[0], I9[4], I9[8])
    coef = principal_coefficients(*I_diag)
    trig0 = orbit_trig(1234.5, orb)
    H0 = momentum_I(x0, I_diag)
    x1, trig1, _, _ = free_step(x0, h, trig0, half_step_rotation(h, orb), orb, principal, I_diag, coef, I9, Iinv9, H0)
    f0 = free_rate(x0, trig0, orb, principal, coef, I9, Iinv9)
    f1 = free_rate(x1, trig1, orb, principal, coef, I9, Iinv9)
    x, trig, H, worst = x0, trig0, H0, 0.0
    rot = half_step_rotation(h / ticks, orb)
    for j in range(1, ticks):
        x, trig, _, H = free_step(x, h / ticks, trig, rot, orb, principal, I_diag, coef, I9, Iinv9, H)
        xs = hermite_state(x0, f0, x1, f1, j / ticks, h)
        worst = max(worst, float(np.abs(np.array(xs) - np.array(x)).max()))
    return worst


@pytest.mark.parametrize("principal", [True, False])
def test_dense_step_interpolant_follows_the_ticks_and_is_third_order(principal: bool) -> None:
    """Inside a 0.5-s step at 0.67 deg/s (the scan's spin and a nutation) the interpolant is within
    1e-12 of the state that RK4 reaches tick by tick (measured 3.0e-13); at twice the rates the error
    grows as |w|^4 (4.5e-12, 15.0x), and halving the step divides it by 16 (17.4x: O(h^4))."""
    run = build(resolve("celestial-scan"))
    q = tuple(float(v) for v in run.S[:4])
    w = np.array([1e-3, -2e-3, float(run.S[6])])
    slow = _hermite_error(run, (*q, *w), 0.5, 10, principal)
    fast = _hermite_error(run, (*q, *(2.0 * w)), 0.5, 10, principal)
    assert 1e-14 < slow < 1e-12
    assert 8.0 < fast / slow < 32.0  # (2 |w|)^4 / |w|^4 = 16
    ratio = _hermite_error(run, (*q, *(2.0 * w)), 0.5, 10, principal) / _hermite_error(
        run, (*q, *(2.0 * w)), 0.25, 5, principal
    )
    assert 12.0 < ratio < 20.0
