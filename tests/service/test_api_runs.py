"""The runs API against the real app and a migrated SQLite file; runs executed by the worker function."""

from __future__ import annotations

import copy
from collections.abc import Callable
from typing import Any

import numpy as np
import sqlalchemy as sa

from engine.presets import get_preset, preset_names
from engine.run import simulate
from schemas.api import Run, RunList, ScenarioValidation
from schemas.scenario import Scenario
from schemas.telemetry import CHANNELS
from service.kit.settings import Settings
from service.runs import repository
from service.storage.db import Database, utcnow
from service.storage.models import run_attempts, run_events, run_metrics, runs, telemetry_chunks
from tests.service.conftest import SHORT, assert_problem


def _post(client: Any, body: dict[str, Any], **headers: str) -> Any:
    return client.post("/v1/runs", json=body, headers=headers)


def test_post_run_is_accepted_with_location_and_queued_state(client: Any) -> None:
    r = _post(client, SHORT)
    assert r.status_code == 202
    run = Run.model_validate(r.json())
    assert r.headers["location"] == f"/v1/runs/{run.id}"
    assert run.state == "queued" and run.attempt == 0 and run.progress == 0.0
    assert run.preset == "gg-free-spin" and run.overrides == {"duration_s": 600.0}
    assert run.duration_s == 600.0 and run.scenario_name == "gg-free-spin"
    got = client.get(r.headers["location"])
    assert got.status_code == 200
    detail = Run.model_validate(got.json())
    assert detail.id == run.id and detail.state == "queued"
    # The stored scenario is the resolved one: the preset with the override, every default filled in.
    expected = Scenario.model_validate({**get_preset("gg-free-spin"), "duration_s": 600.0})
    assert detail.scenario == expected
    assert got.json()["scenario"] == expected.model_dump(mode="json")


def test_run_lifecycle_progress_and_timestamps(client: Any, run_inline: Callable[[], str | None]) -> None:
    run_id = _post(client, SHORT).json()["id"]
    assert run_inline() == "succeeded"
    run = Run.model_validate(client.get(f"/v1/runs/{run_id}").json())
    assert run.state == "succeeded" and run.attempt == 1 and run.progress == 1.0 and run.sim_time_s == 600.0
    assert run.started_at is not None and run.finished_at is not None
    assert run.created_at <= run.started_at <= run.finished_at
    assert run.error is None
    assert run.telemetry is not None and run.telemetry.samples == 601
    assert run.telemetry.channels == [c.name for c in CHANNELS]


def test_a_stored_run_repeats_exactly(client: Any, run_inline: Callable[[], str | None]) -> None:
    """Repeating a run from its stored scenario gives the same telemetry, bit for bit."""
    body = {"preset": "celestial-scan", "overrides": {"duration_s": 1200.0, "sensors.gyros.noise_deg_s": 0.01,
                                                       "seed": 7}}  # fmt: skip
    first = _post(client, body).json()["id"]
    run_inline()
    scenario = client.get(f"/v1/runs/{first}").json()["scenario"]
    second = _post(client, {"scenario": scenario}).json()["id"]
    run_inline()
    a = client.get(f"/v1/runs/{first}/telemetry", params={"format": "json"}).json()
    b = client.get(f"/v1/runs/{second}/telemetry", params={"format": "json"}).json()
    assert a["t"] == b["t"] and a["data"] == b["data"]
    direct = simulate(Scenario.model_validate(scenario))
    assert np.array_equal(np.asarray(a["data"]["gyro_x"]), direct.telemetry["gyro_x"])


def test_full_scenario_with_overrides(client: Any) -> None:
    scenario = get_preset("sun-acquisition")
    r = _post(client, {"scenario": scenario, "overrides": {"duration_s": 300.0, "name": "short-acq"}})
    assert r.status_code == 202, r.text
    detail = client.get(r.headers["location"]).json()
    assert detail["scenario"]["duration_s"] == 300.0 and detail["scenario_name"] == "short-acq"
    assert detail["preset"] is None


def test_list_runs_cursor_pagination_newest_first(client: Any) -> None:
    ids = [_post(client, SHORT).json()["id"] for _ in range(7)]
    seen: list[str] = []
    token = ""
    pages = 0
    while True:
        r = client.get("/v1/runs", params={"page_size": 3, **({"page_token": token} if token else {})})
        assert r.status_code == 200
        page = RunList.model_validate(r.json())
        assert len(page.runs) <= 3
        assert all(run.scenario is None for run in page.runs)  # the list is light
        seen += [run.id for run in page.runs]
        pages += 1
        token = page.next_page_token
        if not token:
            break
    assert pages == 3
    assert seen == list(reversed(ids))
    # A run created while paging does not disturb the pages already issued.
    first = client.get("/v1/runs", params={"page_size": 3}).json()
    _post(client, SHORT)
    nxt = client.get("/v1/runs", params={"page_size": 3, "page_token": first["next_page_token"]}).json()
    assert [r["id"] for r in nxt["runs"]] == seen[3:6][: len(nxt["runs"])]


