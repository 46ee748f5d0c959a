"""The committed openapi.json is the app's schema, it is valid OpenAPI, and the SDK's models cover it.

Any API change shows up as a diff of openapi.json in review: regenerate it with
``python -m tests.contract.openapi_dump``.
"""

from __future__ import annotations

import json
from typing import Any

import pytest
import spinaxis_client
from pydantic import BaseModel
from spinaxis_client import _models, _sweep_models
from spinaxis_client._constants import IDEMPOTENCY_HEADER, PROBLEM_MEDIA_TYPE, RUN_STATES

from tests.contract.openapi_dump import OPENAPI_PATH, REGENERATE, comparable, current_openapi, diff


@pytest.fixture(scope="module")
def committed() -> dict[str, Any]:
    assert OPENAPI_PATH.exists(), f"{OPENAPI_PATH} is missing; generate it with: {REGENERATE}"
    doc: dict[str, Any] = json.loads(OPENAPI_PATH.read_text())
    return doc


@pytest.fixture(scope="module")
def current() -> dict[str, Any]:
    return current_openapi()


def test_committed_openapi_is_the_apps_schema(committed: dict[str, Any], current: dict[str, Any]) -> None:
    if comparable(committed) != comparable(current):
        pytest.fail(
            f"the API changed; if that is deliberate, regenerate the snapshot with `{REGENERATE}` and commit "
            f"openapi.json with the change:\n{diff(committed, current)}",
            pytrace=False,
        )


def test_committed_openapi_is_valid_openapi_3_1(committed: dict[str, Any]) -> None:
    validator = pytest.importorskip("openapi_spec_validator", reason="openapi-spec-validator is not installed")
    assert committed["openapi"].startswith("3.1")
    validator.validate(committed)


def _operations(doc: dict[str, Any]) -> list[tuple[str, str, dict[str, Any]]]:
    methods = {"get", "put", "post", "delete", "patch", "head", "options", "trace"}
    return [(m.upper(), p, op) for p, item in doc["paths"].items() for m, op in item.items() if m in methods]


def test_operation_ids_are_unique_and_tagged(committed: dict[str, Any]) -> None:
    ids = [op["operationId"] for _, _, op in _operations(committed)]
    assert len(ids) == len(set(ids)), ids
    assert all(op.get("tags") for _, _, op in _operations(committed))


def test_every_documented_error_is_a_problem(committed: dict[str, Any]) -> None:
    """RFC 9457: each 4xx/5xx the spec documents is application/problem+json with the Problem schema."""
    bad = []
    for method, path, op in _operations(committed):
        for status, response in op["responses"].items():
            if status[0] in "45":
                content = response.get("content", {})
                schema = content.get(PROBLEM_MEDIA_TYPE, {}).get("schema", {})
                if list(content) != [PROBLEM_MEDIA_TYPE] or schema.get("$ref") != "#/components/schemas/Problem":
                    bad.append(f"{method} {path} {status}: {sorted(content)}")
    assert not bad, bad


def test_post_runs_takes_the_idempotency_key_the_sdk_sends(committed: dict[str, Any]) -> None:
    params = committed["paths"]["/v1/runs"]["post"].get("parameters", [])
    headers = [p["name"] for p in params if p["in"] == "header"]
    assert IDEMPOTENCY_HEADER in headers


def test_run_states_are_the_sdks(committed: dict[str, Any]) -> None:
    state = committed["components"]["schemas"]["Run"]["properties"]["state"]
    assert tuple(state["enum"]) == RUN_STATES


# SDK model <- component of the spec (the SDK reads these documents).
COVERED: list[tuple[type[BaseModel], str]] = [
    (_models.Problem, "Problem"),
    (_models.ValidationIssue, "ValidationIssue"),
    (_models.RunFields, "Run"),
    (_models.RunTelemetryInfo, "RunTelemetryInfo"),
    (_models.RunLinks, "RunLinks"),
    (_models.RunList, "RunList"),
    (_models.RunMetrics, "RunMetrics"),
    (_models.RunEvent, "PlainEvent"),  # one SDK model for every event type; the others' fields are its extras
    (_models.RunEvents, "RunEvents"),
    (_models.TelemetryChannel, "TelemetryChannel"),
    (_models.ChannelCatalog, "ChannelCatalog"),
    (_models.TelemetrySeries, "TelemetrySeries"),
    (_models.PresetSummary, "PresetSummary"),
    (_models.PresetList, "PresetList"),
    (_models.Preset, "Preset"),
    (_models.ScenarioValidation, "ScenarioValidation"),
    (_models.Health, "Health"),
    (_sweep_models.SweepFields, "Sweep"),
    (_sweep_models.SweepLinks, "SweepLinks"),
    (_sweep_models.SweepList, "SweepList"),
]
# Documents the SDK does not read (it calls none of their operations).
NOT_READ_BY_THE_SDK = {"ProblemTypeInfo", "ProblemTypeList", "ServiceRoot", "ModeChangeEvent", "ThrusterPulseEvent",
                       "OffsetChangeEvent"}  # fmt: skip


@pytest.mark.parametrize(("model", "component"), [pytest.param(m, c, id=c) for m, c in COVERED])
def test_sdk_models_cover_the_schema(committed: dict[str, Any], model: type[BaseModel], component: str) -> None:
    """Every field the API documents is a field of the SDK model, and the SDK requires no field the API may omit."""
    schema = committed["components"]["schemas"][component]
    properties = set(schema.get("properties", {}))
    required = set(schema.get("required", []))
    wire_names = {(f.alias or name): f for name, f in model.model_fields.items()}
    missing = sorted(properties - set(wire_names))
    assert not missing, f"spinaxis_client model {model.__name__} lacks the API fields {missing}"
    unknown = sorted(set(wire_names) - properties)
    assert not unknown, f"{model.__name__} has fields {unknown} that the API does not document"
    over_required = sorted(n for n, f in wire_names.items() if f.is_required() and n not in required)
    assert not over_required, f"{model.__name__} requires {over_required}, which the API may omit"
    assert model.model_config.get("extra") == "allow", "responses must keep unknown fields"


def test_every_response_component_is_read_by_the_sdk(committed: dict[str, Any]) -> None:
    """A new response document in the API needs an SDK model (or a deliberate entry here)."""
    responses = set()
    for _, _, op in _operations(committed):
        for status, response in op["responses"].items():
            if status.startswith("2"):
                for media in response.get("content", {}).values():
                    ref = media.get("schema", {}).get("$ref", "")
                    if ref:
                        responses.add(ref.rsplit("/", 1)[-1])
    read = {c for _, c in COVERED} | NOT_READ_BY_THE_SDK
    assert responses <= read, sorted(responses - read)


def test_sdk_public_surface_is_importable() -> None:
    for name in spinaxis_client.__all__:
        assert hasattr(spinaxis_client, name), name
