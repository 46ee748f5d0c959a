"""/v1/runs: create, list, read, cancel, delete, and the results of a run."""

from __future__ import annotations

import json
from typing import Annotated, Any

from fastapi import APIRouter, Depends, Query, Request
from fastapi.responses import Response

from schemas.api import (
    EVENTS_PAGE_SIZE_DEFAULT,
    EVENTS_PAGE_SIZE_MAX,
    RUN_STATES,
    Run,
    RunCreate,
    RunEvents,
    RunList,
    RunMetrics,
    TelemetryFormat,
    TelemetrySeries,
)
from service.kit import pagination
from service.kit.auth import PrincipalDep
from service.kit.bodies import read_json, validate_body
from service.kit.deps import AppState, IdempotencyKeyHeader, StateDep, get_state
from service.kit.ids import is_run_id
from service.kit.problems import ProblemError, problem_openapi, validation_problem
from service.runs import service
from service.runs.telemetry import TelemetryQuery, parse_channels, telemetry_response
from service.storage.results import read_events, read_metrics
from service.sweeps.service import sweep_row

router = APIRouter(prefix="/v1/runs", tags=["runs"])


def _json(doc: Any, status_code: int = 200, headers: dict[str, str] | None = None) -> Response:
    return Response(json.dumps(doc, allow_nan=False), status_code=status_code, media_type="application/json",
                    headers=headers)  # fmt: skip


class RunCreateBody:
    """The parsed JSON body (for the idempotency digest) and its validated model."""

    def __init__(self, data: Any, model: RunCreate) -> None:
        self.data = data
        self.model = model


async def run_create_body(request: Request, state: Annotated[AppState, Depends(get_state)]) -> RunCreateBody:
    data = await read_json(request, state.settings.max_request_bytes)
    return RunCreateBody(data, validate_body(RunCreate, data))


_RUN_CREATE_OPENAPI: dict[str, Any] = {
    "requestBody": {
        "required": True,
        "content": {
            "application/json": {
                "schema": {"$ref": "#/components/schemas/RunCreate"},
                "examples": {
                    "preset": {"summary": "a preset as it is", "value": {"preset": "celestial-scan"}},
                    "overrides": {
                        "summary": "a preset with overrides",
                        "value": {"preset": "gg-free-spin", "overrides": {"duration_s": 600, "orbit.altitude_m": 4e5}},
                    },
                },
            }
        },
    }
}


@router.post(
    "",
    status_code=202,
    response_model=Run,
    summary="Submit a run",
    openapi_extra=_RUN_CREATE_OPENAPI,
    responses={
        202: {"description": "queued; poll the Location", "headers": {"Location": {"schema": {"type": "string"}}}},
        **problem_openapi(400, 409, 413, 415, 422, 429),
    },
)
def create_run(
    state: StateDep,
    principal: PrincipalDep,
    body: Annotated[RunCreateBody, Depends(run_create_body)],
    idempotency_key: IdempotencyKeyHeader = None,
) -> Response:
    """Queue a run of a preset (with overrides) or of a full scenario; 202 with ``Location``.

    With ``Idempotency-Key`` a retry returns the first response (``Idempotent-Replayed: true``).
    429 ``too-many-queued-runs`` (with ``Retry-After``) when the caller already has
    SPINAXIS_MAX_QUEUED_RUNS_PER_OWNER runs queued.
    """
    created = service.create_run(state, principal, body.data, body.model, idempotency_key)
    headers = dict(created.headers)
    if created.replayed:
        headers["Idempotent-Replayed"] = "true"
    return Response(created.body, status_code=created.status_code, media_type="application/json", headers=headers)


def _states(raw: list[str] | None) -> list[str]:
    names = [s.strip() for item in raw or [] for s in item.split(",") if s.strip()]
    bad = [s for s in names if s not in RUN_STATES]
    if bad:
        raise validation_problem(
            [
                {
                    "loc": ["query", "state"],
                    "msg": f"unknown state(s) {', '.join(bad)}; one of {', '.join(RUN_STATES)}",
                    "type": "enum",
                }
            ]  # fmt: skip
        )
    return sorted(set(names))


@router.get("", response_model=RunList, summary="List runs", responses=problem_openapi(400, 404, 422))
def list_runs(
    state: StateDep,
    principal: PrincipalDep,
    state_filter: Annotated[
        list[str] | None,
        Query(alias="state", description="only runs in these states (repeat or comma-separate)"),
    ] = None,
    page_size: Annotated[int, Query(ge=0, description="default 50, at most 500 (larger is coerced)")] = 0,
    page_token: Annotated[str | None, Query(max_length=2000, description="next_page_token of the last page")] = None,
    sweep_id: Annotated[str | None, Query(max_length=100, description="only the members of this sweep")] = None,
) -> Response:
    """The caller's runs, newest first, with cursor pagination (``next_page_token`` is empty on the last page).

    With ``sweep_id``, the members of that sweep only (404 unless the caller may see the sweep).
    """
    if sweep_id is not None:
        sweep_row(state, principal, sweep_id)
    names = _states(state_filter)
    return _json(service.list_runs(state, principal, names, page_size, page_token or None, sweep_id))