def test_list_runs_filter_by_state(client: Any, run_inline: Callable[[], str | None]) -> None:
    done = _post(client, SHORT).json()["id"]
    run_inline()
    queued = _post(client, SHORT).json()["id"]
    cancelled = _post(client, SHORT).json()["id"]
    client.post(f"/v1/runs/{cancelled}/cancel")

    def ids(**params: Any) -> list[str]:
        r = client.get("/v1/runs", params=params)
        assert r.status_code == 200, r.text
        return [run["id"] for run in r.json()["runs"]]

    assert ids(state="succeeded") == [done]
    assert ids(state="queued") == [queued]
    assert ids(state="queued,cancelled") == [cancelled, queued]
    assert ids(state=["cancelled", "succeeded"]) == [cancelled, done]
    assert ids(state="running") == []
    # A token only continues the query it came from.
    token = client.get("/v1/runs", params={"state": "queued,cancelled", "page_size": 1}).json()["next_page_token"]
    assert token
    assert_problem(client.get("/v1/runs", params={"state": "queued", "page_token": token}), 400, "invalid-page-token")
    assert ids(state="cancelled,queued", page_size=1, page_token=token) == [queued]


def test_page_size_is_coerced_and_zero_means_default(client: Any) -> None:
    for _ in range(3):
        _post(client, SHORT)
    assert len(client.get("/v1/runs", params={"page_size": 0}).json()["runs"]) == 3
    r = client.get("/v1/runs", params={"page_size": 100000})
    assert r.status_code == 200 and len(r.json()["runs"]) == 3


def test_cancel_a_queued_run(client: Any, db: Database) -> None:
    run_id = _post(client, SHORT).json()["id"]
    r = client.post(f"/v1/runs/{run_id}/cancel")
    assert r.status_code == 200 and r.json()["state"] == "cancelled" and r.json()["cancel_requested"]
    assert client.post(f"/v1/runs/{run_id}/cancel").status_code == 200  # idempotent
    with db.read() as conn:
        assert repository.next_queued(conn) is None  # no worker will pick it up
    assert_problem(client.get(f"/v1/runs/{run_id}/telemetry"), 409, "results-unavailable")


def test_cancel_a_running_run_asks_its_worker(client: Any, db: Database) -> None:
    run_id = _post(client, SHORT).json()["id"]
    with db.write() as conn:
        assert repository.claim(conn, run_id, 1, "w", utcnow(), 30.0) is not None
    r = client.post(f"/v1/runs/{run_id}/cancel")
    assert r.status_code == 202 and r.json()["state"] == "running" and r.json()["cancel_requested"] is True
    with db.write() as conn:
        renewal = repository.renew(conn, run_id, 1, 0.5, utcnow(), 30.0)
    assert renewal.held and renewal.cancel_requested


def test_cancel_a_finished_run_is_refused(client: Any, run_inline: Callable[[], str | None]) -> None:
    run_id = _post(client, SHORT).json()["id"]
    run_inline()
    body = assert_problem(client.post(f"/v1/runs/{run_id}/cancel"), 409, "run-finished")
    assert body["state"] == "succeeded"


def _rows(db: Database, table: sa.Table, run_id: str) -> int:
    column = table.c.run_id if "run_id" in table.c else table.c.id
    with db.read() as conn:
        return int(conn.execute(sa.select(sa.func.count()).where(column == run_id)).scalar_one())


def test_delete_removes_the_run_and_its_data(client: Any, run_inline: Callable[[], str | None], db: Database) -> None:
    keep = _post(client, SHORT).json()["id"]
    run_inline()
    gone = _post(client, SHORT).json()["id"]
    run_inline()
    tables = (runs, run_attempts, telemetry_chunks, run_metrics, run_events)
    assert all(_rows(db, t, gone) > 0 for t in tables)
    assert client.delete(f"/v1/runs/{gone}").status_code == 204
    assert all(_rows(db, t, gone) == 0 for t in tables)
    assert all(_rows(db, t, keep) > 0 for t in tables)
    assert_problem(client.get(f"/v1/runs/{gone}"), 404, "not-found")
    assert_problem(client.delete(f"/v1/runs/{gone}"), 404, "not-found")


