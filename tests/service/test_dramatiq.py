"""Dramatiq over Redis for real: an API process, two ``spinaxis worker`` processes, Redis and PostgreSQL.

A worker is SIGKILLed in the middle of a long run: its lease expires, the other worker's reconciler
re-queues the run, and it finishes exactly once (one stored result, no duplicate rows). Skipped
where Redis or PostgreSQL is absent. Each test session uses its own Redis namespace.
"""

from __future__ import annotations

import json
import os
import secrets
import signal
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import sqlalchemy as sa

from service.kit.settings import Settings
from service.storage.db import Database
from service.storage.models import run_attempts, run_events, run_metrics, runs, telemetry_chunks, workers
from tests.conftest import wait_for
from tests.service._backends import REDIS_URL, PostgresServer, redis_missing
from tests.service.conftest import SHORT, long_run, make_settings
from tests.service.test_serve import serve


@pytest.fixture(scope="module")
def redis_namespace() -> Iterator[str]:
    missing = redis_missing()
    if missing is not None:
        pytest.skip(f"Redis needed: {missing}")
    import redis

    namespace = f"spinaxis-test-{secrets.token_hex(4)}"
    yield namespace
    client = redis.Redis.from_url(REDIS_URL)
    keys = list(client.scan_iter(match=f"{namespace}*"))
    if keys:
        client.delete(*keys)
    client.close()


def test_time_limit_follows_the_duration_with_a_cap() -> None:
    from service.jobs.process import time_limit_s

    settings = Settings(run_time_limit_base_s=60, run_time_limit_per_sim_s=0.001, run_time_limit_cap_s=600)
    assert time_limit_s(settings, 12000.0) == pytest.approx(72.0)
    assert time_limit_s(settings, 1e9) == 600.0


def test_broker_retries_only_infrastructure_errors() -> None:
    import sqlalchemy.exc

    from service.jobs.dramatiq_backend import infra_only

    retry = infra_only(2)
    assert retry(0, OSError("connection reset"))
    assert retry(1, sqlalchemy.exc.OperationalError("SELECT 1", {}, Exception("server closed")))
    assert not retry(2, OSError("again"))  # bounded
    assert not retry(0, ValueError("diverged"))
    assert not retry(0, ZeroDivisionError())


def test_messages_carry_only_ids_and_the_attempt(redis_namespace: str, databases: Any) -> None:
    import json

    import redis

    from service.jobs.dramatiq_backend import DramatiqQueue
    from service.jobs.queue import Job

    url = databases.new()
    settings = make_settings(url, redis_url=REDIS_URL, redis_namespace=f"{redis_namespace}-unit")
    from fastapi.testclient import TestClient

    from service.api.app import create_app

    db = Database(url)
    queue = DramatiqQueue(settings, db)
    client = TestClient(create_app(settings, queue=queue, require_workers=False))
    run_id = client.post("/v1/runs", json=SHORT).json()["id"]  # the API enqueues after the commit
    queue.enqueue(Job(run_id, 1))
    r = redis.Redis.from_url(REDIS_URL)
    key = f"{settings.redis_namespace}:{settings.dramatiq_queue_name}.msgs"
    messages = [json.loads(m) for m in r.hvals(key)]
    r.delete(*r.keys(f"{settings.redis_namespace}*"))
    r.close()
    queue.close()
    db.dispose()
    assert len(messages) == 2
    for m in messages:
        assert m["actor_name"] == "process_run"
        assert m["args"] == [run_id, 1] and m["kwargs"] == {}
        # The worker enforces the run's own limit; the broker's is a backstop past the cap.
        assert m["options"]["time_limit"] == int((settings.run_time_limit_cap_s + 60.0) * 1000)


