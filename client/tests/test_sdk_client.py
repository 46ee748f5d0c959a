"""Client configuration: base URL and API key from arguments or the environment, headers, timeouts."""

from __future__ import annotations

import math

import httpx
import pytest
from sdk_helpers import RUN_ID, Script, ok, problem, run_async, run_doc, sync_client
from spinaxis_client import DEFAULT_TIMEOUT, AsyncClient, Client, __version__


@pytest.fixture(autouse=True)
def _clean_env(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("SPINAXIS_URL", raising=False)
    monkeypatch.delenv("SPINAXIS_API_KEY", raising=False)


def test_defaults() -> None:
    client = Client()
    assert str(client.base_url) == "http://127.0.0.1:8000"
    assert client.api_key is None
    assert client.timeout == DEFAULT_TIMEOUT
    assert client.max_retries == 2
    assert "Authorization" not in client.default_headers
    client.close()


def test_environment_fallback(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("SPINAXIS_URL", "http://sim.example:9000/")
    monkeypatch.setenv("SPINAXIS_API_KEY", "env-key")
    client = Client()
    assert str(client.base_url) == "http://sim.example:9000"
    assert client.api_key == "env-key"
    assert client.default_headers["Authorization"] == "Bearer env-key"


def test_arguments_beat_the_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("SPINAXIS_URL", "http://sim.example:9000")
    monkeypatch.setenv("SPINAXIS_API_KEY", "env-key")
    client = AsyncClient(base_url="https://other.example/v1", api_key="arg-key")
    assert str(client.base_url) == "https://other.example"
    assert client.api_key == "arg-key"


@pytest.mark.parametrize("url", ["localhost:8000", "ftp://x", "", "http://"])
def test_bad_base_urls_are_refused(url: str) -> None:
    with pytest.raises(ValueError):
        Client(base_url=url or "   ")


def test_requests_carry_the_url_headers_and_key() -> None:
    script = Script(ok(run_doc()))
    client, _ = sync_client(script, base_url="http://api.test/prefix/", api_key="k1", default_headers={"X-Team": "a"})
    client.runs.get(RUN_ID)
    request = script.requests[0]
    assert str(request.url) == f"http://api.test/prefix/v1/runs/{RUN_ID}"
    assert request.headers["Authorization"] == "Bearer k1"
    assert request.headers["User-Agent"] == f"spinaxis-client-python/{__version__}"
    assert request.headers["Accept"] == "application/json"
    assert request.headers["X-Team"] == "a"


def test_timeouts_default_per_client_and_per_copy() -> None:
    script = Script(ok(run_doc()))
    client, _ = sync_client(script)
    client.runs.get(RUN_ID)
    client.with_options(timeout=2.5).runs.get(RUN_ID)
    client.with_options(timeout=None).runs.get(RUN_ID)
    first, second, third = (r.extensions["timeout"] for r in script.requests)
    assert first == DEFAULT_TIMEOUT.as_dict()
    assert second == httpx.Timeout(2.5).as_dict()
    assert third == httpx.Timeout(None).as_dict()


def test_an_injected_clients_timeout_is_kept_and_it_is_not_closed() -> None:
    http = httpx.Client(transport=httpx.MockTransport(Script(ok(run_doc()))), timeout=123.0)
    client = Client(base_url="http://api.test", http_client=http)
    assert client.timeout == httpx.Timeout(123.0)
    with client:
        client.runs.get(RUN_ID)
    assert not http.is_closed
    http.close()


def test_an_owned_client_is_closed() -> None:
    client = Client(base_url="http://api.test")
    with client:
        pass
    assert client._http.is_closed


def test_the_wrong_kind_of_http_client_is_refused() -> None:
    with pytest.raises(TypeError):
        Client(http_client=httpx.AsyncClient())  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        AsyncClient(http_client=httpx.Client())  # type: ignore[arg-type]


def test_bodies_are_strict_json() -> None:
    script = Script(ok(run_doc(), status=202))
    client, _ = sync_client(script)
    with pytest.raises(ValueError):
        client.runs.create(preset="gg-free-spin", overrides={"duration_s": math.nan})
    assert script.requests == []
    client.runs.create(preset="gg-free-spin", overrides={"duration_s": 600.0})
    assert script.requests[0].headers["Content-Type"] == "application/json"


def test_readiness_reports_unavailable_without_retrying() -> None:
    body = problem(503, "not-ready", "workers not ready", checks={"workers": {"ok": False}})
    script = Script(body)
    client, _ = sync_client(script)
    health = client.readiness()
    assert health.status == "unavailable" and not health.ok
    assert health.checks == {"workers": {"ok": False}}
    assert len(script.requests) == 1

    script = Script(ok({"status": "ok", "checks": {}}))
    client, _ = sync_client(script)
    assert client.readiness().ok and client.health().ok


def test_async_client_uses_the_same_configuration() -> None:
    script = Script(ok(run_doc()))
    http = httpx.AsyncClient(transport=httpx.MockTransport(script))

    async def go() -> None:
        async with AsyncClient(base_url="http://api.test", api_key="k", http_client=http) as client:
            run = await client.runs.get(RUN_ID)
            assert run.id == RUN_ID
            copy = client.with_options(max_retries=0)
            assert copy.max_retries == 0 and copy.api_key == "k"
        assert not http.is_closed
        await http.aclose()

    run_async(go())
    assert script.requests[0].headers["Authorization"] == "Bearer k"
