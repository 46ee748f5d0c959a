"""Many members in one task give exactly the results of running each member alone."""

from __future__ import annotations

import numpy as np
import pytest

from engine.batch import simulate_many
from engine.presets import resolve
from engine.run import simulate


def _strip(metrics: dict) -> dict:
    out = dict(metrics)
    out.pop("loop_wall_s")
    return out


@pytest.fixture(scope="module")
def members():
    """Members that differ in law, duration, noise and seed (one control interval each)."""
    return [
        resolve("celestial-scan", {"duration_s": 3200.0, "control.scan.roll.deadzone_deg": 0.3}),
        resolve("celestial-scan", {"duration_s": 3500.0, "sensors.gyros.noise_deg_s": 1e-4, "seed": 7}),
        resolve("gg-free-spin", {"duration_s": 1500.0}),
    ]


def test_batch_equals_one_by_one(members):
    """Telemetry bit for bit, identical events and metrics, member order kept."""
    batch = simulate_many(members, chunk_ticks=10_000)
    for scenario, got in zip(members, batch, strict=True):
        alone = simulate(scenario)
        assert got.status == alone.status == "succeeded"
        assert got.scenario == scenario
        assert set(got.telemetry) == set(alone.telemetry)
        for name, values in alone.telemetry.items():
            np.testing.assert_array_equal(got.telemetry[name], values, err_msg=name)
        assert got.events == alone.events
        assert _strip(got.metrics) == _strip(alone.metrics)


def test_batch_cancel_returns_cancelled(members):
    """A cancellation before the first chunk marks every member cancelled, with no results."""
    results = simulate_many(members, should_cancel=lambda: True)
    assert [r.status for r in results] == ["cancelled"] * len(members)
    assert all(not r.telemetry for r in results)


def test_threads_change_nothing_and_progress_covers_all_members(members):
    """One thread or several give the same results; progress rises to 1 over all members."""
    whole = simulate_many(members, threads=3)
    seen: list[float] = []
    grouped = simulate_many(members, threads=1, chunk_ticks=20_000, progress=seen.append)
    for a, b in zip(whole, grouped, strict=True):
        for name, values in a.telemetry.items():
            np.testing.assert_array_equal(b.telemetry[name], values, err_msg=name)
        assert a.events == b.events
    assert seen == sorted(seen) and seen[-1] == pytest.approx(1.0) and len(seen) > 2
    # one thread: the first two members end at their share of all members' ticks
    ticks = [round(m.duration_s / m.control.control_period_s) for m in members]
    assert min(abs(f - sum(ticks[:2]) / sum(ticks)) for f in seen) < 1e-12


def test_reused_buffers_change_nothing() -> None:
    """Members of one shape on one thread reuse each other's touched buffers: a member that keeps few
    channels after one that kept all (stale rows below), and a noisy one, still equal their runs alone."""
    same = [
        resolve("celestial-scan", {"duration_s": 3200.0}),
        resolve("celestial-scan", {"duration_s": 3200.0, "telemetry.channels": ["thr_x", "psi1"]}),
        resolve("celestial-scan", {"duration_s": 3200.0, "sensors.gyros.noise_deg_s": 1e-4, "seed": 3}),
    ]
    batch = simulate_many(same, threads=1)
    for scenario, got in zip(same, batch, strict=True):
        alone = simulate(scenario)
        assert list(got.telemetry) == list(alone.telemetry)
        for name, values in alone.telemetry.items():
            np.testing.assert_array_equal(got.telemetry[name], values, err_msg=name)
        assert got.events == alone.events and _strip(got.metrics) == _strip(alone.metrics)


def test_a_cancel_mid_batch_keeps_the_members_finished(members):
    """On one thread, a cancel raised during the second member: the first keeps its results."""
    calls: list[int] = []

    def cancel_later() -> bool:
        calls.append(1)
        return len(calls) > 3  # the first member checks before each of its chunks

    results = simulate_many(members, threads=1, chunk_ticks=30_000, should_cancel=cancel_later)
    assert results[0].status == "succeeded" and results[0].telemetry
    assert [r.status for r in results[1:]] == ["cancelled", "cancelled"]
    assert all(not r.telemetry for r in results[1:])
