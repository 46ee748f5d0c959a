"""The dashboard on a service with API keys, in Chromium: the key prompt, a refused key, a good key."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest

from service.kit.settings import Settings
from tests.dashboard.conftest import PageLog, wait_for
from tests.live import serve_app as serve
from tests.service._backends import Databases


@pytest.fixture(scope="module")
def keyed(databases: Databases) -> Iterator[tuple[str, str, str]]:
    """A keyed service (no workers) holding one queued run of the key's owner: (url, key, run id)."""
    from service.api.app import create_app
    from service.dashboard import mount_dashboard
    from service.kit.auth import create_key
    from service.storage.db import Database

    url = databases.new()
    db = Database(url)
    _, key = create_key(db, "browser")
    db.dispose()
    app = create_app(Settings(database_url=url, workers=0), require_workers=False)
    mount_dashboard(app)
    base_url, stop = serve(app)
    try:
        headers = {"Authorization": f"Bearer {key}"}
        response = httpx.post(f"{base_url}/v1/runs", json={"preset": "gg-free-spin"}, headers=headers, timeout=30)
        assert response.status_code == 202, response.text
        yield base_url, key, response.json()["id"]
    finally:
        stop()
        app.state.spinaxis.db.dispose()  # served with lifespan="off": its shutdown never runs


def test_the_home_page_asks_for_a_key_refuses_a_bad_one_and_lists_the_runs_with_a_good_one(
    page: tuple[Any, PageLog], keyed: tuple[str, str, str], artifacts: Path
) -> None:
    pg, log = page
    base_url, key, run_id = keyed
    pg.goto(base_url + "/")
    pg.wait_for_selector("#key-prompt", timeout=30_000)
    assert "requires an API key" in pg.inner_text("#key-prompt")
    assert pg.locator(f'tr[data-run-id="{run_id}"]').count() == 0  # nothing shown without a key
    pg.fill("#key-input", "sk_not-a-key")
    with pg.expect_navigation():
        pg.click("#key-submit")
    pg.wait_for_selector("#key-prompt", timeout=30_000)
    assert "stored key was refused" in pg.inner_text("#key-prompt")
    pg.fill("#key-input", key)
    with pg.expect_navigation():
        pg.click("#key-submit")
    wait_for(lambda: pg.locator(f'tr[data-run-id="{run_id}"]').count() == 1, timeout_s=30)
    assert pg.locator("#key-prompt").count() == 0
    assert pg.evaluate("() => window.sessionStorage.length") == 1  # kept in this tab only
    pg.screenshot(path=str(artifacts / "home-keyed.png"), full_page=True)
    unexpected = [e for e in log.errors if "401" not in e]
    assert unexpected == [], unexpected
