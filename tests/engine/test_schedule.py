"""The time-tagged command schedule: validation, and what each command does in a run.

**Validation Test Description**

* Invalid schedules are refused when the scenario is validated (schemas.scenario), with an error that
  names the offending command (its index in ``schedule.commands``).
* A gain command replaces one axis's law from its time on: a smaller roll deadzone changes the roll
  pulses and leaves a smaller error, deterministically; before the command time the run is identical
  to the run without it.
* A command at time t takes effect at the first flight-software sample at or after t: the open-loop
  grid (step_s) while the loops are open, the control period while they are closed.
* Mode and offset commands change the mode and the Mode 3 reference.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from pydantic import ValidationError

from engine.core import layout
from engine.presets import resolve
from engine.run import SimResult, advance, simulate
from engine.setup import build
from schemas.units import DEG

ONE_INTERVAL_S = 3100.0  # [s] the celestial-scan preset's first control interval is 2794.5-2994.5 s


def _with(commands: list[dict[str, Any]], **more: Any) -> dict[str, Any]:
    return {"schedule.commands": commands, **more}


def _events(res: SimResult, kind: str) -> list[dict[str, Any]]:
    return [e for e in res.events if e["type"] == kind]


# ------------------------------------------------------------------------------- validation

INVALID = {
    "two mode commands at the same time": (
        [
            {"t_s": 100.0, "command": "ground_update"},
            {"t_s": 500.0, "command": "mode", "mode": "free"},
            {"t_s": 500.0, "command": "mode", "mode": "celestial_scan"},
        ],
        (2, "overlap"),
    ),
    "unknown mode": (
        [{"t_s": 100.0, "command": "mode", "mode": "warp_drive"}],
        (0, "celestial_scan"),
    ),
    "offset above 30 deg": (
        [{"t_s": 0.0, "command": "ground_update"}, {"t_s": 100.0, "command": "offset", "offset_deg": 30.5}],
        (1, "less than or equal to 30"),
    ),
    "time beyond the run": (
        [{"t_s": 12000.5, "command": "ground_update"}],
        (0, "after the end of the run"),
    ),
    "out of time order": (
        [{"t_s": 200.0, "command": "ground_update"}, {"t_s": 100.0, "command": "ground_update"}],
        (1, "time order"),
    ),
    "unknown command": (
        [{"t_s": 100.0, "command": "self_destruct"}],
        (0, "self_destruct"),
    ),
    "negative time": (
        [{"t_s": -1.0, "command": "ground_update"}],
        (0, "greater than or equal to 0"),
    ),
    "gain law out of range": (
        [
            {
                "t_s": 0.0,
                "command": "gains",
                "mode": "scan",
                "axis": "roll",
                "law": {"deadzone_deg": 0.2, "position_gain": 1.0, "rate_gain_s": 30.0, "hysteresis_pct": 100.0},
            }
        ],
        (0, "less than 100"),
    ),  # fmt: skip
}


def _names_command(error: dict[str, Any], k: int) -> bool:
    """The error is located at schedule.commands[k] (pydantic loc) or says so in its message."""
    loc = tuple(error["loc"])
    return loc[:3] == ("schedule", "commands", k) or f"schedule.commands[{k}]" in error["msg"]


@pytest.mark.parametrize("case", list(INVALID))
def test_invalid_schedule_is_refused_naming_the_command(case: str) -> None:
    """Refused at validation; the error names the command's index and says what is wrong."""
    commands, (k, what) = INVALID[case]
    with pytest.raises(ValidationError) as info:
        resolve("celestial-scan", _with(commands))
    errors = info.value.errors()
    assert any(_names_command(e, k) and what in str(e.get("msg", "")) + str(e.get("input", "")) for e in errors), errors


def test_valid_schedule_is_accepted_as_typed_commands() -> None:
    """A mixed, ordered schedule validates into the four command types, times kept exactly."""
    sc = resolve(
        "celestial-scan",
        _with(
            [
                {"t_s": 0.0, "command": "ground_update", "attitude_noise_deg": 0.01},
                {"t_s": 0.0, "command": "mode", "mode": "offset_scan"},
                {"t_s": 10.0, "command": "offset", "offset_deg": 30.0, "azimuth_deg": -45.0},
                {"t_s": 10.0, "command": "gains", "mode": "scan", "axis": "yaw",
                 "law": {"deadzone_deg": 0.3, "position_gain": 0.0, "rate_gain_s": 500.0, "hysteresis_pct": 50.0}},
                {"t_s": 12000.0, "command": "mode", "mode": "free"},
            ]
        ),
    )  # fmt: skip
    kinds = [c.command for c in sc.schedule.commands]
    assert kinds == ["ground_update", "mode", "offset", "gains", "mode"]
    assert [c.t_s for c in sc.schedule.commands] == [0.0, 0.0, 10.0, 10.0, 12000.0]


