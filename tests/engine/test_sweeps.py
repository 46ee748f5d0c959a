"""Sweep expansion (grid, Monte Carlo) and the aggregate statistics of member metrics."""

from __future__ import annotations

from array import array

import numpy as np
import pytest
from pydantic import ValidationError

from engine.sweeps import (
    aggregate,
    aggregate_members,
    base_scenario,
    check_paths,
    expand,
    member_count,
    member_seed,
    scalar_metrics,
)
from schemas.overrides import OverrideError, apply_overrides
from schemas.scenario import Scenario
from schemas.sweeps import SweepCreate


def test_grid_is_the_product_in_order():
    """Two axes of 3 and 2 values give 6 members, the last axis varying fastest, values applied."""
    req = SweepCreate(
        preset="celestial-scan",
        overrides={"duration_s": 3000.0},
        grid=[
            {"path": "control.scan.roll.deadzone_deg", "values": [0.2, 0.3, 0.4]},
            {"path": "initial.spin_rate_rpm", "values": [0.1, 0.12]},
        ],
    )
    members = list(expand(req))
    assert member_count(req) == len(members) == 6
    assert [m.params["control.scan.roll.deadzone_deg"] for m in members] == [0.2, 0.2, 0.3, 0.3, 0.4, 0.4]
    assert [m.params["initial.spin_rate_rpm"] for m in members] == [0.1, 0.12] * 3
    assert members[5].scenario.control.scan.roll.deadzone_deg == 0.4
    assert members[5].scenario.control.scan.roll.rate_gain_s == 30.0  # siblings kept
    assert members[5].scenario.duration_s == 3000.0


def test_monte_carlo_members_depend_only_on_seed_and_index():
    """Member 7's draws and noise seed are the same whether 10 or 50 members are expanded."""
    disp = [
        {"path": "spacecraft.inertia_kg_m2", "kind": "normal", "sigma": 0.02, "relative": True, "per_axis": True},
        {"path": "initial.transverse_rates_deg_s", "kind": "uniform", "low": -0.01, "high": 0.01, "per_axis": True},
    ]
    small = list(
        expand(SweepCreate(preset="celestial-scan", monte_carlo={"count": 10, "seed": 42, "dispersions": disp}))
    )
    big = list(expand(SweepCreate(preset="celestial-scan", monte_carlo={"count": 50, "seed": 42, "dispersions": disp})))
    assert small[7].params == big[7].params
    assert small[7].scenario == big[7].scenario
    assert small[7].params["seed"] == member_seed(42, 7)
    assert small[3].params != small[4].params
    other = list(
        expand(SweepCreate(preset="celestial-scan", monte_carlo={"count": 10, "seed": 43, "dispersions": disp}))
    )
    assert other[7].params != small[7].params


def test_monte_carlo_statistics():
    """A relative normal dispersion of 2 % on Izz over 2000 members: mean and sigma within 3 standard errors."""
    req = SweepCreate(
        preset="gg-free-spin",
        monte_carlo={
            "count": 2000,
            "seed": 1,
            "dispersions": [{"path": "initial.spin_rate_rpm", "kind": "normal", "sigma": 0.02, "relative": True}],
        },
    )
    base = base_scenario(req)["initial"]["spin_rate_rpm"]
    values = np.array([m.params["initial.spin_rate_rpm"] for m in expand(req)]) / base - 1.0
    assert abs(values.mean()) < 3 * 0.02 / np.sqrt(2000)
    assert abs(values.std(ddof=1) - 0.02) < 3 * 0.02 / np.sqrt(2 * 1999)


def test_invalid_member_is_reported_not_raised():
    """A draw that breaks the scenario (negative inertia) marks that member with the field's error."""
    req = SweepCreate(
        preset="gg-free-spin",
        grid=[{"path": "spacecraft.inertia_kg_m2", "values": [[1.0, 1.0, 1.5], [1.0, 1.0, 3.0]]}],
    )
    good, bad = list(expand(req))
    assert good.scenario is not None and good.error is None
    assert bad.scenario is None and "spacecraft.inertia_kg_m2" in bad.error


def test_requests_refused():
    """Exactly one base and one kind of sweep; a bad path is refused before anything runs."""
    with pytest.raises(ValidationError):
        SweepCreate(preset="gg-free-spin", grid=[{"path": "duration_s", "values": [1.0]}], monte_carlo={
            "count": 2, "dispersions": [{"path": "duration_s", "kind": "normal", "sigma": 1.0}]})  # fmt: skip
    with pytest.raises(ValidationError):
        SweepCreate(grid=[{"path": "duration_s", "values": [1.0]}])
    with pytest.raises(ValidationError):
        SweepCreate(preset="gg-free-spin", monte_carlo={"count": 2, "dispersions": [{"path": "x", "kind": "uniform"}]})
    req = SweepCreate(preset="gg-free-spin", grid=[{"path": "orbit.nope", "values": [1.0]}])
    with pytest.raises(OverrideError):
        check_paths(req, base_scenario(req))


