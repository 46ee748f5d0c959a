"""The one builder of the ``Sweep`` document (schemas.sweeps.Sweep) from a sweep row and its members.

A sweep's state (schemas.sweeps.SWEEP_STATE_DESCRIPTION): ``queued`` / ``running`` while members
are queued or running; then ``cancelled`` when a cancel stopped members, ``failed`` when the sweep
could not run (no member succeeded), else ``succeeded``, whose failed members are counted and
explained by ``failures`` (grouped by problem type).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

import sqlalchemy as sa
from sqlalchemy.engine import Connection

from schemas.sweeps import MAX_LISTED_MEMBERS, FailureReason, SkippedMember, Sweep, SweepLinks
from service.storage.models import runs, sweeps

_FINISHED = ("succeeded", "failed", "cancelled")


def sweep_state(count: int, counts: Mapping[str, int], cancel_requested: bool) -> str:
    """The sweep's state from its member count and its members' counts by state (module docstring)."""
    active = counts.get("queued", 0) + counts.get("running", 0)
    if active:
        return "running" if active < count or counts.get("running", 0) else "queued"
    if cancel_requested and counts.get("cancelled", 0):
        return "cancelled"
    if counts.get("succeeded", 0) == 0:
        return "failed"
    return "succeeded"


def member_counts(conn: Connection, sweep_ids: list[str]) -> dict[str, dict[str, int]]:
    """Members by state of each sweep, in one statement (ix_runs_sweep_state)."""
    out: dict[str, dict[str, int]] = {s: {} for s in sweep_ids}
    if sweep_ids:
        by_state = (
            sa.select(runs.c.sweep_id, runs.c.state, sa.func.count())
            .where(runs.c.sweep_id.in_(sweep_ids))
            .group_by(runs.c.sweep_id, runs.c.state)
        )
        for sweep_id, run_state, n in conn.execute(by_state).all():
            out[str(sweep_id)][str(run_state)] = int(n)
    return out


def failure_reasons(conn: Connection, sweep_ids: list[str]) -> dict[str, list[FailureReason]]:
    """Why members failed, per sweep: one entry per problem type, the most frequent first."""
    groups: dict[str, dict[str, tuple[str, list[int]]]] = {s: {} for s in sweep_ids}
    if sweep_ids:
        failed = (
            sa.select(runs.c.sweep_id, runs.c.member_index, runs.c.error)
            .where(runs.c.sweep_id.in_(sweep_ids), runs.c.state == "failed")
            .order_by(runs.c.sweep_id, runs.c.member_index)
        )
        for sweep_id, index, error in conn.execute(failed).all():
            error = error if isinstance(error, dict) else {}
            kind = str(error.get("type") or "/problems/simulation-failed")
            title, members = groups[str(sweep_id)].setdefault(kind, (str(error.get("title") or "Failed"), []))
            members.append(int(index))
    return {
        sweep_id: sorted(
            (
                FailureReason(type=kind, title=title, count=len(members), members=members[:MAX_LISTED_MEMBERS])
                for kind, (title, members) in by_kind.items()
            ),
            key=lambda f: (-f.count, f.type),
        )
        for sweep_id, by_kind in groups.items()
    }


def sweep_links(sweep_id: str) -> SweepLinks:
    base = f"/v1/sweeps/{sweep_id}"
    return SweepLinks(self=base, runs=f"/v1/runs?sweep_id={sweep_id}", runs_csv=f"{base}/runs.csv",
                      cancel=f"{base}/cancel")  # fmt: skip


def build_sweep(
    row: Mapping[Any, Any],
    counts: Mapping[str, int],
    failures: Iterable[FailureReason] = (),
    aggregates: dict[str, Any] | None = None,
) -> Sweep:
    """The document of a sweep row from its members' counts by state, why members failed and its aggregates.

    ``aggregates`` None: left out (lists leave them out).
    """
    count = int(row["count"])
    finished = sum(counts.get(s, 0) for s in _FINISHED)
    request = row["request"] if isinstance(row["request"], dict) else {}
    return Sweep(
        id=row["id"],
        name=row["name"],
        kind=row["kind"],
        seed=row["seed"],
        state=sweep_state(count, counts, bool(row["cancel_requested"])),  # type: ignore[arg-type]
        count=count,
        completed=counts.get("succeeded", 0),
        failed=counts.get("failed", 0),
        cancelled=counts.get("cancelled", 0),
        queued=counts.get("queued", 0),
        running=counts.get("running", 0),
        skipped=int(row["skipped"] or 0),
        progress=finished / count if count else 1.0,
        invalid_members=request.get("invalid_members", "refuse"),
        created_at=row["created_at"],
        cancel_requested=bool(row["cancel_requested"]),
        failures=list(failures),
        skipped_members=[SkippedMember(**m) for m in row["skipped_members"] or []],
        aggregates=aggregates,
        links=sweep_links(row["id"]),
    )


def sweep_document_of_row(
    conn: Connection, sweep_id: str, counts: Mapping[str, int], aggregates: dict[str, Any] | None
) -> Sweep:
    """:func:`build_sweep` of a sweep just written in ``conn`` (no member has failed yet)."""
    row = conn.execute(sa.select(sweeps).where(sweeps.c.id == sweep_id)).mappings().one()
    return build_sweep(row, counts, (), aggregates)
