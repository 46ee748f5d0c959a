"""The Scenario schema (schemas/scenario.py) and dotted-path overrides (schemas/overrides.py).

Every preset validates; every bad input is refused with an error that names the field, either in the
error's location or, for checks across fields, in its message. The inertia check is compared with
numpy's eigenvalues of the tensor.
"""

from __future__ import annotations

import copy
import math
from typing import Any

import numpy as np
import pytest
from pydantic import ValidationError

from engine.presets import get_preset, preset_names, resolve
from schemas.overrides import OverrideError, apply_overrides, parse_assignment
from schemas.scenario import Scenario, Spacecraft
from schemas.telemetry import CHANNEL_NAMES


def _base() -> dict[str, Any]:
    return get_preset("gg-free-spin")


def _refused(data: dict[str, Any]) -> list[dict[str, Any]]:
    with pytest.raises(ValidationError) as info:
        Scenario.model_validate(data)
    return info.value.errors()


def _names(err: dict[str, Any], field: str) -> bool:
    """The error names ``field`` (a dotted path; ``[1]`` reads as ``.1``) in its location or its message."""
    loc = ".".join(str(p) for p in err["loc"])
    dotted = field.replace("[", ".").replace("]", "")
    return loc.endswith(dotted) or dotted in loc or field in err["msg"]


# --- presets ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", preset_names())
def test_every_preset_validates(name: str) -> None:
    """Each preset is a valid Scenario whose JSON dump validates again to the same model."""
    scenario = resolve(name)
    assert scenario.name == name
    again = Scenario.model_validate_json(scenario.model_dump_json())
    assert again == scenario


def test_preset_list_is_the_papers_runs() -> None:
    """The five presets exist (celestial scan, acquisition, offset scan, free spin, mission)."""
    assert set(preset_names()) == {"gg-free-spin", "sun-acquisition", "celestial-scan", "offset-scan", "mission"}


# --- spacecraft ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("bad", [[0.0, 1.0, 1.0], [1.0, -2.0, 1.0], [1.0, 1.0, -1e-9]])
def test_non_positive_inertia_refused(bad: list[float]) -> None:
    """A moment of inertia <= 0 is refused at spacecraft.inertia_kg_m2[k]."""
    data = _base()
    data["spacecraft"]["inertia_kg_m2"] = bad
    errors = _refused(data)
    k = next(i for i, v in enumerate(bad) if v <= 0)
    assert errors[0]["loc"] == ("spacecraft", "inertia_kg_m2", k)


def test_triangle_inequality_refused() -> None:
    """Principal moments 1, 1, 3 (no rigid body) are refused at spacecraft.inertia_kg_m2, saying why."""
    data = _base()
    data["spacecraft"]["inertia_kg_m2"] = [1.0, 1.0, 3.0]
    (err,) = _refused(data)
    assert err["loc"] == ("spacecraft", "inertia_kg_m2")
    assert "triangle inequality" in err["msg"]


def test_products_making_tensor_indefinite_refused() -> None:
    """Diagonal 1, 1, 1.5 with Ixy = 1.2 has an eigenvalue -0.2: refused as not positive definite."""
    data = _base()
    data["spacecraft"]["inertia_kg_m2"] = [1.0, 1.0, 1.5]
    data["spacecraft"]["products_kg_m2"] = [1.2, 0.0, 0.0]
    (err,) = _refused(data)
    assert err["loc"] == ("spacecraft", "products_kg_m2")
    assert "positive definite" in err["msg"]


def test_inertia_check_agrees_with_numpy_eigenvalues() -> None:
    """Accept iff numpy's eigenvalues are all > 0 and obey the triangle inequality, over 2000 random tensors."""
    rng = np.random.default_rng(7)
    accepted = refused = 0
    for _ in range(2000):
        d = rng.uniform(1.0, 100.0, 3)
        o = rng.uniform(-50.0, 50.0, 3) * rng.choice([0.0, 1e-6, 0.1, 1.0], 3)
        M = np.array([[d[0], o[0], o[1]], [o[0], d[1], o[2]], [o[1], o[2], d[2]]])
        e = np.sort(np.linalg.eigvalsh(M))
        margin = 1e-6 * e[2]  # leave the boundary itself out of the comparison
        if abs(e[0]) < margin or abs(e[2] - e[0] - e[1]) < margin:
            continue
        expected = bool(e[0] > 0.0 and e[2] <= e[0] + e[1])
        try:
            Spacecraft(inertia_kg_m2=tuple(d), products_kg_m2=tuple(o))
            ok = True
        except ValidationError:
            ok = False
        assert ok == expected, (d, o, e)
        accepted += ok
        refused += not ok
    assert accepted > 100 and refused > 100  # both outcomes exercised


