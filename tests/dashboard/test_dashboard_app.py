"""The dashboard without a browser: mounting, pages, assets, the Fig. 9 endpoint and its 422 problems."""

from __future__ import annotations

import hashlib
import json
import math
import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from fastapi import APIRouter, FastAPI
from fastapi.testclient import TestClient

from engine.analysis.secular import normalized_secular_torque
from service.dashboard import STATIC_DIR, mount_dashboard
from service.dashboard.pages import PAGES_DIR
from service.kit.settings import Settings
from tests.dashboard.conftest import LiveServer, Runs
from tests.service._backends import Databases, expected_dialect, stored_run_state

PAGES = ("/runs/run_00000000000000000000000000", "/sweeps/sweep_1", "/analysis/secular")


def _app(databases: Databases) -> FastAPI:
    from service.api.app import create_app

    return create_app(Settings(database_url=databases.new(), workers=0), require_workers=False)


@pytest.fixture
def app(databases: Databases) -> FastAPI:
    app = _app(databases)
    mount_dashboard(app)
    return app


@pytest.fixture
def client(app: FastAPI) -> Iterator[TestClient]:
    with TestClient(app) as c:
        yield c


HTML = {"Accept": "text/html,application/xhtml+xml,application/xml;q=0.9,*/*;q=0.8"}


def _assert_problem(response: Any, status: int, slug: str) -> dict[str, Any]:
    assert response.status_code == status, response.text
    assert response.headers["content-type"].startswith("application/problem+json")
    body: dict[str, Any] = response.json()
    assert body["type"] == f"/problems/{slug}" and body["status"] == status
    return body


def test_mount_is_idempotent(databases: Databases) -> None:
    app = _app(databases)
    mount_dashboard(app)
    routes = len(app.router.routes)
    mount_dashboard(app)
    assert len(app.router.routes) == routes
    with TestClient(app) as c:
        assert c.get("/analysis/secular").status_code == 200


def test_the_live_server_stores_on_the_backend_asked_for(live_server: LiveServer, runs: Runs) -> None:
    """SPINAXIS_TEST_DATABASE chooses the live server's store: its finished scan run is a row there."""
    assert stored_run_state(live_server.settings.database_url, runs.scan) == (expected_dialect(), "succeeded")


def test_home_is_html_for_browsers_and_json_for_api_clients(client: TestClient) -> None:
    page = client.get("/", headers=HTML)
    assert page.status_code == 200
    assert page.headers["content-type"].startswith("text/html")
    assert "default-src 'self'" in page.headers["content-security-policy"]
    assert 'id="runs-table"' in page.text and 'id="launch-form"' in page.text
    api = client.get("/", headers={"Accept": "application/json"})
    assert api.status_code == 200 and api.json()["api"] == "/v1"
    assert client.get("/").json()["service"] == "spinaxis"  # no Accept header at all (curl's */*)


@pytest.mark.parametrize("path", PAGES)
def test_pages_are_served_with_their_assets(client: TestClient, path: str) -> None:
    page = client.get(path, headers=HTML)
    assert page.status_code == 200 and page.headers["content-type"].startswith("text/html")
    assets = re.findall(r'(?:src|href)="(/dashboard/static/[^"]+)"', page.text)
    assert any(a.endswith(".js") for a in assets) and any(a.endswith(".css") for a in assets)
    for asset in assets:
        response = client.get(asset)
        assert response.status_code == 200, asset
        kind = "javascript" if asset.endswith(".js") else "css"
        assert kind in response.headers["content-type"], (asset, response.headers["content-type"])
    # Nothing from elsewhere: every script and stylesheet is this service's own.
    assert not re.search(r'(?:src|href)="(?:https?:)?//', page.text)


def test_no_page_or_script_refers_to_another_host() -> None:
    for path in [*PAGES_DIR.glob("*.html"), *(STATIC_DIR / "js").glob("*.js"), *(STATIC_DIR / "css").glob("*.css")]:
        text = path.read_text()
        assert not re.search(r"https?://", text), path


def test_every_module_import_resolves() -> None:
    js = STATIC_DIR / "js"
    for module in js.glob("*.js"):
        for target in re.findall(r'from "(\./[^"]+)"', module.read_text()):
            assert (js / target).is_file(), (module.name, target)
    for page in PAGES_DIR.glob("*.html"):
        for src in re.findall(r'src="/dashboard/static/([^"]+)"', page.read_text()):
            assert (STATIC_DIR / src).is_file(), (page.name, src)


def test_vendored_uplot_matches_its_record() -> None:
    record = json.loads((STATIC_DIR / "vendor" / "vendor.json").read_text())["uplot"]
    assert record["version"] == "1.6.32"
    for name, digest in record["files"].items():
        assert hashlib.sha256((STATIC_DIR / "vendor" / name).read_bytes()).hexdigest() == digest, name
    head = (STATIC_DIR / "vendor" / "uplot" / "uPlot.iife.min.js").read_text()[:80]
    assert f"(v{record['version']})" in head


