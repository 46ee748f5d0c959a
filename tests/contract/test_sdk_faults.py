"""Retries and idempotency against the real app (the session's database) behind a transport that injects failures.

The transport forwards each request to the app, then may lose the response ("timeout after
commit": the run is stored, the client never hears of it), or fails before the app sees the
request (connection refused, a 503 from a proxy). The SDK must retry with the same
Idempotency-Key, and the service must then hold exactly one run.
"""

from __future__ import annotations

import asyncio
import json
from collections.abc import Callable
from typing import Any

import httpx
import pytest
from spinaxis_client import (
    APIConnectionError,
    APITimeoutError,
    AsyncClient,
    Client,
    IdempotencyConflictError,
    NotFoundError,
    ValidationError,
)

from tests.contract.conftest import SHORT_RUN, InProcess

BASE_URL = "http://testserver"

# A fault applies to one attempt: None forwards it untouched.
LOSE_RESPONSE = "lose-response"  # the app handles the request; the client gets a ReadTimeout
REFUSE = "refuse"  # the app never sees the request; the client gets a ConnectError
PROXY_503 = "proxy-503"  # the app never sees the request; a 503 with Retry-After: 0


def _proxy_503() -> httpx.Response:
    body = {"type": "/problems/not-ready", "title": "Service not ready", "status": 503}
    return httpx.Response(503, json=body, headers={"Retry-After": "0", "content-type": "application/problem+json"})


class FaultTransport(httpx.BaseTransport):
    """In front of the real app (a TestClient): applies ``faults[i]`` to the i-th request."""

    def __init__(
        self, app: httpx.Client, faults: list[str | None], after: Callable[[httpx.Response], None] | None = None
    ) -> None:
        self.app = app
        self.faults = list(faults)
        self.after = after
        self.requests: list[httpx.Request] = []
        self.reached_app: list[httpx.Response] = []

    def handle_request(self, request: httpx.Request) -> httpx.Response:
        request.read()
        self.requests.append(request)
        fault = self.faults.pop(0) if self.faults else None
        if fault == REFUSE:
            raise httpx.ConnectError("injected: connection refused", request=request)
        if fault == PROXY_503:
            return _proxy_503()
        response = self.app.send(request)
        response.read()
        self.reached_app.append(response)
        if self.after is not None:
            self.after(response)
        if fault == LOSE_RESPONSE:
            raise httpx.ReadTimeout("injected: the response was lost", request=request)
        return httpx.Response(response.status_code, headers=response.headers, content=response.content)


class AsyncFaultTransport(httpx.AsyncBaseTransport):
    """The same in front of ``httpx.ASGITransport(app)``."""

    def __init__(self, app: Any, faults: list[str | None]) -> None:
        self.inner = httpx.ASGITransport(app=app)
        self.faults = list(faults)
        self.requests: list[httpx.Request] = []
        self.reached_app: list[httpx.Response] = []

    async def handle_async_request(self, request: httpx.Request) -> httpx.Response:
        await request.aread()
        self.requests.append(request)
        fault = self.faults.pop(0) if self.faults else None
        if fault == REFUSE:
            raise httpx.ConnectError("injected: connection refused", request=request)
        if fault == PROXY_503:
            return _proxy_503()
        response = await self.inner.handle_async_request(request)
        content = await response.aread()
        self.reached_app.append(response)
        if fault == LOSE_RESPONSE:
            raise httpx.ReadTimeout("injected: the response was lost", request=request)
        return httpx.Response(response.status_code, headers=response.headers, content=content)


def sdk(transport: httpx.BaseTransport, **options: Any) -> tuple[Client, list[float]]:
    sleeps: list[float] = []
    client = Client(base_url=BASE_URL, http_client=httpx.Client(transport=transport), **options)
    client._sleep = sleeps.append  # type: ignore[method-assign,assignment]
    return client, sleeps


def keys(transport: FaultTransport | AsyncFaultTransport) -> list[str | None]:
    return [r.headers.get("Idempotency-Key") for r in transport.requests]


