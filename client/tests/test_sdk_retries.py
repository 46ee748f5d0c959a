"""Retries, backoff, Retry-After and the Idempotency-Key of retried POSTs (sync and async)."""

from __future__ import annotations

import datetime as dt
import email.utils

import httpx
import pytest
import spinaxis_client._base as base
from sdk_helpers import RUN_ID, Script, async_client, ok, problem, run_async, run_doc, sync_client
from spinaxis_client import (
    APIConnectionError,
    APITimeoutError,
    ConflictError,
    IdempotencyConflictError,
    InternalServerError,
    NotFoundError,
    RateLimitError,
    RunNotFinishedError,
    ServiceUnavailableError,
    ValidationError,
)
from spinaxis_client._base import BaseClient, parse_retry_after

GET_RUN = f"/v1/runs/{RUN_ID}"


def test_a_503_is_retried_and_the_retry_count_is_sent() -> None:
    script = Script(problem(503, "not-ready"), ok(run_doc()))
    client, sleeps = sync_client(script)
    run = client.runs.get(RUN_ID)
    assert run.id == RUN_ID
    assert script.header("X-Client-Retry-Count") == ["0", "1"]
    assert len(sleeps) == 1


def test_retries_stop_after_max_retries_and_raise_the_last_error() -> None:
    script = Script(problem(500, "internal-error"))
    client, sleeps = sync_client(script)
    with pytest.raises(InternalServerError) as info:
        client.runs.get(RUN_ID)
    assert info.value.status_code == 500
    assert len(script.requests) == 3  # the first attempt and DEFAULT_MAX_RETRIES = 2 retries
    assert len(sleeps) == 2


@pytest.mark.parametrize("max_retries", [0, 1, 4])
def test_max_retries_is_honoured(max_retries: int) -> None:
    script = Script(problem(502, "internal-error"))
    client, _ = sync_client(script, max_retries=max_retries)
    with pytest.raises(InternalServerError):
        client.runs.get(RUN_ID)
    assert len(script.requests) == max_retries + 1


def test_with_options_changes_retries_for_one_call_chain() -> None:
    script = Script(problem(503, "not-ready"))
    client, _ = sync_client(script)
    with pytest.raises(ServiceUnavailableError):
        client.with_options(max_retries=0).runs.get(RUN_ID)
    assert len(script.requests) == 1


@pytest.mark.parametrize(
    ("status", "slug", "error", "retried"),
    [
        (408, "timeout", None, True),
        (409, "idempotency-conflict", IdempotencyConflictError, True),
        (409, "some-future-conflict", ConflictError, True),
        (409, "run-not-finished", RunNotFinishedError, False),
        (409, "run-finished", ConflictError, False),
        (409, "run-active", ConflictError, False),
        (409, "results-unavailable", ConflictError, False),
        (429, "rate-limited", RateLimitError, True),
        (500, "internal-error", InternalServerError, True),
        (503, "not-ready", ServiceUnavailableError, True),
        (404, "not-found", NotFoundError, False),
        (422, "validation-error", ValidationError, False),
        (400, "malformed-json", None, False),
    ],
)
def test_which_errors_are_retried(status: int, slug: str, error: type[Exception] | None, retried: bool) -> None:
    script = Script(problem(status, slug))
    client, _ = sync_client(script, max_retries=1)
    with pytest.raises(error or Exception) as info:
        client.runs.get(RUN_ID)
    assert info.value.status_code == status  # type: ignore[attr-defined]
    assert len(script.requests) == (2 if retried else 1)


def test_x_should_retry_header_overrides_the_status_rule() -> None:
    script = Script(problem(400, "malformed-json", headers={"x-should-retry": "true"}), ok(run_doc()))
    client, _ = sync_client(script)
    assert client.runs.get(RUN_ID).id == RUN_ID
    assert len(script.requests) == 2

    script = Script(problem(503, "not-ready", headers={"x-should-retry": "false"}))
    client, _ = sync_client(script)
    with pytest.raises(ServiceUnavailableError):
        client.runs.get(RUN_ID)
    assert len(script.requests) == 1


