"""The OpenAPI document and its Swagger UI.

FastAPI writes the document from the routes and the schemas/ models; this module adds what it
cannot: problem bodies for every 422, the bearer-key security of each keyed operation (with its
401), the request models of bodies the routes parse themselves, the presets as an enum, and the
links from each create operation to its reads (so clients, and stateful fuzzing, can follow them).
"""

from __future__ import annotations

import re
from typing import Any

from fastapi import FastAPI
from fastapi.openapi.docs import get_swagger_ui_html, get_swagger_ui_oauth2_redirect_html
from fastapi.responses import HTMLResponse
from fastapi.routing import APIRoute

from engine.presets import preset_names
from schemas.api import Problem, RunCreate
from schemas.overrides import numeric_paths, override_schema
from schemas.scenario import Scenario
from schemas.sweeps import SweepCreate
from service.kit.auth import is_open_path
from service.kit.problems import PROBLEM_TYPES, problem_openapi

DOCS_URL = "/v1/docs"
# Swagger UI, vendored with the dashboard (its vendor.json records it): the docs work offline.
SWAGGER_UI_ASSETS = "/dashboard/static/vendor/swagger-ui"


OPERATION_ID = re.compile(r"(create|list|get|cancel|delete|validate)_[a-z][a-z0-9_]*")
SECURITY_SCHEME = "apiKey"
SECURITY_DESCRIPTION = """\
An API key made by `spinaxis keys create`, sent as `Authorization: Bearer KEY`. Once any key exists
(revoked ones count), every operation that lists this scheme needs a valid, unrevoked key, else 401
`/problems/unauthenticated`. A key sees only the runs and sweeps it created: another owner's answer
404, never 403, so that their existence is not confirmed (no operation answers 403); an admin key
sees all. A development server with no key at all (loopback only) serves every request.
"""

TAGS = [
    {"name": "runs", "description": "One simulation: submit, poll, cancel, delete; its telemetry, metrics, events."},
    {"name": "sweeps", "description": "Many runs from one base: a grid of values or Monte Carlo dispersions."},
    {"name": "scenarios", "description": "Presets, and a request checked and resolved without running it."},
    {"name": "telemetry", "description": "The telemetry channel catalog (UCUM units, CSV columns)."},
    {"name": "problems", "description": "The RFC 9457 problem types every error answers with."},
    {"name": "health", "description": "Liveness and readiness probes (no key needed)."},
    {"name": "service", "description": "Where the API, its documents and the dashboard are (no key needed)."},
]

# Links of each create operation's 202 to the operations that read what it made: link name ->
# (operationId, {parameter: runtime expression}).
_RUN_ID = {"run_id": "$response.body#/id"}
_SWEEP_ID = {"sweep_id": "$response.body#/id"}
LINKS: dict[tuple[str, str], dict[str, tuple[str, dict[str, str]]]] = {
    ("/v1/runs", "post"): {
        "GetRun": ("get_run", _RUN_ID),
        "CancelRun": ("cancel_run", _RUN_ID),
        "DeleteRun": ("delete_run", _RUN_ID),
        "GetRunMetrics": ("get_run_metrics", _RUN_ID),
        "ListRunEvents": ("list_run_events", _RUN_ID),
        "GetRunTelemetry": ("get_run_telemetry", _RUN_ID),
    },
    ("/v1/sweeps", "post"): {
        "GetSweep": ("get_sweep", _SWEEP_ID),
        "GetSweepRunsCsv": ("get_sweep_runs_csv", _SWEEP_ID),
        "CancelSweep": ("cancel_sweep", _SWEEP_ID),
        "ListSweepRuns": ("list_runs", {"sweep_id": "$response.body#/id"}),
    },
}


def unique_id(route: APIRoute) -> str:
    """The operation id: the route function's name, a ``verb_noun`` (create_run, list_sweeps, get_run_telemetry)."""
    if route.include_in_schema and not OPERATION_ID.fullmatch(route.name):
        raise ValueError(f"route {route.path}: {route.name!r} is no verb_noun operation id")
    return route.name


def _problems_for_validation_errors(schema: dict[str, Any]) -> None:
    """FastAPI documents its own 422 body; ours is a problem (validation-error) instead."""
    problem = {
        "description": "`/problems/validation-error`: Request validation failed (see `errors`)",
        "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"}}},
    }
    for path in schema.get("paths", {}).values():
        for operation in path.values():
            responses = operation.get("responses", {})
            body = responses.get("422", {}).get("content", {}).get("application/json", {})
            if body.get("schema", {}).get("$ref", "").endswith("/HTTPValidationError"):
                responses["422"] = problem
    components = schema.get("components", {}).get("schemas", {})
    for name in ("HTTPValidationError", "ValidationError"):
        components.pop(name, None)


