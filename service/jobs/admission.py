"""Admission to the queue: each owner may have at most ``max_queued_runs_per_owner`` runs queued.

Runs and sweeps both add queued runs, and both check here, inside the transaction that inserts them.
"""

from __future__ import annotations

import sqlalchemy as sa
from sqlalchemy.engine import Connection

from service.kit.auth import Principal
from service.kit.deps import AppState
from service.kit.problems import ProblemError
from service.storage.models import runs


def count_queued(conn: Connection, owner: str | None) -> int:
    """Queued runs of ``owner`` (None: the runs made in open mode)."""
    match = runs.c.owner.is_(None) if owner is None else runs.c.owner == owner
    return int(conn.execute(sa.select(sa.func.count()).where(match, runs.c.state == "queued")).scalar_one())


# Namespace of the PostgreSQL advisory locks that serialize one owner's submissions.
_QUEUE_LOCK_NAMESPACE = 0x5A1A


def check_queue_room(state: AppState, conn: Connection, principal: Principal, adding: int) -> None:
    """429 too-many-queued-runs unless ``adding`` more queued runs keep the owner within its limit.

    Call inside the write transaction that inserts them. SQLite serializes writers (BEGIN
    IMMEDIATE); on PostgreSQL a transaction-scoped advisory lock per owner does, so two concurrent
    submissions cannot both squeeze under the limit.
    """
    if conn.dialect.name == "postgresql":
        conn.execute(
            sa.select(sa.func.pg_advisory_xact_lock(_QUEUE_LOCK_NAMESPACE, sa.func.hashtext(principal.owner or "")))
        )
    limit = state.settings.max_queued_runs_per_owner
    queued = count_queued(conn, principal.owner)
    if queued + adding > limit:
        after = state.settings.queue_full_retry_after_s
        raise ProblemError(
            "too-many-queued-runs",
            f"{queued} run(s) of this owner are queued and this request adds {adding}; the limit is {limit} "
            f"(retry after {after} s, or cancel queued runs)",
            headers={"Retry-After": str(after)},
            queued=queued,
            limit=limit,
        )
