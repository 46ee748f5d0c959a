"""The FastAPI application factory: ``create_app(settings)``."""

from __future__ import annotations

from collections.abc import AsyncIterator
from contextlib import asynccontextmanager

from fastapi import FastAPI
from fastapi.responses import Response

from schemas.api import ServiceRoot
from service.api import health, problems
from service.api import runs as runs_endpoints
from service.api import scenarios as scenario_endpoints
from service.api import sweeps as sweep_endpoints
from service.api.docs import DOCS_URL, install_openapi, mount_docs, unique_id
from service.jobs.queue import JobQueue, NullQueue
from service.kit.allow import AllowHeaderMiddleware
from service.kit.auth import AuthMiddleware
from service.kit.deps import AppState
from service.kit.problems import install_problem_handlers
from service.kit.responses import model_response
from service.kit.settings import Settings
from service.kit.version import service_version
from service.runs.fastread import RunReader
from service.storage.db import Database
from service.sweeps.metrics_cache import SweepMetricsCache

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
        docs_url=None,  # mount_docs serves the vendored Swagger UI, not one from a CDN
        redoc_url=None,
        generate_unique_id_function=unique_id,
        lifespan=lifespan,
    )
    app.state.spinaxis = AppState(
        settings=settings,
        db=database,
        queue=queue or NullQueue(),
        run_reader=RunReader(database.engine),
        sweep_metrics=SweepMetricsCache(),
        require_workers=require_workers,
    )
    install_problem_handlers(app)
    app.add_middleware(AuthMiddleware, authenticator=app.state.spinaxis.authenticator)
    app.add_middleware(AllowHeaderMiddleware, openapi=lambda: app.openapi())
    app.include_router(runs_endpoints.router)
    app.include_router(scenario_endpoints.router)
    app.include_router(sweep_endpoints.router)
    app.include_router(health.router)
    app.include_router(problems.router)

    install_openapi(app)
    mount_docs(app)

    @app.get("/", response_model=ServiceRoot, tags=["service"], summary="Where the API, its docs and the dashboard are")
    def get_service_root() -> Response:
        """For API clients; a browser (``Accept: text/html``) gets the dashboard here instead."""
        root = ServiceRoot(
            version=app.version, api="/v1", openapi=str(app.openapi_url), docs=DOCS_URL, dashboard=DASHBOARD_URL
        )
        return model_response(root)

    from service.dashboard import DASHBOARD_URL, mount_dashboard

    mount_dashboard(app)
    return app
