"""The documents of schemas/ describe what the engine produces: every metric and event validates."""

from __future__ import annotations

import json

from pydantic import TypeAdapter

from engine.core.layout import EVENT_NAMES
from engine.presets import resolve
from engine.run import simulate
from schemas.api import EVENT_TYPES, RunEvent, RunMetrics
from schemas.metrics import Metrics


def test_the_event_types_are_the_engines():
    assert sorted(EVENT_TYPES) == sorted(EVENT_NAMES.values())


def test_a_runs_metrics_and_events_validate_with_every_field_named():
    """A scan with control intervals and pulses: no metric is unknown to Metrics, every event is typed."""
    scenario = resolve("celestial-scan", {"duration_s": 4000.0})
    result = simulate(scenario)
    assert result.status == "succeeded"
    doc = json.loads(json.dumps({"run_id": "run_x", "metrics": result.metrics}))
    metrics = RunMetrics.model_validate(doc).metrics
    assert set(doc["metrics"]) == set(Metrics.model_fields)  # nothing left to "extra"
    assert metrics.model_extra == {}
    events = TypeAdapter(list[RunEvent]).validate_python(result.events)
    assert [e.type for e in events] == [e["type"] for e in result.events]
    assert {type(e).__name__ for e in events} >= {"ModeChangeEvent"}