def test_aggregate_matches_numpy():
    """min/max/mean/percentiles of each flattened metric equal numpy's over the members that have it."""
    rows = [scalar_metrics({"a": float(i), "pulses": {"x": i % 3}, "skip": None, "flag": True}) for i in range(101)]
    rows.append({"b": 5.0})
    agg = aggregate(rows)
    a = np.arange(101, dtype=float)
    assert agg["a"]["count"] == 101 and agg["a"]["min"] == 0.0 and agg["a"]["max"] == 100.0
    assert agg["a"]["p50"] == pytest.approx(np.percentile(a, 50), abs=1e-12)
    assert agg["a"]["p95"] == pytest.approx(np.percentile(a, 95), abs=1e-12)
    assert agg["pulses.x"]["mean"] == pytest.approx(np.mean(np.arange(101) % 3), abs=1e-12)
    assert agg["b"]["count"] == 1.0
    assert "skip" not in agg and "flag" not in agg


def _aggregate_one_metric_at_a_time(rows: list[dict[str, float]], percentiles: tuple[int, ...]) -> dict:
    """The reference: each metric's values gathered member by member, as the statistics are defined."""
    out = {}
    for name in sorted({k for row in rows for k in row}):
        values = np.array([row[name] for row in rows if name in row], dtype=float)
        stats = {"count": float(values.size), "min": float(values.min()), "max": float(values.max())}
        stats["mean"] = float(values.mean())
        for p in percentiles:
            stats[f"p{p}"] = float(np.percentile(values, p))
        out[name] = stats
    return out


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_aggregate_equals_the_metric_by_metric_reference_bit_for_bit(seed: int) -> None:
    """Members with different metric sets (and in different key orders), ints, a NaN, one member, none."""
    rng = np.random.default_rng(seed)
    names = [f"m{j}" for j in range(12)]
    rows: list[dict[str, float]] = []
    for _ in range(int(rng.integers(1, 400))):
        keep = [n for n in names if rng.random() < 0.8]
        rng.shuffle(keep)
        scale = 10.0 ** rng.integers(-3, 4)
        rows.append({n: float(rng.normal(0, scale)) if rng.random() < 0.9 else int(rng.integers(9)) for n in keep})
    rows[0]["m3"] = float("nan")
    for case in (rows, rows[:1], [{}], []):
        for percentiles in ((5, 50, 95), (5, 50, 90, 95)):
            want = _aggregate_one_metric_at_a_time(case, percentiles)
            # As the service's metrics cache holds the members: names, and the values as doubles.
            kept = [(tuple(row), array("d", row.values())) for row in case]
            for got in (aggregate(case, percentiles=percentiles), aggregate_members(kept, percentiles)):
                assert got.keys() == want.keys()
                for name in want:  # == on floats, NaN equal to NaN
                    assert np.array_equal(list(got[name].values()), list(want[name].values()), equal_nan=True), name
                    assert list(got[name]) == list(want[name])


def _inertias(dispersion: dict, count: int = 400) -> tuple[np.ndarray, np.ndarray]:
    req = SweepCreate(preset="gg-free-spin", monte_carlo={"count": count, "seed": 3, "dispersions": [dispersion]})
    base = np.array(base_scenario(req)["spacecraft"]["inertia_kg_m2"], dtype=float)
    return base, np.array([m.params["spacecraft.inertia_kg_m2"] for m in expand(req)], dtype=float)


def test_uniform_draws_stay_in_their_bounds_per_axis_or_shared():
    """Absolute uniform draws lie in [low, high], each axis its own (per_axis) or one for all three;
    relative ones scale each base value by 1 + a draw in [low, high]."""
    path = "spacecraft.inertia_kg_m2"
    _, own = _inertias({"path": path, "kind": "uniform", "low": 900.0, "high": 1100.0, "per_axis": True})
    assert own.min() >= 900.0 and own.max() <= 1100.0 and own.max() - own.min() > 150.0
    assert np.unique(own[:, 0]).size == len(own) and not np.allclose(own[:, 0], own[:, 1])
    _, shared = _inertias({"path": path, "kind": "uniform", "low": 900.0, "high": 1100.0})
    assert np.array_equal(shared[:, 0], shared[:, 1]) and np.array_equal(shared[:, 1], shared[:, 2])
    base, scaled = _inertias({"path": path, "kind": "uniform", "low": -0.05, "high": 0.05, "relative": True})
    factor = scaled / base - 1.0
    assert factor.min() >= -0.05 - 1e-12 and factor.max() <= 0.05 + 1e-12
    np.testing.assert_allclose(factor[:, 0], factor[:, 2], rtol=0, atol=1e-12)  # one draw for the vector