def test_queued_runs_that_no_message_names_are_sent_again(redis_namespace: str, databases: Any) -> None:
    """Redis keeps nothing here: after it restarts (its keys gone) the runs still queued in the
    database are sent again once they are older than the setting; runs that a message (plain or
    group) still names, and runs queued more recently, are not."""
    import datetime as dt

    import redis

    from service.jobs.dramatiq_backend import DramatiqQueue
    from service.jobs.queue import Job
    from service.storage.db import utcnow

    url = databases.new()
    settings = make_settings(url, redis_url=REDIS_URL, redis_namespace=f"{redis_namespace}-redeliver")
    from fastapi.testclient import TestClient

    from service.api.app import create_app

    db = Database(url)
    queue = DramatiqQueue(settings, db)
    r = redis.Redis.from_url(REDIS_URL)
    key = f"{settings.redis_namespace}:{settings.dramatiq_queue_name}.msgs"

    def named() -> list[str]:
        return sorted(json.loads(m)["args"][0] for m in r.hvals(key))

    def age(run_ids: list[str], seconds: float) -> None:
        with db.write() as conn:
            conn.execute(
                runs.update().where(runs.c.id.in_(run_ids)).values(updated_at=utcnow() - dt.timedelta(seconds=seconds))
            )

    try:
        client = TestClient(create_app(settings, queue=queue, require_workers=False))
        lost = sorted(client.post("/v1/runs", json=SHORT).json()["id"] for _ in range(2))
        assert named() == lost
        r.delete(*r.keys(f"{settings.redis_namespace}*"))  # Redis restarted
        fresh = client.post("/v1/runs", json=SHORT).json()["id"]
        r.delete(*r.keys(f"{settings.redis_namespace}*"))
        grouped = sorted(client.post("/v1/runs", json=SHORT).json()["id"] for _ in range(2))
        r.delete(*r.keys(f"{settings.redis_namespace}*"))
        queue.enqueue_group([Job(grouped[0], 1), Job(grouped[1], 1)])  # one message names both
        age([*lost, *grouped], 120.0)
        age([fresh], 10.0)

        sent = queue.redeliver_stranded(60.0, page_size=1)  # every page of the backlog, not the first
        assert sorted((j.run_id, j.attempt) for j in sent) == [(i, 1) for i in lost]
        assert sorted(named()) == sorted([grouped[0], *lost])
        assert queue.redeliver_stranded(60.0) == []  # each is named now
        assert [j.run_id for j in queue.redeliver_stranded(5.0)] == [fresh]
    finally:
        keys = r.keys(f"{settings.redis_namespace}*")
        if keys:
            r.delete(*keys)
        r.close()
        queue.close()
        db.dispose()


def test_runs_left_without_messages_by_a_redis_restart_still_run(
    tmp_path: Path, postgres_server: PostgresServer, redis_namespace: str
) -> None:
    """The API keeps running while Redis loses its messages: a worker started afterwards runs the
    queued runs anyway (its reconciler sends them again), each exactly once."""
    import redis

    url = postgres_server.create()
    namespace = f"{redis_namespace}-restart"
    env = _env(url, namespace, SPINAXIS_DRAMATIQ_REDELIVER_AFTER_S="2")
    api_env = {k: v for k, v in env.items() if k.startswith("SPINAXIS_") and k != "SPINAXIS_DATABASE_URL"}
    db = Database(url)
    r = redis.Redis.from_url(REDIS_URL)
    worker = None
    try:
        with serve(url, 0, tmp_path, **api_env) as (client, _api):
            ids = [client.post("/v1/runs", json=SHORT).json()["id"] for _ in range(3)]
            keys = r.keys(f"{namespace}:*")
            assert keys  # the messages were sent
            r.delete(*keys)  # ... and Redis lost them
            worker = _worker(env, tmp_path / "worker.log")
            wait_for(lambda: all(client.get(f"/v1/runs/{i}").json()["state"] == "succeeded" for i in ids),
                     timeout_s=120, interval_s=0.2)  # fmt: skip
            with db.read() as conn:
                attempts = conn.execute(
                    sa.select(run_attempts.c.run_id, run_attempts.c.outcome).where(run_attempts.c.run_id.in_(ids))
                ).all()
            assert sorted(attempts) == sorted((i, "succeeded") for i in ids)
    finally:
        if worker is not None:
            _stop(worker)
        r.close()
        db.dispose()


def _worker(env: dict[str, str], log: Path) -> subprocess.Popen[bytes]:
    out = log.open("wb")
    return subprocess.Popen(
        [sys.executable, "-m", "service.cli.main", "worker", "--processes", "1", "--threads", "1"],
        env=env, stdout=out, stderr=subprocess.STDOUT, start_new_session=True,
    )  # fmt: skip


