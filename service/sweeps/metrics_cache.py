"""The scalar metrics of a sweep's succeeded members, kept between requests.

A member's metrics never change once it has succeeded (its results are written in the same
transaction that marks it succeeded, fenced on the attempt), so a poll of ``GET /v1/sweeps/{id}``
only needs to read and decode the members that succeeded since the previous one. Each request still
lists the succeeded members, so a deleted member drops out at once.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable
from typing import Any

import sqlalchemy as sa

from engine.sweeps import scalar_metrics
from service.models import run_metrics, runs

# Sweeps kept; about 30 floats per member (a 10,000-member sweep is a few MB).
MAX_SWEEPS = 8
_FETCH = 500  # run ids per query of the new members' metrics


class SweepMetricsCache:
    """``rows(conn, sweep_id)``: [(member_index, scalar metrics)] of the succeeded members, by index."""

    def __init__(self, max_sweeps: int = MAX_SWEEPS) -> None:
        self.max_sweeps = max_sweeps
        self._sweeps: OrderedDict[str, dict[str, tuple[int, dict[str, float]]]] = OrderedDict()
        self._summaries: dict[str, tuple[frozenset[str], Any]] = {}  # per sweep: the members it was made of
        self._lock = threading.Lock()

    def summary(self, conn: Any, sweep_id: str, summarize: Callable[[list[dict[str, float]]], Any]) -> Any:
        """``summarize`` of the members' scalar metrics (by member index), kept while no member is added or gone."""
        rows = self.rows(conn, sweep_id)
        with self._lock:
            members = frozenset(self._sweeps.get(sweep_id, {}))
            kept = self._summaries.get(sweep_id)
        if kept is not None and kept[0] == members:
            return kept[1]
        value = summarize([metrics for _, metrics in rows])
        with self._lock:
            if sweep_id in self._sweeps:
                self._summaries[sweep_id] = (members, value)
        return value

    def rows(self, conn: Any, sweep_id: str) -> list[tuple[int, dict[str, float]]]:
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
                known[str(run_id)] = (current[str(run_id)], scalar_metrics(dict(metrics or {})))
        # Members with no metrics row yet are left out, as the join did; deleted members drop out.
        kept = {run_id: known[run_id] for run_id in current if run_id in known}
        with self._lock:
            self._sweeps[sweep_id] = kept
            self._sweeps.move_to_end(sweep_id)
            while len(self._sweeps) > self.max_sweeps:
                gone, _ = self._sweeps.popitem(last=False)
                self._summaries.pop(gone, None)
        return sorted(kept.values(), key=lambda item: item[0])
