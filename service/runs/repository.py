"""Every SQL statement on ``runs`` and ``run_attempts``; the run state machine lives here.

``queued -> running`` is a conditional UPDATE on (id, state, attempt), so exactly one worker wins
a claim. Every later write of a worker names the attempt it holds (``WHERE attempt = :attempt AND
state = 'running'``): a worker that lost its lease can no longer change the run (fencing).
"""

from __future__ import annotations

import datetime as dt
from dataclasses import dataclass
from typing import Any

import sqlalchemy as sa
from sqlalchemy.engine import Connection, RowMapping

from service.kit.problems import run_error
from service.storage.models import TERMINAL_STATES, run_attempts, runs
from service.storage.results import delete_results, json_safe

_c = runs.c


@dataclass(frozen=True)
class Claim:
    """A run a worker now holds: attempt ``attempt`` of ``run_id``."""

    run_id: str
    attempt: int
    scenario: dict[str, Any]


@dataclass(frozen=True)
class Renewal:
    held: bool  # False: the lease was lost (another attempt, or the run finished / was deleted)
    cancel_requested: bool


@dataclass(frozen=True)
class Requeued:
    run_id: str
    attempt: int  # the attempt the next claim creates
    outcome: str  # queued | failed | cancelled


def insert_run(
    conn: Connection,
    *,
    run_id: str,
    scenario: dict[str, Any],
    preset: str | None,
    overrides: dict[str, Any] | None,
    version: str,
    now: dt.datetime,
    owner: str | None = None,
) -> None:
    conn.execute(
        runs.insert().values(
            id=run_id,
            owner=owner,
            state="queued",
            created_at=now,
            updated_at=now,
            preset=preset,
            overrides=overrides,
            scenario=scenario,
            scenario_name=str(scenario.get("name", "scenario"))[:200],
            duration_s=float(scenario["duration_s"]),
            attempt=0,
            lost_attempts=0,
            progress=0.0,
            cancel_requested=False,
            results_stored=False,
            service_version=version[:40],
        )
    )


_SUMMARY_COLUMNS = [c for c in runs.c if c.name != "scenario"]


def get_run(conn: Connection, run_id: str, *, with_scenario: bool = True) -> RowMapping | None:
    columns = list(runs.c) if with_scenario else _SUMMARY_COLUMNS
    return conn.execute(sa.select(*columns).where(_c.id == run_id)).mappings().first()


def list_runs(
    conn: Connection,
    *,
    states: list[str] | None,
    before_seq: int | None,
    limit: int,
    where: sa.ColumnElement[bool] | None = None,
    sweep_id: str | None = None,
) -> list[RowMapping]:
    """Newest first; ``before_seq`` continues after the last run of the previous page; ``where`` filters
    more; ``sweep_id``: only that sweep's members."""
    query = sa.select(*_SUMMARY_COLUMNS)
    if where is not None:
        query = query.where(where)
    if sweep_id is not None:
        query = query.where(_c.sweep_id == sweep_id)
    if states:
        query = query.where(_c.state.in_(states))
    if before_seq is not None:
        query = query.where(_c.seq < before_seq)
    return list(conn.execute(query.order_by(_c.seq.desc()).limit(limit)).mappings().all())


def request_cancel(conn: Connection, run_id: str, now: dt.datetime) -> str | None:
    """Cancel a queued run now, or ask the worker of a running one. Returns the run's state afterwards.

    None: no such run.
    """
    done = conn.execute(
        runs.update()
        .where(_c.id == run_id, _c.state == "queued")
        .values(state="cancelled", cancel_requested=True, finished_at=now, updated_at=now)
    )
    if done.rowcount:
        return "cancelled"
    conn.execute(
        runs.update()
        .where(_c.id == run_id, _c.state == "running", _c.cancel_requested.is_(False))
        .values(cancel_requested=True, updated_at=now)
    )
    row = conn.execute(sa.select(_c.state).where(_c.id == run_id)).first()
    return None if row is None else str(row.state)


def delete_run(conn: Connection, run_id: str) -> str | None:
    """Delete a run that is not running, with all its data. Returns "deleted", "running" or None."""
    row = conn.execute(sa.select(_c.state).where(_c.id == run_id).with_for_update()).first()
    if row is None:
        return None
    if row.state == "running":
        return "running"
    delete_results(conn, run_id)
    conn.execute(run_attempts.delete().where(run_attempts.c.run_id == run_id))
    conn.execute(runs.delete().where(_c.id == run_id, _c.state != "running"))
    return "deleted"


# --- worker side -----------------------------------------------------------------------------------


def next_queued(conn: Connection) -> tuple[str, int] | None:
    """The oldest queued run and the attempt a claim would create."""
    row = conn.execute(sa.select(_c.id, _c.attempt).where(_c.state == "queued").order_by(_c.seq).limit(1)).first()
    return None if row is None else (str(row.id), int(row.attempt) + 1)


def queued_jobs(conn: Connection) -> list[tuple[str, int]]:
    """Every queued run, oldest first, with the attempt a claim would create."""
    rows = conn.execute(sa.select(_c.id, _c.attempt).where(_c.state == "queued").order_by(_c.seq)).all()
    return [(str(r.id), int(r.attempt) + 1) for r in rows]