# --- orbit and numbers ------------------------------------------------------------------------------------


@pytest.mark.parametrize("altitude", [0.0, -100.0])
def test_altitude_not_positive_refused(altitude: float) -> None:
    """orbit.altitude_m <= 0 is refused at orbit.altitude_m."""
    data = _base()
    data["orbit"]["altitude_m"] = altitude
    assert _refused(data)[0]["loc"] == ("orbit", "altitude_m")


@pytest.mark.parametrize(
    ("path", "value"),
    [
        ("duration_s", math.nan),
        ("duration_s", math.inf),
        ("orbit.inclination_deg", math.nan),
        ("initial.transverse_rates_deg_s", [math.nan, 0.0]),
        ("spacecraft.products_kg_m2", [0.0, 0.0, math.inf]),
        ("spacecraft.thrusters.misalignment_deg", [math.nan, 0.0, 0.0]),
        ("sensors.fine_sun.bias_deg", [-math.inf, 0.0]),
        ("sensors.gyros.bias_deg_s", [0.0, math.nan, 0.0]),
    ],
)
def test_nan_and_inf_refused(path: str, value: Any) -> None:
    """NaN and ±Infinity are refused everywhere (allow_inf_nan=False), located at the field."""
    data = apply_overrides(_base(), {path: value}, Scenario)
    errors = _refused(data)
    assert errors[0]["type"] == "finite_number"
    assert ".".join(str(p) for p in errors[0]["loc"]).startswith(path)


# --- the time grid -----------------------------------------------------------------------------------------


def test_step_not_dividing_duration_refused() -> None:
    """duration_s = 600.3 with step_s = 0.5: the message names step_s and duration_s."""
    data = _base()
    data["duration_s"] = 600.3
    (err,) = _refused(data)
    assert _names(err, "step_s") and _names(err, "duration_s")


def test_step_not_multiple_of_control_period_refused() -> None:
    """step_s = 0.52 with a 0.05 s control period: the message names control.control_period_s."""
    data = _base()
    data.update(duration_s=52.0, step_s=0.52)
    (err,) = _refused(data)
    assert _names(err, "step_s") and _names(err, "control.control_period_s")


def test_sample_interval_not_multiple_of_step_refused() -> None:
    """telemetry.sample_interval_s = 0.75 with step_s = 0.5 is refused, the message names it."""
    data = _base()
    data["telemetry"]["sample_interval_s"] = 0.75
    (err,) = _refused(data)
    assert _names(err, "telemetry.sample_interval_s")


def test_decimal_times_on_the_grid_accepted() -> None:
    """0.1 s steps over 0.05 s control ticks and 0.3 s sampling are whole multiples (nanosecond grid)."""
    data = _base()
    data.update(duration_s=600.3, step_s=0.1)
    data["telemetry"]["sample_interval_s"] = 0.3
    scenario = Scenario.model_validate(data)
    assert scenario.step_s == 0.1


# --- unknown fields and channels ---------------------------------------------------------------------------


@pytest.mark.parametrize("where", [(), ("spacecraft",), ("orbit",), ("control", "scan")])
def test_unknown_field_refused(where: tuple[str, ...]) -> None:
    """A misspelt field is refused (extra=forbid) at its own location."""
    data = _base()
    node = data
    for part in where:
        node = node.setdefault(part, {})
    node["bogus_field"] = 1
    errors = _refused(data)
    assert errors[0]["type"] == "extra_forbidden"
    assert errors[0]["loc"] == (*where, "bogus_field")


def test_unknown_telemetry_channel_refused() -> None:
    """telemetry.channels with a name not in the catalog is refused, naming the channel."""
    data = _base()
    data["telemetry"]["channels"] = ["t", "omega_z", "warp_factor"]
    (err,) = _refused(data)
    assert err["loc"] == ("telemetry", "channels")
    assert "warp_factor" in err["msg"]


