"""The built-in web dashboard: HTML pages served beside the API by the same process.

``mount_dashboard(app)`` adds (idempotently):

==============================  ===================================================================
``GET /``                       runs (and sweeps, where the server has them) and a form to launch a
                                preset; only for clients that accept HTML, API clients keep ``/``
``GET /dashboard/``             the same page for any client (the link the JSON root gives)
``GET /runs/{run_id}``          one run, live while it executes, then the paper's Figs. 4-8
``GET /sweeps/{sweep_id}``      a sweep's member metrics (histograms, scatter) and its failures
``GET /analysis/secular``       Fig. 9 (normalised secular torque) for a chosen inclination
``GET /dashboard/api/...``      the JSON the pages need beyond /v1 (service.dashboard.api)
``/dashboard/static/...``       the pages' own JS and CSS and the vendored uPlot (no CDN)
==============================  ===================================================================

The pages are plain HTML files (``pages/``); their scripts fetch JSON from the API with ``fetch()``.
Nothing is loaded from outside the service (the pages' Content-Security-Policy forbids it).
"""

from __future__ import annotations

from pathlib import Path

from fastapi import FastAPI
from fastapi.routing import APIRoute
from fastapi.staticfiles import StaticFiles
from starlette.routing import Match
from starlette.types import Scope

from service.dashboard import api, pages

STATIC_DIR = Path(__file__).parent / "static"
STATIC_PATH = "/dashboard/static"
DASHBOARD_URL = "/dashboard/"
_MOUNTED_FLAG = "spinaxis_dashboard_mounted"

__all__ = ["DASHBOARD_URL", "STATIC_DIR", "STATIC_PATH", "mount_dashboard"]


def _accepts_html(scope: Scope) -> bool:
    for name, value in scope.get("headers", ()):
        if name == b"accept" and b"text/html" in value.lower():
            return True
    return False


class BrowserRoute(APIRoute):
    """A route that matches only requests accepting HTML: browsers get the page, API clients fall through.

    ``GET /`` of the API answers a small JSON service description; a browser's navigation request
    (``Accept: text/html,...``) gets the dashboard's home page instead.
    """

    def matches(self, scope: Scope) -> tuple[Match, Scope]:
        match, child = super().matches(scope)
        if match is not Match.NONE and not _accepts_html(scope):
            return Match.NONE, {}
        return match, child


def mount_dashboard(app: FastAPI) -> None:
    """Add the dashboard's pages, its JSON helpers and its static files to ``app`` (once)."""
    if getattr(app.state, _MOUNTED_FLAG, False):
        return
    setattr(app.state, _MOUNTED_FLAG, True)
    app.include_router(api.router)
    app.include_router(pages.router)
    # Before any other GET /, so that browsers get the home page; it never matches API clients.
    app.router.add_api_route(
        "/",
        pages.home_page,
        methods=["GET"],
        include_in_schema=False,
        name="dashboard-home",
        route_class_override=BrowserRoute,
    )
    home = app.router.routes.pop()
    app.router.routes.insert(0, home)
    for path in (DASHBOARD_URL, DASHBOARD_URL.rstrip("/")):
        app.router.add_api_route(path, pages.home_page, methods=["GET"], include_in_schema=False,
                                 name=f"dashboard-home-{len(path)}")  # fmt: skip
    app.mount(STATIC_PATH, StaticFiles(directory=STATIC_DIR), name="dashboard-static")
