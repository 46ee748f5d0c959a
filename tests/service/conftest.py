"""Fixtures of the service tests: a migrated SQLite file per test, the real app, real workers."""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable, Iterator
from typing import Any

import pytest

from service.kit.settings import Settings
from service.storage.db import Database
from tests.service._backends import Databases, PostgresServer, backend, postgres_missing

SHORT = {"preset": "gg-free-spin", "overrides": {"duration_s": 600.0}}


def pytest_configure(config: pytest.Config) -> None:
    # starlette.testclient still works on httpx; its deprecation notice is not ours to fix.
    warnings.filterwarnings("ignore", message=".*httpx2.*")
    config.addinivalue_line("filterwarnings", "ignore:.*httpx2.*")


@pytest.fixture(scope="session", autouse=True)
def warm_engine() -> None:
    """Compile the engine once (numba caches on disk, so worker processes only load it)."""
    from service.jobs.pool import warm_up

    warm_up()


def long_run(duration_s: float = 1.0e6) -> dict[str, Any]:
    """A celestial-scan run that keeps a worker busy for seconds (sparse telemetry).

    In the engine alone on 2026-12-21: 1e6 s took 0.67 s, 1.5e6 s 0.88 s, 5e6 s 2.75 s; after the
    dense steps (e7b8cac) 5e6 s took 1.8 s.
    """
    return {
        "preset": "celestial-scan",
        "overrides": {"duration_s": duration_s, "telemetry.sample_interval_s": 100.0},
    }


@pytest.fixture(scope="session")
def postgres_server() -> Iterator[PostgresServer]:
    """This session's PostgreSQL databases (skips when there is no server)."""
    missing = postgres_missing()
    if missing is not None:
        pytest.skip(f"PostgreSQL needed: {missing}")
    server = PostgresServer()
    try:
        yield server
    finally:
        server.drop_all()


@pytest.fixture(scope="session")
def databases(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Databases:
    """Fresh migrated databases of the backend under test (SPINAXIS_TEST_DATABASE=sqlite|postgres)."""
    kind = backend()
    if kind not in ("sqlite", "postgres"):
        raise pytest.UsageError(f"SPINAXIS_TEST_DATABASE must be sqlite or postgres, not {kind!r}")
    server = request.getfixturevalue("postgres_server") if kind == "postgres" else None
    return Databases(kind, tmp_path_factory.mktemp("databases"), server)


@pytest.fixture
def db_url(databases: Databases) -> str:
    return databases.new()


@pytest.fixture
def sqlite_only(databases: Databases) -> None:
    if databases.is_postgres:
        pytest.skip("SQLite-specific behaviour (this session tests PostgreSQL)")


def make_settings(db_url: str, **overrides: Any) -> Settings:
    values: dict[str, Any] = {
        "database_url": db_url,
        "workers": 0,
        "lease_s": 5.0,
        "heartbeat_s": 0.1,
        "worker_poll_s": 0.2,
        "reconcile_s": 0.2,
        "worker_warmup": True,
        "shutdown_grace_s": 10.0,
        "telemetry_chunk_samples": 256,
        "max_duration_s": 5e6,  # long runs keep a worker busy for seconds (the engine is fast)
    }
    values.update(overrides)
    return Settings(**values)


@pytest.fixture
def settings(db_url: str) -> Settings:
    return make_settings(db_url)


@pytest.fixture
def db(settings: Settings) -> Iterator[Database]:
    database = Database(settings.database_url)
    yield database
    database.dispose()


@pytest.fixture
def client(settings: Settings) -> Iterator[Any]:
    from fastapi.testclient import TestClient

    from service.api.app import create_app

    with TestClient(create_app(settings, require_workers=False)) as c:
        yield c


@pytest.fixture
def run_inline(settings: Settings, db: Database) -> Callable[..., str | None]:
    """Process the next queued run in this process with the real worker function."""
    from service.jobs.local import LocalQueue
    from service.jobs.process import WorkerContext, process_run

    def go(**ctx_overrides: Any) -> str | None:
        queue = LocalQueue(db)
        job = queue.reserve(0.01)
        assert job is not None, "no queued run"
        ctx = WorkerContext(db=db, settings=settings, worker_id="test-worker", queue=queue, **ctx_overrides)
        return process_run(ctx, job)

    return go


def wait_for(predicate: Callable[[], Any], timeout_s: float = 30.0, interval_s: float = 0.02) -> Any:
    """Poll until ``predicate()`` is truthy; returns its value."""
    deadline = time.monotonic() + timeout_s
    while True:
        value = predicate()
        if value:
            return value
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout_s} s")
        time.sleep(interval_s)


def assert_problem(response: Any, status: int, slug: str) -> dict[str, Any]:
    """The response is an RFC 9457 problem of this status and type."""
    assert response.status_code == status, response.text
    assert response.headers["content-type"].startswith("application/problem+json"), response.headers
    body = response.json()
    assert body["type"] == f"/problems/{slug}", body
    assert body["status"] == status
    assert isinstance(body["title"], str) and body["title"]
    return dict(body)
