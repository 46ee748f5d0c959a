"""Sweep operations: create (every member a queued run row, in one transaction, then enqueued), read, cancel.

Each member is a ``runs`` row with ``sweep_id``, ``member_index``, ``member_params`` and its own fully
resolved scenario (seed included), so it re-runs bit for bit on its own. Aggregates (count, min, max,
mean, p5, p50, p90, p95: engine.sweeps.aggregate) are computed from the stored metrics of the
members that succeeded, kept between requests by service/sweeps/metrics_cache.py.
"""

from __future__ import annotations

import copy
import csv
import io
import json
from array import array
from collections.abc import Iterator
from typing import Any

import sqlalchemy as sa
from pydantic import ValidationError
from sqlalchemy.engine import RowMapping

from engine.sweeps import aggregate_members, base_scenario, check_paths, expand, member_count
from schemas.overrides import OverrideError
from schemas.scenario import Scenario
from schemas.sweeps import SweepCreate
from service.jobs.admission import check_queue_room
from service.jobs.batch import message_groups
from service.jobs.queue import Job, enqueue_groups
from service.kit.auth import Principal
from service.kit.deps import AppState
from service.kit.idempotency import Created, KeyScope, StoredResponse
from service.kit.ids import is_sweep_id, new_run_id, new_sweep_id
from service.kit.pagination import page_size
from service.kit.problems import ProblemError, run_error, validation_problem
from service.kit.timestamps import iso
from service.kit.validation import issues_from_pydantic
from service.kit.version import service_version
from service.scenarios.resolve import control_steps, preset_scenario, telemetry_samples
from service.storage.db import utcnow
from service.storage.models import runs, sweeps

_INSERT_BATCH = 500


def _swept_loc(request: SweepCreate, path: str) -> list[Any]:
    if request.grid is not None:
        i = next(k for k, a in enumerate(request.grid) if a.path == path)
        return ["body", "grid", i, "path"]
    assert request.monte_carlo is not None
    i = next(k for k, d in enumerate(request.monte_carlo.dispersions) if d.path == path)
    return ["body", "monte_carlo", "dispersions", i, "path"]


def resolve_base(request: SweepCreate) -> dict[str, Any]:
    """The complete base scenario, or a 422 naming the bad field (preset, scenario, override, path)."""
    if request.preset is not None:
        preset_scenario(request.preset)  # 422 at body.preset when unknown
    try:
        base = base_scenario(request)
    except OverrideError as exc:
        loc = ["body", "overrides", exc.path]
        raise validation_problem([{"loc": loc, "msg": str(exc), "type": "override"}]) from None
    except ValidationError as exc:
        source = ("body", "scenario") if request.scenario is not None else ("body", "overrides")
        raise validation_problem(issues_from_pydantic(exc, Scenario, prefix=source)) from None
    try:
        check_paths(request, base)
    except OverrideError as exc:
        raise validation_problem(
            [
                {
                    "loc": _swept_loc(request, exc.path),
                    "msg": f"{exc.path}: no such field in the scenario",
                    "type": "unknown_path",
                }
            ]  # fmt: skip
        ) from None
    return base


def _limits(state: AppState, request: SweepCreate) -> int:
    count = member_count(request)
    where = ["body", "monte_carlo", "count"] if request.monte_carlo is not None else ["body", "grid"]
    msg = None
    if count > state.settings.max_sweep_members:
        msg = f"the sweep has {count} members; this service allows at most {state.settings.max_sweep_members}"
    elif count > state.settings.max_queued_runs_per_owner:  # no wait would ever make room: not a 429
        msg = (
            f"the sweep has {count} members; one owner may have at most "
            f"{state.settings.max_queued_runs_per_owner} queued runs"
        )
    if msg is not None:
        raise ProblemError("limit-exceeded", msg, errors=[{"loc": where, "msg": msg, "type": "limit_exceeded"}])
    return count


