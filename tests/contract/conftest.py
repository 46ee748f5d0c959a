"""Fixtures of the contract tests: live ``spinaxis serve`` processes, SDK clients, the in-process app.

The SDK under test is always this checkout's ``client/``: it goes first on ``sys.path``, so a stale
installed ``spinaxis-client`` cannot shadow it, and nothing has to be installed for the suite to run
(an editable install, ``pip install -e ./client``, is the same code). The installed form is
checked separately, in a fresh virtual environment (test_sdk_install.py).

``SPINAXIS_CONTRACT_FULL=1`` makes the bounded parts (the schemathesis run) long and thorough.
``SPINAXIS_TEST_DATABASE=postgres`` puts every server and app of the suite on PostgreSQL databases
of its own, created and dropped by the session (``databases``, tests/conftest.py), as the service suite.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parents[2]
CLIENT_DIR = ROOT / "client"
if str(CLIENT_DIR) not in sys.path:
    sys.path.insert(0, str(CLIENT_DIR))

import spinaxis_client  # noqa: E402

from tests.live import LiveServer, start_server  # noqa: E402
from tests.service._backends import Databases  # noqa: E402

if not Path(spinaxis_client.__file__).resolve().is_relative_to(CLIENT_DIR):
    raise RuntimeError(
        f"spinaxis_client was imported from {spinaxis_client.__file__}, not from {CLIENT_DIR}; "
        "uninstall that copy or install this one with `pip install -e ./client`"
    )

FULL = os.environ.get("SPINAXIS_CONTRACT_FULL", "").strip() not in ("", "0", "false", "no")

SHORT_RUN: dict[str, Any] = {"preset": "gg-free-spin", "overrides": {"duration_s": 600}}


def long_run(duration_s: float = 5.0e6) -> dict[str, Any]:
    """A run that keeps a worker busy for seconds (celestial-scan, sparse telemetry): time to cancel it.

    The default took 3.0 s in the engine alone on 2026-12-21 (it took 10+ s when first written), and
    1.7 s after the dense steps (e7b8cac).
    """
    return {"preset": "celestial-scan", "overrides": {"duration_s": duration_s, "telemetry.sample_interval_s": 1000.0}}


@pytest.fixture(scope="session")
def sdk_server(tmp_path_factory: pytest.TempPathFactory, databases: Databases) -> Iterator[LiveServer]:
    """One live server for the SDK tests: 2 local workers, long runs allowed (for cancellation)."""
    # One member per task: a sweep's members are then queued one by one, and some are still queued
    # when the sweep is cancelled (a worker otherwise claims up to 64 together).
    env = {"SPINAXIS_MAX_DURATION_S": "5e6", "SPINAXIS_SWEEP_BATCH_MEMBERS": "1"}
    server = start_server(
        tmp_path_factory.mktemp("sdk-server"), workers=2, env=env, database_url=databases.new(migrated=False)
    )
    try:
        yield server
    finally:
        server.stop()


@pytest.fixture(scope="session")
def sdk_client(sdk_server: LiveServer) -> Iterator[spinaxis_client.Client]:
    with spinaxis_client.Client(base_url=sdk_server.url, timeout=30.0) as client:
        yield client


@dataclass
class InProcess:
    """The real app over a migrated database, without workers (runs stay queued)."""

    settings: Any
    app: Any
    http: Any  # fastapi.testclient.TestClient, an httpx.Client

    def runs(self) -> list[dict[str, Any]]:
        """Every stored run, newest first (all pages)."""
        out: list[dict[str, Any]] = []
        params: dict[str, Any] = {"page_size": 500}
        while True:
            page = self.http.get("/v1/runs", params=params).json()
            out.extend(page["runs"])
            if not page["next_page_token"]:
                return out
            params["page_token"] = page["next_page_token"]


@pytest.fixture
def inproc(databases: Databases) -> Iterator[InProcess]:
    from fastapi.testclient import TestClient

    from service.api.app import create_app
    from service.kit.settings import Settings

    settings = Settings(database_url=databases.new(), workers=0)
    app = create_app(settings, require_workers=False)
    with TestClient(app, raise_server_exceptions=False) as http:
        yield InProcess(settings=settings, app=app, http=http)
    app.state.spinaxis.db.dispose()