def test_known_channels_keep_t_first() -> None:
    """A channel subset gets t prepended and duplicates dropped; every catalog name is accepted."""
    data = _base()
    data["telemetry"]["channels"] = ["omega_z", "omega_z", "delta_x"]
    assert Scenario.model_validate(data).telemetry.channels == ["t", "omega_z", "delta_x"]
    data["telemetry"]["channels"] = list(CHANNEL_NAMES)
    assert Scenario.model_validate(data).telemetry.channels == list(CHANNEL_NAMES)


# --- the schedule -------------------------------------------------------------------------------------------


def _with_commands(commands: list[dict[str, Any]]) -> dict[str, Any]:
    data = _base()
    data["schedule"]["commands"] = commands
    return data


def test_commands_out_of_order_refused() -> None:
    """A command earlier than the one before it is refused, naming schedule.commands[1]."""
    (err,) = _refused(
        _with_commands([{"t_s": 100.0, "command": "ground_update"}, {"t_s": 50.0, "command": "mode", "mode": "free"}])
    )
    assert _names(err, "schedule.commands[1]") and "time order" in err["msg"]


def test_two_mode_commands_at_the_same_time_refused() -> None:
    """Two mode commands at t = 100 s (even with another command between) are refused, naming the second."""
    (err,) = _refused(
        _with_commands(
            [
                {"t_s": 100.0, "command": "mode", "mode": "free"},
                {"t_s": 100.0, "command": "ground_update"},
                {"t_s": 100.0, "command": "mode", "mode": "celestial_scan"},
            ]
        )
    )
    assert _names(err, "schedule.commands[2]")


def test_mode_and_other_command_at_the_same_time_accepted() -> None:
    """A ground update and a mode command at the same time are allowed (the mission preset does it)."""
    data = _with_commands(
        [{"t_s": 100.0, "command": "ground_update"}, {"t_s": 100.0, "command": "mode", "mode": "offset_scan"}]
    )
    assert len(Scenario.model_validate(data).schedule.commands) == 2


def test_command_after_the_end_refused() -> None:
    """A command after duration_s is refused, naming it; one exactly at the end is allowed."""
    (err,) = _refused(_with_commands([{"t_s": 12000.5, "command": "ground_update"}]))
    assert _names(err, "schedule.commands[0]") and "after the end" in err["msg"]
    assert Scenario.model_validate(_with_commands([{"t_s": 12000.0, "command": "ground_update"}]))


def test_unknown_mode_refused() -> None:
    """An unknown mode name is refused in a mode command and as the initial mode."""
    errors = _refused(_with_commands([{"t_s": 10.0, "command": "mode", "mode": "warp"}]))
    assert errors[0]["loc"][:3] == ("schedule", "commands", 0) and errors[0]["loc"][-1] == "mode"
    data = _base()
    data["schedule"]["initial_mode"] = "warp"
    assert _refused(data)[0]["loc"] == ("schedule", "initial_mode")


def test_unknown_command_type_refused() -> None:
    """A command tag outside mode/offset/gains/ground_update is refused at that command."""
    errors = _refused(_with_commands([{"t_s": 10.0, "command": "self_destruct"}]))
    assert errors[0]["loc"] == ("schedule", "commands", 0)


def test_offset_above_30_deg_refused() -> None:
    """The offset reference is at most 30 deg from the Sun line, in control.offset and in offset commands."""
    data = _base()
    data["control"] = {"offset": {"offset_deg": 30.5}}
    assert _refused(data)[0]["loc"] == ("control", "offset", "offset_deg")
    errors = _refused(_with_commands([{"t_s": 10.0, "command": "offset", "offset_deg": 31.0}]))
    assert errors[0]["loc"][:3] == ("schedule", "commands", 0) and errors[0]["loc"][-1] == "offset_deg"
    data = _base()
    data["control"] = {"offset": {"offset_deg": 30.0}}
    assert Scenario.model_validate(data).control.offset.offset_deg == 30.0


# --- overrides ---------------------------------------------------------------------------------------------


