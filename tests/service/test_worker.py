"""The worker function on real scenarios: claims, fencing, retries, atomic results, reconciliation."""

from __future__ import annotations

import datetime as dt
from collections.abc import Callable
from typing import Any

import sqlalchemy as sa

from service.jobs.lease import reconcile
from service.jobs.local import LocalQueue
from service.jobs.process import WorkerContext, process_run
from service.jobs.queue import Job
from service.runs import repository
from service.storage.db import Database, utcnow
from service.storage.models import run_attempts, run_events, run_metrics, runs, telemetry_chunks
from tests.service.conftest import SHORT


class RecordingQueue:
    """A JobQueue that keeps what was enqueued (the contract a broker implementation fulfils)."""

    def __init__(self) -> None:
        self.jobs: list[Job] = []

    def enqueue(self, job: Job) -> None:
        self.jobs.append(job)


def _ctx(db: Database, settings: Any, queue: Any = None, **kw: Any) -> WorkerContext:
    return WorkerContext(db=db, settings=settings, worker_id="w-test", queue=queue or RecordingQueue(), **kw)


def _run(db: Database, run_id: str) -> dict[str, Any]:
    with db.read() as conn:
        row = repository.get_run(conn, run_id)
    assert row is not None
    return dict(row)


def _count(db: Database, table: sa.Table, run_id: str) -> int:
    with db.read() as conn:
        return int(conn.execute(sa.select(sa.func.count()).where(table.c.run_id == run_id)).scalar_one())


def _attempts(db: Database, run_id: str) -> list[tuple[int, str | None]]:
    with db.read() as conn:
        rows = conn.execute(
            sa.select(run_attempts.c.attempt, run_attempts.c.outcome)
            .where(run_attempts.c.run_id == run_id)
            .order_by(run_attempts.c.attempt)
        ).all()
    return [(int(a), o) for a, o in rows]


def test_a_job_is_claimed_once(client: Any, db: Database, settings: Any) -> None:
    run_id = client.post("/v1/runs", json=SHORT).json()["id"]
    job = LocalQueue(db).reserve(0.01)
    assert job == Job(run_id, 1)
    assert process_run(_ctx(db, settings), job) == "succeeded"
    assert process_run(_ctx(db, settings), job) is None  # a duplicate delivery does nothing
    assert process_run(_ctx(db, settings), Job(run_id, 2)) is None  # nor does a stale one
    assert _run(db, run_id)["attempt"] == 1 and _attempts(db, run_id) == [(1, "succeeded")]


def test_results_are_stored_with_the_final_state(client: Any, db: Database, run_inline: Callable[[], Any]) -> None:
    run_id = client.post("/v1/runs", json={"preset": "sun-acquisition"}).json()["id"]
    assert run_inline() == "succeeded"
    row = _run(db, run_id)
    assert row["state"] == "succeeded" and row["results_stored"] and row["telemetry_samples"] == 1201
    assert _count(db, telemetry_chunks, run_id) == 39 * 5  # 39 channels x ceil(1201 / 256)
    assert _count(db, run_metrics, run_id) == 1 and _count(db, run_events, run_id) > 100
    assert row["lease_expires_at"] is None and row["progress"] == 1.0


def test_a_numerical_failure_is_final(client: Any, db: Database, settings: Any) -> None:
    run_id = client.post("/v1/runs", json={"preset": "sun-acquisition", "overrides": {"max_rate_deg_s": 0.5}}).json()[
        "id"
    ]
    queue = RecordingQueue()
    assert process_run(_ctx(db, settings, queue), Job(run_id, 1)) == "failed"
    row = _run(db, run_id)
    assert row["state"] == "failed" and row["attempt"] == 1 and row["lost_attempts"] == 0
    assert row["error"]["type"] == "/problems/numerical-divergence"
    assert queue.jobs == [] and LocalQueue(db).reserve(0.01) is None  # not retried


def test_an_engine_exception_is_final(client: Any, db: Database, settings: Any, monkeypatch: Any) -> None:
    import engine.run

    def broken(*_a: Any, **_k: Any) -> Any:
        raise ZeroDivisionError("boom")

    monkeypatch.setattr(engine.run, "simulate", broken)
    run_id = client.post("/v1/runs", json=SHORT).json()["id"]
    assert process_run(_ctx(db, settings), Job(run_id, 1)) == "failed"
    row = _run(db, run_id)
    assert row["error"]["type"] == "/problems/engine-error" and "ZeroDivisionError: boom" in row["error"]["detail"]
    assert _attempts(db, run_id) == [(1, "failed")]