def test_a_lost_response_is_retried_with_the_same_key_and_one_run_exists(inproc: InProcess) -> None:
    transport = FaultTransport(inproc.http, [LOSE_RESPONSE])
    client, _ = sdk(transport)
    run = client.runs.create(**SHORT_RUN)
    assert len(transport.requests) == 2 and len(transport.reached_app) == 2
    first_key, second_key = keys(transport)
    assert first_key and first_key == second_key
    first, replay = transport.reached_app
    assert first.status_code == replay.status_code == 202
    assert replay.headers.get("Idempotent-Replayed") == "true"
    stored = inproc.runs()
    assert [r["id"] for r in stored] == [run.id]
    assert first.json()["id"] == run.id


def test_every_attempt_lost_raises_timeout_yet_stores_exactly_one_run(inproc: InProcess) -> None:
    transport = FaultTransport(inproc.http, [LOSE_RESPONSE] * 3)
    client, sleeps = sdk(transport)
    with pytest.raises(APITimeoutError):
        client.runs.create(**SHORT_RUN)
    assert len(transport.requests) == 3 and len(set(keys(transport))) == 1
    assert len(sleeps) == 2
    assert len(inproc.runs()) == 1
    # The next logical call is a new run: a new key.
    transport.faults = []
    client.runs.create(**SHORT_RUN)
    assert len(set(keys(transport))) == 2
    assert len(inproc.runs()) == 2


def test_a_refused_connection_is_retried_and_one_run_exists(inproc: InProcess) -> None:
    transport = FaultTransport(inproc.http, [REFUSE, REFUSE])
    client, _ = sdk(transport)
    run = client.runs.create(**SHORT_RUN)
    assert len(transport.requests) == 3 and len(transport.reached_app) == 1
    assert len(set(keys(transport))) == 1
    assert [r["id"] for r in inproc.runs()] == [run.id]


def test_refused_on_every_attempt_raises_connection_error_and_stores_nothing(inproc: InProcess) -> None:
    transport = FaultTransport(inproc.http, [REFUSE] * 3)
    client, _ = sdk(transport)
    with pytest.raises(APIConnectionError) as info:
        client.runs.create(**SHORT_RUN)
    assert not isinstance(info.value, APITimeoutError)
    assert inproc.runs() == []


def test_a_503_honours_retry_after_and_one_run_exists(inproc: InProcess) -> None:
    transport = FaultTransport(inproc.http, [PROXY_503, LOSE_RESPONSE])
    client, sleeps = sdk(transport)
    run = client.runs.create(**SHORT_RUN)
    assert sleeps[0] == 0.0  # Retry-After: 0
    assert [r.headers["X-Client-Retry-Count"] for r in transport.requests] == ["0", "1", "2"]
    assert len(set(keys(transport))) == 1
    assert [r["id"] for r in inproc.runs()] == [run.id]


def test_a_request_still_in_flight_is_a_409_that_is_retried_after_retry_after(inproc: InProcess) -> None:
    """Another request holds the key (in flight): 409 + Retry-After: 1; once it is gone the retry wins."""
    from service.kit.idempotency import KeyScope, request_hash

    key = "in-flight-key-1"
    body = {"preset": SHORT_RUN["preset"], "overrides": SHORT_RUN["overrides"]}
    store = inproc.app.state.spinaxis.idempotency
    scope = KeyScope(key, "POST", "/v1/runs")
    assert store.begin(scope, request_hash(body)) is None  # the other request owns the key now

    def release_after_conflict(response: httpx.Response) -> None:
        if response.status_code == 409:
            store.abandon(scope)  # the other request died before storing a response

    transport = FaultTransport(inproc.http, [], after=release_after_conflict)
    client, sleeps = sdk(transport)
    run = client.runs.create(**SHORT_RUN, idempotency_key=key)
    first, second = transport.reached_app
    assert first.status_code == 409 and first.json()["type"] == "/problems/idempotency-conflict"
    assert second.status_code == 202
    assert sleeps == [1.0]
    assert [r["id"] for r in inproc.runs()] == [run.id]


def test_a_conflict_that_outlasts_the_retries_raises_idempotency_conflict(inproc: InProcess) -> None:
    from service.kit.idempotency import KeyScope, request_hash

    body = {"preset": SHORT_RUN["preset"], "overrides": SHORT_RUN["overrides"]}
    inproc.app.state.spinaxis.idempotency.begin(KeyScope("busy-key", "POST", "/v1/runs"), request_hash(body))
    transport = FaultTransport(inproc.http, [])
    client, sleeps = sdk(transport, max_retries=1)
    with pytest.raises(IdempotencyConflictError):
        client.runs.create(**SHORT_RUN, idempotency_key="busy-key")
    assert len(transport.requests) == 2 and sleeps == [1.0]
    assert inproc.runs() == []