# ------------------------------------------------------------------------------ gain commands

ROLL_02 = {
    "deadzone_deg": 0.2,
    "position_gain": 1.0,
    "rate_gain_s": 30.0,
    "hysteresis_pct": 95.0,
    "error_limit_deg": 1.0,
}


@pytest.fixture(scope="module")
def gain_runs() -> dict[str, SimResult]:
    base = {"duration_s": ONE_INTERVAL_S}
    gain = {"command": "gains", "mode": "scan", "axis": "roll", "law": ROLL_02}
    return {
        "base": simulate(resolve("celestial-scan", base)),
        "at 0": simulate(resolve("celestial-scan", {**base, "schedule.commands": [{"t_s": 0.0, **gain}]})),
        "at 0 again": simulate(resolve("celestial-scan", {**base, "schedule.commands": [{"t_s": 0.0, **gain}]})),
        "at 2900": simulate(resolve("celestial-scan", {**base, "schedule.commands": [{"t_s": 2900.0, **gain}]})),
    }


def _roll_pulses(res: SimResult) -> list[tuple[float, int, float]]:
    return [(p["t_s"], p["sign"], p["width_s"]) for p in _events(res, "thruster_pulse") if p["axis"] == "x"]


def test_gain_command_at_start_changes_the_roll_law(gain_runs: dict[str, SimResult]) -> None:
    """Roll deadzone 0.4 -> 0.2 deg (Table 2 otherwise): more, shorter roll pulses and a smaller error at the
    end of the interval (measured 0.159 -> 0.097 deg; 5 -> 7 roll pulses)."""
    base, new = gain_runs["base"], gain_runs["at 0"]
    iv0, iv1 = base.metrics["control_intervals"][0], new.metrics["control_intervals"][0]
    assert iv0["start_s"] == iv1["start_s"]  # the scan-axis motion before the interval is untouched
    assert iv1["error_end_deg"] < iv0["error_end_deg"]
    assert iv1["pulses"]["x"] > iv0["pulses"]["x"]
    assert _roll_pulses(new) != _roll_pulses(base)
    # The smaller deadzone is respected at the end: |delta_x| within 0.2 deg plus the rate term's share.
    tel = new.telemetry
    i_end = int(np.searchsorted(tel["t"], iv1["end_s"]))
    assert abs(tel["delta_x"][i_end]) < 0.2


def test_gain_command_is_deterministic(gain_runs: dict[str, SimResult]) -> None:
    """The same scenario twice: identical events and telemetry, bit for bit."""
    a, b = gain_runs["at 0"], gain_runs["at 0 again"]
    assert a.events == b.events
    for name, values in a.telemetry.items():
        assert np.array_equal(values, b.telemetry[name]), name


def test_gain_command_mid_interval_acts_from_its_time(gain_runs: dict[str, SimResult]) -> None:
    """A gain command at 2900 s, inside the first interval: every pulse before 2900 s as without it, the
    roll pulses after it different."""
    base, mid = gain_runs["base"], gain_runs["at 2900"]
    before = [p for p in base.events if p["t_s"] < 2900.0]
    assert [p for p in mid.events if p["t_s"] < 2900.0] == before
    after_base = [p for p in _roll_pulses(base) if p[0] >= 2900.0]
    after_mid = [p for p in _roll_pulses(mid) if p[0] >= 2900.0]
    assert after_mid != after_base
    assert all(abs(w - 0.1) <= 1e-9 for _, _, w in after_mid)  # 95 % hysteresis at 0.2 deg: 0.1 s pulses
    i = int(np.searchsorted(base.telemetry["t"], 2899.0))
    for name in ("omega_x", "omega_y", "omega_z", "delta_x", "delta_y"):
        assert np.array_equal(base.telemetry[name][: i + 1], mid.telemetry[name][: i + 1]), name