def _env(url: str, redis_namespace: str, **extra: str) -> dict[str, str]:
    return {
        **{k: v for k, v in os.environ.items() if not k.startswith("SPINAXIS_")},
        "SPINAXIS_DATABASE_URL": url,
        "SPINAXIS_QUEUE": "dramatiq",
        "SPINAXIS_REDIS_URL": REDIS_URL,
        "SPINAXIS_REDIS_NAMESPACE": redis_namespace,
        "SPINAXIS_LEASE_S": "3",
        "SPINAXIS_HEARTBEAT_S": "0.2",
        "SPINAXIS_RECONCILE_S": "0.5",
        "SPINAXIS_MAX_DURATION_S": "5e6",
        **extra,
    }


def _idle_workers(db: Database) -> int:
    with db.read() as conn:
        return len(conn.execute(sa.select(workers.c.id).where(workers.c.state == "idle")).all())


def _stop(process: subprocess.Popen[bytes]) -> None:
    if process.poll() is None:
        process.send_signal(signal.SIGTERM)
        try:
            process.wait(timeout=30)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)  # its own session: only the processes it started
            process.wait(timeout=10)


def test_api_and_two_workers_a_sigkilled_worker_run_finishes_once(
    tmp_path: Path, postgres_server: PostgresServer, redis_namespace: str
) -> None:
    url = postgres_server.create()
    env = _env(url, redis_namespace)
    api_env = {k: v for k, v in env.items() if k.startswith("SPINAXIS_") and k != "SPINAXIS_DATABASE_URL"}
    procs = [_worker(env, tmp_path / f"worker{i}.log") for i in (1, 2)]
    db = Database(url)
    try:
        with serve(url, 0, tmp_path, **api_env) as (client, _api):
            wait_for(lambda: _idle_workers(db) >= 2, timeout_s=120, interval_s=0.2)
            short = [client.post("/v1/runs", json=SHORT).json()["id"] for _ in range(4)]
            long_id = client.post("/v1/runs", json=long_run(4.0e6)).json()["id"]
            wait_for(lambda: all(client.get(f"/v1/runs/{i}").json()["state"] == "succeeded" for i in short),
                     timeout_s=120, interval_s=0.1)  # fmt: skip
            wait_for(lambda: client.get(f"/v1/runs/{long_id}").json()["progress"] > 0.05, timeout_s=60)
            with db.read() as conn:
                holder = conn.execute(sa.text("SELECT worker_id FROM runs WHERE id = :i"), {"i": long_id}).scalar_one()
                pid = conn.execute(sa.select(workers.c.pid).where(workers.c.id == holder)).scalar_one()
            os.kill(int(pid), signal.SIGKILL)
            doc = wait_for(
                lambda: (d := client.get(f"/v1/runs/{long_id}").json())["state"] in ("succeeded", "failed") and d,
                timeout_s=120, interval_s=0.1,
            )  # fmt: skip
            assert doc["state"] == "succeeded", doc
            assert doc["attempt"] == 2 and doc["telemetry"]["samples"] == 40001
            with db.read() as conn:
                attempts = conn.execute(
                    sa.select(run_attempts.c.attempt, run_attempts.c.outcome, run_attempts.c.worker_id)
                    .where(run_attempts.c.run_id == long_id).order_by(run_attempts.c.attempt)
                ).all()  # fmt: skip
                metrics_rows = conn.execute(
                    sa.select(sa.func.count()).select_from(run_metrics).where(run_metrics.c.run_id == long_id)
                ).scalar_one()
                chunks = conn.execute(
                    sa.select(telemetry_chunks.c.channel, sa.func.count(), sa.func.sum(telemetry_chunks.c.n))
                    .where(telemetry_chunks.c.run_id == long_id).group_by(telemetry_chunks.c.channel)
                ).all()  # fmt: skip
                events = conn.execute(
                    sa.select(sa.func.count(), sa.func.count(sa.distinct(run_events.c.seq)))
                    .where(run_events.c.run_id == long_id)
                ).one()  # fmt: skip
            assert [(a, o) for a, o, _ in attempts] == [(1, "lost"), (2, "succeeded")]
            assert attempts[0][2] != attempts[1][2]  # the other worker finished it
            assert metrics_rows == 1
            assert chunks and all(total == 40001 for _, _, total in chunks)
            assert events[0] == events[1]
            # Redelivery of the dead worker's message later is harmless: its attempt can no longer claim.
            doc_again = client.get(f"/v1/runs/{long_id}").json()
            assert doc_again["attempt"] == 2 and doc_again["state"] == "succeeded"
    finally:
        for p in procs:
            _stop(p)
        db.dispose()


