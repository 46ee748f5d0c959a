"""JSON the dashboard needs beyond /v1: the Fig. 9 curves (engine.analysis.secular) and the server's capabilities.

Bad query values are refused by FastAPI's own validation (typed, bounded ``Query`` parameters), which
the app's problem handlers turn into 422 ``application/problem+json`` documents.
"""

from __future__ import annotations

import json
import math
from typing import Annotated, Any

import numpy as np
from fastapi import APIRouter, Query, Request
from fastapi.responses import Response
from starlette.routing import Match

from engine.analysis.secular import (
    MAX_CONDITION_SINE,
    PEAK_NORMALIZED_TORQUE,
    computer_search,
    fig9_table,
    zero_condition_theta_s,
)
from engine.constants import OBLIQUITY_PAPER_RAD
from engine.reports.claims import MAXIMA_COUNT as PAPER_MAXIMA_COUNT

router = APIRouter(prefix="/dashboard/api", include_in_schema=False)

PAPER_INCLINATION_DEG = 28.5  # [deg] the paper's orbit (Fig. 9, the 160 maxima)
SWEEPS_PATH = "/v1/sweeps"  # the sweeps API (GET /v1/sweeps, GET /v1/sweeps/{id}), where the server has it


def _json(doc: Any) -> Response:
    return Response(json.dumps(doc, allow_nan=False), media_type="application/json")


@router.get("/secular", name="dashboard-secular-data")
def secular_curves(
    inclination_deg: Annotated[
        float, Query(ge=0.0, le=180.0, allow_inf_nan=False, description="orbit inclination xi [deg]")
    ] = PAPER_INCLINATION_DEG,
    theta_step_deg: Annotated[
        float, Query(ge=0.1, le=45.0, allow_inf_nan=False, description="theta_s step of the curves [deg]")
    ] = 1.0,
    beta_step_deg: Annotated[
        float, Query(ge=5.0, le=360.0, allow_inf_nan=False, description="step of the node angles beta [deg]")
    ] = 45.0,
) -> Response:
    """Fig. 9: ``Ts/(K I)`` against theta_s in [0, 180] deg, one curve per node angle beta in [0, 360] deg.

    Also the zero of each curve (Eq. A20, corrected) and the count of the Appendix's "computer search"
    for maxima (Eq. A19; the paper found 160 for xi = 28.5 deg).
    """
    xi = math.radians(inclination_deg)
    thetas = np.arange(0.0, 180.0 + 1e-9, theta_step_deg)
    if thetas[-1] < 180.0:
        thetas = np.append(thetas, 180.0)
    betas = [float(b) for b in np.arange(0.0, 360.0 + 1e-9, beta_step_deg)]
    rows = fig9_table(xi, betas, thetas)
    curves: dict[float, list[float]] = {b: [] for b in betas}
    for row in rows:
        curves[row["beta_deg"]].append(row["ts_over_ki"])
    zeros = zero_condition_theta_s(np.radians(betas), xi)
    search = computer_search(xi)
    return _json(
        {
            "inclination_deg": inclination_deg,
            "obliquity_deg": math.degrees(OBLIQUITY_PAPER_RAD),
            "theta_s_deg": [float(t) for t in thetas],
            "curves": [{"beta_deg": b, "ts_over_ki": values} for b, values in curves.items()],
            "peak_ts_over_ki": PEAK_NORMALIZED_TORQUE,
            "peak_condition_sine": MAX_CONDITION_SINE,
            "zeros": [
                {"beta_deg": b, "theta_s_deg": float(math.degrees(z))} for b, z in zip(betas, zeros, strict=True)
            ],
            "maxima_count": search.count,
            "maxima_count_paper": PAPER_MAXIMA_COUNT if inclination_deg == PAPER_INCLINATION_DEG else None,
            "maxima_rule": search.interpretation,
        }
    )


def serves(app: Any, path: str, method: str = "GET") -> bool:
    """Whether a route of ``app`` answers ``method path`` (asked of the routes, so nested routers count)."""
    scope = {"type": "http", "path": path, "root_path": "", "method": method, "headers": [], "query_string": b""}
    return any(route.matches(scope)[0] is not Match.NONE for route in app.router.routes)


@router.get("/capabilities", name="dashboard-capabilities")
def capabilities(request: Request) -> Response:
    """Which optional parts of the API this server has, so pages never probe an endpoint that is absent."""
    sweeps = serves(request.app, SWEEPS_PATH) or serves(request.app, f"{SWEEPS_PATH}/sweep")
    return _json({"sweeps": sweeps})
