"""The compiled truth channels against the vectorised numpy reference, on a run through eclipses."""

from __future__ import annotations

import numpy as np
import pytest

from engine.core import layout
from engine.core.layout import C_N_REC, ORB_THETA_RATE, TRUTH_ROW_NAMES
from engine.core.truth import NO_ROW, truth_rows
from engine.presets import resolve
from engine.run import advance
from engine.setup import build
from tests.engine.oracles import truth_channels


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
    got = truth_rows(t, X, run.orb, np.ascontiguousarray(run.I_B), run.spin_ref_rad_s, every, NO_ROW)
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
    full = truth_rows(*args, np.ones(len(TRUTH_ROW_NAMES), dtype=np.uint8), NO_ROW)
    want = np.array([name in names for name in TRUTH_ROW_NAMES], dtype=np.uint8)
    got = truth_rows(*args, want, NO_ROW)
    assert got.shape == (len(names), t.size)
    asked = [j for j, name in enumerate(TRUTH_ROW_NAMES) if name in names]
    for k, j in enumerate(asked):
        assert np.array_equal(got[k], full[j]), TRUTH_ROW_NAMES[j]


def test_the_reference_error_outside_mode_3_is_the_sun_error_and_mode_3_keeps_the_loops() -> None:
    """The loop writes ref_error in Mode 3 only and truth_rows completes the rest: the mission
    (acquisition, scan, then offset scan) gives the truth Sun error (the numpy reference, its own
    formula) outside Mode 3 to 1e-13 rad, and in Mode 3 the loop's values, untouched, which are not
    the Sun error there (the reference is offset from the Sun by tens of degrees)."""
    run = build(resolve("mission"))
    advance(run, run.k_total)
    rec = run.REC[:, : int(run.C[C_N_REC])]
    t, X = rec[layout.REC_T], rec[layout.REC_X : layout.REC_X + 7]
    offset = rec[layout.REC_MODE] == layout.MODE_OFFSET
    assert 0 < offset.sum() < offset.size
    loop_values = rec[layout.REC_REF_ERR].copy()
    assert np.isnan(loop_values[~offset]).all() and np.isfinite(loop_values[offset]).all()
    none = np.zeros(len(TRUTH_ROW_NAMES), dtype=np.uint8)
    assert truth_rows(
        t, X, run.orb, np.ascontiguousarray(run.I_B), run.spin_ref_rad_s, none, rec[layout.REC_REF_ERR]
    ).shape == (0, t.size)
    ref = truth_channels(t, np.ascontiguousarray(X.T), run.orb, run.I_B, run.spin_ref_rad_s)
    filled = rec[layout.REC_REF_ERR]
    np.testing.assert_allclose(filled[~offset], ref["error"][~offset], rtol=0, atol=1e-13)
    assert np.array_equal(filled[offset], loop_values[offset])
    assert float(np.abs(filled[offset] - ref["error"][offset]).max()) > 0.1  # [rad]


def test_samples_beyond_the_series_take_the_second_pass_and_equal_the_reference(recorded) -> None:
    """Samples where the first pass's series do not hold (the Sun angle after ~10 days, deltas above
    7 deg, a ref_error to complete far off the Sun line) are done again by the scalar pass: every
    row and the completed ref_error equal the numpy reference, in both regimes."""
    run, _, _ = recorded
    rng = np.random.default_rng(7)
    n = 4000
    t = np.sort(rng.uniform(0.0, 3.0e6, n))  # [s]: the Sun angle's increment passes 0.1 rad
    q = rng.normal(size=(n, 4))
    q[: n // 2, 1:3] *= 1e-3  # half the samples near the Sun line, half anywhere
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    X = np.vstack([q.T, rng.normal(scale=0.02, size=(3, n))])
    ref = truth_channels(t, np.ascontiguousarray(X.T), run.orb, run.I_B, run.spin_ref_rad_s)
    names = ("delta_x", "delta_y", "spin_rate_error", "h_x", "h_y", "h_z")
    want = np.array([name in names for name in TRUTH_ROW_NAMES], dtype=np.uint8)
    ref_err = np.where(np.arange(n) % 3 == 0, 0.5, np.nan)  # every third sample as in Mode 3: kept
    got = truth_rows(t, X, run.orb, np.ascontiguousarray(run.I_B), run.spin_ref_rad_s, want, ref_err)
    for k, name in enumerate(names):
        scale = max(1.0, float(np.abs(ref[name]).max()))
        np.testing.assert_allclose(got[k], ref[name], rtol=0, atol=1e-13 * scale, err_msg=name)
    kept = np.arange(n) % 3 == 0
    assert np.array_equal(ref_err[kept], np.full(kept.sum(), 0.5))
    np.testing.assert_allclose(ref_err[~kept], ref["error"][~kept], rtol=0, atol=1e-13)
    # Both regimes are present: deltas below and above the series' 7 deg, Sun angles both sides of 0.1 rad.
    small = np.abs(ref["delta_x"]) < 0.12
    assert 0 < small.sum() < n
    assert (run.orb[ORB_THETA_RATE] * t[0]) ** 2 < 0.01 < (run.orb[ORB_THETA_RATE] * t[-1]) ** 2
