"""The SDK's models come from the committed openapi.json: _generated.py records the spec it was made
from, regenerating gives the same file, and the models not yet generated (no schema in the spec)
match the spec's schema as soon as it has one."""

from __future__ import annotations

import hashlib
import importlib.util
import json
import re
import subprocess
import sys
from importlib import metadata
from pathlib import Path
from typing import Any

import pytest
from pydantic import BaseModel
from spinaxis_client import _generated
from spinaxis_client._sweep_models import SweepFields, SweepLinks, SweepList

CLIENT = Path(__file__).resolve().parents[1]
OPENAPI = CLIENT.parent / "openapi.json"
SCRIPT = CLIENT / "scripts" / "generate_models.py"
REGENERATE = "python client/scripts/generate_models.py"

# Hand-written until openapi.json has their schemas (the sweep responses' schemas are empty today).
HAND_WRITTEN: dict[type[BaseModel], str] = {SweepFields: "Sweep", SweepList: "SweepList", SweepLinks: "SweepLinks"}


def _schemas() -> dict[str, Any]:
    return json.loads(OPENAPI.read_text(encoding="utf-8"))["components"]["schemas"]


def test_the_models_were_generated_from_the_committed_openapi_json() -> None:
    recorded = re.search(r"^# openapi\.json sha256: ([0-9a-f]{64})$", Path(_generated.__file__).read_text(), re.M)
    assert recorded, "_generated.py has no openapi.json hash: regenerate it"
    digest = hashlib.sha256(OPENAPI.read_bytes()).hexdigest()
    assert recorded.group(1) == digest, f"openapi.json changed since the models were generated: run {REGENERATE}"


def test_every_component_schema_with_properties_is_a_generated_model() -> None:
    missing = [
        name  # a schema of several shapes (oneOf) is generated as numbered models: Dispersion1, Dispersion2
        for name, schema in _schemas().items()
        if schema.get("properties") and not (hasattr(_generated, name) or hasattr(_generated, f"{name}1"))
    ]
    assert missing == [], f"not generated: {missing}; run {REGENERATE}"


def _pinned() -> str:
    import tomllib

    extra = tomllib.loads((CLIENT / "pyproject.toml").read_text())["project"]["optional-dependencies"]["codegen"]
    return extra[0].split("==")[1]


@pytest.mark.skipif(importlib.util.find_spec("datamodel_code_generator") is None,
                    reason="the pinned generator is not installed (pip install './client[codegen]')")  # fmt: skip
def test_regenerating_gives_the_committed_file() -> None:
    if metadata.version("datamodel-code-generator") != _pinned():
        pytest.skip(f"datamodel-code-generator {metadata.version('datamodel-code-generator')} is not the pinned one")
    done = subprocess.run([sys.executable, str(SCRIPT), "--check"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-2000:]


def _fields(model: type[BaseModel]) -> dict[str, Any]:
    return {(info.alias or name): info for name, info in model.model_fields.items()}


def drift(model: type[BaseModel], schema: dict[str, Any]) -> list[str]:
    """Where ``model`` and the JSON schema disagree: property names and required members."""
    fields = _fields(model)
    properties = schema.get("properties", {})
    found = [f"{name}: in the spec, not in the model" for name in properties if name not in fields]
    found += [f"{name}: in the model, not in the spec" for name in fields if name not in properties]
    for name in schema.get("required", []):
        if name in fields and not fields[name].is_required():
            found.append(f"{name}: required by the spec, optional in the model")
    return found


@pytest.mark.parametrize("model", list(HAND_WRITTEN), ids=lambda m: m.__name__)
def test_a_hand_written_model_matches_its_schema_once_the_spec_has_one(model: type[BaseModel]) -> None:
    schema = _schemas().get(HAND_WRITTEN[model])
    if schema is None:
        pytest.skip(f"openapi.json has no {HAND_WRITTEN[model]} schema yet")
    assert drift(model, schema) == [], f"derive {model.__name__} from _generated.{HAND_WRITTEN[model]} instead"


def test_the_drift_check_sees_a_missing_and_an_extra_field() -> None:
    class Shape(BaseModel):
        a: int
        b: int = 0

    schema = {"properties": {"a": {}, "b": {}, "c": {}}, "required": ["a", "b"]}
    assert drift(Shape, schema) == [
        "c: in the spec, not in the model",
        "b: required by the spec, optional in the model",
    ]
    assert drift(_generated.Run, _schemas()["Run"]) == []


def test_a_metric_is_read_by_name_from_a_dict_or_from_typed_metrics() -> None:
    """RunMetrics['name'] keeps working when the contract types the metrics (a model, not a dict)."""
    from spinaxis_client import RunMetrics
    from spinaxis_client._base_model import SpinaxisModel

    class Metrics(SpinaxisModel):
        duration_s: float

    assert RunMetrics.model_construct(run_id="r", metrics={"duration_s": 600.0})["duration_s"] == 600.0
    assert RunMetrics.model_construct(run_id="r", metrics=Metrics(duration_s=600.0))["duration_s"] == 600.0


def test_a_closed_model_refuses_an_unknown_field_in_a_request_and_drops_it_in_a_response() -> None:
    """Scenario is closed (a misspelling fails when built) but a newer service's scenario field in a
    response is dropped, not a reason to refuse the whole document."""
    import pydantic
    from spinaxis_client._base_model import RESPONSE_CONTEXT
    from spinaxis_client.scenario import Scenario

    doc = {"duration_s": 600.0, "spacecraft": {"inertia_kg_m2": [1.0, 1.0, 1.5], "new_part": 1}, "new_field": "x"}
    with pytest.raises(pydantic.ValidationError) as info:
        Scenario.model_validate(doc)
    assert {e["loc"] for e in info.value.errors()} == {("new_field",), ("spacecraft", "new_part")}
    read = Scenario.model_validate(doc, context=RESPONSE_CONTEXT)
    assert read.duration_s == 600.0 and read.model_dump(exclude_unset=True) == {
        "duration_s": 600.0, "spacecraft": {"inertia_kg_m2": (1.0, 1.0, 1.5)}
    }  # fmt: skip


def test_an_event_of_a_type_this_client_does_not_know_is_kept() -> None:
    from sdk_helpers import RUN_ID, Script, ok, sync_client

    page = {"run_id": RUN_ID, "next_page_token": "", "events": [
        {"t_s": 0.0, "type": "mode_change", "mode": "free"}, {"t_s": 5.0, "type": "new_kind", "level": 3},
    ]}  # fmt: skip
    client, _ = sync_client(Script(ok(page)))
    events = list(client.runs.events(RUN_ID))
    assert [(e.t_s, e.type) for e in events] == [(0.0, "mode_change"), (5.0, "new_kind")]
    assert events[1].model_extra == {"level": 3}