def claim(
    conn: Connection, run_id: str, attempt: int, worker_id: str, now: dt.datetime, lease_s: float
) -> Claim | None:
    """queued -> running for attempt ``attempt`` (the run's attempt + 1); None if another worker won."""
    result = conn.execute(
        runs.update()
        .where(_c.id == run_id, _c.state == "queued", _c.attempt == attempt - 1)
        .values(
            state="running",
            attempt=attempt,
            worker_id=worker_id,
            lease_expires_at=now + dt.timedelta(seconds=lease_s),
            heartbeat_at=now,
            started_at=sa.func.coalesce(_c.started_at, now),
            progress=0.0,
            updated_at=now,
        )
    )
    if result.rowcount != 1:
        return None
    conn.execute(run_attempts.insert().values(run_id=run_id, attempt=attempt, worker_id=worker_id, started_at=now))
    scenario = conn.execute(sa.select(_c.scenario).where(_c.id == run_id)).scalar_one()
    return Claim(run_id=run_id, attempt=attempt, scenario=dict(scenario))


def _held(run_id: str, attempt: int) -> sa.ColumnElement[bool]:
    return sa.and_(_c.id == run_id, _c.attempt == attempt, _c.state == "running")


def renew(conn: Connection, run_id: str, attempt: int, progress: float, now: dt.datetime, lease_s: float) -> Renewal:
    """Extend the lease, record progress, and report whether a cancel was asked for."""
    row = conn.execute(
        runs.update()
        .where(_held(run_id, attempt))
        .values(
            lease_expires_at=now + dt.timedelta(seconds=lease_s),
            heartbeat_at=now,
            progress=min(max(progress, 0.0), 1.0),
            updated_at=now,
        )
        .returning(_c.cancel_requested)
    ).first()
    if row is None:
        return Renewal(held=False, cancel_requested=False)
    return Renewal(held=True, cancel_requested=bool(row.cancel_requested))


def _end_attempt(conn: Connection, run_id: str, attempt: int, outcome: str, now: dt.datetime) -> None:
    conn.execute(
        run_attempts.update()
        .where(run_attempts.c.run_id == run_id, run_attempts.c.attempt == attempt, run_attempts.c.ended_at.is_(None))
        .values(ended_at=now, outcome=outcome)
    )


def finish(
    conn: Connection,
    run_id: str,
    attempt: int,
    state: str,
    now: dt.datetime,
    *,
    error: dict[str, Any] | None = None,
    telemetry_samples: int | None = None,
    telemetry_channels: list[str] | None = None,
) -> bool:
    """running -> ``state`` (succeeded | failed | cancelled) if the attempt still holds the run.

    Call inside the transaction that writes the results, first: if it returns False, roll back.
    """
    assert state in TERMINAL_STATES
    stored = telemetry_samples is not None
    result = conn.execute(
        runs.update()
        .where(_held(run_id, attempt))
        .values(
            state=state,
            finished_at=now,
            updated_at=now,
            lease_expires_at=None,
            progress=1.0 if state == "succeeded" else _c.progress,
            error=json_safe(error),
            results_stored=stored,
            telemetry_samples=telemetry_samples,
            telemetry_channels=telemetry_channels,
        )
    )
    if result.rowcount != 1:
        return False
    _end_attempt(conn, run_id, attempt, state, now)
    return True


def requeue_interrupted(conn: Connection, run_id: str, attempt: int, now: dt.datetime) -> bool:
    """Put a run back in the queue after a graceful stop (the attempt does not count as lost)."""
    result = conn.execute(
        runs.update()
        .where(_held(run_id, attempt))
        .values(state="queued", worker_id=None, lease_expires_at=None, progress=0.0, updated_at=now)
    )
    if result.rowcount != 1:
        return False
    _end_attempt(conn, run_id, attempt, "interrupted", now)
    return True


def release_lost(
    conn: Connection, run_id: str, attempt: int, now: dt.datetime, max_attempts: int, reason: str
) -> Requeued | None:
    """An attempt that will not finish (dead worker, expired lease, infrastructure error).

    The run is re-queued, or failed with ``worker-lost`` after ``max_attempts`` lost attempts, or
    cancelled if a cancel was pending.
    """
    row = conn.execute(sa.select(_c.lost_attempts, _c.cancel_requested).where(_held(run_id, attempt))).first()
    if row is None:
        return None
    lost = int(row.lost_attempts) + 1
    values: dict[str, Any] = {"lost_attempts": lost, "worker_id": None, "lease_expires_at": None, "updated_at": now}
    if row.cancel_requested:
        values.update(state="cancelled", finished_at=now)
    elif lost >= max_attempts:
        values.update(
            state="failed",
            finished_at=now,
            error=run_error(
                "worker-lost", f"{lost} attempt(s) lost (last: {reason}); the limit is {max_attempts}", attempts=lost
            ),
        )
    else:
        values.update(state="queued", progress=0.0)
    result = conn.execute(runs.update().where(_held(run_id, attempt)).values(**values))
    if result.rowcount != 1:
        return None
    _end_attempt(conn, run_id, attempt, "lost", now)
    return Requeued(run_id=run_id, attempt=attempt + 1, outcome=str(values.get("state", "queued")))


def expired_leases(conn: Connection, now: dt.datetime) -> list[tuple[str, int]]:
    rows = conn.execute(
        sa.select(_c.id, _c.attempt).where(_c.state == "running", _c.lease_expires_at < now).order_by(_c.seq)
    ).all()
    return [(str(r.id), int(r.attempt)) for r in rows]


def expire_worker_leases(conn: Connection, worker_id: str, now: dt.datetime) -> int:
    """End the leases of a worker known to be dead, so its runs are recovered at once."""
    result = conn.execute(
        runs.update().where(_c.worker_id == worker_id, _c.state == "running").values(lease_expires_at=now)
    )
    return int(result.rowcount)


def count_by_state(conn: Connection) -> dict[str, int]:
    rows = conn.execute(sa.select(_c.state, sa.func.count()).group_by(_c.state)).all()
    return {str(state): int(n) for state, n in rows}
