"""A run that records a few channels keeps exactly those, with the metrics of the full run."""

from __future__ import annotations

import numpy as np
import pytest

from engine.core import layout
from engine.core.layout import C_N_REC
from engine.metrics import METRIC_CHANNELS, computed_channels
from engine.presets import resolve
from engine.run import advance, simulate
from engine.setup import build
from engine.telemetry import record_mask


@pytest.fixture(scope="module")
def full():
    return simulate(resolve("celestial-scan", {"duration_s": 3200.0}))


@pytest.mark.parametrize(
    "channels",
    [["thr_y", "t", "delta_x"], ["psi1"], ["gyro_x", "err_y", "mu_x", "propellant"], ["t"], ["q2", "sun_valid"]],
)
def test_a_channel_subset_changes_neither_the_channels_kept_nor_the_metrics(full, channels) -> None:
    few = simulate(resolve("celestial-scan", {"duration_s": 3200.0, "telemetry.channels": channels}))
    expected = ["t", *[c for c in channels if c != "t"]] if "t" not in channels else channels
    assert list(few.telemetry) == expected
    for name in few.telemetry:
        np.testing.assert_array_equal(few.telemetry[name], full.telemetry[name], err_msg=name)
    drop = {"loop_wall_s"}
    assert {k: v for k, v in few.metrics.items() if k not in drop} == {
        k: v for k, v in full.metrics.items() if k not in drop
    }
    assert full.metrics["control_interval_count"] == 1 and few.events == full.events


def test_the_loop_writes_only_the_record_rows_of_the_channels_computed() -> None:
    """Rows outside the mask keep what was there (never touched); rows inside are written at every sample."""
    scenario = resolve("celestial-scan", {"duration_s": 600.0, "telemetry.channels": ["thr_x", "psi1"]})
    run = build(scenario)
    mask = record_mask(computed_channels(scenario.telemetry.channels))
    run.REC[:] = 7.0  # a sentinel no recorded value takes at every sample
    advance(run, run.k_total)
    rec = run.REC[:, : int(run.C[C_N_REC])]
    written = {j for j in range(layout.REC_WIDTH) if mask >> j & 1}
    assert {layout.REC_T, layout.REC_THR, layout.REC_PSI1, layout.REC_REF_ERR, layout.REC_X + 6} <= written
    assert layout.REC_GYRO not in written and layout.REC_HGG_I not in written and layout.REC_MU_X not in written
    for j in range(layout.REC_WIDTH):
        if j in written:
            assert not np.all(rec[j] == 7.0), j
        else:
            assert np.all(rec[j] == 7.0), j
    assert record_mask(None) == layout.REC_ALL
    assert record_mask(METRIC_CHANNELS) & ~mask == 0


def test_a_channel_subset_keeps_the_acquisition_metrics() -> None:
    """The Sun error behind acquisition_time_s and final_sun_error_deg, computed where the run kept no channel of it."""
    full = simulate(resolve("sun-acquisition"))
    few = simulate(resolve("sun-acquisition", {"telemetry.channels": ["t", "q0"]}))
    assert "error" not in few.telemetry and full.metrics["acquisition_time_s"] is not None
    drop = {"loop_wall_s"}
    assert {k: v for k, v in few.metrics.items() if k not in drop} == {
        k: v for k, v in full.metrics.items() if k not in drop
    }


def test_kept_channels_are_copies_when_the_metrics_read_views() -> None:
    """The metrics read their own channels as views of the loop's buffers; the channels a run keeps are
    its own arrays, unchanged when the next run reuses those buffers (as a batch member's do)."""
    buffers: dict[str, np.ndarray] = {}
    channels = ["t", "mode", "h_x", "ref_error"]
    first = simulate(resolve("celestial-scan", {"duration_s": 3200.0, "telemetry.channels": channels}), buffers=buffers)
    kept = {name: values.copy() for name, values in first.telemetry.items()}
    for values in first.telemetry.values():
        assert values.base is None or not np.shares_memory(values, buffers["REC"])
    simulate(resolve("celestial-scan", {"duration_s": 3200.0, "initial.pitch_deg": 3.0}), buffers=buffers)
    for name, values in first.telemetry.items():
        np.testing.assert_array_equal(values, kept[name], err_msg=name)
