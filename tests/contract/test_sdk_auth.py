"""The SDK against the real app with API keys: the bearer header, 401 and 429 as typed errors.

The app runs in this process (no workers: runs stay queued, which is what the queue limit needs);
the SDK talks to it through Starlette's TestClient, an ``httpx.Client``, so every byte goes through
the same request code as against a server. Sleeps between retries are recorded, not slept.
"""

from __future__ import annotations

import asyncio
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import httpx
import pytest
from spinaxis_client import (
    AsyncClient,
    AuthenticationError,
    Client,
    NotFoundError,
    RateLimitError,
    TooManyQueuedRunsError,
)

from tests.contract.conftest import SHORT_RUN
from tests.service._backends import Databases

BASE = "http://testserver"


@dataclass
class Keyed:
    app: Any
    http: Any  # TestClient
    keys: dict[str, str]
    settings: Any

    def client(self, api_key: str | None = None, **options: Any) -> tuple[Client, list[float]]:
        client = Client(base_url=BASE, api_key=api_key, http_client=self.http, **options)
        sleeps: list[float] = []
        client._sleep = sleeps.append  # type: ignore[method-assign]
        return client, sleeps

    def stored_runs(self) -> int:
        import sqlalchemy as sa

        from service.storage.models import runs

        with self.app.state.spinaxis.db.read() as conn:
            return int(conn.execute(sa.select(sa.func.count()).select_from(runs)).scalar_one())


@pytest.fixture
def keyed(databases: Databases) -> Iterator[Keyed]:
    from fastapi.testclient import TestClient

    from service.api.app import create_app
    from service.kit.auth import create_key
    from service.kit.settings import Settings
    from service.storage.db import Database

    url = databases.new()
    db = Database(url)
    keys = {who: create_key(db, who)[1] for who in ("a", "b")}
    db.dispose()
    settings = Settings(database_url=url, workers=0, max_queued_runs_per_owner=2, queue_full_retry_after_s=3)
    app = create_app(settings, require_workers=False)
    with TestClient(app, raise_server_exceptions=False) as http:
        yield Keyed(app=app, http=http, keys=keys, settings=settings)
    app.state.spinaxis.db.dispose()


def test_without_a_key_the_sdk_raises_authentication_error_at_once(keyed: Keyed, monkeypatch: Any) -> None:
    monkeypatch.delenv("SPINAXIS_API_KEY", raising=False)
    client, sleeps = keyed.client()
    with pytest.raises(AuthenticationError) as caught:
        client.runs.create(**SHORT_RUN)
    err = caught.value
    assert err.status_code == 401 and err.type == "/problems/unauthenticated"
    assert err.response.headers["www-authenticate"].startswith("Bearer")
    assert "no API key was sent" in str(err)
    assert sleeps == []  # a 401 is not retried
    bad, sleeps = keyed.client(api_key="sk_wrong")
    with pytest.raises(AuthenticationError) as caught:
        bad.presets.list()
    assert "no API key was sent" not in str(caught.value) and sleeps == []
    assert client.health().status == "ok"  # the probes need no key


def test_the_key_is_sent_as_a_bearer_header_from_the_argument_or_the_environment(
    keyed: Keyed, monkeypatch: Any
) -> None:
    a, _ = keyed.client(api_key=keyed.keys["a"])
    run = a.runs.create(**SHORT_RUN)
    assert run.state == "queued" and run.sweep_id is None and run.member_index is None
    assert a.runs.get(run.id).id == run.id
    monkeypatch.setenv("SPINAXIS_API_KEY", keyed.keys["b"])
    b, _ = keyed.client()
    assert b.api_key == keyed.keys["b"]
    with pytest.raises(NotFoundError):  # another owner's run does not exist for b
        b.runs.get(run.id)
    assert run.id not in [r.id for r in b.runs.list()]
    assert run.id in [r.id for r in a.runs.list()]
    assert a.with_options(api_key=keyed.keys["b"]).api_key == keyed.keys["b"]


def test_too_many_queued_runs_is_retried_after_retry_after_then_raised(keyed: Keyed) -> None:
    a, sleeps = keyed.client(api_key=keyed.keys["a"])
    for _ in range(2):
        a.runs.create(**SHORT_RUN)
    with pytest.raises(TooManyQueuedRunsError) as caught:
        a.runs.create(**SHORT_RUN)
    err = caught.value
    assert isinstance(err, RateLimitError) and err.status_code == 429
    assert err.type == "/problems/too-many-queued-runs" and err.retry_after == 3.0
    assert sleeps == [3.0, 3.0]  # the default 2 retries, each after the server's Retry-After
    assert keyed.stored_runs() == 2  # three attempts of one logical request, none stored
    b, _ = keyed.client(api_key=keyed.keys["b"])
    assert b.runs.create(**SHORT_RUN).state == "queued"  # the limit is per key


