"""The FastAPI application factory: ``create_app(settings)``."""

from __future__ import annotations

from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from typing import Any

from fastapi import APIRouter, FastAPI
from fastapi.openapi.docs import get_swagger_ui_html, get_swagger_ui_oauth2_redirect_html
from fastapi.responses import HTMLResponse, Response
from fastapi.routing import APIRoute

from schemas.api import Problem, RunCreate
from schemas.sweeps import SweepCreate
from service.api import health
from service.api import runs as runs_endpoints
from service.api import scenarios as scenario_endpoints
from service.api import sweeps as sweep_endpoints
from service.jobs.queue import JobQueue, NullQueue
from service.kit.allow import AllowHeaderMiddleware
from service.kit.auth import AuthMiddleware, is_open_path
from service.kit.deps import AppState
from service.kit.problems import PROBLEM_TYPES, ProblemError, install_problem_handlers, problem_openapi
from service.kit.settings import Settings
from service.kit.version import service_version
from service.storage.db import Database

DOCS_URL = "/v1/docs"
# Swagger UI, vendored with the dashboard (its vendor.json records it): the docs work offline.
SWAGGER_UI_ASSETS = "/dashboard/static/vendor/swagger-ui"

API_DESCRIPTION = """\
Simulation service for the periodic attitude control of a slowly spinning spacecraft.

Submit a run (`POST /v1/runs`, 202 + `Location`), poll it (`GET /v1/runs/{id}`) and fetch its
telemetry, metrics and events. Every error is an RFC 9457 `application/problem+json` document with
a stable `type` (see `GET /problems`).

Once API keys exist (`spinaxis keys create`), every request except the health probes, the problem
catalog and this document needs `Authorization: Bearer KEY` (else 401 `/problems/unauthenticated`);
a key sees only the runs and sweeps it created (others are 404), an admin key sees all. With no key
the service is open.
"""


def _unique_id(route: APIRoute) -> str:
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


problems_router = APIRouter(tags=["problems"])


@problems_router.get("/problems", summary="Problem types")
def list_problem_types() -> dict[str, Any]:
    """Every problem ``type`` the service answers with (or stores as a run's ``error``)."""
    return {
        "problems": [
            {"type": t.uri, "title": t.title, "status": t.status, "description": t.description}
            for t in PROBLEM_TYPES.values()
        ]
    }


@problems_router.get(
    "/problems/{slug}", summary="Describe a problem type", responses=problem_openapi(404, database=False)
)
def get_problem_type(slug: str) -> dict[str, Any]:
    kind = PROBLEM_TYPES.get(slug)
    if kind is None:
        raise ProblemError("not-found", f"no problem type {slug!r}")
    return {"type": kind.uri, "title": kind.title, "status": kind.status, "description": kind.description}


def create_app(
    settings: Settings,
    *,
    queue: JobQueue | None = None,
    db: Database | None = None,
    require_workers: bool = True,
) -> FastAPI:
    """The API over ``settings.database_url`` (already migrated); ``queue`` wakes the workers.

    A database the app opens itself (no ``db``) is closed when the app shuts down; one passed in
    stays its owner's.
    """
    database = db or Database(settings.database_url, busy_timeout_ms=settings.sqlite_busy_timeout_ms)

    @asynccontextmanager
    async def lifespan(_: FastAPI) -> AsyncIterator[None]:
        try:
            yield
        finally:
            if db is None:
                database.dispose()  # its pooled connections, not left for the garbage collector

    app = FastAPI(
        title="spinaxis",
        version=service_version(),
        description=API_DESCRIPTION,
        openapi_url="/v1/openapi.json",
        docs_url=None,  # served below from the vendored Swagger UI, not from a CDN
        redoc_url=None,
        generate_unique_id_function=_unique_id,
        lifespan=lifespan,
    )
    app.state.spinaxis = AppState(
        settings=settings, db=database, queue=queue or NullQueue(), require_workers=require_workers
    )
    install_problem_handlers(app)
    app.add_middleware(AuthMiddleware, authenticator=app.state.spinaxis.authenticator)
    app.add_middleware(AllowHeaderMiddleware, openapi=lambda: app.openapi())
    app.include_router(runs_endpoints.router)
    app.include_router(scenario_endpoints.router)
    app.include_router(sweep_endpoints.router)
    app.include_router(health.router)
    app.include_router(problems_router)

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

    @app.get("/", include_in_schema=False)
    def root() -> Response:
        return Response('{"service": "spinaxis", "api": "/v1", "docs": "/v1/docs"}', media_type="application/json")

    from service.dashboard import mount_dashboard

    mount_dashboard(app)
    return app
