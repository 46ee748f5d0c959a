"""Members of one sweep taken together: a worker that claims one member claims queued siblings too.

Each sibling is claimed with the same conditional UPDATE as a single run (``repository.claim``), so
a member is still held by exactly one attempt of one worker, its lease is renewed, and its results
are stored by its own fenced transaction. A member whose worker dies is re-queued alone when its
lease expires.

With a broker, a new sweep is sent as one message per group of members (:func:`message_groups`,
the same budget a worker claims by) rather than one per member: a message that a batch had made
idle still cost the broker's handling of it. The worker claims exactly the members its message
lists, each fenced by its attempt as above.
"""

from __future__ import annotations

import datetime as dt
from typing import Any

import sqlalchemy as sa
from sqlalchemy.engine import Connection

from service.jobs.queue import Job
from service.runs import repository
from service.storage.models import runs


def _member_bytes(scenario: dict[str, Any]) -> int:
    """Engine buffer memory of a stored member scenario [bytes] (huge when it does not say)."""
    from engine.sim.setup import buffer_bytes_for

    try:
        return buffer_bytes_for(
            float(scenario["duration_s"]),
            float(scenario["control"]["control_period_s"]),
            float(scenario["telemetry"]["sample_interval_s"]),
        )
    except (KeyError, TypeError, ValueError, ZeroDivisionError):
        return 2**62


def claim_siblings(
    conn: Connection,
    run_id: str,
    worker_id: str,
    now: dt.datetime,
    lease_s: float,
    *,
    limit: int,
    budget_bytes: int,
) -> list[repository.Claim]:
    """Claim up to ``limit`` queued members of the sweep of ``run_id`` (none if it is not a member).

    Members are taken in order while their engine buffers, twice over (the loop's buffers and the
    telemetry copied out of them), fit in ``budget_bytes``: the members of one sweep may differ in duration
    and sampling.
    """
    if limit <= 0:
        return []
    sweep_id = conn.execute(sa.select(runs.c.sweep_id).where(runs.c.id == run_id)).scalar_one_or_none()
    if sweep_id is None:
        return []
    rows = conn.execute(
        sa.select(runs.c.id, runs.c.attempt, runs.c.scenario)
        .where(runs.c.sweep_id == sweep_id, runs.c.state == "queued")
        .order_by(runs.c.member_index)
        .limit(limit)
    ).all()
    claims = []
    for row in rows:
        need = 2 * _member_bytes(dict(row.scenario or {}))
        if need > budget_bytes:
            break
        claim = repository.claim(conn, str(row.id), int(row.attempt) + 1, worker_id, now, lease_s)
        if claim is not None:
            claims.append(claim)
            budget_bytes -= need
    return claims


def message_groups(members: list[tuple[Job, dict[str, Any]]], *, limit: int, budget_bytes: int) -> list[list[Job]]:
    """The jobs of a sweep's queued members (with their scenarios) cut into the groups one task takes.

    In member order, a group grows while it has fewer than ``limit`` members and their buffers, twice
    over, fit in ``budget_bytes`` (as a worker counts its siblings, ``sweep_batch_bytes``); a member
    too big for the budget is a group of its own.
    """
    groups: list[list[Job]] = []
    used = 0
    for job, scenario in members:
        need = 2 * _member_bytes(scenario)
        if groups and len(groups[-1]) < max(1, limit) and used + need <= budget_bytes:
            groups[-1].append(job)
            used += need
        else:
            groups.append([job])
            used = need
    return groups