def test_delete_a_queued_run_and_refuse_a_running_one(client: Any, db: Database) -> None:
    queued = _post(client, SHORT).json()["id"]
    assert client.delete(f"/v1/runs/{queued}").status_code == 204
    running = _post(client, SHORT).json()["id"]
    with db.write() as conn:
        repository.claim(conn, running, 1, "w", utcnow(), 30.0)
    assert_problem(client.delete(f"/v1/runs/{running}"), 409, "run-active")
    assert client.get(f"/v1/runs/{running}").json()["state"] == "running"


def test_metrics_and_events(client: Any, run_inline: Callable[[], str | None]) -> None:
    run_id = _post(client, {"preset": "sun-acquisition"}).json()["id"]
    assert_problem(client.get(f"/v1/runs/{run_id}/metrics"), 409, "run-not-finished")
    assert_problem(client.get(f"/v1/runs/{run_id}/events"), 409, "run-not-finished")
    run_inline()
    metrics = client.get(f"/v1/runs/{run_id}/metrics").json()
    direct = simulate(Scenario.model_validate(get_preset("sun-acquisition")))
    assert metrics["run_id"] == run_id
    assert metrics["metrics"]["pulses"] == direct.metrics["pulses"]
    assert metrics["metrics"]["final_pointing_error_deg"] == direct.metrics["final_pointing_error_deg"]
    # Events page through in time order and add up to the engine's list.
    events: list[dict[str, Any]] = []
    token = ""
    while True:
        params: dict[str, Any] = {"page_size": 50, **({"page_token": token} if token else {})}
        page = client.get(f"/v1/runs/{run_id}/events", params=params).json()
        events += page["events"]
        token = page["next_page_token"]
        if not token:
            break
    assert len(events) == len(direct.events) > 50
    assert [e["t_s"] for e in events] == sorted(e["t_s"] for e in direct.events)
    assert sorted(map(repr, events)) == sorted(map(repr, direct.events))
    pulses = client.get(f"/v1/runs/{run_id}/events", params={"type": "thruster_pulse", "page_size": 10000}).json()
    assert pulses["events"] and all(e["type"] == "thruster_pulse" for e in pulses["events"])
    assert len(pulses["events"]) == sum(e["type"] == "thruster_pulse" for e in direct.events)
    window = client.get(f"/v1/runs/{run_id}/events", params={"start_s": 10, "end_s": 20, "page_size": 10000}).json()
    assert all(10 <= e["t_s"] <= 20 for e in window["events"])
    assert len(window["events"]) == sum(10 <= e["t_s"] <= 20 for e in direct.events)


def test_presets_and_validation(client: Any) -> None:
    presets = client.get("/v1/presets").json()["presets"]
    assert [p["name"] for p in presets] == preset_names()
    one = client.get("/v1/presets/celestial-scan").json()
    assert one["scenario"] == Scenario.model_validate(get_preset("celestial-scan")).model_dump(mode="json")
    assert_problem(client.get("/v1/presets/no-such"), 404, "not-found")
    r = client.post("/v1/scenarios/validate", json={"preset": "celestial-scan", "overrides": {"duration_s": 3600}})
    assert r.status_code == 200
    result = ScenarioValidation.model_validate(r.json())
    assert result.valid and result.scenario.duration_s == 3600.0 and result.telemetry_samples == 3601
    before = client.get("/v1/runs").json()["runs"]
    assert before == []  # validating does not create runs


def test_channel_catalog(client: Any) -> None:
    channels = client.get("/v1/telemetry/channels").json()["channels"]
    assert [(c["name"], c["unit"], c["column"]) for c in channels] == [(c.name, c.ucum, c.column) for c in CHANNELS]


def test_health_and_readiness_without_workers(client: Any, settings: Any) -> None:
    assert client.get("/healthz").json()["status"] == "ok"
    r = client.get("/readyz")
    assert r.status_code == 200 and r.json()["checks"]["database"]["ok"]

    from fastapi.testclient import TestClient

    from service.api.app import create_app

    strict = TestClient(create_app(settings, require_workers=True))
    body = assert_problem(strict.get("/readyz"), 503, "not-ready")
    assert body["checks"]["workers"] == {"ok": False, "alive": 0, "busy": 0}


def test_readiness_fails_on_an_unmigrated_database(databases: Any, settings: Any) -> None:
    from fastapi.testclient import TestClient

    from service.api.app import create_app

    empty = settings.model_copy(update={"database_url": databases.new(migrated=False)})
    body = assert_problem(TestClient(create_app(empty, require_workers=False)).get("/readyz"), 503, "not-ready")
    assert body["checks"]["database"]["ok"] is False


