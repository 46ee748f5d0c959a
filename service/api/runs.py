"""/v1/runs: create, list, read, cancel, delete, and the results of a run."""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Depends, Query, Request
from fastapi.responses import Response

from schemas.api import (
    EVENT_TYPES,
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
from schemas.telemetry import CHANNEL_NAMES
from service.kit import pagination
from service.kit.auth import PrincipalDep
from service.kit.bodies import read_json, validate_body
from service.kit.deps import AppState, IdempotencyKeyHeader, StateDep, get_state
from service.kit.ids import is_run_id
from service.kit.problems import ProblemError, problem_openapi
from service.kit.query import names_item, split_names
from service.kit.responses import model_response
from service.runs import service
from service.runs.telemetry import TelemetryQuery, telemetry_response
from service.storage.results import read_events, read_metrics
from service.sweeps.service import sweep_row

router = APIRouter(prefix="/v1/runs", tags=["runs"])

RunStateItem = names_item(RUN_STATES, "state")
EventTypeItem = names_item(EVENT_TYPES, "event type")
ChannelItem = names_item(CHANNEL_NAMES, "channel")
_PAGE_TOKEN = "next_page_token of the previous page, with the same other parameters (400 invalid-page-token else)"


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
                    "scenario": {
                        "summary": "a complete scenario (required: duration_s and spacecraft)",
                        "value": {
                            "scenario": {
                                "name": "short-scan",
                                "duration_s": 600,
                                "spacecraft": {"inertia_kg_m2": [6209.6, 72807.4, 75519.1]},
                                "initial": {"spin_rate_rpm": 0.1087},
                                "schedule": {"initial_mode": "celestial_scan"},
                            }
                        },
                    },  # fmt: skip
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


@router.get("", response_model=RunList, summary="List runs", responses=problem_openapi(400, 404, 422))
def list_runs(
    state: StateDep,
    principal: PrincipalDep,
    state_filter: Annotated[
        list[RunStateItem] | None,  # type: ignore[valid-type]
        Query(alias="state", description="only runs in these states (repeat, or comma-separate: queued,running)"),
    ] = None,
    page_size: Annotated[int, Query(ge=0, description="0: the default, 50; at most 500 (larger is coerced)")] = 0,
    page_token: Annotated[str | None, Query(max_length=2000, description=_PAGE_TOKEN)] = None,
    sweep_id: Annotated[str | None, Query(max_length=100, description="only the members of this sweep")] = None,
) -> Response:
    """The caller's runs, newest first, with cursor pagination (``next_page_token`` is empty on the last page).

    With ``sweep_id``, the members of that sweep only (404 unless the caller may see the sweep).
    """
    if sweep_id is not None:
        sweep_row(state, principal, sweep_id)
    names = sorted(split_names(state_filter) or [])
    return model_response(service.list_runs(state, principal, names, page_size, page_token or None, sweep_id))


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
    return model_response(doc, status_code=status)


@router.get("/{run_id}", response_model=Run, summary="Get a run", responses=problem_openapi(404))
async def get_run(state: StateDep, principal: PrincipalDep, run_id: str) -> Response:
    """State, progress (simulated-time fraction), timestamps, error, and the resolved scenario."""
    # On the event loop on purpose: one primary-key SELECT (WAL readers never wait for writers)
    # costs less than the hop to the threadpool.
    doc = state.run_reader.document(run_id, principal) if is_run_id(run_id) else None
    if doc is None:
        raise service.not_found(run_id)
    return Response(doc, media_type="application/json")


@router.delete("/{run_id}", status_code=204, summary="Delete a run and its data", responses=problem_openapi(404, 409))
def delete_run(state: StateDep, principal: PrincipalDep, run_id: str) -> Response:
    """Remove a run that is not running, with its telemetry, metrics and events."""
    service.delete_run(state, principal, run_id)
    return Response(status_code=204)


@router.get("/{run_id}/metrics", response_model=RunMetrics, summary="Summary metrics",
            responses=problem_openapi(404, 409))  # fmt: skip
def get_run_metrics(state: StateDep, principal: PrincipalDep, run_id: str) -> Response:
    """The run's summary metrics, each named with its unit, and one record per control interval."""
    service.results_row(state, principal, run_id)
    with state.db.read() as conn:
        metrics = read_metrics(conn, run_id)
    if metrics is None:
        raise ProblemError("results-unavailable", f"run {run_id} has no metrics")
    return model_response(RunMetrics.model_construct(run_id=run_id, metrics=metrics))


@router.get("/{run_id}/events", response_model=RunEvents, summary="Events of a run",
            responses=problem_openapi(400, 404, 409, 422))  # fmt: skip
def list_run_events(
    state: StateDep,
    principal: PrincipalDep,
    run_id: str,
    type_filter: Annotated[
        list[EventTypeItem] | None,  # type: ignore[valid-type]
        Query(alias="type", description="only these event types (repeat, or comma-separate)"),
    ] = None,
    start_s: Annotated[float | None, Query(ge=0, allow_inf_nan=False, description="from this time [s]")] = None,
    end_s: Annotated[float | None, Query(ge=0, allow_inf_nan=False, description="up to this time [s]")] = None,
    page_size: Annotated[int, Query(ge=0, description="0: the default, 1000; at most 10000 (larger is coerced)")] = 0,
    page_token: Annotated[str | None, Query(max_length=2000, description=_PAGE_TOKEN)] = None,
) -> Response:
    """Events in time order, paginated like GET /v1/runs."""
    service.results_row(state, principal, run_id)
    types = sorted(split_names(type_filter) or [])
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
    return model_response(RunEvents.model_construct(run_id=run_id, events=[e for _, e in rows], next_page_token=token))


@router.get(
    "/{run_id}/telemetry",
    response_model=TelemetrySeries,
    summary="Telemetry as CSV or columnar JSON",
    responses={
        200: {
            "description": "format=json: TelemetrySeries; format=csv: a header of CSV columns (name_suffix), then "
            "one row per sample, floats in their shortest round-trip text",
            "content": {
                "text/csv": {
                    "schema": {"type": "string"},
                    "example": "t_s,delta_x_deg,omega_z_deg_s\n0.0,0.0,0.6522\n1.0,0.00012,0.6522\n",
                }
            },
        },
        **problem_openapi(404, 409, 422),
    },
)
def get_run_telemetry(
    state: StateDep,
    principal: PrincipalDep,
    run_id: str,
    format: Annotated[
        TelemetryFormat, Query(description="csv (streamed, header row of name_suffix columns) or json")
    ] = "json",
    channels: Annotated[
        list[ChannelItem] | None,  # type: ignore[valid-type]
        Query(
            description="channel names of GET /v1/telemetry/channels (repeat, or comma-separate); default all "
            "the run recorded (422 channel-not-recorded for another)"
        ),
    ] = None,
    start_s: Annotated[float | None, Query(ge=0, allow_inf_nan=False, description="window start [s]")] = None,
    end_s: Annotated[float | None, Query(ge=0, allow_inf_nan=False, description="window end [s], inclusive")] = None,
    max_points: Annotated[
        int | None,
        Query(
            ge=2,
            le=10_000_000,
            description="decimate to at most this many points, keeping each bucket's extremes "
            "of every channel: at least 2 x channels + 2 (422 else)",
        ),
    ] = None,
) -> Response:
    """A time window of some channels; ``t`` [s] always comes first."""
    query = TelemetryQuery(format, split_names(channels), start_s, end_s, max_points)
    return telemetry_response(state, principal, run_id, query)