def test_a_key_reused_with_another_body_is_refused_without_retrying(inproc: InProcess) -> None:
    transport = FaultTransport(inproc.http, [])
    client, sleeps = sdk(transport)
    first = client.runs.create(**SHORT_RUN, idempotency_key="reused-key")
    with pytest.raises(ValidationError) as info:
        client.runs.create(preset="gg-free-spin", overrides={"duration_s": 900}, idempotency_key="reused-key")
    assert info.value.type == "/problems/idempotency-key-mismatch"
    assert len(transport.requests) == 2 and sleeps == []
    again = client.runs.create(**SHORT_RUN, idempotency_key="reused-key")
    assert again.id == first.id
    assert len(inproc.runs()) == 1


def test_validation_errors_name_the_fields_and_are_not_retried(inproc: InProcess) -> None:
    transport = FaultTransport(inproc.http, [])
    client, _ = sdk(transport)
    with pytest.raises(ValidationError) as info:
        client.runs.create(preset="gg-free-spin", overrides={"duration_s": -5})
    assert info.value.fields == ["overrides.duration_s"]
    assert info.value.errors[0].location == "body"
    with pytest.raises(ValidationError) as info:
        client.scenarios.validate({"duration_s": 600, "spacecraft": {"inertia_kg_m2": [1, 1, 1]}, "colour": "red"})
    assert "scenario.colour" in info.value.fields
    assert len(transport.requests) == 2
    assert inproc.runs() == []


def test_the_sync_client_works_on_a_testclient_directly(inproc: InProcess) -> None:
    """The injection point: any httpx.Client, here Starlette's TestClient."""
    client = Client(base_url=BASE_URL, http_client=inproc.http)
    names = [p.name for p in client.presets.list()]
    assert "celestial-scan" in names and "gg-free-spin" in names
    assert client.scenarios.validate(**SHORT_RUN).telemetry_samples == 601
    with pytest.raises(NotFoundError):
        client.runs.get("run_00000000000000000000000000")
    run = client.runs.create(**SHORT_RUN)
    assert client.runs.get(run.id).state == "queued"  # no workers here
    assert client.runs.cancel(run).state == "cancelled"
    client.runs.delete(run)
    assert inproc.runs() == []


# --- async: the same guarantees through httpx.ASGITransport -----------------------------------------


def _async_sdk(transport: AsyncFaultTransport, **options: Any) -> tuple[AsyncClient, list[float]]:
    sleeps: list[float] = []
    client = AsyncClient(base_url=BASE_URL, http_client=httpx.AsyncClient(transport=transport), **options)

    async def fake_sleep(seconds: float) -> None:
        sleeps.append(seconds)

    client._sleep = fake_sleep  # type: ignore[method-assign]
    return client, sleeps


def test_async_lost_response_is_retried_with_the_same_key_and_one_run_exists(inproc: InProcess) -> None:
    transport = AsyncFaultTransport(inproc.app, [LOSE_RESPONSE, PROXY_503])
    client, sleeps = _async_sdk(transport)
    run = asyncio.run(client.runs.create(**SHORT_RUN))
    assert len(transport.requests) == 3 and len(transport.reached_app) == 2
    assert len(set(keys(transport))) == 1
    assert json.loads(transport.reached_app[0].content)["id"] == run.id
    assert [r["id"] for r in inproc.runs()] == [run.id]
    assert len(sleeps) == 2


def test_async_every_attempt_lost_raises_timeout_with_one_run(inproc: InProcess) -> None:
    transport = AsyncFaultTransport(inproc.app, [LOSE_RESPONSE] * 3)
    client, _ = _async_sdk(transport)

    async def go() -> None:
        with pytest.raises(APITimeoutError):
            await client.runs.create(**SHORT_RUN)

    asyncio.run(go())
    assert len(set(keys(transport))) == 1 and len(transport.requests) == 3
    assert len(inproc.runs()) == 1
