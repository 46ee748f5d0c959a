"""Angular-momentum bookkeeping of a controlled run: Newton's law (Eq. 5) integrated, and pulse accounting.

**Validation Test Description**

d/dt H = T (Eq. 5) in the inertial frame I, so at every telemetry sample

    H(t) - H(0) = (gravity-gradient angular impulse)(t) + (thruster angular impulse)(t)

with both impulses accumulated by the loop in frame I (REC_HGG_I, REC_HTHR_I). For a non-principal
vehicle both are RK4 quadratures, as the state: H comes from the recorded state (telemetry h_x/y/z,
catalog unit N·m·s), so the identity checks the integrator, the thruster windows (split at valve
closings) and the frame transformation together. For principal axes the loop takes the
gravity-gradient impulse as the momentum change less the thrusters' (engine.core.integrators.
rk4_step_principal), so there it checks the bookkeeping: the record, the telemetry's H, the frames.
It must hold to round-off, asserted as 1e-9 of |H|.

The per-axis scalar impulse (sum of |torque| x on-time, metrics ``impulse_nms``) must equal the sum
over logged pulse events of width x torque, and the propellant the flow formula over the same widths.

**Test Parameters**

The celestial-scan preset (200 min, four intervals), and a one-interval run with couple misalignment,
torque scale errors and products of inertia (the identity does not depend on the vehicle being
principal or the couples aligned).
"""

from __future__ import annotations

import time

import numpy as np
import pytest

from engine.arrays import RunArrays
from engine.constants import G0_M_S2
from engine.core import layout
from engine.core.layout import C_N_REC
from engine.presets import resolve
from engine.run import SimResult, advance, collect
from engine.setup import build

CASES = {
    "celestial-scan preset": {},
    "misaligned, scaled, non-principal": {
        "duration_s": 3100.0,
        "spacecraft.thrusters.misalignment_deg": [2.0, -1.5, 3.0],
        "spacecraft.thrusters.torque_scale_error": [0.05, -0.08, 0.02],
        "spacecraft.products_kg_m2": [150.0, -80.0, 40.0],
    },
}


@pytest.fixture(scope="module", params=list(CASES))
def accounted(request: pytest.FixtureRequest) -> tuple[RunArrays, SimResult]:
    run = build(resolve("celestial-scan", CASES[request.param]))
    status = advance(run, run.k_total)
    assert status == 0
    return run, collect(run, status, time.perf_counter(), 0.0)


def _H(res: SimResult) -> np.ndarray:
    tel = res.telemetry
    return np.stack([tel["h_x"], tel["h_y"], tel["h_z"]], axis=1)


def test_momentum_change_equals_external_angular_impulse(accounted: tuple[RunArrays, SimResult]) -> None:
    """H(t) - H(0) = H_gg(t) + H_thr(t) in frame I at every sample, to 1e-9 |H| (measured ~1e-12)."""
    run, res = accounted
    rec = run.REC[:, : int(run.C[C_N_REC])].T
    H = _H(res)
    gg = rec[:, layout.REC_HGG_I : layout.REC_HGG_I + 3]
    thr = rec[:, layout.REC_HTHR_I : layout.REC_HTHR_I + 3]
    residual = H - H[0] - gg - thr
    scale = float(np.linalg.norm(H[0]))
    assert float(np.max(np.abs(residual))) <= 1e-9 * scale
    # Both terms matter: the thrusters remove about what the gravity gradient adds each half orbit.
    assert float(np.linalg.norm(thr[-1])) >= 50.0  # [N·m·s]
    assert float(np.linalg.norm(gg[-1])) >= 50.0  # [N·m·s]