def test_an_unmigrated_database_answers_503_naming_the_migration_not_500(databases: Any, settings: Any) -> None:
    from fastapi.testclient import TestClient

    from service.api.app import create_app
    from service.storage.db import head_revision, upgrade

    url = databases.new(migrated=False)
    http = TestClient(create_app(settings.model_copy(update={"database_url": url}), require_workers=False))
    for response in (http.get("/v1/runs"), http.post("/v1/runs", json={"preset": "gg-free-spin"})):
        body = assert_problem(response, 503, "not-ready")
        assert "spinaxis db upgrade" in body["detail"] and head_revision() in body["detail"]
    upgrade(url)
    assert http.get("/v1/runs").status_code == 200


def test_openapi_documents_the_api(client: Any) -> None:
    doc = client.get("/v1/openapi.json").json()
    paths = doc["paths"]
    for path in ("/v1/runs", "/v1/runs/{run_id}", "/v1/runs/{run_id}/cancel", "/v1/runs/{run_id}/telemetry",
                 "/v1/runs/{run_id}/metrics", "/v1/runs/{run_id}/events", "/v1/presets", "/v1/presets/{name}",
                 "/v1/scenarios/validate", "/v1/telemetry/channels", "/healthz", "/readyz"):  # fmt: skip
        assert path in paths, path
    post = paths["/v1/runs"]["post"]
    assert post["operationId"] == "create_run"
    body = post["requestBody"]["content"]["application/json"]
    assert body["schema"] == {"$ref": "#/components/schemas/RunCreate"} and body["examples"]
    assert "Scenario" in doc["components"]["schemas"] and "Problem" in doc["components"]["schemas"]
    assert "application/problem+json" in post["responses"]["422"]["content"]
    assert "HTTPValidationError" not in str(doc)
    kinds = client.get("/problems").json()["problems"]
    assert {"/problems/validation-error", "/problems/not-found", "/problems/idempotency-conflict"} <= {
        k["type"] for k in kinds
    }
    assert client.get("/problems/run-not-finished").json()["status"] == 409


def test_post_does_not_mutate_presets(client: Any) -> None:
    before = copy.deepcopy(get_preset("gg-free-spin"))
    _post(client, {"preset": "gg-free-spin", "overrides": {"orbit.altitude_m": 500000.0, "duration_s": 600.0}})
    assert get_preset("gg-free-spin") == before


def test_the_fast_run_read_matches_the_general_view(
    client: Any, run_inline: Callable[[], str | None], db: Database
) -> None:
    """GET /v1/runs/{id} (service.runs.fastread) gives exactly run_document's document, in every state."""
    import json

    from service.runs.document import run_document
    from service.runs.fastread import RunReader

    done = _post(client, SHORT).json()["id"]
    run_inline()
    failed = _post(client, {"preset": "sun-acquisition", "overrides": {"max_rate_deg_s": 0.5}}).json()["id"]
    run_inline()
    running = _post(client, {"scenario": get_preset("gg-free-spin")}).json()["id"]
    with db.write() as conn:
        repository.claim(conn, running, 1, "w", utcnow(), 30.0)
        repository.renew(conn, running, 1, 0.37, utcnow(), 30.0)
    cancelled = _post(client, SHORT).json()["id"]
    client.post(f"/v1/runs/{cancelled}/cancel")
    queued = _post(client, SHORT).json()["id"]
    reader = RunReader(db.engine)
    for run_id in (done, failed, running, cancelled, queued):
        with db.read() as conn:
            row = repository.get_run(conn, run_id)
        assert row is not None
        expected = json.loads(run_document(row, with_scenario=True).model_dump_json(warnings=False))
        assert json.loads(reader.document(run_id) or "null") == expected, run_id
        assert client.get(f"/v1/runs/{run_id}").json() == expected
        Run.model_validate(expected)
        summary = json.loads(reader.document(run_id, with_scenario=False) or "null")
        assert summary == json.loads(run_document(row, with_scenario=False).model_dump_json(warnings=False))
        assert summary["scenario"] is None and expected["scenario"] is not None
    assert reader.document("run_00000000000000000000000000") is None


def test_the_app_closes_the_database_it_opened_and_only_that(settings: Settings, db: Database) -> None:
    """Shutting the app down closes the pooled connections of the database it opened (each test's
    app left one open per database until the garbage collector came: a PostgreSQL server ran out of
    connections under the parallel suite), and leaves a database passed in to its owner."""
    from fastapi.testclient import TestClient

    from service.api.app import create_app

    own = create_app(settings, require_workers=False)
    with TestClient(own) as c:
        assert c.get("/v1/runs").status_code == 200
        assert own.state.spinaxis.db.engine.pool.checkedin() >= 1
    assert own.state.spinaxis.db.engine.pool.checkedin() == 0
    with TestClient(create_app(settings, db=db, require_workers=False)) as c:
        assert c.get("/v1/runs").status_code == 200
    assert db.engine.pool.checkedin() >= 1
