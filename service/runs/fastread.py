"""The hot read of GET /v1/runs/{id}: one primary-key SELECT, the stored JSON spliced in as text.

The general path (repository.get_run + views.run_document) parses the stored JSON columns and
encodes them again; this one compiles the SELECT once per dialect, runs it on a pooled DBAPI
connection (no transaction round trips: a single SELECT is its own snapshot) and copies the JSON
text of ``scenario``, ``overrides``, ``error`` and ``telemetry_channels`` into the document. It
returns the same document as ``run_document`` (tests compare the two).
"""

from __future__ import annotations

import datetime as dt
import json
from typing import Any

import sqlalchemy as sa
from sqlalchemy.engine import Engine

from service.kit.auth import OPEN, Principal
from service.runs.views import run_links
from service.storage.models import runs

_COLUMNS = (
    "id", "state", "created_at", "updated_at", "started_at", "finished_at", "progress", "duration_s",
    "scenario_name", "preset", "overrides", "attempt", "cancel_requested", "error", "results_stored",
    "telemetry_samples", "telemetry_channels", "scenario", "sweep_id", "member_index", "owner",
)  # fmt: skip


def _iso(value: Any) -> str | None:
    if value is None:
        return None
    if isinstance(value, dt.datetime):
        if value.tzinfo is None:
            value = value.replace(tzinfo=dt.UTC)
        return value.astimezone(dt.UTC).isoformat(timespec="microseconds").replace("+00:00", "Z")
    text = str(value)  # SQLite: "YYYY-MM-DD HH:MM:SS.ffffff" in UTC (SQLAlchemy's storage format)
    if "." not in text:
        text += ".000000"
    return text.replace(" ", "T", 1) + "Z"


def _raw_json(value: Any) -> str:
    """JSON text of a JSON column as the driver returns it (text on SQLite, objects on PostgreSQL)."""
    if value is None:
        return "null"
    if isinstance(value, str | bytes):
        return value.decode() if isinstance(value, bytes) else value
    return json.dumps(value, allow_nan=False)


class RunReader:
    """Reads one run as a JSON document, as fast as the driver allows."""

    def __init__(self, engine: Engine) -> None:
        self.engine = engine
        columns: list[sa.ColumnClause[Any]] = [sa.literal_column(f"runs.{c}") for c in _COLUMNS]
        stmt = sa.select(*columns).select_from(runs).where(runs.c.id == sa.bindparam("run_id"))
        compiled = stmt.compile(dialect=engine.dialect)
        self._sql = str(compiled)
        self._positional = compiled.positiontup is not None

    def document(self, run_id: str, principal: Principal = OPEN, *, with_scenario: bool = True) -> str | None:
        """The ``Run`` document as JSON text, or None when there is no such run that ``principal`` may see.

        The default principal sees every run: endpoints always pass the caller.
        """
        params: Any = (run_id,) if self._positional else {"run_id": run_id}
        raw = self.engine.raw_connection()
        try:
            cursor = raw.cursor()
            try:
                cursor.execute(self._sql, params)
                row = cursor.fetchone()
            finally:
                cursor.close()
        finally:
            raw.close()  # back to the pool
        if row is None:
            return None
        r = dict(zip(_COLUMNS, row, strict=True))
        if not principal.sees(r["owner"]):
            return None
        progress = float(r["progress"])
        duration = float(r["duration_s"])
        head = {
            "id": r["id"],
            "state": r["state"],
            "created_at": _iso(r["created_at"]),
            "updated_at": _iso(r["updated_at"]),
            "started_at": _iso(r["started_at"]),
            "finished_at": _iso(r["finished_at"]),
            "progress": progress,
            "sim_time_s": progress * duration,
            "duration_s": duration,
            "scenario_name": r["scenario_name"],
            "preset": r["preset"],
        }
        telemetry = "null"
        if r["results_stored"]:
            telemetry = (
                f'{{"samples": {int(r["telemetry_samples"] or 0)}, '
                f'"channels": {_raw_json(r["telemetry_channels"]) if r["telemetry_channels"] else "[]"}}}'
            )
        parts = [
            json.dumps(head, allow_nan=False)[:-1],
            f', "overrides": {_raw_json(r["overrides"])}',
            f', "sweep_id": {json.dumps(r["sweep_id"])}',
            f', "member_index": {"null" if r["member_index"] is None else int(r["member_index"])}',
            f', "attempt": {int(r["attempt"])}',
            f', "cancel_requested": {"true" if r["cancel_requested"] else "false"}',
            f', "error": {_raw_json(r["error"])}',
            f', "telemetry": {telemetry}',
            f', "links": {json.dumps(run_links(r["id"]))}',
        ]
        if with_scenario:
            parts.append(f', "scenario": {_raw_json(r["scenario"])}')
        parts.append("}")
        return "".join(parts)
