"""/v1/sweeps: submit, list, read (with aggregates), the members as CSV, cancel."""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Query, Request
from fastapi.responses import Response, StreamingResponse

from schemas.sweeps import MEMBER_CSV_DESCRIPTION, Sweep, SweepCreate, SweepList
from service.kit.auth import PrincipalDep
from service.kit.bodies import read_json, validate_body
from service.kit.deps import IdempotencyKeyHeader, StateDep
from service.kit.problems import problem_openapi
from service.kit.responses import CSVResponse, model_response
from service.sweeps import service
from service.sweeps.create import create_sweep as store_sweep

router = APIRouter(prefix="/v1/sweeps", tags=["sweeps"])

_CREATE_EXAMPLES: dict[str, Any] = {
    "grid": {
        "summary": "a grid over one field of a preset",
        "value": {"name": "deadzone", "preset": "gg-free-spin", "overrides": {"duration_s": 600},
                  "grid": [{"path": "orbit.altitude_m", "values": [350000, 400000, 450000]}]},
    },
    "monte_carlo": {
        "summary": "inertia dispersed 1 % per axis; invalid draws drawn again",
        "value": {"name": "inertia-1pct", "preset": "gg-free-spin", "overrides": {"duration_s": 600},
                  "monte_carlo": {"count": 10, "seed": 2026, "dispersions": [
                      {"path": "spacecraft.inertia_kg_m2", "kind": "normal", "sigma": 0.01, "relative": True,
                       "per_axis": True}]},
                  "invalid_members": "redraw"},
    },
}  # fmt: skip


@router.post(
    "",
    status_code=202,
    response_model=Sweep,
    summary="Submit a sweep",
    openapi_extra={
        "requestBody": {
            "required": True,
            "content": {
                "application/json": {
                    "schema": {"$ref": "#/components/schemas/SweepCreate"},
                    "examples": _CREATE_EXAMPLES,
                }
            },
        }
    },
    responses={
        202: {
            "description": "members queued; poll the Location",
            "headers": {"Location": {"schema": {"type": "string"}}},
        },  # fmt: skip
        **problem_openapi(400, 409, 413, 415, 422, 429),
    },
)
async def create_sweep(
    request: Request,
    state: StateDep,
    principal: PrincipalDep,
    idempotency_key: IdempotencyKeyHeader = None,
) -> Response:
    """Validate and queue every member of a grid or Monte Carlo sweep (each a run with its own resolved scenario).

    Members that make no valid scenario are refused (422 naming them), skipped or redrawn, as the
    request's ``invalid_members`` says. With ``Idempotency-Key`` a retry returns the first response
    (``Idempotent-Replayed: true``) and creates nothing. 422 ``limit-exceeded`` for more members than
    SPINAXIS_MAX_SWEEP_MEMBERS; 429 ``too-many-queued-runs`` (with ``Retry-After``) when the members
    would take the caller over SPINAXIS_MAX_QUEUED_RUNS_PER_OWNER queued runs.
    """
    from starlette.concurrency import run_in_threadpool

    data = await read_json(request, state.settings.max_request_bytes)
    body = validate_body(SweepCreate, data)
    created = await run_in_threadpool(store_sweep, state, principal, data, body, idempotency_key)
    headers = dict(created.headers)
    if created.replayed:
        headers["Idempotent-Replayed"] = "true"
    return Response(created.body, status_code=created.status_code, media_type="application/json", headers=headers)


@router.get("", response_model=SweepList, summary="List sweeps", responses=problem_openapi(400, 422))
def list_sweeps(
    state: StateDep,
    principal: PrincipalDep,
    page_size: Annotated[int, Query(ge=0, description="0: the default, 50; at most 500 (larger is coerced)")] = 0,
    page_token: Annotated[
        str | None, Query(max_length=2000, description="next_page_token of the previous page (400 if not ours)")
    ] = None,
) -> Response:
    """The caller's sweeps, newest first, without aggregates; ``next_page_token`` is empty on the last page."""
    page = service.list_sweeps(state, principal, page_size, page_token or None)
    return model_response(page, exclude={"sweeps": {"__all__": {"aggregates"}}})


@router.get("/{sweep_id}", response_model=Sweep, summary="Get a sweep", responses=problem_openapi(404))
def get_sweep(state: StateDep, principal: PrincipalDep, sweep_id: str) -> Response:
    """State, member counts, why members failed, progress, and count/min/p5/p50/p90/p95/max/mean of every metric."""
    return model_response(service.sweep_document(state, principal, sweep_id))


@router.get(
    "/{sweep_id}/runs.csv",
    response_class=CSVResponse,
    summary="Members as CSV",
    responses={
        200: {
            "description": MEMBER_CSV_DESCRIPTION,
            "content": {
                "text/csv": {
                    "schema": {"type": "string"},
                    "example": "index,run_id,state,orbit.altitude_m,pulses.x\n"
                    "0,run_01jf3v5k9q2w8x7y6z5a4b3c2d,succeeded,350000.0,12.0\n",
                }
            },
        },
        **problem_openapi(404),
    },
)
def get_sweep_runs_csv(state: StateDep, principal: PrincipalDep, sweep_id: str) -> Response:
    """One row per member: index, run_id, state, its parameters, its scalar metrics."""
    chunks = list(service.runs_csv(state, principal, sweep_id))
    return StreamingResponse(iter(chunks), media_type="text/csv")


@router.post("/{sweep_id}/cancel", response_model=Sweep, summary="Cancel a sweep", responses=problem_openapi(404))
def cancel_sweep(state: StateDep, principal: PrincipalDep, sweep_id: str) -> Response:
    """Cancel the queued members at once (running members finish); the sweep's document after it."""
    return model_response(service.cancel_sweep(state, principal, sweep_id))