def test_a_retry_succeeds_once_the_queue_has_room(keyed: Keyed) -> None:
    a, sleeps = keyed.client(api_key=keyed.keys["a"])
    first = a.runs.create(**SHORT_RUN)
    a.runs.create(**SHORT_RUN)

    def make_room(seconds: float) -> None:  # what a worker would do while the client waits
        sleeps.append(seconds)
        a.runs.cancel(first.id)

    a._sleep = make_room  # type: ignore[method-assign]
    third = a.runs.create(**SHORT_RUN, idempotency_key="one-logical-request")
    assert third.state == "queued" and sleeps == [3.0]
    assert keyed.stored_runs() == 3


def test_the_async_client_sends_the_key_and_raises_the_same_errors(keyed: Keyed) -> None:
    async def go() -> None:
        transport = httpx.ASGITransport(app=keyed.app)
        async with httpx.AsyncClient(transport=transport) as http:
            anonymous = AsyncClient(base_url=BASE, api_key="", http_client=http, max_retries=0)
            with pytest.raises(AuthenticationError):
                await anonymous.presets.list()
            a = AsyncClient(base_url=BASE, api_key=keyed.keys["a"], http_client=http, max_retries=0)
            run = await a.runs.create(**SHORT_RUN)
            assert (await a.runs.get(run.id)).id == run.id
            await a.runs.create(**SHORT_RUN)
            with pytest.raises(TooManyQueuedRunsError) as caught:
                await a.runs.create(**SHORT_RUN)
            assert caught.value.retry_after == 3.0

    asyncio.run(go())


@pytest.fixture(scope="module")
def keyed_server(
    tmp_path_factory: pytest.TempPathFactory, databases: Databases
) -> Iterator[tuple[Any, dict[str, str]]]:
    """A live ``spinaxis serve`` (one worker) whose database got two keys from ``spinaxis keys create`` first."""
    import os
    import subprocess
    import sys

    from tests.live import ROOT, start_server

    directory = tmp_path_factory.mktemp("keyed-server")
    database_url = databases.new(migrated=False)
    env = {k: v for k, v in os.environ.items() if not k.startswith("SPINAXIS_")}
    keys = {}
    for who in ("a", "b"):
        made = subprocess.run(
            [sys.executable, "-m", "service.cli.main", "keys", "create", "--name", who,
             "--database-url", database_url],
            cwd=ROOT, env=env, capture_output=True, text=True, timeout=120, check=True,
        )  # fmt: skip
        keys[who] = made.stdout.strip()
    server = start_server(directory, workers=1, database_url=database_url)
    try:
        yield server, keys
    finally:
        server.stop()


def test_a_keyed_live_server_runs_the_sdk_of_its_key_owner(keyed_server: tuple[Any, dict[str, str]]) -> None:
    """Real HTTP and a real worker: the owner's run goes from create to telemetry; others cannot see it."""
    server, keys = keyed_server
    with Client(base_url=server.url, api_key=keys["a"], timeout=30.0) as a:
        run = a.runs.create_and_wait(**SHORT_RUN, timeout=120.0, poll_interval=0.1)
        assert run.state == "succeeded"
        assert len(run.telemetry(["delta_x"]).t) == 601
        assert a.runs.metrics(run.id).run_id == run.id
    with Client(base_url=server.url, api_key=keys["b"], timeout=30.0) as b:
        with pytest.raises(NotFoundError):
            b.runs.get(run.id)
    with Client(base_url=server.url, api_key="", timeout=30.0) as nobody:
        with pytest.raises(AuthenticationError) as caught:
            nobody.runs.get(run.id)
        assert caught.value.response.headers["www-authenticate"].startswith("Bearer")
        assert nobody.health().status == "ok"


def test_keys_json_gives_the_key_once_and_lists_it_without(databases: Databases) -> None:
    """``keys create --json`` prints the key with its id; ``keys list --json`` lists that id, never a key."""
    import json
    import os
    import subprocess
    import sys

    from tests.live import ROOT

    url = databases.new(migrated=False)
    env = {k: v for k, v in os.environ.items() if not k.startswith("SPINAXIS_")}

    def spinaxis(*args: str) -> Any:
        done = subprocess.run([sys.executable, "-m", "service.cli.main", "keys", *args, "--database-url", url],
                              cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)  # fmt: skip
        assert done.returncode == 0, done.stderr
        return json.loads(done.stdout)

    assert spinaxis("list", "--json") == []
    made = spinaxis("create", "--name", "ci", "--admin", "--json")
    assert made["name"] == "ci" and made["admin"] is True and made["key"].startswith("sk_")
    assert made["id"].startswith("key_")
    assert spinaxis("create", "--name", "again", "--if-none", "--json") is None
    (listed,) = spinaxis("list", "--json")
    assert listed["id"] == made["id"] and listed["revoked_at"] is None and "key" not in listed
    assert listed["created_at"].endswith("Z")
