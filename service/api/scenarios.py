"""/v1/presets, /v1/scenarios/validate and /v1/telemetry/channels."""

from __future__ import annotations

import json
from typing import Annotated, Any

from fastapi import APIRouter, Depends, Request
from fastapi.responses import Response

from engine.presets import get_preset, preset_names
from schemas.api import ChannelCatalog, Preset, PresetList, RunCreate, ScenarioValidation
from schemas.scenario import Scenario
from schemas.telemetry import CHANNELS
from service.kit.bodies import read_json, validate_body
from service.kit.deps import AppState, get_state
from service.kit.problems import ProblemError, problem_openapi
from service.scenarios.resolve import check_limits, resolve_run, telemetry_samples

router = APIRouter(tags=["scenarios"])


def _json(doc: Any) -> Response:
    return Response(json.dumps(doc, allow_nan=False), media_type="application/json")


@router.get("/v1/presets", response_model=PresetList, summary="List presets")
def list_presets() -> Response:
    """The built-in scenarios, by name."""
    out = []
    for name in preset_names():
        data = get_preset(name)
        out.append(
            {
                "name": name,
                "scenario_name": data.get("name", name),
                "description": data.get("description", ""),
                "duration_s": float(data["duration_s"]),
            }
        )
    return _json({"presets": out})


@router.get("/v1/presets/{name}", response_model=Preset, summary="Get a preset", responses=problem_openapi(404))
def get_preset_doc(name: str) -> Response:
    """The preset's fully resolved scenario (every default filled in)."""
    if name not in preset_names():
        raise ProblemError("not-found", f"no preset named {name!r} (known: {', '.join(preset_names())})")
    scenario = Scenario.model_validate(get_preset(name))
    return _json({"name": name, "scenario": scenario.model_dump(mode="json")})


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
    responses=problem_openapi(400, 413, 415, 422),
)
def validate_scenario(
    state: Annotated[AppState, Depends(get_state)], body: Annotated[RunCreate, Depends(_validate_body)]
) -> Response:
    """The body of POST /v1/runs, checked (schema, overrides, limits) and resolved, but not run."""
    resolved = resolve_run(body)
    check_limits(resolved, state.settings)
    return _json(
        {"valid": True, "scenario": resolved.scenario_json, "telemetry_samples": telemetry_samples(resolved.scenario)}
    )


@router.get("/v1/telemetry/channels", response_model=ChannelCatalog, tags=["telemetry"], summary="Channel catalog")
def channel_catalog() -> Response:
    """Every telemetry channel: name, unit, CSV column (name_unit) and meaning."""
    return _json(
        {
            "channels": [
                {"name": c.name, "unit": c.unit, "column": c.column, "description": c.description} for c in CHANNELS
            ]
        }
    )
