"""Metrics and events of a run, and the one write that stores all of a run's results."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import sqlalchemy as sa
from sqlalchemy.engine import Connection

from service.storage.models import run_events, run_metrics
from service.storage.telemetry import chunk_rows, delete_telemetry, write_telemetry


def json_safe(value: Any) -> Any:
    """A copy of ``value`` that JSON can encode strictly: numpy scalars unwrapped, NaN/inf -> None."""
    kind = type(value)
    # Exact types first: a run's metrics and events are thousands of plain floats, ints and dicts,
    # and isinstance against the abstract Mapping costs several times more.
    if kind is float:
        return value if math.isfinite(value) else None
    if kind is int or kind is str or kind is bool or value is None:
        return value
    if kind is dict:
        return {str(k): json_safe(v) for k, v in value.items()}
    if kind is list:
        return [json_safe(v) for v in value]
    if isinstance(value, Mapping):
        return {str(k): json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [json_safe(v) for v in value]
    if isinstance(value, np.ndarray):
        return [json_safe(v) for v in value.tolist()]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def delete_results(conn: Connection, run_id: str) -> None:
    """Remove every stored result of the run (telemetry, metrics, events)."""
    delete_telemetry(conn, run_id)
    conn.execute(run_metrics.delete().where(run_metrics.c.run_id == run_id))
    conn.execute(run_events.delete().where(run_events.c.run_id == run_id))


@dataclass(frozen=True)
class PreparedResults:
    """A run's results as rows, made before the write transaction so that it holds the lock (SQLite's
    one writer) only for the inserts."""

    telemetry_rows: list[dict[str, object]]
    samples: int
    metrics: Any
    event_rows: list[dict[str, Any]]


def prepare_results(
    run_id: str,
    *,
    telemetry: Mapping[str, np.ndarray],
    events: Sequence[Mapping[str, Any]],
    metrics: Mapping[str, Any],
    chunk_samples: int,
) -> PreparedResults:
    """Telemetry chunks, JSON-safe metrics and event rows (in time order) of one run."""
    has_t = "t" in telemetry
    rows = chunk_rows(run_id, telemetry, chunk_samples) if has_t else []
    ordered = sorted(enumerate(events), key=lambda item: (float(item[1].get("t_s", 0.0)), item[0]))
    event_rows = []
    for seq, (_, event) in enumerate(ordered):
        data = json_safe(event)
        t_s = data.get("t_s")
        event_rows.append(
            {
                "run_id": run_id,
                "seq": seq,
                "t_s": float(t_s) if isinstance(t_s, int | float) else 0.0,
                "type": str(data.get("type", "event"))[:64],
                "data": data,
            }
        )
    samples = int(np.asarray(telemetry["t"]).shape[0]) if has_t else 0
    return PreparedResults(rows, samples, json_safe(metrics), event_rows)


def write_results(conn: Connection, run_id: str, attempt: int, prepared: PreparedResults) -> int:
    """Replace the run's results inside the caller's transaction; returns the telemetry sample count."""
    delete_results(conn, run_id)
    if prepared.telemetry_rows:
        write_telemetry(conn, prepared.telemetry_rows)
    conn.execute(run_metrics.insert(), {"run_id": run_id, "attempt": attempt, "metrics": prepared.metrics})
    rows = prepared.event_rows
    for start in range(0, len(rows), 1000):
        conn.execute(run_events.insert(), rows[start : start + 1000])
    return prepared.samples


def read_metrics(conn: Connection, run_id: str) -> dict[str, Any] | None:
    row = conn.execute(sa.select(run_metrics.c.metrics).where(run_metrics.c.run_id == run_id)).first()
    return None if row is None else dict(row.metrics)


def read_events(
    conn: Connection,
    run_id: str,
    *,
    after_seq: int,
    limit: int,
    types: Sequence[str] | None = None,
    start_s: float | None = None,
    end_s: float | None = None,
) -> list[tuple[int, dict[str, Any]]]:
    """Up to ``limit`` events after ``after_seq`` in time order, as ``(seq, event)``."""
    c = run_events.c
    query = sa.select(c.seq, c.data).where(c.run_id == run_id, c.seq > after_seq)
    if types:
        query = query.where(c.type.in_(list(types)))
    if start_s is not None:
        query = query.where(c.t_s >= start_s)
    if end_s is not None:
        query = query.where(c.t_s <= end_s)
    rows = conn.execute(query.order_by(c.seq).limit(limit)).all()
    return [(r.seq, dict(r.data)) for r in rows]
