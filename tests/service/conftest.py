"""Fixtures of the service tests: a migrated database per test (tests/conftest.py), the real app, real workers."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Any

import pytest

from service.kit.settings import Settings
from service.storage.db import Database
from tests.service._backends import Databases

SHORT = {"preset": "gg-free-spin", "overrides": {"duration_s": 600.0}}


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


def assert_problem(response: Any, status: int, slug: str) -> dict[str, Any]:
    """The response is an RFC 9457 problem of this status and type."""
    assert response.status_code == status, response.text
    assert response.headers["content-type"].startswith("application/problem+json"), response.headers
    body = response.json()
    assert body["type"] == f"/problems/{slug}", body
    assert body["status"] == status
    assert isinstance(body["title"], str) and body["title"]
    return dict(body)
