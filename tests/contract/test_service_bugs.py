"""Regression tests of service bugs found by the contract tests (strict xfail until fixed).

Each one reproduces deterministically what schemathesis found at random; schemathesis_hooks.py
drops exactly these failures from the fuzzing run. When a fix lands, its test passes, the strict
xfail turns that into a failure, and the marker (and the matching KnownBug) come out.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Iterator
from typing import Any

import pytest

from tests.contract.conftest import InProcess
from tests.contract.openapi_dump import OPENAPI_PATH


@pytest.fixture(autouse=True)
def _quiet_unhandled_error_log() -> Iterator[None]:
    """The service logs each 500 with its traceback; the test output only needs the status."""
    logger = logging.getLogger("service.kit.problems")
    previous = logger.disabled
    logger.disabled = True
    yield
    logger.disabled = previous


@pytest.fixture(scope="module")
def spec() -> dict[str, Any]:
    doc: dict[str, Any] = json.loads(OPENAPI_PATH.read_text())
    return doc


def _assert_validation_problem(response: Any, field: str) -> None:
    assert response.status_code == 422, f"{response.status_code}: {response.text[:300]}"
    assert response.headers["content-type"].startswith("application/problem+json")
    body = response.json()
    assert body["type"] == "/problems/validation-error"
    assert any(field in ".".join(str(p) for p in issue["loc"]) for issue in body["errors"]), body


HUGE_INERTIA = {
    "scenario": {
        "duration_s": 600,
        "spacecraft": {"inertia_kg_m2": [1e200, 2e200, 2.5e200], "products_kg_m2": [1.0, 0.0, 0.0]},
    }
}


@pytest.mark.parametrize("path", ["/v1/runs", "/v1/scenarios/validate"])
def test_huge_inertia_is_refused_with_422_not_500(inproc: InProcess, path: str) -> None:
    _assert_validation_problem(inproc.http.post(path, json=HUGE_INERTIA), "spacecraft")


@pytest.mark.parametrize("path", ["/v1/runs", "/v1/scenarios/validate"])
def test_sub_nanosecond_sample_interval_is_refused_with_422_not_500(inproc: InProcess, path: str) -> None:
    body = {"preset": "gg-free-spin", "overrides": {"telemetry.sample_interval_s": 1e-10}}
    _assert_validation_problem(inproc.http.post(path, json=body), "sample_interval_s")


def test_unknown_problem_type_404_is_documented(inproc: InProcess, spec: dict[str, Any]) -> None:
    response = inproc.http.get("/problems/no-such-problem")
    assert response.status_code == 404
    assert response.headers["content-type"].startswith("application/problem+json")
    assert "404" in spec["paths"]["/problems/{slug}"]["get"]["responses"]


@pytest.mark.parametrize(
    ("method", "path", "allowed"),
    [
        ("PUT", "/v1/runs", {"GET", "POST"}),
        ("PATCH", "/v1/runs/run_01m9twq8bk4wnkv2yc4vsnmnhq", {"GET", "DELETE"}),
    ],
)
def test_405_allow_lists_every_method_of_the_path(inproc: InProcess, method: str, path: str, allowed: set[str]) -> None:
    response = inproc.http.request(method, path)
    assert response.status_code == 405
    assert response.json()["type"] == "/problems/method-not-allowed"
    assert {m.strip() for m in response.headers["allow"].split(",")} == allowed


def test_run_create_schema_requires_exactly_one_of_preset_or_scenario(spec: dict[str, Any]) -> None:
    jsonschema = pytest.importorskip("jsonschema", reason="jsonschema is not installed")
    schema = {**spec["components"]["schemas"]["RunCreate"], "components": spec["components"]}
    validator = jsonschema.Draft202012Validator(schema)
    assert validator.is_valid({"preset": "gg-free-spin"})
    assert validator.is_valid({"preset": "gg-free-spin", "scenario": None})  # the service accepts it too
    assert not validator.is_valid({}), "{} passes the RunCreate schema but the service refuses it"
    assert not validator.is_valid({"preset": "gg-free-spin", "scenario": {"name": "x"}})
    assert not validator.is_valid({"preset": None, "scenario": None})
    from engine.presets import resolve

    assert validator.is_valid({"scenario": resolve("gg-free-spin").model_dump(mode="json")})


def test_cancel_202_documents_its_run_body(spec: dict[str, Any]) -> None:
    accepted = spec["paths"]["/v1/runs/{run_id}/cancel"]["post"]["responses"]["202"]
    schema = accepted.get("content", {}).get("application/json", {}).get("schema", {})
    assert schema.get("$ref") == "#/components/schemas/Run"
