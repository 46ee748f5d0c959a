"""The compiled truth channels against the vectorised numpy reference, on a run through eclipses."""

from __future__ import annotations

import numpy as np
import pytest

from engine.presets import resolve
from engine.sim import layout
from engine.sim.run import advance
from engine.sim.setup import build
from engine.sim.state import C_N_REC
from engine.telemetry import TRUTH_ROW_NAMES, truth_channels, truth_rows


@pytest.fixture(scope="module")
def recorded():
    """A 200-minute celestial-scan run with a product of inertia (every term of the torque and H)."""
    run = build(resolve("celestial-scan", {"spacecraft.products_kg_m2": [3.0, -2.0, 1.5]}))
    advance(run, run.k_total)
    rec = run.REC[:, : int(run.C[C_N_REC])]
    return run, rec[layout.REC_T], rec[layout.REC_X : layout.REC_X + 7]


def test_truth_rows_equal_the_numpy_reference(recorded) -> None:
    run, t, X = recorded
    ref = truth_channels(t, np.ascontiguousarray(X.T), run.orb, run.I_B, run.spin_ref_rad_s)
    every = np.ones(len(TRUTH_ROW_NAMES), dtype=np.uint8)
    got = truth_rows(t, X, run.orb, np.ascontiguousarray(run.I_B), run.spin_ref_rad_s, every)
    assert got.shape == (len(TRUTH_ROW_NAMES), t.size)
    for j, name in enumerate(TRUTH_ROW_NAMES):
        scale = max(1.0, float(np.abs(ref[name]).max()))
        np.testing.assert_allclose(got[j], ref[name], rtol=0, atol=1e-13 * scale, err_msg=name)
    assert np.array_equal(got[TRUTH_ROW_NAMES.index("in_eclipse")], ref["in_eclipse"])
    assert 0 < ref["in_eclipse"].mean() < 1  # the run crosses the shadow both ways
    assert np.abs(ref["torque_gg_x"]).max() > 0 and np.abs(ref["h_y"]).max() > 0


@pytest.mark.parametrize("names", [("delta_x",), ("h_y", "in_eclipse"), ("torque_gg_z", "psi", "spin_rate_error"), ()])
def test_truth_rows_compute_only_the_columns_asked_for(recorded, names) -> None:
    """The rows asked for, in TRUTH_ROW_NAMES order, equal the same rows of a call that asks for all."""
    run, t, X = recorded
    args = (t, X, run.orb, np.ascontiguousarray(run.I_B), run.spin_ref_rad_s)
    full = truth_rows(*args, np.ones(len(TRUTH_ROW_NAMES), dtype=np.uint8))
    want = np.array([name in names for name in TRUTH_ROW_NAMES], dtype=np.uint8)
    got = truth_rows(*args, want)
    assert got.shape == (len(names), t.size)
    asked = [j for j, name in enumerate(TRUTH_ROW_NAMES) if name in names]
    for k, j in enumerate(asked):
        assert np.array_equal(got[k], full[j]), TRUTH_ROW_NAMES[j]