def test_gain_command_rewrites_the_flight_law_table() -> None:
    """After a gain command the FSW's LAW row is the commanded law in SI: deadzone and limit [rad], H = pct/100."""
    sc = resolve(
        "celestial-scan", _with([{"t_s": 10.0, "command": "gains", "mode": "scan", "axis": "roll", "law": ROLL_02}])
    )
    run = build(sc)
    k = round(10.0 / run.tick_s)
    advance(run, k)
    before = run.LAW[layout.LAW_SCAN, 0].copy()
    advance(run, k + 1)
    row = run.LAW[layout.LAW_SCAN, 0]
    expected = [0.2 * DEG, 1.0, 30.0, 0.95, 1.0 * DEG]
    assert abs(before[layout.LAW_D] - 0.4 * DEG) <= 1e-15
    assert float(np.max(np.abs(row - expected))) <= 1e-15
    assert np.array_equal(run.LAW[layout.LAW_SCAN, 1:], build(resolve("celestial-scan")).LAW[layout.LAW_SCAN, 1:])


# --------------------------------------------------------------------------- command timing


@pytest.mark.parametrize(
    ("preset", "t_cmd", "t_event"),
    [
        ("celestial-scan", 1000.0, 1000.0),  # loops open: FSW samples every step_s = 0.5 s
        ("celestial-scan", 123.456, 123.5),
        ("celestial-scan", 1000.01, 1000.5),
        ("sun-acquisition", 100.0, 100.0),  # loops closed: FSW samples every 0.05 s
        ("sun-acquisition", 100.02, 100.05),
        ("sun-acquisition", 123.456, 123.5),
    ],
)
def test_ground_update_logged_at_the_first_sample_at_or_after_its_time(
    preset: str, t_cmd: float, t_event: float
) -> None:
    """ground_update at t: one ground_update event at the first flight-software sample >= t."""
    res = simulate(resolve(preset, _with([{"t_s": t_cmd, "command": "ground_update"}], duration_s=1500.0)))
    [ev] = _events(res, "ground_update")
    assert abs(ev["t_s"] - t_event) <= 1e-9


@pytest.mark.parametrize("t_cmd", [599.7, 600.0])
def test_command_in_the_last_step_is_executed_or_refused(t_cmd: float) -> None:
    """Either refused at validation or executed (logged) at the first sample >= t, which is the final one.

    Regression: the loop used to stop at the last tick before applying due commands, so a command in
    (duration - step_s, duration] was validated and then silently dropped (fixed in 720b69a)."""
    try:
        sc = resolve("celestial-scan", _with([{"t_s": t_cmd, "command": "ground_update"}], duration_s=600.0))
    except ValidationError:
        return
    res = simulate(sc)
    assert len(_events(res, "ground_update")) == 1


def test_mode_command_switches_mode_at_its_time() -> None:
    """celestial_scan -> free at 1000 s: a mode_change event then, and no control interval afterwards."""
    res = simulate(
        resolve(
            "celestial-scan", _with([{"t_s": 1000.0, "command": "mode", "mode": "free"}], duration_s=ONE_INTERVAL_S)
        )
    )
    assert [(e["t_s"], e["mode"]) for e in _events(res, "mode_change")] == [(0.0, "celestial_scan"), (1000.0, "free")]
    assert res.metrics["control_interval_count"] == 0
    assert _events(res, "thruster_pulse") == []
    tel = res.telemetry
    assert bool(np.all(tel["mode"][tel["t"] > 1001.0] == 0.0))


def test_offset_command_moves_the_reference() -> None:
    """Mode 3 with an offset command to 20 deg at 100 s: an offset_change event; after two intervals the
    spin axis holds 20 deg from the Sun (within the deadzone plus the Sun's motion)."""
    res = simulate(
        resolve(
            "offset-scan",
            _with([{"t_s": 0.0, "command": "ground_update"},
                   {"t_s": 100.0, "command": "offset", "offset_deg": 20.0, "azimuth_deg": 90.0}]),
        )
    )  # fmt: skip
    [ev] = _events(res, "offset_change")
    assert ev["t_s"] == 100.0 and abs(ev["offset_deg"] - 20.0) <= 1e-12
    tel = res.telemetry
    ivs = res.metrics["control_intervals"]
    assert len(ivs) == 4
    for iv in ivs[1:]:
        assert iv["error_end_deg"] <= 0.4
        sun_err = float(np.interp(iv["end_s"], tel["t"], tel["error"]))
        assert abs(sun_err - 20.0) <= 0.4 + 0.2  # [deg] deadzone + Sun motion over the run
    assert math.isclose(res.scenario.control.offset.offset_deg, 30.0)  # the initial reference was 30 deg