def test_momentum_only_changes_by_gravity_gradient_with_loops_open(accounted: tuple[RunArrays, SimResult]) -> None:
    """Between intervals the thruster impulse is constant (valves closed): the momentum change there is
    the gravity-gradient impulse alone."""
    run, res = accounted
    rec = run.REC[:, : int(run.C[C_N_REC])].T
    t = res.telemetry["t"]
    thr = rec[:, layout.REC_HTHR_I : layout.REC_HTHR_I + 3]
    ivs = res.metrics["control_intervals"]
    first = ivs[0]["start_s"]
    before = t <= first
    assert float(np.max(np.abs(thr[before]))) == 0.0
    for a, b in zip(ivs, [*ivs[1:], None], strict=True):
        t1 = b["start_s"] if b else t[-1]
        quiet = (t > a["end_s"] + 1.0) & (t <= t1)
        assert float(np.max(np.abs(thr[quiet] - thr[quiet][0]))) == 0.0


def test_pulse_events_sum_to_the_per_axis_impulse(accounted: tuple[RunArrays, SimResult]) -> None:
    """sum(width x torque) over the logged pulses of each axis = metrics impulse_nms[axis] (1e-9 relative),
    and the same per control interval; the totals add up."""
    run, res = accounted
    pulses = [e for e in res.events if e["type"] == "thruster_pulse"]
    total = 0.0
    for j, axis in enumerate("xyz"):
        tau = run.P[layout.P_TAU_X + j]
        widths = sum(p["width_s"] for p in pulses if p["axis"] == axis)
        logged = res.metrics["impulse_nms"][axis]
        assert logged > 0.0
        assert abs(widths * tau - logged) <= 1e-9 * logged
        total += logged
        for iv in res.metrics["control_intervals"]:
            in_iv = sum(p["width_s"] for p in pulses if p["axis"] == axis and iv["start_s"] <= p["t_s"] <= iv["end_s"])
            assert abs(in_iv * tau - iv["impulse_nms"][axis]) <= 1e-9 * iv["impulse_nms"][axis]
            count = sum(1 for p in pulses if p["axis"] == axis and iv["start_s"] <= p["t_s"] <= iv["end_s"])
            assert count == iv["pulses"][axis]
        assert res.metrics["pulses"][axis] == sum(1 for p in pulses if p["axis"] == axis)
    assert abs(res.metrics["total_impulse_nms"] - total) <= 1e-9 * total
    assert abs(res.telemetry["impulse"][-1] - total) <= 1e-9 * total


def test_vector_impulse_bounded_by_scalar_impulse(accounted: tuple[RunArrays, SimResult]) -> None:
    """|integral of C_IB tau dt| <= integral of |tau| dt (triangle inequality), per interval."""
    run, res = accounted
    rec = run.REC[:, : int(run.C[C_N_REC])].T
    t = res.telemetry["t"]
    thr = rec[:, layout.REC_HTHR_I : layout.REC_HTHR_I + 3]
    for iv in res.metrics["control_intervals"]:
        i0 = int(np.searchsorted(t, iv["start_s"]))
        i1 = int(np.searchsorted(t, iv["end_s"] + 2.0))
        vector = float(np.linalg.norm(thr[i1] - thr[i0 - 1]))
        scalar = sum(iv["impulse_nms"].values())
        assert vector <= scalar * (1.0 + 1e-12)


def test_propellant_is_flow_times_on_time(accounted: tuple[RunArrays, SimResult]) -> None:
    """m = sum over axes of 2 tau_j W_j / (d_j Isp g0), W_j the summed pulse widths (1e-9 relative; the
    metric is rounded to 1e-9 kg)."""
    run, res = accounted
    thr = res.scenario.spacecraft.thrusters
    pulses = [e for e in res.events if e["type"] == "thruster_pulse"]
    expected = 0.0
    for j, axis in enumerate("xyz"):
        tau = thr.torque_nm[j] * (1.0 + thr.torque_scale_error[j])
        width = sum(p["width_s"] for p in pulses if p["axis"] == axis)
        expected += 2.0 * tau * width / (thr.moment_arm_m[j] * thr.isp_s * G0_M_S2)
    assert abs(res.telemetry["propellant"][-1] - expected) <= 1e-9 * expected
    assert abs(res.metrics["propellant_kg"] - expected) <= 5e-10  # [kg] the metric is rounded to 1e-9 kg