def _member_limits(state: AppState, index: int, scenario: Scenario) -> None:
    settings = state.settings
    msg = None
    if scenario.duration_s > settings.max_duration_s:
        msg = f"member {index}: duration_s {scenario.duration_s:g} s exceeds the limit of {settings.max_duration_s:g} s"
    elif control_steps(scenario) > settings.max_steps:
        msg = f"member {index}: more than {settings.max_steps} control steps (duration_s / control.control_period_s)"
    elif telemetry_samples(scenario) > settings.max_telemetry_samples:
        msg = f"member {index}: more than {settings.max_telemetry_samples} telemetry samples"
    if msg is not None:
        raise ProblemError("limit-exceeded", msg, errors=[{"loc": ["body"], "msg": msg, "type": "limit_exceeded"}])


def create_sweep(
    state: AppState, principal: Principal, body: Any, request: SweepCreate, idempotency_key: str | None = None
) -> Created:
    """Store the sweep and all its members (one transaction), then enqueue the queued members.

    With ``idempotency_key`` the 202 response is stored in that transaction and replayed for a
    retry (service/kit/idempotency.py): a client that retries a timed-out POST never makes two sweeps.
    """
    base = resolve_base(request)
    count = _limits(state, request)
    scope, stored = state.idempotency.begin_request(
        idempotency_key, "POST", "/v1/sweeps", principal.idempotency_owner, body
    )
    if stored is not None:
        return Created(stored.status_code, stored.body, stored.headers, replayed=True)
    try:
        created, rows = _insert_sweep(state, principal, request, base, count, scope)
    except BaseException:
        if scope is not None:
            state.idempotency.abandon(scope)
        raise
    # After the commit (a job never names a row that is not there), in the groups a worker takes.
    queued = [(Job(row["id"], 1), row["scenario"]) for row in rows if row["state"] == "queued"]
    settings = state.settings
    groups = message_groups(queued, limit=settings.sweep_batch_members, budget_bytes=settings.sweep_batch_bytes)
    enqueue_groups(state.queue, groups)
    return created


def _insert_sweep(
    state: AppState, principal: Principal, request: SweepCreate, base: dict[str, Any], count: int,
    scope: KeyScope | None,
) -> tuple[Created, list[dict[str, Any]]]:  # fmt: skip
    """Expand the members and store the sweep with them (and the idempotent response) in one transaction."""
    now = utcnow()
    version = service_version()[:40]
    sweep_id = new_sweep_id()
    owner = principal.owner
    rows: list[dict[str, Any]] = []
    for member in expand(request, base):
        row: dict[str, Any] = {
            "id": new_run_id(), "created_at": now, "updated_at": now, "preset": request.preset,
            "overrides": None, "attempt": 0, "lost_attempts": 0, "progress": 0.0, "cancel_requested": False,
            "results_stored": False, "service_version": version, "sweep_id": sweep_id,
            "member_index": member.index, "member_params": json.loads(json.dumps(member.params)), "owner": owner,
        }  # fmt: skip
        if member.scenario is not None:
            _member_limits(state, member.index, member.scenario)
            scenario = member.scenario.model_dump(mode="json")
            row.update(state="queued", scenario=scenario, error=None, finished_at=None)
        else:  # a member whose values make no valid scenario: failed at once, never queued
            scenario = base
            error = run_error("scenario-invalid", member.error or "invalid member")
            row.update(state="failed", scenario=scenario, error=error, finished_at=now)
        row.update(scenario_name=str(scenario.get("name", "scenario"))[:200], duration_s=float(scenario["duration_s"]))
        rows.append(row)
    mc = request.monte_carlo
    with state.db.write() as conn:
        check_queue_room(state, conn, principal, sum(1 for r in rows if r["state"] == "queued"))
        conn.execute(
            sweeps.insert().values(
                id=sweep_id, name=request.name, created_at=now, updated_at=now,
                request=request.model_dump(mode="json"), base_scenario=base,
                kind="monte_carlo" if mc is not None else "grid", seed=mc.seed if mc is not None else None,
                count=count, cancel_requested=False, service_version=version, owner=owner,
            )
        )  # fmt: skip
        for start in range(0, len(rows), _INSERT_BATCH):
            conn.execute(runs.insert(), rows[start : start + _INSERT_BATCH])
        sweep = conn.execute(sa.select(sweeps).where(sweeps.c.id == sweep_id)).mappings().one()
        counts: dict[str, int] = {}
        for row in rows:
            counts[row["state"]] = counts.get(row["state"], 0) + 1
        doc = json.dumps(_document(sweep, counts, {}), allow_nan=False)  # no member has run yet
        headers = {"Location": f"/v1/sweeps/{sweep_id}"}
        if scope is not None:
            state.idempotency.complete(conn, scope, StoredResponse(202, doc, headers))
    return Created(202, doc, headers, replayed=False), rows