@router.get("/{run_id}", response_model=Run, summary="Get a run", responses=problem_openapi(404))
async def get_run(state: StateDep, principal: PrincipalDep, run_id: str) -> Response:
    """State, progress (simulated-time fraction), timestamps, error, and the resolved scenario."""
    # On the event loop on purpose: one primary-key SELECT (WAL readers never wait for writers)
    # costs less than the hop to the threadpool.
    doc = state.run_reader.document(run_id, principal) if is_run_id(run_id) else None
    if doc is None:
        raise service.not_found(run_id)
    return Response(doc, media_type="application/json")


@router.post(
    "/{run_id}/cancel",
    response_model=Run,
    summary="Cancel a run",
    responses={
        202: {"description": "cancellation requested; the worker stops within a second", "model": Run},
        **problem_openapi(404, 409),
    },  # fmt: skip
)
def cancel_run(state: StateDep, principal: PrincipalDep, run_id: str) -> Response:
    """A queued run is cancelled at once (200); a running one stops within a second (202)."""
    status, doc = service.cancel_run(state, principal, run_id)
    return _json(doc, status_code=status)


@router.delete("/{run_id}", status_code=204, summary="Delete a run and its data", responses=problem_openapi(404, 409))
def delete_run(state: StateDep, principal: PrincipalDep, run_id: str) -> Response:
    """Remove a run that is not running, with its telemetry, metrics and events."""
    service.delete_run(state, principal, run_id)
    return Response(status_code=204)


@router.get("/{run_id}/metrics", response_model=RunMetrics, summary="Summary metrics",
            responses=problem_openapi(404, 409))  # fmt: skip
def get_metrics(state: StateDep, principal: PrincipalDep, run_id: str) -> Response:
    service.results_row(state, principal, run_id)
    with state.db.read() as conn:
        metrics = read_metrics(conn, run_id)
    if metrics is None:
        raise ProblemError("results-unavailable", f"run {run_id} has no metrics")
    return _json({"run_id": run_id, "metrics": metrics})


@router.get("/{run_id}/events", response_model=RunEvents, summary="Events of a run",
            responses=problem_openapi(400, 404, 409, 422))  # fmt: skip
def get_events(
    state: StateDep,
    principal: PrincipalDep,
    run_id: str,
    type_filter: Annotated[list[str] | None, Query(alias="type", description="only these event types")] = None,
    start_s: Annotated[float | None, Query(ge=0, allow_inf_nan=False)] = None,
    end_s: Annotated[float | None, Query(ge=0, allow_inf_nan=False)] = None,
    page_size: Annotated[int, Query(ge=0, description="default 1000, at most 10000")] = 0,
    page_token: Annotated[str | None, Query(max_length=2000)] = None,
) -> Response:
    """Events in time order, paginated like GET /v1/runs."""
    service.results_row(state, principal, run_id)
    types = sorted({t.strip() for item in type_filter or [] for t in item.split(",") if t.strip()})
    query = {"run": run_id, "type": types, "start_s": start_s, "end_s": end_s}
    after = -1
    if page_token:
        after = state.tokens.decode(page_token, "events", query).get("seq", -1)
        if not isinstance(after, int):
            raise ProblemError("invalid-page-token", "the page_token is not one this service issued")
    limit = pagination.page_size(page_size, EVENTS_PAGE_SIZE_DEFAULT, EVENTS_PAGE_SIZE_MAX)
    with state.db.read() as conn:
        rows = read_events(conn, run_id, after_seq=after, limit=limit + 1, types=types, start_s=start_s, end_s=end_s)
    more = len(rows) > limit
    rows = rows[:limit]
    token = state.tokens.encode("events", query, {"seq": rows[-1][0]}) if more and rows else ""
    return _json({"run_id": run_id, "events": [e for _, e in rows], "next_page_token": token})


@router.get(
    "/{run_id}/telemetry",
    response_model=TelemetrySeries,
    summary="Telemetry as CSV or columnar JSON",
    responses={
        200: {"content": {"text/csv": {"schema": {"type": "string"}, "example": "t_s,delta_x_deg\n0.0,0.0\n"}}},
        **problem_openapi(404, 409, 422),
    },
)
def get_telemetry(
    state: StateDep,
    principal: PrincipalDep,
    run_id: str,
    format: Annotated[
        TelemetryFormat, Query(description="csv (streamed, header row of name_unit columns) or json")
    ] = "json",
    channels: Annotated[
        list[str] | None, Query(description="channel names (comma-separated or repeated); default all")
    ] = None,
    start_s: Annotated[float | None, Query(ge=0, allow_inf_nan=False, description="window start [s]")] = None,
    end_s: Annotated[float | None, Query(ge=0, allow_inf_nan=False, description="window end [s], inclusive")] = None,
    max_points: Annotated[
        int | None,
        Query(ge=2, le=10_000_000, description="decimate to at most this many points, keeping each bucket's extremes"),
    ] = None,
) -> Response:
    """A time window of some channels; ``t`` [s] always comes first."""
    query = TelemetryQuery(format, parse_channels(channels), start_s, end_s, max_points)
    return telemetry_response(state, principal, run_id, query)
