"""/v1/sweeps: submit, list, read (with aggregates), the members as CSV, cancel."""

from __future__ import annotations

import json
from typing import Annotated, Any

from fastapi import APIRouter, Query, Request
from fastapi.responses import Response, StreamingResponse

from schemas.sweeps import SweepCreate
from service.kit.auth import PrincipalDep
from service.kit.bodies import read_json, validate_body
from service.kit.deps import IdempotencyKeyHeader, StateDep
from service.kit.problems import problem_openapi
from service.sweeps import service

router = APIRouter(prefix="/v1/sweeps", tags=["sweeps"])


def _json(doc: Any, status_code: int = 200, headers: dict[str, str] | None = None) -> Response:
    return Response(json.dumps(doc, allow_nan=False), status_code=status_code, media_type="application/json",
                    headers=headers)  # fmt: skip


@router.post(
    "",
    status_code=202,
    summary="Submit a sweep",
    openapi_extra={
        "requestBody": {
            "required": True,
            "content": {"application/json": {"schema": {"$ref": "#/components/schemas/SweepCreate"}}},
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
    """Queue every member of a grid or Monte Carlo sweep (each a run with its own resolved scenario).

    With ``Idempotency-Key`` a retry returns the first response (``Idempotent-Replayed: true``)
    and creates nothing. 429 ``too-many-queued-runs`` (with ``Retry-After``) when the members would
    take the caller over SPINAXIS_MAX_QUEUED_RUNS_PER_OWNER queued runs.
    """
    from starlette.concurrency import run_in_threadpool

    data = await read_json(request, state.settings.max_request_bytes)
    body = validate_body(SweepCreate, data)
    created = await run_in_threadpool(service.create_sweep, state, principal, data, body, idempotency_key)
    headers = dict(created.headers)
    if created.replayed:
        headers["Idempotent-Replayed"] = "true"
    return Response(created.body, status_code=created.status_code, media_type="application/json", headers=headers)


@router.get("", summary="List sweeps", responses=problem_openapi(400, 422))
def list_sweeps(
    state: StateDep,
    principal: PrincipalDep,
    page_size: Annotated[int, Query(ge=0, description="default 50, at most 500 (larger is coerced)")] = 0,
    page_token: Annotated[str | None, Query(max_length=2000, description="next_page_token of the last page")] = None,
) -> Response:
    """The caller's sweeps, newest first, without aggregates; ``next_page_token`` is empty on the last page."""
    return _json(service.list_sweeps(state, principal, page_size, page_token or None))


@router.get("/{sweep_id}", summary="Get a sweep", responses=problem_openapi(404))
def get_sweep(state: StateDep, principal: PrincipalDep, sweep_id: str) -> Response:
    """State, member counts, progress, and count/min/p5/p50/p90/p95/max/mean of every member metric."""
    return _json(service.sweep_document(state, principal, sweep_id))


@router.get(
    "/{sweep_id}/runs.csv",
    summary="Members as CSV",
    responses={200: {"content": {"text/csv": {"schema": {"type": "string"}}}}, **problem_openapi(404)},
)
def get_runs_csv(state: StateDep, principal: PrincipalDep, sweep_id: str) -> Response:
    """One row per member: index, run_id, state, its parameters, its scalar metrics."""
    chunks = list(service.runs_csv(state, principal, sweep_id))
    return StreamingResponse(iter(chunks), media_type="text/csv")


@router.post("/{sweep_id}/cancel", summary="Cancel a sweep", responses=problem_openapi(404))
def cancel_sweep(state: StateDep, principal: PrincipalDep, sweep_id: str) -> Response:
    """Cancel the queued members at once (running members finish)."""
    return _json(service.cancel_sweep(state, principal, sweep_id))
