"""Sweep creation: the base and every member validated, then the sweep and its members stored in one transaction.

Each member is a ``runs`` row with ``sweep_id``, ``member_index``, ``member_params`` and its own fully
resolved scenario (seed included), so it re-runs bit for bit on its own. A member is valid when
schemas.scenario.Scenario accepts it, the model a worker validates a stored scenario with; what
happens to invalid members is the request's ``invalid_members`` (schemas.sweeps): the sweep is
refused (422 naming them), created without them (recorded as skipped), or they are drawn again
(engine.sweeps.expand). No member is stored that a worker would refuse.
"""

from __future__ import annotations

import json
from typing import Any

from pydantic import ValidationError

from engine.sweeps import Member, base_scenario, check_paths, expand, member_count
from schemas.overrides import OverrideError
from schemas.scenario import Scenario
from schemas.sweeps import MAX_LISTED_MEMBERS, MAX_REDRAWS, SweepCreate
from service.jobs.admission import check_queue_room
from service.jobs.batch import message_groups
from service.jobs.queue import Job, enqueue_groups
from service.kit.auth import Principal
from service.kit.deps import AppState
from service.kit.idempotency import Created, KeyScope, StoredResponse
from service.kit.ids import new_run_id, new_sweep_id
from service.kit.problems import ProblemError, validation_problem
from service.kit.validation import issues_from_pydantic
from service.kit.version import service_version
from service.scenarios.resolve import control_steps, preset_scenario, telemetry_samples
from service.storage.db import utcnow
from service.storage.models import runs, sweeps
from service.sweeps.document import sweep_document_of_row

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
        issue = {"loc": _swept_loc(request, exc.path), "msg": str(exc), "type": "unknown_path"}
        raise validation_problem([issue]) from None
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


def _refusal(request: SweepCreate, invalid: list[Member]) -> ProblemError:
    """The 422 naming the invalid members (the first MAX_LISTED_MEMBERS) and the rule each breaks."""
    where = "monte_carlo" if request.monte_carlo is not None else "grid"
    why = {"refuse": "", "skip": " (every member is invalid: nothing to run)",
           "redraw": f" (still invalid after {MAX_REDRAWS} redraws)"}[request.invalid_members]  # fmt: skip
    issues: list[dict[str, Any]] = [
        {
            "loc": ["body", where, "members", m.index],
            "msg": f"member {m.index}{why}: {m.error}",
            "type": "member_invalid",
        }
        for m in invalid[:MAX_LISTED_MEMBERS]
    ]
    detail = f"{len(invalid)} member(s) make no valid scenario: " + "; ".join(str(i["msg"]) for i in issues[:3])
    if len(invalid) > 3:
        detail += f"; and {len(invalid) - 3} more"
    if request.invalid_members == "refuse":
        detail += ' (invalid_members "skip" leaves them out; with monte_carlo, "redraw" draws them again)'
    return validation_problem(issues, detail)


def members_of(state: AppState, request: SweepCreate, base: dict[str, Any]) -> tuple[list[Member], list[Member]]:
    """(members to store, members skipped), or the 422 refusing the sweep for its invalid members."""
    valid: list[Member] = []
    invalid: list[Member] = []
    for member in expand(request, base):
        if member.scenario is None:
            invalid.append(member)
        else:
            _member_limits(state, member.index, member.scenario)
            valid.append(member)
    if invalid and (request.invalid_members != "skip" or not valid):
        raise _refusal(request, invalid)
    return valid, invalid


def create_sweep(
    state: AppState, principal: Principal, body: Any, request: SweepCreate, idempotency_key: str | None = None
) -> Created:
    """Validate every member, store the sweep and its members (one transaction), then enqueue them.

    With ``idempotency_key`` the 202 response is stored in that transaction and replayed for a
    retry (service/kit/idempotency.py): a client that retries a timed-out POST never makes two sweeps.
    A refused request is not stored under the key (the key stays free for a corrected body).
    """
    base = resolve_base(request)
    _limits(state, request)
    members, skipped = members_of(state, request, base)
    scope, stored = state.idempotency.begin_request(
        idempotency_key, "POST", "/v1/sweeps", principal.idempotency_owner, body
    )
    if stored is not None:
        return Created(stored.status_code, stored.body, stored.headers, replayed=True)
    try:
        created, rows = _insert_sweep(state, principal, request, base, (members, skipped), scope)
    except BaseException:
        if scope is not None:
            state.idempotency.abandon(scope)
        raise
    # After the commit (a job never names a row that is not there), in the groups a worker takes.
    queued = [(Job(row["id"], 1), row["scenario"]) for row in rows]
    settings = state.settings
    groups = message_groups(queued, limit=settings.sweep_batch_members, budget_bytes=settings.sweep_batch_bytes)
    enqueue_groups(state.queue, groups)
    return created


def _member_row(request: SweepCreate, member: Member, sweep_id: str, owner: str | None, now: Any) -> dict[str, Any]:
    assert member.scenario is not None
    scenario = member.scenario.model_dump(mode="json")
    return {
        "id": new_run_id(), "created_at": now, "updated_at": now, "preset": request.preset, "overrides": None,
        "attempt": 0, "lost_attempts": 0, "progress": 0.0, "cancel_requested": False, "results_stored": False,
        "service_version": service_version()[:40], "sweep_id": sweep_id, "member_index": member.index,
        "member_params": json.loads(json.dumps(member.params)), "owner": owner, "state": "queued",
        "scenario": scenario, "error": None, "finished_at": None,
        "scenario_name": str(scenario.get("name", "scenario"))[:200], "duration_s": float(scenario["duration_s"]),
    }  # fmt: skip


def _insert_sweep(
    state: AppState, principal: Principal, request: SweepCreate, base: dict[str, Any],
    members: tuple[list[Member], list[Member]], scope: KeyScope | None,
) -> tuple[Created, list[dict[str, Any]]]:  # fmt: skip
    """Store the sweep with its members (and the idempotent response) in one transaction."""
    valid, skipped = members
    now = utcnow()
    sweep_id = new_sweep_id()
    rows = [_member_row(request, m, sweep_id, principal.owner, now) for m in valid]
    listed = [{"index": m.index, "reason": m.error or "invalid"} for m in skipped[:MAX_LISTED_MEMBERS]]
    mc = request.monte_carlo
    with state.db.write() as conn:
        check_queue_room(state, conn, principal, len(rows))
        conn.execute(
            sweeps.insert().values(
                id=sweep_id, name=request.name, created_at=now, updated_at=now,
                request=request.model_dump(mode="json"), base_scenario=base,
                kind="monte_carlo" if mc is not None else "grid", seed=mc.seed if mc is not None else None,
                count=len(rows), cancel_requested=False, service_version=service_version()[:40],
                owner=principal.owner, skipped=len(skipped), skipped_members=listed or None,
            )
        )  # fmt: skip
        for start in range(0, len(rows), _INSERT_BATCH):
            conn.execute(runs.insert(), rows[start : start + _INSERT_BATCH])
        doc = sweep_document_of_row(conn, sweep_id, counts={"queued": len(rows)}, aggregates={}).model_dump_json(
            warnings=False
        )  # no member has run yet
        headers = {"Location": f"/v1/sweeps/{sweep_id}"}
        if scope is not None:
            state.idempotency.complete(conn, scope, StoredResponse(202, doc, headers))
    return Created(202, doc, headers, replayed=False), rows