def test_infrastructure_errors_are_retried_a_bounded_number_of_times(
    client: Any, db: Database, settings: Any, monkeypatch: Any
) -> None:
    import engine.run

    def disk_full(*_a: Any, **_k: Any) -> Any:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(engine.run, "simulate", disk_full)
    run_id = client.post("/v1/runs", json=SHORT).json()["id"]
    queue = RecordingQueue()
    for attempt in (1, 2):
        assert process_run(_ctx(db, settings, queue), Job(run_id, attempt)) == "lost"
        assert _run(db, run_id)["state"] == "queued"
    assert queue.jobs == [Job(run_id, 2), Job(run_id, 3)]
    assert process_run(_ctx(db, settings, queue), Job(run_id, 3)) == "lost"
    row = _run(db, run_id)
    assert row["state"] == "failed" and row["lost_attempts"] == settings.max_attempts == 3
    assert row["error"]["type"] == "/problems/worker-lost"
    assert _attempts(db, run_id) == [(1, "lost"), (2, "lost"), (3, "lost")]


def test_a_stored_scenario_that_no_longer_validates_fails(client: Any, db: Database, settings: Any) -> None:
    run_id = client.post("/v1/runs", json=SHORT).json()["id"]
    with db.write() as conn:
        scenario = _run(db, run_id)["scenario"]
        conn.execute(runs.update().where(runs.c.id == run_id).values(scenario={**scenario, "retired_field": 1}))
    assert process_run(_ctx(db, settings), Job(run_id, 1)) == "failed"
    assert _run(db, run_id)["error"]["type"] == "/problems/scenario-invalid"


def test_writes_are_fenced_on_the_attempt(client: Any, db: Database) -> None:
    run_id = client.post("/v1/runs", json=SHORT).json()["id"]
    now = utcnow()
    with db.write() as conn:
        assert repository.claim(conn, run_id, 1, "old-worker", now, 5.0) is not None
    # Attempt 1 goes silent; its lease expires and the run is re-queued, then claimed again.
    later = now + dt.timedelta(seconds=10)
    outcomes = reconcile(db, RecordingQueue(), max_attempts=3, now=later)
    assert [o.outcome for o in outcomes] == ["queued"]
    with db.write() as conn:
        assert repository.claim(conn, run_id, 2, "new-worker", later, 5.0) is not None
    # The old attempt wakes up: every write it tries is refused.
    with db.write() as conn:
        assert repository.renew(conn, run_id, 1, 0.9, later, 5.0).held is False
        assert repository.finish(conn, run_id, 1, "succeeded", later, telemetry_samples=0) is False
        assert repository.requeue_interrupted(conn, run_id, 1, later) is False
        assert repository.release_lost(conn, run_id, 1, later, 3, "x") is None
    row = _run(db, run_id)
    assert row["state"] == "running" and row["attempt"] == 2 and row["worker_id"] == "new-worker"
    assert _attempts(db, run_id) == [(1, "lost"), (2, None)]


def test_a_worker_that_lost_its_lease_abandons_the_run(client: Any, db: Database, settings: Any) -> None:
    """While simulating, the lease keeper notices another attempt took over and the engine is stopped."""
    run_id = client.post("/v1/runs", json={"preset": "celestial-scan", "overrides": {"duration_s": 1.2e6,
                                            "telemetry.sample_interval_s": 100.0}}).json()["id"]  # fmt: skip
    import threading

    def steal() -> None:
        import time

        time.sleep(0.3)
        with db.write() as conn:
            conn.execute(runs.update().where(runs.c.id == run_id).values(state="queued", attempt=5))

    thief = threading.Thread(target=steal)
    thief.start()
    assert process_run(_ctx(db, settings), Job(run_id, 1)) == "abandoned"
    thief.join()
    row = _run(db, run_id)
    assert row["state"] == "queued" and row["attempt"] == 5 and not row["results_stored"]
    assert _count(db, telemetry_chunks, run_id) == 0


def test_a_half_written_run_is_never_succeeded(client: Any, db: Database, settings: Any, monkeypatch: Any) -> None:
    """If storing the results fails midway, nothing of them is visible and the run is recovered."""
    import service.storage.results as results

    real = results.write_telemetry
    calls = {"n": 0}

    def fail_midway(conn: Any, rows: Any) -> None:
        real(conn, rows[:10])  # some rows...
        calls["n"] += 1
        raise sa.exc.OperationalError("INSERT", {}, Exception("disk I/O error"))

    monkeypatch.setattr(results, "write_telemetry", fail_midway)
    monkeypatch.setattr("service.jobs.process.time.sleep", lambda _s: None)
    run_id = client.post("/v1/runs", json=SHORT).json()["id"]
    queue = RecordingQueue()
    assert process_run(_ctx(db, settings, queue), Job(run_id, 1)) == "lost"
    assert calls["n"] == 3  # retried, then given up
    row = _run(db, run_id)
    # Released at once as a lost attempt (not left running until its lease expires), results unseen.
    assert row["state"] == "queued" and row["lost_attempts"] == 1 and not row["results_stored"]
    assert _count(db, telemetry_chunks, run_id) == 0 and _count(db, run_metrics, run_id) == 0
    assert client.get(f"/v1/runs/{run_id}/telemetry").status_code == 409
    assert [(j.run_id, j.attempt) for j in queue.jobs] == [(run_id, 2)]
    monkeypatch.setattr(results, "write_telemetry", real)
    assert process_run(_ctx(db, settings), Job(run_id, 2)) == "succeeded"
    assert _count(db, telemetry_chunks, run_id) == 39 * 3