def sweep_row(state: AppState, principal: Principal, sweep_id: str) -> RowMapping:
    """The sweep row, or 404 (also for another owner's sweep)."""
    if not is_sweep_id(sweep_id):
        raise ProblemError("not-found", f"no sweep with id {sweep_id!r}")
    with state.db.read() as conn:
        row = conn.execute(sa.select(sweeps).where(sweeps.c.id == sweep_id)).mappings().first()
    if row is None or not principal.sees(row["owner"]):
        raise ProblemError("not-found", f"no sweep with id {sweep_id!r}")
    return row


def sweep_state(count: int, counts: dict[str, int], cancel_requested: bool) -> str:
    """queued | running while members are not finished; then cancelled, failed (any member) or succeeded."""
    active = counts.get("queued", 0) + counts.get("running", 0)
    if active:
        return "running" if active < count or counts.get("running", 0) else "queued"
    if cancel_requested and counts.get("cancelled", 0):
        return "cancelled"
    if counts.get("failed", 0) or counts.get("cancelled", 0):
        return "failed"
    return "succeeded"


def _aggregates(members: list[tuple[tuple[str, ...], array]]) -> dict[str, dict[str, float]]:
    return aggregate_members(members, percentiles=(5, 50, 90, 95))


def sweep_document(
    state: AppState, principal: Principal, sweep_id: str, *, with_aggregates: bool = True
) -> dict[str, Any]:
    row = sweep_row(state, principal, sweep_id)
    with state.db.read() as conn:
        counts = {
            str(s): int(n)
            for s, n in conn.execute(
                sa.select(runs.c.state, sa.func.count()).where(runs.c.sweep_id == sweep_id).group_by(runs.c.state)
            ).all()
        }
        aggregates = state.sweep_metrics.summary(conn, sweep_id, _aggregates) if with_aggregates else None
    # A copy: the kept summary is shared between requests.
    return _document(row, counts, None if aggregates is None else copy.deepcopy(aggregates))


def _document(row: RowMapping, counts: dict[str, int], aggregates: dict[str, Any] | None) -> dict[str, Any]:
    """The sweep document from its row, its members' counts by state and its aggregates (None: left out)."""
    sweep_id = row["id"]
    count = int(row["count"])
    finished = sum(counts.get(s, 0) for s in ("succeeded", "failed", "cancelled"))
    doc: dict[str, Any] = {
        "id": row["id"],
        "name": row["name"],
        "kind": row["kind"],
        "seed": row["seed"],
        "state": sweep_state(count, counts, bool(row["cancel_requested"])),
        "count": count,
        "completed": counts.get("succeeded", 0),
        "failed": counts.get("failed", 0),
        "cancelled": counts.get("cancelled", 0),
        "queued": counts.get("queued", 0),
        "running": counts.get("running", 0),
        "progress": finished / count if count else 1.0,
        "created_at": iso(row["created_at"]),
        "cancel_requested": bool(row["cancel_requested"]),
        "links": {
            "self": f"/v1/sweeps/{sweep_id}",
            "runs_csv": f"/v1/sweeps/{sweep_id}/runs.csv",
            "cancel": f"/v1/sweeps/{sweep_id}/cancel",
        },  # fmt: skip
    }
    if aggregates is not None:
        doc["aggregates"] = aggregates
    return doc


