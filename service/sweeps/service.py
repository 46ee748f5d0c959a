"""Sweep reads: the document (with aggregates), the list, cancel, and the members as CSV.

Creation is service/sweeps/create.py. Aggregates (count, min, max, mean, p5, p50, p90, p95:
engine.sweeps.aggregate_members) are computed from the stored metrics of the members that succeeded,
kept between requests by service/sweeps/metrics_cache.py.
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
from sqlalchemy.engine import RowMapping

from engine.sweeps import aggregate_members
from schemas.sweeps import Sweep, SweepList
from service.kit.auth import Principal
from service.kit.deps import AppState
from service.kit.ids import is_sweep_id
from service.kit.pagination import page_size
from service.kit.problems import ProblemError
from service.storage.db import utcnow
from service.storage.models import runs, sweeps
from service.sweeps.document import build_sweep, failure_reasons, member_counts


def sweep_row(state: AppState, principal: Principal, sweep_id: str) -> RowMapping:
    """The sweep row, or 404 (also for another owner's sweep)."""
    if not is_sweep_id(sweep_id):
        raise ProblemError("not-found", f"no sweep with id {sweep_id!r}")
    with state.db.read() as conn:
        row = conn.execute(sa.select(sweeps).where(sweeps.c.id == sweep_id)).mappings().first()
    if row is None or not principal.sees(row["owner"]):
        raise ProblemError("not-found", f"no sweep with id {sweep_id!r}")
    return row


def _aggregates(members: list[tuple[tuple[str, ...], array]]) -> dict[str, dict[str, float]]:
    return aggregate_members(members, percentiles=(5, 50, 90, 95))


def sweep_document(state: AppState, principal: Principal, sweep_id: str, *, with_aggregates: bool = True) -> Sweep:
    row = sweep_row(state, principal, sweep_id)
    with state.db.read() as conn:
        counts = member_counts(conn, [sweep_id])[sweep_id]
        failures = failure_reasons(conn, [sweep_id])[sweep_id]
        aggregates = state.sweep_metrics.summary(conn, sweep_id, _aggregates) if with_aggregates else None
    # A copy: the kept summary is shared between requests.
    return build_sweep(row, counts, failures, None if aggregates is None else copy.deepcopy(aggregates))


def list_sweeps(state: AppState, principal: Principal, size: int, token: str | None) -> SweepList:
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
        ids = [str(r["id"]) for r in rows]
        counts = member_counts(conn, ids)
        failures = failure_reasons(conn, ids)
    next_token = state.tokens.encode("sweeps", query, {"seq": int(rows[-1]["seq"])}) if more and rows else ""
    documents = [build_sweep(r, counts[str(r["id"])], failures[str(r["id"])]) for r in rows]
    return SweepList(sweeps=documents, next_page_token=next_token)


def cancel_sweep(state: AppState, principal: Principal, sweep_id: str) -> Sweep:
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