def test_retry_after_seconds_is_slept() -> None:
    script = Script(problem(429, "rate-limited", headers={"Retry-After": "3"}), ok(run_doc()))
    client, sleeps = sync_client(script)
    client.runs.get(RUN_ID)
    assert sleeps == [3.0]


def test_retry_after_on_an_idempotency_conflict_is_slept() -> None:
    conflict = problem(409, "idempotency-conflict", headers={"Retry-After": "1"})
    script = Script(conflict, ok(run_doc(), status=202))
    client, sleeps = sync_client(script)
    client.runs.create(preset="gg-free-spin")
    assert sleeps == [1.0]


def test_retry_after_beyond_sixty_seconds_falls_back_to_backoff(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(base.random, "random", lambda: 0.0)
    script = Script(problem(503, "not-ready", headers={"Retry-After": "3600"}), ok(run_doc()))
    client, sleeps = sync_client(script)
    client.runs.get(RUN_ID)
    assert sleeps == [0.5]


@pytest.mark.parametrize(
    ("headers", "expected"),
    [
        ({}, None),
        ({"retry-after": "2"}, 2.0),
        ({"retry-after": "0.25"}, 0.25),
        ({"retry-after": "0"}, 0.0),
        ({"retry-after-ms": "1500"}, 1.5),
        ({"retry-after-ms": "1500", "retry-after": "9"}, 1.5),
        ({"retry-after-ms": "soon", "retry-after": "9"}, 9.0),
        ({"retry-after": "Fri, 01 Jan 2100 00:00:10 GMT"}, 10.0),
        ({"retry-after": "not a date"}, None),
    ],
)
def test_parse_retry_after(headers: dict[str, str], expected: float | None) -> None:
    now = dt.datetime(2100, 1, 1, tzinfo=dt.UTC)
    value = parse_retry_after(httpx.Headers(headers), now=now)
    assert value == (pytest.approx(expected) if expected is not None else None)


def test_retry_after_as_http_date_is_slept() -> None:
    when = email.utils.format_datetime(dt.datetime.now(dt.UTC) + dt.timedelta(seconds=30), usegmt=True)
    script = Script(problem(503, "not-ready", headers={"Retry-After": when}), ok(run_doc()))
    client, sleeps = sync_client(script)
    client.runs.get(RUN_ID)
    assert 28.0 < sleeps[0] <= 30.0


@pytest.mark.parametrize(
    ("jitter", "expected"),
    [(0.0, [0.5, 1.0, 2.0, 4.0, 8.0, 8.0]), (1.0, [0.375, 0.75, 1.5, 3.0, 6.0, 6.0])],
)
def test_exponential_backoff_with_jitter(monkeypatch: pytest.MonkeyPatch, jitter: float, expected: list[float]) -> None:
    monkeypatch.setattr(base.random, "random", lambda: jitter)
    assert [BaseClient._retry_delay(n) for n in range(6)] == pytest.approx(expected)


def test_backoff_is_jittered_between_75_and_100_percent() -> None:
    delays = [BaseClient._retry_delay(2) for _ in range(200)]
    assert all(1.5 <= d <= 2.0 for d in delays)
    assert len(set(delays)) > 100


def test_connection_errors_are_retried_then_raised() -> None:
    script = Script(httpx.ConnectError("connection refused"))
    client, sleeps = sync_client(script)
    with pytest.raises(APIConnectionError) as info:
        client.runs.get(RUN_ID)
    assert not isinstance(info.value, APITimeoutError)
    assert "connection refused" in str(info.value)
    assert info.value.request.url.path == GET_RUN
    assert len(script.requests) == 3 and len(sleeps) == 2


def test_timeouts_are_retried_then_raised_as_api_timeout_error() -> None:
    script = Script(httpx.ReadTimeout("slow"), httpx.ReadTimeout("slow"), httpx.ReadTimeout("slow"))
    client, _ = sync_client(script)
    with pytest.raises(APITimeoutError) as info:
        client.runs.get(RUN_ID)
    assert isinstance(info.value, APIConnectionError)
    assert len(script.requests) == 3


def test_a_timeout_then_success_returns_the_result() -> None:
    script = Script(httpx.ReadTimeout("slow"), ok(run_doc(state="running", progress=0.5)))
    client, _ = sync_client(script)
    assert client.runs.get(RUN_ID).progress == 0.5


def test_one_idempotency_key_is_reused_across_the_retries_of_a_post() -> None:
    script = Script(httpx.ReadTimeout("lost"), problem(503, "not-ready"), ok(run_doc(), status=202))
    client, _ = sync_client(script)
    client.runs.create(preset="gg-free-spin", overrides={"duration_s": 600})
    keys = script.header("Idempotency-Key")
    assert len(keys) == 3 and keys[0] and len(set(keys)) == 1
    assert script.header("X-Client-Retry-Count") == ["0", "1", "2"]
    assert script.bodies() == [{"preset": "gg-free-spin", "overrides": {"duration_s": 600}}] * 3


def test_each_logical_post_gets_its_own_key_and_gets_send_none() -> None:
    script = Script(ok(run_doc(), status=202))
    client, _ = sync_client(script)
    client.runs.create(preset="gg-free-spin")
    client.runs.create(preset="gg-free-spin")
    first, second = script.header("Idempotency-Key")
    assert first and second and first != second
    assert len(first) <= 255 and first.isascii()

    script = Script(ok(run_doc()))
    client, _ = sync_client(script)
    client.runs.get(RUN_ID)
    assert script.header("Idempotency-Key") == [None]


def test_the_callers_idempotency_key_is_sent_on_every_attempt() -> None:
    script = Script(httpx.ConnectError("reset"), ok(run_doc(), status=202))
    client, _ = sync_client(script)
    client.runs.create(preset="gg-free-spin", idempotency_key="my-key-1")
    assert script.header("Idempotency-Key") == ["my-key-1", "my-key-1"]


def test_validation_errors_are_not_retried_even_for_posts() -> None:
    issues = [{"loc": ["body", "overrides", "duration_s"], "msg": "must be > 0", "type": "greater_than"}]
    script = Script(problem(422, "validation-error", "bad", errors=issues))
    client, sleeps = sync_client(script)
    with pytest.raises(ValidationError):
        client.runs.create(preset="gg-free-spin", overrides={"duration_s": -1})
    assert len(script.requests) == 1 and sleeps == []


# --- async -----------------------------------------------------------------------------------------


def test_async_retries_reuse_the_idempotency_key() -> None:
    script = Script(httpx.ReadTimeout("lost"), problem(502, "internal-error"), ok(run_doc(), status=202))
    client, sleeps = async_client(script)

    async def go() -> None:
        async with client:
            run = await client.runs.create(preset="gg-free-spin")
            assert run.id == RUN_ID

    run_async(go())
    keys = script.header("Idempotency-Key")
    assert len(keys) == 3 and keys[0] and len(set(keys)) == 1
    assert script.header("X-Client-Retry-Count") == ["0", "1", "2"]
    assert len(sleeps) == 2


def test_async_errors_after_retries() -> None:
    script = Script(httpx.ConnectError("refused"))
    client, _ = async_client(script, max_retries=1)

    async def go() -> None:
        with pytest.raises(APIConnectionError):
            await client.runs.get(RUN_ID)
        with pytest.raises(NotFoundError):
            client2, _ = async_client(Script(problem(404, "not-found")))
            await client2.runs.get(RUN_ID)

    run_async(go())
    assert len(script.requests) == 2


def test_async_retry_after_is_slept() -> None:
    script = Script(problem(429, "rate-limited", headers={"Retry-After": "2"}), ok(run_doc()))
    client, sleeps = async_client(script)
    run_async(client.runs.get(RUN_ID))
    assert sleeps == [2.0]