def test_vendored_swagger_ui_matches_its_record() -> None:
    record = json.loads((STATIC_DIR / "vendor" / "vendor.json").read_text())["swagger-ui"]
    assert record["version"] == "5.36.0"
    for name, digest in record["files"].items():
        assert hashlib.sha256((STATIC_DIR / "vendor" / name).read_bytes()).hexdigest() == digest, name


def test_api_docs_load_nothing_from_outside(client: TestClient) -> None:
    """GET /v1/docs names only the vendored Swagger UI (no CDN), and the service serves each file."""
    html = client.get("/v1/docs").text
    assets = re.findall(r'(?:src|href)="([^"]+)"', html) + re.findall(r"url: '([^']+)'", html)
    assert "/v1/openapi.json" in assets and len(assets) == 4, assets
    assert all(a.startswith("/") and not a.startswith("//") for a in assets), assets
    assert not re.search(r"https?://", html), html
    for asset in assets:
        response = client.get(asset)
        assert response.status_code == 200, asset
    assert client.get("/docs/oauth2-redirect").status_code == 200
    for path in ("/v1/docs", "/docs/oauth2-redirect"):
        head = client.head(path)
        assert head.status_code == 200 and head.content == b"", path


def test_missing_static_file_is_a_problem(client: TestClient) -> None:
    _assert_problem(client.get("/dashboard/static/js/nope.js"), 404, "not-found")


def test_secular_curves_are_the_engine_values(client: TestClient) -> None:
    response = client.get("/dashboard/api/secular", params={"inclination_deg": 28.5, "theta_step_deg": 5})
    assert response.status_code == 200, response.text
    doc = response.json()
    thetas = np.array(doc["theta_s_deg"])
    assert thetas[0] == 0.0 and thetas[-1] == 180.0 and len(thetas) == 37
    assert [c["beta_deg"] for c in doc["curves"]] == [0, 45, 90, 135, 180, 225, 270, 315, 360]
    for curve in doc["curves"]:
        expected = normalized_secular_torque(np.radians(thetas), math.radians(curve["beta_deg"]), math.radians(28.5))
        np.testing.assert_allclose(curve["ts_over_ki"], expected, rtol=0, atol=1e-15)
        assert max(curve["ts_over_ki"]) <= doc["peak_ts_over_ki"] + 1e-12
    assert doc["maxima_count"] == 160 and doc["maxima_count_paper"] == 160  # the Appendix's computer search
    for zero in doc["zeros"]:  # Eq. A20 (corrected): the torque vanishes there
        s = normalized_secular_torque(
            math.radians(zero["theta_s_deg"]), math.radians(zero["beta_deg"]), math.radians(28.5)
        )
        assert abs(s) < 1e-12


def test_secular_default_is_the_papers_orbit(client: TestClient) -> None:
    doc = client.get("/dashboard/api/secular").json()
    assert doc["inclination_deg"] == 28.5 and len(doc["theta_s_deg"]) == 181 and len(doc["curves"]) == 9


@pytest.mark.parametrize(
    ("query", "field"),
    [
        ({"inclination_deg": "200"}, "inclination_deg"),
        ({"inclination_deg": "-1"}, "inclination_deg"),
        ({"inclination_deg": "abc"}, "inclination_deg"),
        ({"inclination_deg": "nan"}, "inclination_deg"),
        ({"theta_step_deg": "0"}, "theta_step_deg"),
        ({"theta_step_deg": "inf"}, "theta_step_deg"),
        ({"beta_step_deg": "1"}, "beta_step_deg"),
    ],
)
def test_secular_bad_query_is_a_422_problem(client: TestClient, query: dict[str, str], field: str) -> None:
    body = _assert_problem(client.get("/dashboard/api/secular", params=query), 422, "validation-error")
    assert [e["loc"] for e in body["errors"]] == [["query", field]]


def test_capabilities_follow_the_routes_the_app_has(client: TestClient) -> None:
    # The service has the sweeps API (service.api.sweeps): the dashboard reports it.
    assert client.get("/v1/sweeps").status_code == 200
    assert client.get("/dashboard/api/capabilities").json() == {"sweeps": True}


