"""The one builder of the ``Run`` document (schemas.api.Run) from a ``runs`` row.

Both reads use it: the general path (repository rows, SQLAlchemy types) and the fast path of
``GET /v1/runs/{id}`` (service.runs.fastread: raw driver values). The stored columns are this
service's own writes, so the model is built without validating them again (``model_construct``) and
serialised by pydantic-core in the model's field order.
"""

from __future__ import annotations

import datetime as dt
import json
from collections.abc import Mapping
from typing import Any

from schemas.api import Run, RunLinks, RunTelemetryInfo


def run_links(run_id: str) -> RunLinks:
    base = f"/v1/runs/{run_id}"
    return RunLinks.model_construct(
        self=base, cancel=f"{base}/cancel", telemetry=f"{base}/telemetry", metrics=f"{base}/metrics",
        events=f"{base}/events",
    )  # fmt: skip


def _utc(value: Any) -> dt.datetime | None:
    """A stored timestamp as an aware UTC datetime (SQLite's raw driver gives 'YYYY-MM-DD HH:MM:SS.ffffff')."""
    if value is None:
        return None
    if not isinstance(value, dt.datetime):
        value = dt.datetime.fromisoformat(str(value))
    return value.replace(tzinfo=dt.UTC) if value.tzinfo is None else value.astimezone(dt.UTC)


def _json_value(value: Any) -> Any:
    """A JSON column as Python values (raw drivers give SQLite's JSON as text)."""
    if isinstance(value, bytes):
        value = value.decode()
    return json.loads(value) if isinstance(value, str) else value


def run_document(row: Mapping[Any, Any], *, with_scenario: bool) -> Run:
    """The ``Run`` document of a ``runs`` row; its ``scenario`` only ``with_scenario`` (null otherwise)."""
    progress = float(row["progress"])
    duration = float(row["duration_s"])
    telemetry = None
    if row["results_stored"]:
        channels = _json_value(row["telemetry_channels"]) or []
        telemetry = RunTelemetryInfo.model_construct(
            samples=int(row["telemetry_samples"] or 0), channels=list(channels)
        )
    return Run.model_construct(
        id=row["id"],
        state=row["state"],
        created_at=_utc(row["created_at"]),
        updated_at=_utc(row["updated_at"]),
        started_at=_utc(row["started_at"]),
        finished_at=_utc(row["finished_at"]),
        progress=progress,
        sim_time_s=progress * duration,
        duration_s=duration,
        scenario_name=row["scenario_name"],
        preset=row["preset"],
        overrides=_json_value(row["overrides"]),
        sweep_id=row["sweep_id"],
        member_index=None if row["member_index"] is None else int(row["member_index"]),
        attempt=int(row["attempt"]),
        cancel_requested=bool(row["cancel_requested"]),
        error=_json_value(row["error"]),
        telemetry=telemetry,
        scenario=_json_value(row["scenario"]) if with_scenario else None,
        links=run_links(row["id"]),
    )


def run_json(row: Mapping[Any, Any], *, with_scenario: bool) -> str:
    """:func:`run_document` as JSON text."""
    return run_document(row, with_scenario=with_scenario).model_dump_json(warnings=False)
