"""From error responses to the typed exceptions, with the parsed RFC 9457 problem."""

from __future__ import annotations

import httpx
import pytest
from sdk_helpers import RUN_ID, Script, ok, problem, run_doc, sync_client
from spinaxis_client import (
    APIError,
    APIResponseValidationError,
    APIStatusError,
    AuthenticationError,
    BadRequestError,
    ConflictError,
    IdempotencyConflictError,
    InternalServerError,
    NotFoundError,
    PermissionDeniedError,
    Problem,
    RateLimitError,
    RequestTooLargeError,
    RunNotFinishedError,
    ServiceUnavailableError,
    SpinaxisError,
    UnsupportedMediaTypeError,
    ValidationError,
)


@pytest.mark.parametrize(
    ("status", "slug", "cls"),
    [
        (400, "malformed-json", BadRequestError),
        (401, "unauthorized", AuthenticationError),
        (403, "forbidden", PermissionDeniedError),
        (404, "not-found", NotFoundError),
        (409, "run-finished", ConflictError),
        (409, "run-not-finished", RunNotFinishedError),
        (409, "idempotency-conflict", IdempotencyConflictError),
        (413, "request-too-large", RequestTooLargeError),
        (415, "unsupported-media-type", UnsupportedMediaTypeError),
        (422, "validation-error", ValidationError),
        (422, "limit-exceeded", ValidationError),
        (429, "rate-limited", RateLimitError),
        (500, "internal-error", InternalServerError),
        (503, "not-ready", ServiceUnavailableError),
        (504, "gateway-timeout", InternalServerError),
        (418, "teapot", APIStatusError),
    ],
)
def test_status_and_problem_type_choose_the_exception(status: int, slug: str, cls: type[APIStatusError]) -> None:
    client, _ = sync_client(Script(problem(status, slug, f"detail of {slug}", state="running")), max_retries=0)
    with pytest.raises(cls) as info:
        client.runs.get(RUN_ID)
    error = info.value
    assert type(error) is cls
    assert isinstance(error, APIStatusError) and isinstance(error, APIError) and isinstance(error, SpinaxisError)
    assert error.status_code == status
    assert error.type == f"/problems/{slug}"
    assert error.detail == f"detail of {slug}"
    assert isinstance(error.problem, Problem)
    assert error.problem.slug == slug
    assert error.problem.model_extra == {"state": "running"}  # extension members are kept
    assert f"/problems/{slug}" in str(error) and f"detail of {slug}" in str(error)
    assert error.request.url.path == f"/v1/runs/{RUN_ID}"


def test_validation_error_lists_field_paths() -> None:
    issues = [
        {"loc": ["body", "scenario", "schedule", "commands", 3, "t_s"], "msg": "after the end", "type": "value_error"},
        {"loc": ["body", "overrides", "duration_s"], "msg": "must be > 0", "type": "greater_than"},
        {"loc": ["query", "channels"], "msg": "unknown channel", "type": "unknown_channel"},
    ]
    client, _ = sync_client(Script(problem(422, "validation-error", "3 errors", errors=issues)))
    with pytest.raises(ValidationError) as info:
        client.scenarios.validate(preset="celestial-scan")
    error = info.value
    assert error.fields == ["scenario.schedule.commands[3].t_s", "overrides.duration_s", "channels"]
    assert [e.location for e in error.errors] == ["body", "body", "query"]
    assert error.errors[0].msg == "after the end"


def test_an_error_that_is_not_a_problem_keeps_its_body() -> None:
    reply = httpx.Response(502, text="<html>bad gateway</html>", headers={"content-type": "text/html"})
    client, _ = sync_client(Script(reply), max_retries=0)
    with pytest.raises(InternalServerError) as info:
        client.runs.get(RUN_ID)
    assert info.value.problem is None and info.value.type is None
    assert info.value.body == "<html>bad gateway</html>"
    assert "bad gateway" in str(info.value)


def test_a_json_error_without_problem_members_is_not_a_problem() -> None:
    client, _ = sync_client(Script(httpx.Response(404, json={"detail": "Not Found"})))
    with pytest.raises(NotFoundError) as info:
        client.runs.get(RUN_ID)
    assert info.value.problem is None and info.value.body == {"detail": "Not Found"}


def test_a_success_that_is_not_json_raises_response_validation_error() -> None:
    client, _ = sync_client(Script(httpx.Response(200, text="hello")))
    with pytest.raises(APIResponseValidationError) as info:
        client.runs.get(RUN_ID)
    assert info.value.status_code == 200


def test_a_success_missing_required_fields_raises_response_validation_error() -> None:
    client, _ = sync_client(Script(ok({"state": "queued"})))
    with pytest.raises(APIResponseValidationError, match="Run"):
        client.runs.get(RUN_ID)


def test_unknown_fields_and_states_from_a_newer_server_are_kept() -> None:
    doc = run_doc(state="paused", priority=7, telemetry={"samples": 5, "channels": ["t"], "bytes": 40})
    doc["error"] = {"type": "/problems/new-kind", "title": "New", "hint": "x"}
    client, _ = sync_client(Script(ok(doc)))
    run = client.runs.get(RUN_ID)
    assert run.state == "paused" and not run.done
    assert run.model_extra == {"priority": 7}
    assert run.priority == 7  # type: ignore[attr-defined]
    assert run.telemetry_info is not None and run.telemetry_info.model_extra == {"bytes": 40}
    assert run.error is not None and run.error.model_extra == {"hint": "x"}


def test_a_problem_body_is_in_the_exception_of_a_failed_post() -> None:
    client, _ = sync_client(Script(problem(422, "idempotency-key-mismatch", "use a new key")))
    with pytest.raises(ValidationError) as info:
        client.runs.create(preset="gg-free-spin", idempotency_key="k")
    assert info.value.type == "/problems/idempotency-key-mismatch"
    assert info.value.fields == []
