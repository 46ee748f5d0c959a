"""The scalar metrics of a sweep's succeeded members, kept between requests.

A member's metrics never change once it has succeeded (its results are written in the same
transaction that marks it succeeded, fenced on the attempt), so a poll of ``GET /v1/sweeps/{id}``
only needs to read and decode the members that succeeded since the previous one. Each request still
lists the succeeded members, so a deleted member drops out at once.
"""

from __future__ import annotations

import threading
from array import array
from collections import OrderedDict
from collections.abc import Callable
from typing import Any

import sqlalchemy as sa

from engine.sweeps import scalar_metrics
from service.storage.models import run_metrics, runs

# Members kept over all sweeps, least recently read sweeps dropped first. A member is its metric
# names (one tuple shared by the members that have the same) and its values as doubles: 553 bytes
# with its run id for the 23 metrics of a celestial-scan member (tracemalloc, 3,000 members), so
# at most about 55 MB.
MAX_MEMBERS = 100_000
_FETCH = 500  # run ids per query of the new members' metrics

Member = tuple[int, tuple[str, ...], array]  # member index, metric names, values


class SweepMetricsCache:
    """The succeeded members' scalar metrics of recently read sweeps, per API process."""

    def __init__(self, max_members: int = MAX_MEMBERS) -> None:
        self.max_members = max_members
        self._sweeps: OrderedDict[str, dict[str, Member]] = OrderedDict()
        self._summaries: dict[str, tuple[frozenset[str], Any]] = {}  # per sweep: the members it was made of
        self._names: dict[tuple[str, ...], tuple[str, ...]] = {}
        self._lock = threading.Lock()

    def rows(self, conn: Any, sweep_id: str) -> list[tuple[int, dict[str, float]]]:
        """[(member_index, scalar metrics)] of the succeeded members, by member index."""
        members = self._refresh(conn, sweep_id)
        return [(index, dict(zip(names, values, strict=True))) for index, names, values in _ordered(members)]

    def summary(self, conn: Any, sweep_id: str, summarize: Callable[[list[tuple[tuple[str, ...], array]]], Any]) -> Any:
        """``summarize`` of the members' scalar metrics as (names, values), by member index (as
        engine.sweeps.aggregate_members takes them), kept while no member is added or gone."""
        members = self._refresh(conn, sweep_id)
        ids = frozenset(members)
        with self._lock:
            kept = self._summaries.get(sweep_id)
        if kept is not None and kept[0] == ids:
            return kept[1]
        value = summarize([(names, values) for _, names, values in _ordered(members)])
        with self._lock:
            if sweep_id in self._sweeps:
                self._summaries[sweep_id] = (ids, value)
        return value

    def _refresh(self, conn: Any, sweep_id: str) -> dict[str, Member]:
        succeeded = conn.execute(
            sa.select(runs.c.id, runs.c.member_index).where(runs.c.sweep_id == sweep_id, runs.c.state == "succeeded")
        ).all()
        with self._lock:
            known = dict(self._sweeps.get(sweep_id, {}))
        current = {str(run_id): int(index) for run_id, index in succeeded}
        missing = [run_id for run_id in current if run_id not in known]
        for start in range(0, len(missing), _FETCH):
            batch = missing[start : start + _FETCH]
            for run_id, metrics in conn.execute(
                sa.select(run_metrics.c.run_id, run_metrics.c.metrics).where(run_metrics.c.run_id.in_(batch))
            ).all():
                scalars = scalar_metrics(dict(metrics or {}))
                names = tuple(scalars)
                with self._lock:
                    names = self._names.setdefault(names, names)
                known[str(run_id)] = (current[str(run_id)], names, array("d", scalars.values()))
        # Members with no metrics row yet are left out, as the join did; deleted members drop out.
        kept = {run_id: known[run_id] for run_id in current if run_id in known}
        with self._lock:
            self._sweeps[sweep_id] = kept
            self._sweeps.move_to_end(sweep_id)
            total = sum(len(m) for m in self._sweeps.values())
            while total > self.max_members and len(self._sweeps) > 1:
                gone, dropped = self._sweeps.popitem(last=False)
                self._summaries.pop(gone, None)
                total -= len(dropped)
        return kept


def _ordered(members: dict[str, Member]) -> list[Member]:
    return sorted(members.values(), key=lambda member: member[0])
