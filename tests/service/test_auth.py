"""API keys: every endpoint of the app needs one once keys exist, and owners never see each other's data.

The endpoints are read from ``app.routes``: an endpoint added without a case in CASES (or in the
open list) fails ``test_every_endpoint``. Each protected endpoint must answer 401 without a key, with
an unknown key and with a revoked key; an owned resource must be 404 for another owner and 2xx for
its owner and for an admin key.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest
import sqlalchemy as sa

from service.kit.auth import create_key, hash_key, is_open_path, revoke_key
from service.kit.settings import Settings
from service.storage.db import Database
from service.storage.models import api_keys, idempotency_keys, runs, sweeps
from tests.service._backends import Databases
from tests.service.conftest import SHORT, assert_problem, make_settings

SWEEP = {"name": "auth", "preset": "gg-free-spin", "overrides": {"duration_s": 300.0},
         "grid": [{"path": "orbit.altitude_m", "values": [3.5e5, 4.0e5]}]}  # fmt: skip


def _app_routes() -> list[tuple[str, str]]:
    """(method, path) of every route of the app, included routers flattened (HEAD aside: it is GET's)."""
    from service.api.app import create_app

    with tempfile.TemporaryDirectory() as tmp:
        app = create_app(Settings(database_url=f"sqlite:///{Path(tmp) / 'unused.db'}", workers=0))
    try:  # FastAPI >= 0.168 keeps included routers as such; this walks into them
        from fastapi.routing import iter_route_contexts

        routes: list[Any] = list(iter_route_contexts(app.routes))
    except ImportError:
        routes = list(app.routes)
    out = set()
    for route in routes:
        methods = getattr(route, "methods", None)  # mounts (static files) have none
        if methods:
            out.update((m, route.path) for m in methods if m != "HEAD")
    assert len(out) > 20, out
    return sorted(out, key=lambda r: (r[1], r[0]))


ROUTES = _app_routes()


@dataclass
class Env:
    http: Any
    db: Database
    keys: dict[str, str]  # a, b (owners), admin, revoked
    ids: dict[str, str]  # the key ids of a, b, admin
    done_run: str  # a succeeded run of a
    sweep: str  # a sweep of a

    def headers(self, who: str | None) -> dict[str, str]:
        return {} if who is None else {"Authorization": f"Bearer {self.keys[who]}"}

    def call(self, who: str | None, method: str, url: str, **kwargs: Any) -> Any:
        headers = {**self.headers(who), **kwargs.pop("headers", {})}
        return self.http.request(method, url, headers=headers, **kwargs)

    def queued_run(self, who: str = "a") -> str:
        r = self.call(who, "POST", "/v1/runs", json=SHORT)
        assert r.status_code == 202, r.text
        return str(r.json()["id"])

    def new_sweep(self, who: str = "a") -> str:
        r = self.call(who, "POST", "/v1/sweeps", json=SWEEP)
        assert r.status_code == 202, r.text
        return str(r.json()["id"])


def _run_queued(db: Database, settings: Settings) -> None:
    """Run every queued run with the real worker function, in this process."""
    from service.jobs.local import LocalQueue
    from service.jobs.process import WorkerContext, process_run

    queue = LocalQueue(db)
    while (job := queue.reserve(0.01)) is not None:
        process_run(WorkerContext(db=db, settings=settings, worker_id="auth-test", queue=queue), job)


@pytest.fixture(scope="module")
def env(databases: Databases) -> Iterator[Env]:
    from fastapi.testclient import TestClient

    from service.api.app import create_app

    settings = make_settings(databases.new())
    db = Database(settings.database_url)
    keys: dict[str, str] = {}
    ids: dict[str, str] = {}
    for who, admin in (("a", False), ("b", False), ("admin", True), ("revoked", False)):
        info, keys[who] = create_key(db, f"test {who}", admin=admin)
        ids[who] = info.id
    assert revoke_key(db, ids["revoked"]) is not None
    with TestClient(create_app(settings, require_workers=False)) as http:
        e = Env(http=http, db=db, keys=keys, ids=ids, done_run="", sweep="")
        e.done_run = e.queued_run()
        _run_queued(db, settings)
        assert e.call("a", "GET", f"/v1/runs/{e.done_run}").json()["state"] == "succeeded"
        e.sweep = e.new_sweep()
        yield e
    db.dispose()


@dataclass(frozen=True)
class Owned:
    """An endpoint on a resource of owner a: ``url(env, fresh)`` (fresh: a new resource, for destructive calls)."""

    url: Callable[[Env, bool], str]
    status: int = 200
    params: dict[str, Any] | None = None


@dataclass(frozen=True)
class Shared:
    """An endpoint that owns nothing (or creates): any valid key gets ``status``."""

    url: str
    status: int = 200
    json: Any = None


@dataclass(frozen=True)
class Listing:
    """A list: owner a's resource is in a's and the admin's answer, not in b's."""

    url: str
    item: Callable[[Env], str]
    field: str


def _run(env: Env, fresh: bool) -> str:
    return env.queued_run() if fresh else env.done_run


def _sweep(env: Env, fresh: bool) -> str:
    return env.new_sweep() if fresh else env.sweep


CASES: dict[tuple[str, str], Owned | Shared | Listing] = {
    ("POST", "/v1/runs"): Shared("/v1/runs", 202, SHORT),
    ("GET", "/v1/runs"): Listing("/v1/runs?page_size=500", lambda e: e.done_run, "runs"),
    ("GET", "/v1/runs/{run_id}"): Owned(lambda e, f: f"/v1/runs/{_run(e, f)}"),
    ("POST", "/v1/runs/{run_id}/cancel"): Owned(lambda e, f: f"/v1/runs/{e.queued_run()}/cancel"),
    ("DELETE", "/v1/runs/{run_id}"): Owned(lambda e, f: f"/v1/runs/{e.queued_run()}", 204),
    ("GET", "/v1/runs/{run_id}/metrics"): Owned(lambda e, f: f"/v1/runs/{e.done_run}/metrics"),
    ("GET", "/v1/runs/{run_id}/events"): Owned(lambda e, f: f"/v1/runs/{e.done_run}/events"),
    ("GET", "/v1/runs/{run_id}/telemetry"): Owned(lambda e, f: f"/v1/runs/{e.done_run}/telemetry"),
    ("POST", "/v1/sweeps"): Shared("/v1/sweeps", 202, SWEEP),
    ("GET", "/v1/sweeps"): Listing("/v1/sweeps?page_size=500", lambda e: e.sweep, "sweeps"),
    ("GET", "/v1/sweeps/{sweep_id}"): Owned(lambda e, f: f"/v1/sweeps/{_sweep(e, f)}"),
    ("GET", "/v1/sweeps/{sweep_id}/runs.csv"): Owned(lambda e, f: f"/v1/sweeps/{_sweep(e, f)}/runs.csv"),
    ("POST", "/v1/sweeps/{sweep_id}/cancel"): Owned(lambda e, f: f"/v1/sweeps/{e.new_sweep()}/cancel"),
    ("GET", "/v1/presets"): Shared("/v1/presets"),
    ("GET", "/v1/presets/{name}"): Shared("/v1/presets/gg-free-spin"),
    ("POST", "/v1/scenarios/validate"): Shared("/v1/scenarios/validate", 200, SHORT),
    ("GET", "/v1/telemetry/channels"): Shared("/v1/telemetry/channels"),
    ("GET", "/dashboard/api/secular"): Shared("/dashboard/api/secular?beta_step_deg=90&theta_step_deg=10"),
    ("GET", "/dashboard/api/capabilities"): Shared("/dashboard/api/capabilities"),
}

# Open whatever the keys: probes, the problem catalog, the API description, the dashboard's pages.
OPEN: dict[tuple[str, str], str] = {
    ("GET", "/"): "/",
    ("GET", "/healthz"): "/healthz",
    ("GET", "/readyz"): "/readyz",
    ("GET", "/problems"): "/problems",
    ("GET", "/problems/{slug}"): "/problems/unauthenticated",
    ("GET", "/v1/openapi.json"): "/v1/openapi.json",
    ("GET", "/v1/docs"): "/v1/docs",
    ("GET", "/docs/oauth2-redirect"): "/docs/oauth2-redirect",
    ("GET", "/runs/{run_id}"): "/runs/run_x",
    ("GET", "/sweeps/{sweep_id}"): "/sweeps/swp_x",
    ("GET", "/analysis/secular"): "/analysis/secular",
    ("GET", "/dashboard"): "/dashboard",
    ("GET", "/dashboard/"): "/dashboard/",
}


def _assert_401(response: Any) -> None:
    assert_problem(response, 401, "unauthenticated")
    assert response.headers["www-authenticate"].startswith("Bearer")


def _refused_without_a_valid_key(env: Env, method: str, url: str, **kwargs: Any) -> None:
    _assert_401(env.call(None, method, url, **kwargs))
    _assert_401(env.call(None, method, url, headers={"Authorization": "Bearer sk_not_a_key"}, **kwargs))
    _assert_401(env.call(None, method, url, headers={"Authorization": f"Basic {env.keys['a']}"}, **kwargs))
    _assert_401(env.call("revoked", method, url, **kwargs))


@pytest.mark.parametrize(("method", "path"), ROUTES, ids=[f"{m} {p}" for m, p in ROUTES])
def test_every_endpoint(env: Env, method: str, path: str) -> None:
    if (method, path) in OPEN:
        assert is_open_path(path)
        headers = {"Accept": "text/html"} if path in ("/", "/runs/{run_id}", "/sweeps/{sweep_id}") else {}
        assert env.call(None, method, OPEN[(method, path)], headers=headers).status_code == 200
        return
    assert not is_open_path(path), f"{method} {path} is served without a key but is not in OPEN"
    case = CASES.get((method, path))
    assert case is not None, f"{method} {path} has no case in CASES: say what a key may do with it"
    if isinstance(case, Shared):
        _refused_without_a_valid_key(env, method, case.url, json=case.json)
        for who in ("a", "b", "admin"):
            r = env.call(who, method, case.url, json=case.json)
            assert r.status_code == case.status, (who, r.text)
    elif isinstance(case, Listing):
        _refused_without_a_valid_key(env, method, case.url)
        item = case.item(env)
        for who, present in (("a", True), ("b", False), ("admin", True)):
            r = env.call(who, method, case.url)
            assert r.status_code == 200, r.text
            assert (item in {x["id"] for x in r.json()[case.field]}) is present, who
    else:
        url = case.url(env, False)
        _refused_without_a_valid_key(env, method, url)
        body = assert_problem(env.call("b", method, url), 404, "not-found")
        assert set(body) <= {"type", "title", "status", "detail", "instance"}  # nothing of the resource
        r = env.call("a", method, url)
        assert r.status_code == case.status, r.text
        r = env.call("admin", method, case.url(env, True))
        assert r.status_code == case.status, r.text


def test_every_case_names_a_route() -> None:
    """A case for a route that no longer exists is a test that tests nothing."""
    assert set(CASES) | set(OPEN) <= set(ROUTES)


def test_unknown_paths_need_a_key_too(env: Env) -> None:
    """Fail closed: only the listed paths are open, not whatever does not match a route."""
    _assert_401(env.call(None, "GET", "/v1/nothing-here"))
    _assert_401(env.call(None, "GET", "/runs/run_x/extra"))
    assert_problem(env.call("a", "GET", "/v1/nothing-here"), 404, "not-found")
    assert env.call(None, "GET", "/dashboard/static/js/api.js").status_code == 200


def test_other_owners_runs_are_invisible_in_every_form(env: Env) -> None:
    """b cannot see a's telemetry as CSV either, nor a sweep member, nor page through a's list."""
    url = f"/v1/runs/{env.done_run}/telemetry"
    assert_problem(env.call("b", "GET", url, params={"format": "csv"}), 404, "not-found")
    assert env.call("a", "GET", url, params={"format": "csv"}).text.startswith("t_s,")
    member = env.call("a", "GET", f"/v1/sweeps/{env.sweep}/runs.csv").text.splitlines()[1].split(",")[1]
    assert_problem(env.call("b", "GET", f"/v1/runs/{member}"), 404, "not-found")
    assert env.call("admin", "GET", f"/v1/runs/{member}").json()["sweep_id"] == env.sweep
    first = env.call("a", "GET", "/v1/runs", params={"page_size": 1}).json()
    assert first["next_page_token"]
    stolen = env.call("b", "GET", "/v1/runs", params={"page_size": 1, "page_token": first["next_page_token"]})
    assert_problem(stolen, 400, "invalid-page-token")
    # Nor a's sweep as a filter of the list, nor a page of a's sweeps.
    assert_problem(env.call("b", "GET", "/v1/runs", params={"sweep_id": env.sweep}), 404, "not-found")
    listed = env.call("admin", "GET", "/v1/runs", params={"sweep_id": env.sweep, "page_size": 500}).json()["runs"]
    assert member in {r["id"] for r in listed} and {r["sweep_id"] for r in listed} == {env.sweep}
    env.new_sweep()
    first = env.call("a", "GET", "/v1/sweeps", params={"page_size": 1}).json()
    assert first["next_page_token"]
    stolen = env.call("b", "GET", "/v1/sweeps", params={"page_size": 1, "page_token": first["next_page_token"]})
    assert_problem(stolen, 400, "invalid-page-token")
    with env.db.read() as conn:
        owners = dict(conn.execute(sa.select(runs.c.id, runs.c.owner)).all())
        sweep_owner = conn.execute(sa.select(sweeps.c.owner).where(sweeps.c.id == env.sweep)).scalar_one()
    assert owners[env.done_run] == env.ids["a"] and owners[member] == env.ids["a"] and sweep_owner == env.ids["a"]


def test_idempotency_keys_are_scoped_per_owner(env: Env) -> None:
    """The same Idempotency-Key from two owners makes two runs; neither replays nor blocks the other."""
    key = {"Idempotency-Key": "shared-key-1"}
    a1 = env.call("a", "POST", "/v1/runs", json=SHORT, headers=key)
    b1 = env.call("b", "POST", "/v1/runs", json={**SHORT, "overrides": {"duration_s": 300.0}}, headers=key)
    assert a1.status_code == b1.status_code == 202, (a1.text, b1.text)
    assert a1.json()["id"] != b1.json()["id"]
    assert "idempotent-replayed" not in b1.headers
    a2 = env.call("a", "POST", "/v1/runs", json=SHORT, headers=key)
    assert a2.headers["idempotent-replayed"] == "true" and a2.json()["id"] == a1.json()["id"]
    b2 = env.call("b", "POST", "/v1/runs", json={**SHORT, "overrides": {"duration_s": 300.0}}, headers=key)
    assert b2.json()["id"] == b1.json()["id"]
    assert_problem(env.call("a", "POST", "/v1/runs", json=SHORT | {"overrides": {}}, headers=key), 422,
                   "idempotency-key-mismatch")  # fmt: skip
    with env.db.read() as conn:
        owners = conn.execute(
            sa.select(idempotency_keys.c.owner).where(idempotency_keys.c.key == "shared-key-1")
        ).scalars()
        assert sorted(owners) == sorted([env.ids["a"], env.ids["b"]])


def test_keys_are_stored_only_as_their_sha256(env: Env) -> None:
    with env.db.read() as conn:
        stored = conn.execute(sa.select(api_keys)).mappings().all()
    text = repr([dict(r) for r in stored])
    for key in env.keys.values():
        assert key.startswith("sk_") and len(key) >= 40
        assert key not in text
        assert hash_key(key) in text


def test_the_first_key_closes_a_running_open_service(client: Any, db: Database) -> None:
    """Open mode serves anyone and records no owner; a key made while it runs closes it at once."""
    r = client.post("/v1/runs", json=SHORT)
    assert r.status_code == 202
    run_id = r.json()["id"]
    with db.read() as conn:
        assert conn.execute(sa.select(runs.c.owner).where(runs.c.id == run_id)).scalar_one() is None
    _, key = create_key(db, "late")
    _assert_401(client.get(f"/v1/runs/{run_id}"))
    other = {"Authorization": f"Bearer {key}"}
    assert_problem(client.get(f"/v1/runs/{run_id}", headers=other), 404, "not-found")  # an open-mode run
    assert client.get("/healthz").status_code == 200
    _, admin = create_key(db, "root", admin=True)
    assert client.get(f"/v1/runs/{run_id}", headers={"Authorization": f"Bearer {admin}"}).status_code == 200


def test_a_database_error_while_checking_the_key_is_a_503(client: Any, monkeypatch: pytest.MonkeyPatch) -> None:
    """The key check runs before any route (and its handlers): a locked database there is still a 503."""
    import sqlite3

    authenticator = client.app.state.spinaxis.authenticator

    def locked(*_args: Any) -> Any:
        raise sqlite3.OperationalError("database is locked")

    monkeypatch.setattr(authenticator, "_first", locked)
    response = client.get("/v1/runs")
    body = assert_problem(response, 503, "database-unavailable")
    assert response.headers["retry-after"] == "1"
    assert "busy" in body["detail"] and "database is locked" not in response.text  # the driver's words stay in the log
    monkeypatch.undo()
    assert client.get("/v1/runs").status_code == 200