def test_capabilities_of_an_app_without_sweeps_routes() -> None:
    # The dashboard mounted on an app that has no /v1/sweeps routes: the pages are told not to ask.
    bare = FastAPI()
    mount_dashboard(bare)
    with TestClient(bare) as bare_client:
        assert bare_client.get("/v1/sweeps").status_code == 404
        assert bare_client.get("/dashboard/api/capabilities").json() == {"sweeps": False}
    router = APIRouter()
    router.add_api_route("/v1/sweeps/{sweep_id}", lambda sweep_id: {"id": sweep_id}, methods=["GET"])
    bare.include_router(router)
    with TestClient(bare) as bare_client:
        assert bare_client.get("/dashboard/api/capabilities").json() == {"sweeps": True}


def test_dashboard_routes_stay_out_of_the_api_document(client: TestClient) -> None:
    paths = client.get("/v1/openapi.json").json()["paths"]
    assert not [p for p in paths if p.startswith(("/dashboard", "/runs", "/sweeps", "/analysis"))]


def test_with_keys_the_pages_load_and_their_data_calls_need_the_key(app: FastAPI, client: TestClient) -> None:
    """The pages hold no data (they load and ask for the key); what they fetch is the API's, keyed."""
    from service.kit.auth import create_key

    _, key = create_key(app.state.spinaxis.db, "dashboard")
    for path in ("/", *PAGES):
        assert client.get(path, headers=HTML).status_code == 200, path
    assert client.get("/dashboard/static/js/api.js").status_code == 200
    for path in ("/dashboard/api/capabilities", "/dashboard/api/secular", "/v1/runs", "/v1/presets"):
        _assert_problem(client.get(path), 401, "unauthenticated")
        assert client.get(path, headers={"Authorization": f"Bearer {key}"}).status_code == 200, path


# api.js run by node with a stand-in window, document and fetch: the header, the prompt, the storage.
_NODE_HARNESS = r"""
const store = new Map();
const calls = [];
const made = [];
class El {
  constructor(tag) { this.tag = tag; this.children = []; this.listeners = {}; this.attrs = {}; made.push(this); }
  append(...c) { this.children.push(...c); }
  prepend(...c) { this.children.unshift(...c); }
  setAttribute(k, v) { this.attrs[k] = v; }
  addEventListener(type, fn) { this.listeners[type] = fn; }
  focus() { this.focused = true; }
  remove() {}
  click() {}
}
const main = new El("main");
let reloads = 0;
globalThis.window = {
  sessionStorage: {
    getItem: (k) => store.get(k) ?? null, setItem: (k, v) => store.set(k, v), removeItem: (k) => store.delete(k),
  },
  location: { href: "http://dash.test/", origin: "http://dash.test", reload: () => { reloads += 1; } },
};
globalThis.document = {
  body: new El("body"),
  createElement: (tag) => new El(tag),
  querySelector: (sel) => (sel === "main" ? main : null),
  addEventListener: () => {},
};
let status = 401;
globalThis.fetch = async (url, init) => {
  calls.push({ url: String(url), headers: { ...(init && init.headers) } });
  const body = status === 401
    ? { type: "/problems/unauthenticated", title: "Missing or invalid API key", status: 401 }
    : { runs: [] };
  return new Response(JSON.stringify(body), { status, headers: { "content-type": "application/json" } });
};
const api = await import(process.argv[2]);
const out = {};
try { await api.getJSON("/v1/runs"); } catch (err) { out.error = err.type; }
out.first_auth = calls[0].headers.Authorization ?? null;
const form = main.children[0];
out.prompt = form ? form.id : null;
const input = made.find((e) => e.id === "key-input");
out.input_type = input ? input.type : null;
input.value = "  sk_from_the_prompt  ";
form.listeners.submit({ preventDefault() {} });
out.stored = store.get("spinaxis.apiKey") ?? null;
out.reloads = reloads;
status = 200;
await api.getJSON("/v1/runs");
await api.postJSON("/v1/runs", { preset: "x" }, { "Idempotency-Key": "k" });
out.later_auth = calls.slice(1).map((c) => c.headers.Authorization ?? null);
out.idempotency = calls[2].headers["Idempotency-Key"];
console.log(JSON.stringify(out));
"""


def test_api_js_sends_the_stored_key_and_asks_for_one_on_401(tmp_path: Path) -> None:
    import shutil
    import subprocess

    node = shutil.which("node")
    if node is None:
        pytest.skip("node is needed to run api.js outside a browser")
    harness = tmp_path / "harness.mjs"
    harness.write_text(_NODE_HARNESS)
    module = (STATIC_DIR / "js" / "api.js").resolve().as_uri()
    out = subprocess.run([node, str(harness), module], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout.strip().splitlines()[-1])
    assert result == {
        "error": "/problems/unauthenticated",
        "first_auth": None,  # no key yet: no header
        "prompt": "key-prompt",
        "input_type": "password",
        "stored": "sk_from_the_prompt",
        "reloads": 1,
        "later_auth": ["Bearer sk_from_the_prompt", "Bearer sk_from_the_prompt"],
        "idempotency": "k",
    }