def test_a_shared_normal_draw_shifts_or_scales_every_element_alike():
    """Without per_axis one deviate serves the vector: an absolute normal moves each element by the
    same offset about its own base value (not all to the first element's), a relative one scales
    them by the same factor; the offsets have the asked sigma (3 standard errors)."""
    path = "spacecraft.inertia_kg_m2"
    base, moved = _inertias({"path": path, "kind": "normal", "sigma": 20.0}, count=2000)
    offset = moved - base
    np.testing.assert_allclose(offset[:, 1], offset[:, 0], rtol=0, atol=1e-9)
    np.testing.assert_allclose(offset[:, 2], offset[:, 0], rtol=0, atol=1e-9)
    assert abs(offset[:, 0].mean()) < 3 * 20.0 / np.sqrt(2000)
    assert abs(offset[:, 0].std(ddof=1) - 20.0) < 3 * 20.0 / np.sqrt(2 * 1999)
    base, scaled = _inertias({"path": path, "kind": "normal", "sigma": 0.01, "relative": True})
    ratio = scaled / base
    np.testing.assert_allclose(ratio[:, 1], ratio[:, 0], rtol=1e-13)
    assert 0.005 < (ratio[:, 0] - 1.0).std() < 0.015


# --- invalid members and the paths a sweep may name ------------------------------------------------

# The Monte Carlo of benchmarks/scale_montecarlo.py: inertia dispersed 1 % per axis. Its member 262
# draws principal moments 6193.98, 70917.3, 77342.4 kg·m², which break the triangle inequality.
INERTIA_1PCT = {
    "count": 300,
    "seed": 2026,
    "dispersions": [
        {"path": "spacecraft.inertia_kg_m2", "kind": "normal", "sigma": 0.01, "relative": True, "per_axis": True}
    ],
}


def test_member_262_of_the_inertia_monte_carlo_is_invalid_by_the_workers_model():
    """Whether a member is valid is what Scenario says of its stored JSON, as a worker reads it."""
    members = list(expand(SweepCreate(preset="celestial-scan", monte_carlo=INERTIA_1PCT)))
    invalid = [m for m in members if m.scenario is None]
    assert [m.index for m in invalid] == [262]
    assert "triangle inequality" in invalid[0].error and invalid[0].error.startswith("spacecraft.inertia_kg_m2")
    for m in members[255:270]:
        stored = m.scenario.model_dump(mode="json") if m.scenario is not None else None
        if stored is None:
            base = base_scenario(SweepCreate(preset="celestial-scan", monte_carlo=INERTIA_1PCT))
            with pytest.raises(ValidationError, match="triangle inequality"):
                Scenario.model_validate(apply_overrides(base, m.params, Scenario))
        else:
            assert Scenario.model_validate(stored) == m.scenario


def test_redraw_replaces_an_invalid_member_from_its_own_stream_and_leaves_the_others():
    plain = list(expand(SweepCreate(preset="celestial-scan", monte_carlo=INERTIA_1PCT)))
    redraw = SweepCreate(preset="celestial-scan", monte_carlo=INERTIA_1PCT, invalid_members="redraw")
    members = list(expand(redraw))
    assert all(m.scenario is not None for m in members)
    assert members[262].redraws >= 1 and members[262].params["redraws"] == members[262].redraws
    for a, b in zip(plain, members, strict=True):
        if a.index != 262:
            assert b.redraws == 0 and b.scenario == a.scenario
    # Deterministic: the same member whether 263 or 300 members are expanded.
    shorter = SweepCreate(preset="celestial-scan", monte_carlo={**INERTIA_1PCT, "count": 263}, invalid_members="redraw")
    assert list(expand(shorter))[262].scenario == members[262].scenario
    moments = members[262].scenario.spacecraft.inertia_kg_m2
    a, b, c = sorted(moments)
    assert c <= a + b


def test_redraw_is_for_monte_carlo_only():
    with pytest.raises(ValidationError, match="redraw"):
        SweepCreate(preset="celestial-scan", grid=[{"path": "duration_s", "values": [10]}], invalid_members="redraw")


def test_an_empty_grid_is_refused_by_the_schema_and_check_paths_reads_the_grid():
    """Regression: ``"grid": []`` with a preset made check_paths read monte_carlo (None): HTTP 500."""
    with pytest.raises(ValidationError, match="grid"):
        SweepCreate(preset="celestial-scan", grid=[])
    req = SweepCreate.model_construct(preset="celestial-scan", grid=[], monte_carlo=None, overrides={})
    check_paths(req, base_scenario(SweepCreate(preset="celestial-scan", grid=[{"path": "duration_s", "values": [1]}])))


def test_a_dispersion_of_a_field_that_is_no_number_is_refused_by_path():
    req = SweepCreate(
        preset="celestial-scan",
        monte_carlo={"count": 2, "dispersions": [{"path": "name", "kind": "uniform", "low": 0, "high": 1}]},
    )
    with pytest.raises(OverrideError, match="name: a dispersion needs a number"):
        check_paths(req, base_scenario(req))
