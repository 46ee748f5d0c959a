"""Idempotency-Key on POST /v1/runs: replay, mismatch (422), in flight (409), races, expiry."""

from __future__ import annotations

import datetime as dt
import json
import threading
from typing import Any

import pytest
import sqlalchemy as sa

from service.kit.idempotency import IdempotencyStore, KeyScope, StoredResponse, request_hash
from service.kit.problems import ProblemError
from service.storage.db import Database, utcnow
from service.storage.models import idempotency_keys, runs
from tests.service.conftest import SHORT, assert_problem


def _count_runs(db: Database) -> int:
    with db.read() as conn:
        return int(conn.execute(sa.select(sa.func.count()).select_from(runs)).scalar_one())


def test_same_key_same_body_replays_the_first_response(client: Any, db: Database) -> None:
    first = client.post("/v1/runs", json=SHORT, headers={"Idempotency-Key": "k-1"})
    assert first.status_code == 202 and "idempotent-replayed" not in first.headers
    # The same document in other formatting and key order is the same body.
    text = json.dumps({"overrides": {"duration_s": 600.0}, "preset": "gg-free-spin"}, indent=3)
    again = client.post("/v1/runs", content=text, headers={"Idempotency-Key": "k-1",
                                                          "content-type": "application/json"})  # fmt: skip
    assert again.status_code == 202
    assert again.headers["idempotent-replayed"] == "true"
    assert again.headers["location"] == first.headers["location"]
    assert again.json() == first.json()
    assert _count_runs(db) == 1
    other = client.post("/v1/runs", json=SHORT, headers={"Idempotency-Key": "k-2"})
    assert other.json()["id"] != first.json()["id"] and _count_runs(db) == 2
    plain = client.post("/v1/runs", json=SHORT)
    assert plain.json()["id"] not in (first.json()["id"], other.json()["id"]) and _count_runs(db) == 3


def test_same_key_different_body_is_refused(client: Any, db: Database) -> None:
    client.post("/v1/runs", json=SHORT, headers={"Idempotency-Key": "k"})
    body = {"preset": "gg-free-spin", "overrides": {"duration_s": 1200.0}}
    assert_problem(
        client.post("/v1/runs", json=body, headers={"Idempotency-Key": "k"}), 422, "idempotency-key-mismatch"
    )
    assert _count_runs(db) == 1


def test_same_key_while_the_first_is_in_flight_conflicts(client: Any, db: Database, settings: Any) -> None:
    store = IdempotencyStore(db, ttl_s=settings.idempotency_ttl_s, in_flight_s=settings.idempotency_in_flight_s)
    scope = KeyScope("busy", "POST", "/v1/runs")
    assert store.begin(scope, request_hash(SHORT)) is None  # another request now owns the key
    r = client.post("/v1/runs", json=SHORT, headers={"Idempotency-Key": "busy"})
    assert_problem(r, 409, "idempotency-conflict")
    assert r.headers["retry-after"] == "1"
    assert _count_runs(db) == 0


def test_an_abandoned_in_flight_key_is_taken_over(client: Any, db: Database, settings: Any) -> None:
    store = IdempotencyStore(db, ttl_s=settings.idempotency_ttl_s, in_flight_s=settings.idempotency_in_flight_s)
    assert store.begin(KeyScope("dead", "POST", "/v1/runs"), request_hash(SHORT)) is None
    with db.write() as conn:
        conn.execute(idempotency_keys.update().values(created_at=utcnow() - dt.timedelta(seconds=600)))
    r = client.post("/v1/runs", json=SHORT, headers={"Idempotency-Key": "dead"})
    assert r.status_code == 202 and _count_runs(db) == 1
    assert client.post("/v1/runs", json=SHORT, headers={"Idempotency-Key": "dead"}).json()["id"] == r.json()["id"]


def test_expired_keys_are_pruned(client: Any, db: Database) -> None:
    first = client.post("/v1/runs", json=SHORT, headers={"Idempotency-Key": "old"}).json()["id"]
    with db.write() as conn:
        conn.execute(idempotency_keys.update().values(created_at=utcnow() - dt.timedelta(days=2)))
    second = client.post("/v1/runs", json=SHORT, headers={"Idempotency-Key": "old"}).json()["id"]
    assert second != first and _count_runs(db) == 2


