"""Fixtures and helpers shared by every suite: the session's test databases, polling, warning filters.

``SPINAXIS_TEST_DATABASE=postgres`` puts the databases on PostgreSQL (tests/service/_backends.py);
the live servers of the suites are started by tests/live.py.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable, Iterator
from typing import Any

import pytest

from tests.service._backends import Databases, PostgresServer, postgres_missing, selected_backend


def pytest_configure(config: pytest.Config) -> None:
    # starlette.testclient still works on httpx; its deprecation notice is not ours to fix.
    warnings.filterwarnings("ignore", message=".*httpx2.*")
    config.addinivalue_line("filterwarnings", "ignore:.*httpx2.*")


@pytest.fixture(scope="session")
def postgres_server() -> Iterator[PostgresServer]:
    """This session's PostgreSQL databases (skips when there is no server); dropped at the end."""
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
    """New database URLs of the backend under test (SPINAXIS_TEST_DATABASE=sqlite|postgres)."""
    kind = selected_backend()
    server = request.getfixturevalue("postgres_server") if kind == "postgres" else None
    return Databases(kind, tmp_path_factory.mktemp("databases"), server)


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