def test_queued_runs_are_redelivered_at_start(client: Any, db: Database, settings: Any) -> None:
    from service.jobs.lease import redeliver_queued

    ids = [client.post("/v1/runs", json=SHORT).json()["id"] for _ in range(3)]
    client.post(f"/v1/runs/{ids[1]}/cancel")
    queue = RecordingQueue()
    assert redeliver_queued(db, queue) == 2
    assert queue.jobs == [Job(ids[0], 1), Job(ids[2], 1)]
    assert process_run(_ctx(db, settings), queue.jobs[0]) == "succeeded"
    assert process_run(_ctx(db, settings), queue.jobs[0]) is None  # a second delivery is harmless


def test_reconcile_cancels_a_lost_run_that_was_being_cancelled(client: Any, db: Database) -> None:
    run_id = client.post("/v1/runs", json=SHORT).json()["id"]
    now = utcnow()
    with db.write() as conn:
        repository.claim(conn, run_id, 1, "w", now, 1.0)
        repository.request_cancel(conn, run_id, now)
    queue = RecordingQueue()
    [outcome] = reconcile(db, queue, max_attempts=3, now=now + dt.timedelta(seconds=2))
    assert outcome.outcome == "cancelled" and queue.jobs == []
    assert _run(db, run_id)["state"] == "cancelled"


def test_shutdown_interrupts_and_requeues_without_counting_a_loss(client: Any, db: Database, settings: Any) -> None:
    run_id = client.post("/v1/runs", json=SHORT).json()["id"]
    queue = RecordingQueue()
    assert process_run(_ctx(db, settings, queue, stopping=lambda: True), Job(run_id, 1)) == "interrupted"
    row = _run(db, run_id)
    assert row["state"] == "queued" and row["attempt"] == 1 and row["lost_attempts"] == 0
    assert queue.jobs == [Job(run_id, 2)]
    assert process_run(_ctx(db, settings), Job(run_id, 2)) == "succeeded"
    assert _attempts(db, run_id) == [(1, "interrupted"), (2, "succeeded")]


def test_progress_heartbeat_and_cancel_while_running(client: Any, db: Database, settings: Any) -> None:
    """A long run in this process: progress and heartbeats appear, and a cancel stops it within a second."""
    import threading
    import time

    run_id = client.post("/v1/runs", json={"preset": "celestial-scan", "overrides": {"duration_s": 4e6,
                                            "telemetry.sample_interval_s": 100.0}}).json()["id"]  # fmt: skip
    seen: dict[str, Any] = {}

    def watch_then_cancel() -> None:
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            doc = client.get(f"/v1/runs/{run_id}").json()
            if doc["state"] == "running" and doc["progress"] > 0.02:
                seen["progress"] = doc["progress"]
                break
            time.sleep(0.02)
        seen["asked"] = time.monotonic()
        client.post(f"/v1/runs/{run_id}/cancel")

    watcher = threading.Thread(target=watch_then_cancel)
    watcher.start()
    outcome = process_run(_ctx(db, settings), Job(run_id, 1))
    stopped = time.monotonic()
    watcher.join()
    assert outcome == "cancelled"
    assert 0.02 < seen["progress"] < 1.0
    assert stopped - seen["asked"] < 1.0
    row = _run(db, run_id)
    assert row["state"] == "cancelled" and not row["results_stored"] and row["heartbeat_at"] is not None
    assert _count(db, telemetry_chunks, run_id) == 0


def test_the_worker_loop_registers_survives_a_failing_job_and_stops(
    client: Any, db: Database, settings: Any, monkeypatch: Any
) -> None:
    import service.jobs.workers as workers_module
    from service.storage.models import workers

    ids = [client.post("/v1/runs", json=SHORT).json()["id"] for _ in range(2)]
    real = workers_module.process_run
    calls: list[str] = []

    def flaky(ctx: WorkerContext, job: Job) -> str | None:
        calls.append(job.run_id)
        if len(calls) == 1:
            real(ctx, job)  # claims and succeeds...
            raise RuntimeError("disk went away after the commit")  # ...then the loop sees an error
        return real(ctx, job)

    monkeypatch.setattr(workers_module, "process_run", flaky)
    queue = LocalQueue(db)
    done = lambda: all(_run(db, i)["state"] == "succeeded" for i in ids)  # noqa: E731
    processed = workers_module.worker_loop(_ctx(db, settings, queue), queue, done)
    assert processed == 2 and calls == ids
    with db.read() as conn:
        row = conn.execute(sa.select(workers).where(workers.c.id == "w-test")).mappings().one()
    assert row["state"] == "stopped" and row["runs_done"] == 2
