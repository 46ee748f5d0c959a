"""The typed Scenario: checked when built and changed, sent as the fields given, refused before sending."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Literal

import pydantic
import pytest
from sdk_helpers import Script, ok, run_doc, sync_client
from spinaxis_client.scenario import (
    ModeCommand,
    MonteCarlo,
    Scenario,
    Schedule,
    Spacecraft,
    UniformDispersion,
)

PAPER_INERTIA = (6209.6, 72807.4, 75519.1)  # [kg·m²]


def test_a_scenario_is_sent_as_the_fields_given_with_the_command_tags() -> None:
    script = Script(ok(run_doc(), 202))
    client, _ = sync_client(script)
    scenario = Scenario(
        duration_s=600,
        spacecraft=Spacecraft(inertia_kg_m2=PAPER_INERTIA),
        schedule=Schedule(initial_mode="acquisition", commands=[ModeCommand(t_s=300, mode="celestial_scan")]),
    )
    client.runs.create(scenario)
    command = {"t_s": 300.0, "mode": "celestial_scan", "command": "mode"}
    assert script.bodies() == [{"scenario": {
        "duration_s": 600.0,
        "spacecraft": {"inertia_kg_m2": list(PAPER_INERTIA)},
        "schedule": {"initial_mode": "acquisition", "commands": [command]},
    }}]  # fmt: skip


@pytest.mark.parametrize(
    ("build", "field"),
    [
        (lambda: Scenario(duration_s=-1, spacecraft=Spacecraft(inertia_kg_m2=PAPER_INERTIA)), "duration_s"),
        (lambda: Scenario(durration_s=600, spacecraft=Spacecraft(inertia_kg_m2=PAPER_INERTIA)), "durration_s"),
        (lambda: ModeCommand(t_s=0, mode="spin_up"), "mode"),
        (lambda: Spacecraft(inertia_kg_m2=(1.0, 2.0)), "inertia_kg_m2"),
    ],
    ids=["out of bounds", "misspelled", "not an enum value", "two of three"],
)
def test_a_bad_scenario_is_refused_when_built(build: object, field: str) -> None:
    with pytest.raises(pydantic.ValidationError) as info:
        build()  # type: ignore[operator]
    assert field in {str(e["loc"][0]) for e in info.value.errors()}


def test_a_change_is_checked_at_once_and_a_nested_one_before_sending() -> None:
    script = Script(ok(run_doc(), 202))
    client, _ = sync_client(script)
    scenario = Scenario(duration_s=600, spacecraft=Spacecraft(inertia_kg_m2=PAPER_INERTIA), schedule=Schedule())
    with pytest.raises(pydantic.ValidationError):
        scenario.duration_s = 0.0
    scenario.schedule.commands = []  # type: ignore[union-attr]
    # built without validation, then put in a list: only the check before sending sees it
    scenario.schedule.commands.append(ModeCommand.model_construct(t_s=-5.0, mode="free"))  # type: ignore[union-attr]
    with pytest.raises(pydantic.ValidationError, match="t_s"):
        client.runs.create(scenario)
    assert script.requests == []  # nothing was sent


def test_a_preset_comes_back_as_a_typed_scenario_to_change_and_run() -> None:
    from sdk_helpers import Router

    preset = {"duration_s": 12000.0, "name": "celestial-scan", "spacecraft": {"inertia_kg_m2": list(PAPER_INERTIA)}}
    router = Router({
        ("GET", "/v1/presets/celestial-scan"): lambda r: ok({"name": "celestial-scan", "scenario": preset}),
        ("POST", "/v1/runs"): lambda r: ok(run_doc(), 202),
    })  # fmt: skip
    client, _ = sync_client(router)
    scenario = client.presets.scenario("celestial-scan")
    assert isinstance(scenario, Scenario) and scenario.spacecraft.inertia_kg_m2 == PAPER_INERTIA
    scenario.duration_s = 7200.0
    client.runs.create(scenario)
    import json

    sent = json.loads(router.requests[-1].content)["scenario"]
    assert sent == {**preset, "duration_s": 7200.0}


def test_typed_sweep_parts_are_sent_as_json() -> None:
    from test_sdk_sweeps import sweep_doc

    script = Script(ok(sweep_doc(), 202))
    client, _ = sync_client(script)
    mc = MonteCarlo(
        count=10, seed=3, dispersions=[UniformDispersion(path="orbit.altitude_m", kind="uniform", low=3e5, high=4e5)]
    )
    client.sweeps.create(preset="gg-free-spin", monte_carlo=mc)
    (first,) = script.bodies()
    dispersion = {"path": "orbit.altitude_m", "kind": "uniform", "low": 3e5, "high": 4e5}
    assert first["monte_carlo"] == {"count": 10, "seed": 3, "dispersions": [dispersion]}


def test_the_pandas_hint_names_the_readme_s_install(monkeypatch: pytest.MonkeyPatch) -> None:
    """Without pandas, a DataFrame asks for the extra the way client/README.md installs the client."""
    from sdk_helpers import series_doc
    from spinaxis_client import TelemetrySeries

    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas -> ImportError
    with pytest.raises(ImportError) as info:
        TelemetrySeries.model_validate(series_doc()).to_dataframe()
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    assert "pip install './client[pandas]'" in str(info.value)
    assert "pip install ./client " in readme and "'./client[pandas" in readme


def test_the_two_dispersion_shapes_are_named_by_their_kind() -> None:
    from spinaxis_client.scenario import NormalDispersion

    assert UniformDispersion.model_fields["kind"].annotation == Literal["uniform"]
    assert NormalDispersion.model_fields["kind"].annotation == Literal["normal"]