def test_unknown_override_path_refused_with_its_path() -> None:
    """An override of a field that does not exist raises OverrideError carrying the path."""
    with pytest.raises(OverrideError) as info:
        resolve("gg-free-spin", {"orbit.altitud_m": 400000.0})
    assert info.value.path == "orbit.altitud_m"
    assert "altitud_m" in str(info.value)
    with pytest.raises(OverrideError) as info:
        resolve("gg-free-spin", {"initial.spin_rate_rpm.x": 1.0})
    assert info.value.path == "initial.spin_rate_rpm.x"


def test_nested_override_changes_one_field_and_keeps_the_rest() -> None:
    """orbit.altitude_m alone changes the altitude and keeps the other orbit values; the input is left as it was."""
    base = _base()
    before = copy.deepcopy(base)
    scenario = resolve(None, {"orbit.altitude_m": 400000.0, "spacecraft.inertia_kg_m2.0": 5000.0}, base)
    assert base == before
    assert scenario.orbit.altitude_m == 400000.0
    assert scenario.orbit.inclination_deg == base["orbit"]["inclination_deg"]
    assert scenario.orbit.sun_angle_deg == pytest.approx(base["orbit"]["sun_angle_deg"])
    assert scenario.spacecraft.inertia_kg_m2[0] == 5000.0
    assert scenario.spacecraft.inertia_kg_m2[1:] == tuple(base["spacecraft"]["inertia_kg_m2"][1:])


def test_object_valued_override_merges() -> None:
    """orbit = {"altitude_m": ...} merges into the preset's orbit instead of replacing it."""
    base = _base()
    scenario = resolve(None, {"orbit": {"altitude_m": 400000.0}}, base)
    assert scenario.orbit.altitude_m == 400000.0
    assert scenario.orbit.sun_angle_deg == pytest.approx(base["orbit"]["sun_angle_deg"])


def test_override_value_is_still_validated() -> None:
    """A known path with a bad value passes the path check and is refused by the schema at that field."""
    with pytest.raises(ValidationError) as info:
        resolve("gg-free-spin", {"orbit.altitude_m": -1.0})
    assert info.value.errors()[0]["loc"] == ("orbit", "altitude_m")


def test_override_index_out_of_range_refused() -> None:
    """spacecraft.inertia_kg_m2.7 is refused as out of range, with its path."""
    with pytest.raises(OverrideError) as info:
        resolve("gg-free-spin", {"spacecraft.inertia_kg_m2.7": 1.0})
    assert info.value.path == "spacecraft.inertia_kg_m2.7"


def test_override_inside_a_list_item() -> None:
    """schedule.commands.1.mode addresses the second command's mode (list items are addressed by index)."""
    scenario = resolve("mission", {"schedule.commands.1.mode": "celestial_scan"})
    assert scenario.schedule.commands[1].mode == "celestial_scan"


def test_unknown_field_inside_object_override_names_the_full_path() -> None:
    """orbit = {"bogus": 1} is refused with the full path orbit.bogus."""
    with pytest.raises(OverrideError) as info:
        resolve("gg-free-spin", {"orbit": {"bogus": 1}})
    assert info.value.path == "orbit.bogus"


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("duration_s=600", ("duration_s", 600)),
        ("duration_s=600.5", ("duration_s", 600.5)),
        ("name=my run", ("name", "my run")),
        ('name="42"', ("name", "42")),
        ("name=42", ("name", 42)),
        ("orbit.j2_regression=false", ("orbit.j2_regression", False)),
        ('telemetry.channels=["t", "omega_z"]', ("telemetry.channels", ["t", "omega_z"])),
        ('orbit={"altitude_m": 4e5}', ("orbit", {"altitude_m": 400000.0})),
        ("description=a=b", ("description", "a=b")),
    ],
)
def test_parse_assignment_json_or_string(text: str, expected: tuple[str, Any]) -> None:
    """path=value: the value is JSON when it parses (numbers, booleans, lists, objects), else the raw string."""
    assert parse_assignment(text) == expected


@pytest.mark.parametrize("text", ["duration_s", "=5", "  =5"])
def test_parse_assignment_refuses_missing_parts(text: str) -> None:
    """No '=' or an empty path raises OverrideError."""
    with pytest.raises(OverrideError):
        parse_assignment(text)