def test_a_sweep_is_one_message_per_group_and_a_sigkilled_group_finishes_once(
    tmp_path: Path, postgres_server: PostgresServer, redis_namespace: str
) -> None:
    """Two groups of three long members on two workers; the worker of one group is SIGKILLed."""
    import redis

    url = postgres_server.create()
    namespace = f"{redis_namespace}-groups"
    # Long members have large event buffers (80 MB each): a budget that takes three of them. One
    # engine thread a worker: a group's members run one after another, so the kill finds one mid-run.
    env = _env(
        url, namespace, SPINAXIS_SWEEP_BATCH_MEMBERS="3", SPINAXIS_SWEEP_BATCH_BYTES=str(2**30), NUMBA_NUM_THREADS="1"
    )
    api_env = {k: v for k, v in env.items() if k.startswith("SPINAXIS_") and k != "SPINAXIS_DATABASE_URL"}
    sweep = {"name": "groups", **long_run(3.0e6), "grid": [{"path": "initial.roll_deg", "values": [0, 1, 2, 3, 4, 5]}]}
    db = Database(url)
    procs: list[subprocess.Popen[bytes]] = []
    r = redis.Redis.from_url(REDIS_URL)
    try:
        with serve(url, 0, tmp_path, **api_env) as (client, _api):
            sweep_id = client.post("/v1/sweeps", json=sweep).json()["id"]
            key = f"{namespace}:{Settings().dramatiq_queue_name}.msgs"
            messages = [json.loads(m) for m in r.hvals(key)]
            assert len(messages) == 2  # not six
            assert sorted(len(m["kwargs"]["group"]) for m in messages) == [2, 2]
            procs = [_worker(env, tmp_path / f"worker{i}.log") for i in (1, 2)]

            def members() -> list[dict[str, Any]]:
                with db.read() as conn:
                    rows = conn.execute(
                        sa.select(runs.c.state).where(runs.c.sweep_id == sweep_id).order_by(runs.c.member_index)
                    )
                    return [dict(m) for m in rows.mappings()]

            wait_for(lambda: sum(m["state"] == "running" for m in members()) == 6, timeout_s=120, interval_s=0.2)
            with db.read() as conn:
                # The worker that claimed last is killed: its group has only just started (a worker
                # stores each member as it finishes, so the first group may already be partly stored).
                holders = conn.execute(sa.text(
                    "SELECT worker_id FROM runs WHERE sweep_id = :s GROUP BY worker_id ORDER BY max(started_at) DESC"),
                    {"s": sweep_id}).scalars().all()  # fmt: skip
                assert len(holders) == 2  # a group on each worker

            def pid_of(worker_id: str) -> int | None:
                with db.read() as conn:
                    return conn.execute(sa.select(workers.c.pid).where(workers.c.id == worker_id)).scalar_one_or_none()

            os.kill(int(wait_for(lambda: pid_of(holders[0]), timeout_s=30, interval_s=0.1)), signal.SIGKILL)

            def finished() -> list[str] | None:
                states = [m["state"] for m in members()]
                return states if all(s in ("succeeded", "failed") for s in states) else None

            assert wait_for(finished, timeout_s=180, interval_s=0.2) == ["succeeded"] * 6
            with db.read() as conn:
                rows = conn.execute(sa.text(
                    "SELECT r.id, r.worker_id, r.attempt, (SELECT count(*) FROM run_metrics m WHERE m.run_id = r.id)"
                    " FROM runs r WHERE r.sweep_id = :s"), {"s": sweep_id}).all()  # fmt: skip
            assert all(n == 1 for *_, n in rows)  # each stored once
            # A member the killed worker finished before it died is stored (attempt 1); the rest of its
            # group was re-queued (attempt 2) and finished by the other worker.
            stored_first = [a for _, w, a, _ in rows if w == holders[0]]
            assert all(a == 1 for a in stored_first) and len(stored_first) < 3
            assert sorted(a for _, _, a, _ in rows) == [1] * (3 + len(stored_first)) + [2] * (3 - len(stored_first))
            assert {w for _, w, a, _ in rows if a == 2} == {holders[1]}
    finally:
        for p in procs:
            _stop(p)
        keys = list(r.scan_iter(match=f"{namespace}*"))
        if keys:
            r.delete(*keys)
        r.close()
        db.dispose()
