"""A run that records a few channels keeps exactly those, with the metrics of the full run."""

from __future__ import annotations

import numpy as np

from engine.presets import resolve
from engine.sim.run import simulate


def test_a_channel_subset_changes_neither_the_channels_kept_nor_the_metrics() -> None:
    full = simulate(resolve("celestial-scan", {"duration_s": 3200.0}))
    few = simulate(resolve("celestial-scan", {"duration_s": 3200.0, "telemetry.channels": ["thr_y", "t", "delta_x"]}))
    assert list(few.telemetry) == ["thr_y", "t", "delta_x"]
    for name in few.telemetry:
        np.testing.assert_array_equal(few.telemetry[name], full.telemetry[name], err_msg=name)
    drop = {"loop_wall_s"}
    assert {k: v for k, v in few.metrics.items() if k not in drop} == {
        k: v for k, v in full.metrics.items() if k not in drop
    }
    assert full.metrics["control_interval_count"] == 1 and few.events == full.events
