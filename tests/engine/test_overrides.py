"""Dotted-path overrides of presets."""

from __future__ import annotations

import pytest

from engine.presets import resolve
from schemas.overrides import OverrideError


def test_override_inside_a_default_object_keeps_its_siblings():
    """control.scan.roll.deadzone_deg alone changes the deadzone and keeps Table 2's other values."""
    s = resolve("celestial-scan", {"control.scan.roll.deadzone_deg": 0.25})
    assert s.control.scan.roll.deadzone_deg == 0.25
    assert s.control.scan.roll.rate_gain_s == 30.0
    assert s.control.scan.roll.hysteresis_pct == 95.0
    assert s.control.scan.roll.error_limit_deg == 1.0
    assert s.control.scan.pitch.deadzone_deg == 0.4


def test_override_an_item_of_a_defaulted_vector():
    """initial.transverse_rates_deg_s.1 on a preset that leaves the vector to its default sets that item."""
    s = resolve("celestial-scan", {"initial.transverse_rates_deg_s.1": 0.5})
    assert s.initial.transverse_rates_deg_s == (0.0, 0.5)


@pytest.mark.parametrize("path", ["orbit.altitude_m.0", "duration_s.x"])
def test_path_through_a_number_is_refused(path):
    """A path that continues past a number is an OverrideError naming it, not a TypeError."""
    with pytest.raises(OverrideError) as info:
        resolve("celestial-scan", {path: 1})
    assert info.value.path == path