def _document_keys(schema: dict[str, Any]) -> None:
    """The bearer-key scheme, required by every operation outside the open paths, each with its 401."""
    schema.setdefault("components", {})["securitySchemes"] = {
        SECURITY_SCHEME: {"type": "http", "scheme": "bearer", "description": SECURITY_DESCRIPTION}
    }
    unauthenticated = problem_openapi(401)[401]
    unauthenticated = {
        **unauthenticated,
        "headers": {"WWW-Authenticate": {"schema": {"type": "string"}, "description": "`Bearer`"}},
    }
    database_unavailable = problem_openapi()[503]
    for path, item in schema.get("paths", {}).items():
        for operation in item.values():
            if is_open_path(path):
                operation["security"] = []  # explicitly none
                continue
            operation["security"] = [{SECURITY_SCHEME: []}]
            responses = operation.setdefault("responses", {})
            responses["401"] = unauthenticated
            # The key is looked up in the database: a keyed operation can meet a database outage too.
            responses.setdefault("503", database_unavailable)


def _link(schema: dict[str, Any]) -> None:
    """OpenAPI links from the 202 of each create operation to the reads of what it created."""
    for (path, method), links in LINKS.items():
        response = schema["paths"][path][method]["responses"]["202"]
        response["links"] = {
            name: {"operationId": op, "parameters": params, "description": f"{op} of the created resource"}
            for name, (op, params) in links.items()
        }


def _scenario_paths(schema: dict[str, Any]) -> None:
    """What the dotted paths of overrides, grid axes and dispersions may name, from the Scenario schema."""
    components = schema["components"]["schemas"]
    overrides, partials = override_schema(Scenario)
    components.update(partials)
    components["ScenarioOverrides"] = overrides
    for model in ("RunCreate", "SweepCreate"):
        prop = components[model]["properties"]["overrides"]
        components[model]["properties"]["overrides"] = {
            "$ref": "#/components/schemas/ScenarioOverrides", "default": prop.get("default", {}),
        }  # fmt: skip
    axis = components["GridAxis"]
    values = axis["properties"]["values"]
    axis["oneOf"] = [
        {
            "properties": {"path": {"const": path}, "values": {**values, "items": value}},
            "required": ["path", "values"],
        }
        for path, value in overrides["properties"].items()
    ]
    dispersion = components["Dispersion"]["properties"]["path"]
    dispersion["enum"] = numeric_paths(Scenario)


def _problem_slugs(schema: dict[str, Any]) -> None:
    """``GET /problems/{slug}`` takes the slug of a problem type of ``GET /problems``."""
    for parameter in schema["paths"]["/problems/{slug}"]["get"]["parameters"]:
        if parameter["name"] == "slug":
            parameter["schema"] = {"type": "string", "enum": sorted(PROBLEM_TYPES), "title": "Slug"}


def _preset_enum(schema: dict[str, Any]) -> None:
    """``preset`` (in RunCreate and SweepCreate) and the preset path parameter name a preset of GET /v1/presets."""
    names = preset_names()
    for model in ("RunCreate", "SweepCreate"):
        prop = schema["components"]["schemas"][model]["properties"]["preset"]
        prop["anyOf"] = [{"type": "string", "enum": names}, {"type": "null"}]
    for parameter in schema["paths"]["/v1/presets/{name}"]["get"]["parameters"]:
        if parameter["name"] == "name":
            parameter["schema"] = {"type": "string", "enum": names, "title": "Name"}


def install_openapi(app: FastAPI) -> None:
    """``app.openapi()``: FastAPI's document with the request models, problem 422s and key 401s."""

    def openapi() -> dict[str, Any]:
        if app.openapi_schema is None:
            from fastapi.openapi.utils import get_openapi

            schema = get_openapi(title=app.title, version=app.version, description=app.description, routes=app.routes)
            components = schema.setdefault("components", {}).setdefault("schemas", {})
            for model in (RunCreate, SweepCreate, Problem):
                extra = model.model_json_schema(ref_template="#/components/schemas/{model}")
                for name, sub in extra.pop("$defs", {}).items():
                    components.setdefault(name, sub)
                components.setdefault(model.__name__, extra)
            _problems_for_validation_errors(schema)
            _document_keys(schema)
            _link(schema)
            _preset_enum(schema)
            _scenario_paths(schema)
            _problem_slugs(schema)
            schema["tags"] = TAGS
            app.openapi_schema = schema
        return app.openapi_schema

    app.openapi = openapi  # type: ignore[method-assign]


def mount_docs(app: FastAPI) -> None:
    """The Swagger UI at ``/v1/docs`` (and its OAuth2 redirect page), from the vendored assets."""

    # GET and HEAD, as the routes FastAPI would have added (uptime and link checkers send HEAD).
    @app.api_route(DOCS_URL, methods=["GET", "HEAD"], include_in_schema=False)
    def swagger_ui() -> HTMLResponse:
        return get_swagger_ui_html(
            openapi_url="/v1/openapi.json",
            title=f"{app.title} - Swagger UI",
            oauth2_redirect_url=app.swagger_ui_oauth2_redirect_url,
            swagger_js_url=f"{SWAGGER_UI_ASSETS}/swagger-ui-bundle.js",
            swagger_css_url=f"{SWAGGER_UI_ASSETS}/swagger-ui.css",
            swagger_favicon_url=f"{SWAGGER_UI_ASSETS}/favicon-32x32.png",
        )

    @app.api_route(str(app.swagger_ui_oauth2_redirect_url), methods=["GET", "HEAD"], include_in_schema=False)
    def swagger_ui_redirect() -> HTMLResponse:
        return get_swagger_ui_oauth2_redirect_html()
