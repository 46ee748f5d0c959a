"""/v1/presets, /v1/scenarios/validate and /v1/telemetry/channels."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Depends, Request
from fastapi.responses import Response

from engine.presets import get_preset as preset_scenario
from engine.presets import preset_names
from schemas.api import (
    ChannelCatalog,
    Preset,
    PresetList,
    PresetSummary,
    RunCreate,
    ScenarioValidation,
    TelemetryChannel,
)
from schemas.scenario import Scenario
from schemas.telemetry import CHANNELS
from service.kit.bodies import read_json, validate_body
from service.kit.deps import AppState, get_state
from service.kit.problems import ProblemError, problem_openapi
from service.kit.responses import model_response
from service.scenarios.resolve import check_limits, resolve_run, telemetry_samples

router = APIRouter(tags=["scenarios"])


@router.get("/v1/presets", response_model=PresetList, summary="List presets", responses=problem_openapi(database=False))
def list_presets() -> Response:
    """The built-in scenarios, by name."""
    out = []
    for name in preset_names():
        data = preset_scenario(name)
        out.append(
            PresetSummary(
                name=name,
                scenario_name=data.get("name", name),
                description=data.get("description", ""),
                duration_s=float(data["duration_s"]),
            )
        )
    return model_response(PresetList(presets=out))


@router.get("/v1/presets/{name}", response_model=Preset, summary="Get a preset",
            responses=problem_openapi(404, database=False))  # fmt: skip
def get_preset(name: str) -> Response:
    """The preset's fully resolved scenario (every default filled in)."""
    if name not in preset_names():
        raise ProblemError("not-found", f"no preset named {name!r} (known: {', '.join(preset_names())})")
    return model_response(Preset(name=name, scenario=Scenario.model_validate(preset_scenario(name))))


async def _validate_body(request: Request, state: Annotated[AppState, Depends(get_state)]) -> RunCreate:
    return validate_body(RunCreate, await read_json(request, state.settings.max_request_bytes))


@router.post(
    "/v1/scenarios/validate",
    response_model=ScenarioValidation,
    summary="Validate without running",
    openapi_extra={
        "requestBody": {
            "required": True,
            "content": {
                "application/json": {
                    "schema": {"$ref": "#/components/schemas/RunCreate"},
                    "example": {"preset": "celestial-scan", "overrides": {"duration_s": 3600}},
                }
            },
        }
    },
    responses=problem_openapi(400, 413, 415, 422, database=False),
)
def validate_scenario(
    state: Annotated[AppState, Depends(get_state)], body: Annotated[RunCreate, Depends(_validate_body)]
) -> Response:
    """The body of POST /v1/runs, checked (schema, overrides, limits) and resolved, but not run."""
    resolved = resolve_run(body)
    check_limits(resolved, state.settings)
    doc = ScenarioValidation(
        valid=True, scenario=resolved.scenario, telemetry_samples=telemetry_samples(resolved.scenario)
    )
    return model_response(doc)


@router.get("/v1/telemetry/channels", response_model=ChannelCatalog, tags=["telemetry"], summary="Channel catalog",
            responses=problem_openapi(database=False))  # fmt: skip
def list_telemetry_channels() -> Response:
    """Every telemetry channel: name, unit (a UCUM code), CSV column (name_suffix) and meaning."""
    return model_response(ChannelCatalog(channels=[TelemetryChannel.of(c) for c in CHANNELS]))