def test_refused_requests_do_not_consume_the_key(client: Any, db: Database) -> None:
    bad = {"preset": "gg-free-spin", "overrides": {"duration_s": -5}}
    assert_problem(client.post("/v1/runs", json=bad, headers={"Idempotency-Key": "k"}), 422, "validation-error")
    r = client.post("/v1/runs", json=SHORT, headers={"Idempotency-Key": "k"})
    assert r.status_code == 202 and "idempotent-replayed" not in r.headers
    with db.read() as conn:
        assert conn.execute(sa.select(idempotency_keys.c.state)).scalar_one() == "done"


def test_concurrent_requests_with_one_key_create_one_run(client: Any, db: Database) -> None:
    results: list[Any] = []
    barrier = threading.Barrier(8)

    def post() -> None:
        barrier.wait()
        results.append(client.post("/v1/runs", json=SHORT, headers={"Idempotency-Key": "race"}))

    threads = [threading.Thread(target=post) for _ in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert _count_runs(db) == 1
    accepted = [r for r in results if r.status_code == 202]
    assert accepted and {r.json()["id"] for r in accepted} == {accepted[0].json()["id"]}
    for r in results:
        if r.status_code != 202:
            assert_problem(r, 409, "idempotency-conflict")


def test_a_key_whose_run_was_deleted_makes_a_new_run(client: Any, db: Database) -> None:
    """A replay would point at a run that is gone: the key is free again, and the retry makes one run."""
    first = client.post("/v1/runs", json=SHORT, headers={"Idempotency-Key": "gone"})
    assert client.delete(first.headers["location"]).status_code == 204
    again = client.post("/v1/runs", json=SHORT, headers={"Idempotency-Key": "gone"})
    assert again.status_code == 202 and "idempotent-replayed" not in again.headers
    assert again.json()["id"] != first.json()["id"] and _count_runs(db) == 1
    assert client.get(again.headers["location"]).status_code == 200
    replay = client.post("/v1/runs", json=SHORT, headers={"Idempotency-Key": "gone"})
    assert replay.headers["idempotent-replayed"] == "true" and replay.json()["id"] == again.json()["id"]
    other = {"preset": "gg-free-spin", "overrides": {"duration_s": 1200.0}}
    assert_problem(
        client.post("/v1/runs", json=other, headers={"Idempotency-Key": "gone"}), 422, "idempotency-key-mismatch"
    )


def test_replays_are_stable_after_the_run_changes(client: Any, run_inline: Any) -> None:
    first = client.post("/v1/runs", json=SHORT, headers={"Idempotency-Key": "stable"})
    run_inline()
    replay = client.post("/v1/runs", json=SHORT, headers={"Idempotency-Key": "stable"})
    assert replay.json() == first.json() and replay.json()["state"] == "queued"  # the first response, as sent
    assert client.get(first.headers["location"]).json()["state"] == "succeeded"


def test_a_key_the_database_would_not_free_is_freed_once_it_is_back(db: Database, monkeypatch: Any) -> None:
    import time

    store = IdempotencyStore(db, ttl_s=3600, in_flight_s=30)
    scope = KeyScope(key="outage-1", method="POST", path="/v1/runs")
    assert store.begin(scope, request_hash({"preset": "gg-free-spin"})) is None  # in flight now
    real = store._abandon
    calls: list[int] = []

    def refused_twice(s: KeyScope, before: dt.datetime) -> None:
        calls.append(1)
        if len(calls) <= 2:
            raise sa.exc.OperationalError("DELETE", {}, Exception("database is locked"))
        real(s, before)

    monkeypatch.setattr(store, "_abandon", refused_twice)
    store.abandon(scope)  # does not raise: the request's own error is what the client must see

    def rows() -> int:
        with db.read() as conn:
            return len(conn.execute(sa.select(idempotency_keys.c.key).where(scope.where())).all())

    deadline = time.monotonic() + 10
    while rows() and time.monotonic() < deadline:
        time.sleep(0.1)
    assert rows() == 0 and len(calls) == 3
    assert store.begin(scope, request_hash({"preset": "gg-free-spin"})) is None  # the retry owns the key


def test_a_late_release_never_frees_a_key_a_retry_took_over(db: Database) -> None:
    store = IdempotencyStore(db, ttl_s=3600, in_flight_s=30)
    scope = KeyScope(key="outage-2", method="POST", path="/v1/runs")
    digest = request_hash({"preset": "gg-free-spin"})
    assert store.begin(scope, digest) is None
    before = utcnow()
    with db.write() as conn:  # the first claim went stale; a retry takes the key over now
        conn.execute(
            idempotency_keys.update().where(scope.where()).values(created_at=before - dt.timedelta(seconds=60))
        )
    assert store.begin(scope, digest) is None
    store._abandon(scope, before)  # the first request's release, arriving late
    with db.read() as conn:
        rows = conn.execute(sa.select(idempotency_keys.c.state).where(scope.where())).all()
    assert [r.state for r in rows] == ["in_flight"]  # still the retry's


def test_a_request_that_lost_its_key_to_a_retry_creates_nothing(db: Database) -> None:
    """A request slower than the in-flight limit loses its key to the client's retry: its completion
    is refused (409, its transaction rolled back) and its release leaves the retry's claim alone."""
    store = IdempotencyStore(db, ttl_s=3600, in_flight_s=30)
    body = {"preset": "gg-free-spin"}
    slow, stored = store.begin_request("slow-1", "POST", "/v1/runs", "", body)
    assert stored is None and slow is not None and slow.claimed_at is not None
    with db.write() as conn:  # its claim goes stale; the retry takes the key over
        conn.execute(
            idempotency_keys.update().where(slow.where()).values(created_at=utcnow() - dt.timedelta(seconds=60))
        )
    retry, stored = store.begin_request("slow-1", "POST", "/v1/runs", "", body)
    assert stored is None and retry is not None and retry.claimed_at != slow.claimed_at

    response = StoredResponse(202, '{"id": "run_slow"}', {"Location": "/v1/runs/run_slow"})
    with pytest.raises(ProblemError) as refused:
        with db.write() as conn:
            # what the slow request created in its transaction, rolled back with it
            conn.execute(
                idempotency_keys.insert().values(
                    key="witness",
                    method="POST",
                    path="/v1/runs",
                    owner="",
                    request_hash="-",
                    state="in_flight",
                    created_at=utcnow(),
                )
            )
            store.complete(conn, slow, response)
    assert refused.value.slug == "idempotency-conflict"
    store.abandon(slow)  # what the service does after the refusal
    with db.read() as conn:
        assert conn.execute(sa.select(idempotency_keys.c.state).where(retry.where())).scalar_one() == "in_flight"
        assert conn.execute(sa.select(idempotency_keys.c.key).where(idempotency_keys.c.key == "witness")).all() == []
    with db.write() as conn:
        store.complete(conn, retry, StoredResponse(202, '{"id": "run_retry"}', {}))
    assert store.begin(retry, request_hash(body)) == StoredResponse(202, '{"id": "run_retry"}', {})


def test_the_openapi_bounds_of_the_key_are_the_ones_the_service_enforces(client) -> None:
    """A generated client validating against the document accepts exactly the keys the API accepts."""
    import re

    from service.kit.idempotency import check_key
    from service.kit.problems import ProblemError

    params = client.get("/v1/openapi.json").json()["paths"]["/v1/runs"]["post"]["parameters"]
    schema = next(p for p in params if p["name"] == "Idempotency-Key")["schema"]
    pattern = re.compile(schema["pattern"])
    for key in ["a", "x" * 255, "x" * 256, " a", "a ", "a b", "é", "k\t", "9f1c-uuid", "", "~" * 2]:
        documented = schema["minLength"] <= len(key) <= schema["maxLength"] and pattern.search(key) is not None
        try:
            check_key(key)
            accepted = True
        except ProblemError:
            accepted = False
        assert documented == accepted, key
