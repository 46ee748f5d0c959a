"""Run operations behind the endpoints: create (idempotent), read, list, cancel, delete."""

from __future__ import annotations

import json
from typing import Any

from sqlalchemy.engine import RowMapping

from schemas.api import Run, RunCreate, RunList
from service.jobs.admission import check_queue_room
from service.jobs.queue import Job
from service.kit.auth import Principal
from service.kit.deps import AppState
from service.kit.idempotency import Created, StoredResponse
from service.kit.ids import is_run_id, new_run_id
from service.kit.pagination import page_size
from service.kit.problems import ProblemError
from service.kit.version import service_version
from service.runs import repository
from service.runs.document import run_document, run_json
from service.scenarios.resolve import check_limits, resolve_run
from service.storage.db import utcnow
from service.storage.models import runs


def not_found(run_id: str) -> ProblemError:
    return ProblemError("not-found", f"no run with id {run_id!r}")


def load_run(state: AppState, run_id: str, principal: Principal, *, with_scenario: bool = True) -> RowMapping:
    """The run row, or 404 (also for strings that cannot be run ids, and for another owner's run)."""
    if not is_run_id(run_id):
        raise not_found(run_id)
    with state.db.read() as conn:
        row = repository.get_run(conn, run_id, with_scenario=with_scenario)
    if row is None or not principal.sees(row["owner"]):
        raise not_found(run_id)
    return row


def create_run(
    state: AppState, principal: Principal, body: Any, request: RunCreate, idempotency_key: str | None
) -> Created:
    """Validate, store the run (and the idempotent response) in one transaction, then enqueue it."""
    resolved = resolve_run(request)
    check_limits(resolved, state.settings)
    scope, stored = state.idempotency.begin_request(
        idempotency_key, "POST", "/v1/runs", principal.idempotency_owner, body
    )
    if stored is not None and scope is not None and _replays_a_deleted_run(state, stored):
        # The run this key made was deleted since: a replay would point at nothing; the key is free.
        state.idempotency.forget(scope)
        scope, stored = state.idempotency.begin_request(
            idempotency_key, "POST", "/v1/runs", principal.idempotency_owner, body
        )
    if stored is not None:
        return Created(stored.status_code, stored.body, stored.headers, replayed=True)
    run_id = new_run_id()
    try:
        with state.db.write() as conn:
            check_queue_room(state, conn, principal, 1)
            repository.insert_run(
                conn,
                run_id=run_id,
                owner=principal.owner,
                scenario=resolved.scenario_json,
                preset=resolved.preset,
                overrides=resolved.overrides,
                version=service_version(),
                now=utcnow(),
            )
            row = repository.get_run(conn, run_id, with_scenario=False)
            assert row is not None
            doc = run_json(row, with_scenario=False)
            headers = {"Location": f"/v1/runs/{run_id}"}
            if scope is not None:
                state.idempotency.complete(conn, scope, StoredResponse(202, doc, headers))
    except BaseException:
        if scope is not None:
            state.idempotency.abandon(scope)
        raise
    state.queue.enqueue(Job(run_id, 1))
    return Created(202, doc, headers, replayed=False)


def _replays_a_deleted_run(state: AppState, stored: StoredResponse) -> bool:
    try:
        run_id = json.loads(stored.body).get("id") if stored.status_code == 202 else None
    except (ValueError, AttributeError):
        return False
    if not isinstance(run_id, str):
        return False
    with state.db.read() as conn:
        return repository.get_run(conn, run_id, with_scenario=False) is None


def list_runs(
    state: AppState, principal: Principal, states: list[str], size: int, token: str | None, sweep_id: str | None = None
) -> RunList:
    """A page of the runs ``principal`` may see, newest first; ``sweep_id``: only that sweep's members."""
    query: dict[str, Any] = {"state": sorted(states)}
    if sweep_id is not None:
        query["sweep_id"] = sweep_id
    if not principal.sees_all:
        query["owner"] = principal.owner  # a token of one owner is no good to another
    before = None
    if token:
        position = state.tokens.decode(token, "runs", query)
        before = position.get("seq")
        if not isinstance(before, int):
            raise ProblemError("invalid-page-token", "the page_token is not one this service issued")
    limit = page_size(size)
    with state.db.read() as conn:
        rows = repository.list_runs(
            conn,
            states=states or None,
            before_seq=before,
            limit=limit + 1,
            where=principal.only_own(runs.c.owner),
            sweep_id=sweep_id,
        )
    more = len(rows) > limit
    rows = rows[:limit]
    next_token = state.tokens.encode("runs", query, {"seq": int(rows[-1]["seq"])}) if more and rows else ""
    return RunList.model_construct(
        runs=[run_document(r, with_scenario=False) for r in rows], next_page_token=next_token
    )


def cancel_run(state: AppState, principal: Principal, run_id: str) -> tuple[int, Run]:
    """200 with the cancelled run, 202 while a running run is being cancelled."""
    load_run(state, run_id, principal, with_scenario=False)  # 404 unless it is the caller's (owners never change)
    with state.db.write() as conn:
        outcome = repository.request_cancel(conn, run_id, utcnow())
        row = repository.get_run(conn, run_id, with_scenario=False)
    if outcome is None or row is None:
        raise not_found(run_id)
    if outcome in ("succeeded", "failed"):
        raise ProblemError("run-finished", f"run {run_id} already {outcome}", state=outcome)
    status = 202 if outcome == "running" else 200
    return status, run_document(row, with_scenario=False)


def delete_run(state: AppState, principal: Principal, run_id: str) -> None:
    load_run(state, run_id, principal, with_scenario=False)
    with state.db.write() as conn:
        outcome = repository.delete_run(conn, run_id)
    if outcome is None:
        raise not_found(run_id)
    if outcome == "running":
        raise ProblemError("run-active", f"run {run_id} is running; cancel it, then delete it")


def results_row(state: AppState, principal: Principal, run_id: str) -> RowMapping:
    """A run of ``principal`` that has stored results, or the 404/409 problem explaining why not."""
    row = load_run(state, run_id, principal, with_scenario=False)
    if row["state"] in ("queued", "running"):
        raise ProblemError(
            "run-not-finished",
            f"run {run_id} is {row['state']} ({float(row['progress']):.0%}); results exist once it finishes",
            state=row["state"],
            headers={"Retry-After": "1"},
        )
    if not row["results_stored"]:
        raise ProblemError("results-unavailable", f"run {run_id} {row['state']} without results", state=row["state"])
    return row
