"""Dotted-path overrides of presets."""

from __future__ import annotations

from engine.presets import resolve


def test_override_inside_a_default_object_keeps_its_siblings():
    """control.scan.roll.deadzone_deg alone changes the deadzone and keeps Table 2's other values."""
    s = resolve("celestial-scan", {"control.scan.roll.deadzone_deg": 0.25})
    assert s.control.scan.roll.deadzone_deg == 0.25
    assert s.control.scan.roll.rate_gain_s == 30.0
    assert s.control.scan.roll.hysteresis_pct == 95.0
    assert s.control.scan.roll.error_limit_deg == 1.0
    assert s.control.scan.pitch.deadzone_deg == 0.4
