"""Fixtures of the dashboard tests: a live server (``spinaxis serve`` on a free 127.0.0.1 port, a
migrated database, one real worker process), real runs, and headless Chromium.

``SPINAXIS_TEST_DATABASE=postgres`` puts the servers and apps on PostgreSQL databases of their own
(the session's ``databases``, tests/conftest.py), as the service suite.

Browser tests skip with the reason when Debian's chromium or Playwright's Python package is missing;
Playwright's own browser downloads are never used (``executable_path`` is the system chromium).
"""

from __future__ import annotations

import importlib.util
import os
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import httpx
import pytest

from service.kit.settings import Settings
from tests.conftest import wait_for as shared_wait_for
from tests.live import serve_app, start_server
from tests.service._backends import Databases

ROOT = Path(__file__).resolve().parents[2]
ARTIFACTS = ROOT / "test-artifacts" / "dashboard"
CHROMIUM = os.environ.get("SPINAXIS_CHROMIUM", "/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]

SCAN = {"preset": "celestial-scan"}  # the paper's Figs. 5-8: 200 min, four control intervals
FREE = {"preset": "gg-free-spin", "overrides": {"duration_s": 600}}
ACQUISITION = {"preset": "sun-acquisition"}  # Fig. 4
MISSION = {"preset": "mission"}  # acquisition, hand-over to the scan, then the 30 deg offset scan
# Seconds of work for the one worker, with sparse telemetry: long enough to watch it run. Every
# tick integrated, as CANCEL below: in the engine alone, with a CI run sharing the cores, 10.4 to
# 11.8 s, where 2e6 s at 0.5-s steps took 1.6 to 1.8 s (2026-12-21) and shrank with every speed-up.
LIVE = {
    "preset": "celestial-scan",
    "overrides": {"duration_s": 2.0e6, "step_s": 0.05, "telemetry.sample_interval_s": 100.0},
}
# A step of one tick (step_s = the control period) integrates every tick, so the run's time does
# not shrink with a faster coast or control interval: 5.1 s in the engine alone on 2026-12-21,
# where 5e6 s at 0.5-s steps had fallen to 1.8 s and could end before the page's cancel landed.
CANCEL = {
    "preset": "celestial-scan",
    "overrides": {"duration_s": 2.5e6, "step_s": 0.05, "telemetry.sample_interval_s": 100.0},
}
# Three free spins at different rates, and a fourth member spinning at 60 rpm (360 deg/s): a valid
# scenario, refused by nobody at creation, that fails at once as diverged (above max_rate_deg_s, 60).
SWEEP_RATES = [0.1, 0.12, 0.14, 60.0]
SWEEP = {
    "name": "free-spin rates",
    "preset": "gg-free-spin",
    "overrides": {"duration_s": 600},
    "grid": [{"path": "initial.spin_rate_rpm", "values": SWEEP_RATES}],
}


def wait_for(predicate: Callable[[], Any], timeout_s: float = 60.0, interval_s: float = 0.05) -> Any:
    """tests.conftest.wait_for with the dashboard's longer defaults (a live server and one worker)."""
    return shared_wait_for(predicate, timeout_s, interval_s)


@dataclass
class LiveServer:
    """A real ``spinaxis serve`` (tests.live.start_server) with one worker, and a client on it."""

    base_url: str
    settings: Settings  # the server's settings (given to it as SPINAXIS_* variables)
    stop: Callable[[], None]
    client: httpx.Client = field(init=False)

    def __post_init__(self) -> None:
        self.client = httpx.Client(base_url=self.base_url, timeout=30.0)

    def submit(self, body: dict[str, Any]) -> str:
        response = self.client.post("/v1/runs", json=body)
        assert response.status_code == 202, response.text
        return str(response.json()["id"])

    def run(self, run_id: str) -> dict[str, Any]:
        doc: dict[str, Any] = self.client.get(f"/v1/runs/{run_id}").json()
        return doc

    def submit_sweep(self, body: dict[str, Any]) -> str:
        response = self.client.post("/v1/sweeps", json=body)
        assert response.status_code == 202, response.text
        return str(response.json()["id"])

    def sweep(self, sweep_id: str) -> dict[str, Any]:
        doc: dict[str, Any] = self.client.get(f"/v1/sweeps/{sweep_id}").json()
        return doc

    def wait_sweep_finished(self, sweep_id: str, timeout_s: float = 120.0) -> dict[str, Any]:
        doc: dict[str, Any] = wait_for(
            lambda: (d := self.sweep(sweep_id))["state"] not in ("queued", "running") and d, timeout_s, 0.1
        )
        return doc

    def wait_finished(self, run_id: str, timeout_s: float = 120.0) -> dict[str, Any]:
        doc: dict[str, Any] = wait_for(
            lambda: (d := self.run(run_id))["state"] not in ("queued", "running") and d, timeout_s, 0.1
        )
        return doc


def start_live_server(database_url: str, directory: Path, workers: int = 1) -> LiveServer:
    """``spinaxis serve`` on a migrated database with ``workers`` local workers, ready to take runs."""
    settings = Settings(
        database_url=database_url,
        workers=workers,
        lease_s=5.0,
        heartbeat_s=0.1,
        worker_poll_s=0.2,
        reconcile_s=0.2,
        shutdown_grace_s=10.0,
        max_duration_s=5e6,
    )
    env = {
        f"SPINAXIS_{name.upper()}": str(getattr(settings, name))
        for name in ("lease_s", "heartbeat_s", "worker_poll_s", "reconcile_s", "shutdown_grace_s", "max_duration_s")
    }
    server = start_server(directory, workers=workers, database_url=database_url, env=env)
    return LiveServer(base_url=server.url, settings=settings, stop=server.stop)


@pytest.fixture(scope="session")
def live_server(databases: Databases, tmp_path_factory: pytest.TempPathFactory) -> Iterator[LiveServer]:
    live = start_live_server(databases.new(), tmp_path_factory.mktemp("dashboard-server"))
    try:
        yield live
    finally:
        live.client.close()
        live.stop()


@dataclass(frozen=True)
class Runs:
    scan: str
    free: str
    acquisition: str
    mission: str


@pytest.fixture(scope="session")
def runs(live_server: LiveServer) -> Runs:
    """Finished real runs: the paper's celestial scan (Figs. 5-8), a free spin, a sun acquisition (Fig. 4)
    and the mission (all three modes)."""
    ids = Runs(
        scan=live_server.submit(SCAN),
        free=live_server.submit(FREE),
        acquisition=live_server.submit(ACQUISITION),
        mission=live_server.submit(MISSION),
    )
    for run_id in (ids.scan, ids.free, ids.acquisition, ids.mission):
        doc = live_server.wait_finished(run_id)
        assert doc["state"] == "succeeded", doc
    return ids


@pytest.fixture(scope="session")
def sweep(live_server: LiveServer, runs: Runs) -> str:  # noqa: ARG001 (after the runs: one worker)
    """A finished real grid sweep (SWEEP): three free spins succeeded, the 60-rpm member diverged.
    A sweep with members that succeeded is ``succeeded``; its document counts the failed one."""
    sweep_id = live_server.submit_sweep(SWEEP)
    doc = live_server.wait_sweep_finished(sweep_id)
    assert doc["state"] == "succeeded" and doc["completed"] == 3 and doc["failed"] == 1, doc
    return sweep_id


@pytest.fixture(scope="session")
def bare_server() -> Iterator[str]:
    """The dashboard alone on a bare FastAPI app (no /v1 routes at all, so no sweeps API): its base URL."""
    from fastapi import FastAPI

    from service.dashboard import mount_dashboard

    app = FastAPI()
    mount_dashboard(app)
    base_url, stop = serve_app(app)
    try:
        yield base_url
    finally:
        stop()


# --- the browser ---------------------------------------------------------------------------------


def browser_missing() -> str | None:
    """Why the browser tests cannot run here, or None."""
    if not Path(CHROMIUM).exists():
        return f"no chromium at {CHROMIUM} (apt-get install -y chromium, or set SPINAXIS_CHROMIUM)"
    if importlib.util.find_spec("playwright") is None:
        return "the playwright Python package is not installed (pip install playwright; no playwright install needed)"
    return None


@dataclass
class PageLog:
    """What a page said: console errors, uncaught exceptions, failed requests, every URL it asked for."""

    errors: list[str] = field(default_factory=list)
    requests: list[str] = field(default_factory=list)

    def clear(self) -> None:
        self.errors.clear()
        self.requests.clear()


# Module scope: Playwright's sync API keeps an event loop running in this thread while it is open,
# which would break asyncio.run() in every later test of the session.
@pytest.fixture(scope="module")
def playwright_api() -> Iterator[Any]:
    reason = browser_missing()
    if reason:
        pytest.skip(reason)
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        yield p


def launch_context(playwright_api: Any, profile: Path) -> Any:
    """Debian's Chromium with a profile of its own in ``profile``."""
    try:
        return playwright_api.chromium.launch_persistent_context(
            str(profile),
            executable_path=CHROMIUM,
            args=CHROMIUM_ARGS,
            headless=True,
            viewport={"width": 1280, "height": 900},
            device_scale_factor=1,
        )
    except Exception as exc:  # a chromium that cannot start here is an environment problem, not ours
        pytest.skip(f"chromium at {CHROMIUM} did not start: {exc}")


@pytest.fixture(scope="module")
def browser_context(playwright_api: Any, tmp_path_factory: pytest.TempPathFactory) -> Iterator[Any]:
    context = launch_context(playwright_api, tmp_path_factory.mktemp("chromium-profile"))
    try:
        yield context
    finally:
        context.close()


def open_page(context: Any) -> tuple[Any, PageLog]:
    """A new tab that records its console errors, uncaught exceptions and requests."""
    log = PageLog()
    pg = context.new_page()
    pg.on("console", lambda m: log.errors.append(f"console.{m.type}: {m.text} ({m.location.get('url')})")
          if m.type in ("error", "warning") else None)  # fmt: skip
    pg.on("pageerror", lambda exc: log.errors.append(f"pageerror: {exc}"))
    pg.on("requestfailed", lambda r: log.errors.append(f"requestfailed: {r.url} {r.failure}"))
    pg.on("request", lambda r: log.requests.append(r.url))
    return pg, log


@pytest.fixture
def page(browser_context: Any) -> Iterator[tuple[Any, PageLog]]:
    pg, log = open_page(browser_context)
    try:
        yield pg, log
    finally:
        pg.close()


@pytest.fixture
def clock_page(playwright_api: Any, tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[Any, PageLog]]:
    """A page in a browser of its own, whose clock is installed and stands still (at the real time
    plus 1 s) but for the test's ``run_for``: a clock belongs to its whole browser context, and a
    paused one would stop the timers of every later test's page."""
    context = launch_context(playwright_api, tmp_path_factory.mktemp("chromium-clock"))
    try:
        pg, log = open_page(context)
        pg.clock.install()
        pg.clock.pause_at(int(time.time() * 1000) + 1000)
        yield pg, log
    finally:
        context.close()


@pytest.fixture(scope="session")
def artifacts() -> Path:
    """test-artifacts/dashboard/, emptied of the last session's screenshots."""
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    for old in ARTIFACTS.glob("*.png"):
        old.unlink()
    return ARTIFACTS
