"""The channel catalog's units are UCUM codes, and its CSV columns follow from them."""

from __future__ import annotations

import re

from schemas.telemetry import CHANNELS, CHANNELS_BY_NAME, DIMENSIONLESS, column_suffix

# The UCUM atoms the catalog may use (case-sensitive codes of the UCUM tables): second, degree,
# kilogram, newton, metre, percent; "1" is unity.
UCUM_ATOMS = {"s", "deg", "kg", "N", "m", "%"}
_TERM = re.compile(r"^[^./]+(?:[./][^./]+)*$")


def _atoms(code: str) -> list[str]:
    assert _TERM.match(code), code
    return re.split(r"[./]", code)


def test_every_unit_is_a_ucum_code():
    for ch in CHANNELS:
        if ch.ucum == DIMENSIONLESS:
            continue
        assert set(_atoms(ch.ucum)) <= UCUM_ATOMS, (ch.name, ch.ucum)


def test_the_units_of_the_physical_channels():
    expected = {
        "t": "s", "delta_x": "deg", "omega_z": "deg/s", "gyro_x": "deg/s", "spin_rate_error": "%",
        "torque_gg_x": "N.m", "h_z": "N.m.s", "impulse": "N.m.s", "propellant": "kg", "mode": "1", "q0": "1",
    }  # fmt: skip
    assert {name: CHANNELS_BY_NAME[name].ucum for name in expected} == expected


def test_columns_spell_the_unit_as_an_identifier_and_are_unique():
    assert column_suffix("deg/s") == "deg_s" and column_suffix("%") == "pct" and column_suffix("N.m.s") == "N_m_s"
    assert column_suffix("1") == ""
    assert CHANNELS_BY_NAME["torque_gg_x"].column == "torque_gg_x_N_m"
    assert CHANNELS_BY_NAME["omega_z"].column == "omega_z_deg_s" and CHANNELS_BY_NAME["mode"].column == "mode"
    columns = [ch.column for ch in CHANNELS]
    assert len(set(columns)) == len(columns)
    assert all(re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", c) for c in columns)
