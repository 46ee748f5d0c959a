"""Run rows as API documents (plain JSON-ready dicts shaped like schemas.api.Run)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from service.kit.timestamps import iso


def run_links(run_id: str) -> dict[str, str]:
    base = f"/v1/runs/{run_id}"
    return {
        "self": base,
        "cancel": f"{base}/cancel",
        "telemetry": f"{base}/telemetry",
        "metrics": f"{base}/metrics",
        "events": f"{base}/events",
    }


def run_document(row: Mapping[Any, Any], *, with_scenario: bool) -> dict[str, Any]:
    """The ``Run`` document of a ``runs`` row."""
    progress = float(row["progress"])
    duration = float(row["duration_s"])
    doc: dict[str, Any] = {
        "id": row["id"],
        "state": row["state"],
        "created_at": iso(row["created_at"]),
        "updated_at": iso(row["updated_at"]),
        "started_at": iso(row["started_at"]),
        "finished_at": iso(row["finished_at"]),
        "progress": progress,
        "sim_time_s": progress * duration,
        "duration_s": duration,
        "scenario_name": row["scenario_name"],
        "preset": row["preset"],
        "overrides": row["overrides"],
        "sweep_id": row["sweep_id"],
        "member_index": None if row["member_index"] is None else int(row["member_index"]),
        "attempt": int(row["attempt"]),
        "cancel_requested": bool(row["cancel_requested"]),
        "error": row["error"],
        "telemetry": (
            {"samples": int(row["telemetry_samples"] or 0), "channels": list(row["telemetry_channels"] or [])}
            if row["results_stored"]
            else None
        ),
        "links": run_links(row["id"]),
    }
    if with_scenario:
        doc["scenario"] = row["scenario"]
    return doc
