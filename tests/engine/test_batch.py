"""Many members in one task give exactly the results of running each member alone."""

from __future__ import annotations

import numpy as np
import pytest

from engine.presets import resolve
from engine.sim.batch import simulate_many
from engine.sim.run import simulate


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


def test_groups_change_nothing_and_progress_covers_all_members(members):
    """Members run a group at a time give the same results; progress rises to 1 over all groups."""
    whole = simulate_many(members)
    seen: list[float] = []
    grouped = simulate_many(members, group=2, chunk_ticks=20_000, progress=seen.append)
    for a, b in zip(whole, grouped, strict=True):
        for name, values in a.telemetry.items():
            np.testing.assert_array_equal(b.telemetry[name], values, err_msg=name)
        assert a.events == b.events
    assert seen == sorted(seen) and seen[-1] == pytest.approx(1.0) and len(seen) > 2
    # the first group (two members) ends at its share of all members' ticks
    ticks = [round(m.duration_s / m.control.control_period_s) for m in members]
    assert min(abs(f - sum(ticks[:2]) / sum(ticks)) for f in seen) < 1e-12
