"""The dashboard's HTML pages: static files; their scripts read ids from the URL path and fetch the API."""

from __future__ import annotations

from functools import cache
from pathlib import Path

from fastapi import APIRouter
from fastapi.responses import Response

PAGES_DIR = Path(__file__).parent / "pages"

# Everything a page needs comes from this service: scripts, styles and data alike. uPlot sizes its
# elements through the CSSOM (element.style), which style-src does not restrict.
CONTENT_SECURITY_POLICY = (
    "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data:; connect-src 'self'; "
    "object-src 'none'; base-uri 'none'; form-action 'self'; frame-ancestors 'none'"
)

router = APIRouter(include_in_schema=False)


@cache
def _read(name: str) -> bytes:
    return (PAGES_DIR / name).read_bytes()


def page(name: str) -> Response:
    """The page ``pages/{name}`` with the dashboard's security headers."""
    return Response(
        _read(name),
        media_type="text/html; charset=utf-8",
        headers={
            "Content-Security-Policy": CONTENT_SECURITY_POLICY,
            "Cache-Control": "no-cache",
            "X-Content-Type-Options": "nosniff",
            "Referrer-Policy": "same-origin",
        },
    )


def home_page() -> Response:
    """Runs and sweeps, and the form that launches a preset (mounted by mount_dashboard at ``/``)."""
    return page("home.html")


@router.get("/runs/{run_id}", name="dashboard-run")
def run_page() -> Response:
    """One run: progress while it executes, then Figs. 4-8, the timeline, metrics and downloads."""
    return page("run.html")


@router.get("/sweeps/{sweep_id}", name="dashboard-sweep")
def sweep_page() -> Response:
    """One sweep: histograms and scatter plots of member metrics, and the failed members."""
    return page("sweep.html")


@router.get("/analysis/secular", name="dashboard-secular")
def secular_page() -> Response:
    """Fig. 9: normalised secular gravity-gradient torque against theta_s for the node angles beta."""
    return page("secular.html")
