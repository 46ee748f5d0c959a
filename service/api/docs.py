"""The OpenAPI document (problem bodies for 422, the 401 of keyed operations) and its Swagger UI."""

from __future__ import annotations

from typing import Any

from fastapi import FastAPI
from fastapi.openapi.docs import get_swagger_ui_html, get_swagger_ui_oauth2_redirect_html
from fastapi.responses import HTMLResponse
from fastapi.routing import APIRoute

from schemas.api import Problem, RunCreate
from schemas.sweeps import SweepCreate
from service.kit.auth import is_open_path
from service.kit.problems import problem_openapi

DOCS_URL = "/v1/docs"
# Swagger UI, vendored with the dashboard (its vendor.json records it): the docs work offline.
SWAGGER_UI_ASSETS = "/dashboard/static/vendor/swagger-ui"


def unique_id(route: APIRoute) -> str:
    """``tag-name`` operation ids, so generated clients get clean method names."""
    tag = str(route.tags[0]) if route.tags else "default"
    return f"{tag}-{route.name}"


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
    """Every operation that needs a key (once keys exist) documents the 401 it may answer.

    No ``security`` requirement is declared: with no keys the same operations take none.
    """
    unauthenticated = problem_openapi(401)[401]
    unauthenticated = {
        **unauthenticated,
        "headers": {"WWW-Authenticate": {"schema": {"type": "string"}, "description": "`Bearer`"}},
    }
    for path, item in schema.get("paths", {}).items():
        if is_open_path(path):
            continue
        for operation in item.values():
            operation.setdefault("responses", {})["401"] = unauthenticated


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