def list_sweeps(state: AppState, principal: Principal, size: int, token: str | None) -> dict[str, Any]:
    """A page of the sweeps ``principal`` may see, newest first (cursor pagination and page sizes as runs)."""
    limit = page_size(size)
    query: dict[str, Any] = {}
    if not principal.sees_all:
        query["owner"] = principal.owner  # a token of one owner is no good to another
    select = sa.select(sweeps)
    own = principal.only_own(sweeps.c.owner)
    if own is not None:
        select = select.where(own)
    if token:
        before = state.tokens.decode(token, "sweeps", query).get("seq")
        if not isinstance(before, int):
            raise ProblemError("invalid-page-token", "the page_token is not one this service issued")
        select = select.where(sweeps.c.seq < before)
    with state.db.read() as conn:
        rows = conn.execute(select.order_by(sweeps.c.seq.desc()).limit(limit + 1)).mappings().all()
        more = len(rows) > limit
        rows = rows[:limit]
        # The page's member counts in one statement (ix_runs_sweep_state), not one per sweep.
        counts: dict[str, dict[str, int]] = {str(r["id"]): {} for r in rows}
        if counts:
            by_state = (
                sa.select(runs.c.sweep_id, runs.c.state, sa.func.count())
                .where(runs.c.sweep_id.in_(list(counts)))
                .group_by(runs.c.sweep_id, runs.c.state)
            )
            for sweep_id, run_state, n in conn.execute(by_state).all():
                counts[str(sweep_id)][str(run_state)] = int(n)
    next_token = state.tokens.encode("sweeps", query, {"seq": int(rows[-1]["seq"])}) if more and rows else ""
    return {"sweeps": [_document(r, counts[str(r["id"])], None) for r in rows], "next_page_token": next_token}


def cancel_sweep(state: AppState, principal: Principal, sweep_id: str) -> dict[str, Any]:
    """Cancel every queued member (running members finish); later GETs report ``cancelled``."""
    sweep_row(state, principal, sweep_id)
    now = utcnow()
    with state.db.write() as conn:
        conn.execute(sweeps.update().where(sweeps.c.id == sweep_id).values(cancel_requested=True, updated_at=now))
        conn.execute(
            runs.update()
            .where(runs.c.sweep_id == sweep_id, runs.c.state == "queued")
            .values(state="cancelled", cancel_requested=True, finished_at=now, updated_at=now)
        )
    return sweep_document(state, principal, sweep_id)


def _cell(value: Any) -> Any:
    if isinstance(value, list | dict):
        return json.dumps(value)
    return "" if value is None else value


def runs_csv(state: AppState, principal: Principal, sweep_id: str) -> Iterator[str]:
    """One row per member: index, run_id, state, its parameters, its scalar metrics (empty if none)."""
    sweep_row(state, principal, sweep_id)
    with state.db.read() as conn:
        members = conn.execute(
            sa.select(runs.c.member_index, runs.c.id, runs.c.state, runs.c.member_params)
            .where(runs.c.sweep_id == sweep_id)
            .order_by(runs.c.member_index)
        ).all()
        metrics = dict(state.sweep_metrics.rows(conn, sweep_id))
    params = sorted({k for m in members for k in (m.member_params or {})})
    names = sorted({k for m in metrics.values() for k in m})
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(["index", "run_id", "state", *params, *names])
    for m in members:
        p = m.member_params or {}
        values = metrics.get(int(m.member_index), {})
        writer.writerow([m.member_index, m.id, m.state, *(_cell(p.get(k)) for k in params),
                         *(repr(values[k]) if k in values else "" for k in names)])  # fmt: skip
        if buf.tell() > 65536:
            yield buf.getvalue()
            buf.seek(0)
            buf.truncate()
    yield buf.getvalue()
