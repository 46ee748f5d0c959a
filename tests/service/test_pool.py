"""Real worker processes (spawn): concurrent runs, cancel within a second, SIGKILL mid-run."""

from __future__ import annotations

import multiprocessing as mp
import os
import signal
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import sqlalchemy as sa

from service.jobs.pool import StopFlag, WorkerPool, worker_process_main
from service.kit.settings import Settings
from service.storage.db import Database
from service.storage.models import run_attempts, run_metrics, telemetry_chunks, workers
from tests.conftest import wait_for
from tests.service.conftest import SHORT, long_run, make_settings


def _client(settings: Settings, pool: WorkerPool | None) -> Any:
    from fastapi.testclient import TestClient

    from service.api.app import create_app

    return TestClient(create_app(settings, queue=pool.queue if pool else None, require_workers=True))


@pytest.fixture(scope="module")
def pool_env(databases: Any) -> Iterator[tuple[Settings, WorkerPool, Any]]:
    url = databases.new()
    settings = make_settings(url, workers=2)
    pool = WorkerPool(settings)
    pool.start(wait=True)
    client = _client(settings, pool)
    try:
        yield settings, pool, client
    finally:
        pool.stop()


def _state(client: Any, run_id: str) -> dict[str, Any]:
    doc: dict[str, Any] = client.get(f"/v1/runs/{run_id}").json()
    return doc


def test_workers_run_jobs_concurrently_and_report_ready(pool_env: Any) -> None:
    settings, pool, client = pool_env
    ready = client.get("/readyz")
    assert ready.status_code == 200, ready.text
    assert ready.json()["checks"]["workers"]["alive"] == 2
    ids = [client.post("/v1/runs", json=SHORT).json()["id"] for _ in range(6)]
    done = wait_for(lambda: all(_state(client, i)["state"] == "succeeded" for i in ids), timeout_s=60)
    assert done
    db = Database(settings.database_url)
    with db.read() as conn:
        used = {r.worker_id for r in conn.execute(sa.select(run_attempts.c.worker_id)).all()}
        pids = {r.pid for r in conn.execute(sa.select(workers.c.pid)).all()}
    db.dispose()
    assert used <= set(pool.worker_ids()) and pids == {p.pid for p in pool.processes()}
    # Each worker process runs with one BLAS thread.
    for p in pool.processes():
        environ = Path(f"/proc/{p.pid}/environ").read_bytes().split(b"\0")
        assert b"OPENBLAS_NUM_THREADS=1" in environ


def test_an_idle_worker_starts_a_run_at_once(pool_env: Any) -> None:
    _, _, client = pool_env
    wait_for(lambda: client.get("/readyz").json()["checks"]["workers"]["busy"] == 0)
    t0 = time.monotonic()
    run_id = client.post("/v1/runs", json=long_run(2e5)).json()["id"]
    wait_for(lambda: _state(client, run_id)["state"] != "queued", timeout_s=10, interval_s=0.002)
    latency = time.monotonic() - t0
    assert latency < 0.5, latency  # woken by the doorbell, not by polling (worker_poll_s is 0.2 s)
    wait_for(lambda: _state(client, run_id)["state"] == "succeeded", timeout_s=30)


def test_cancel_a_running_run_within_a_second(pool_env: Any) -> None:
    _, _, client = pool_env
    run_id = client.post("/v1/runs", json=long_run(5e6)).json()["id"]
    wait_for(lambda: _state(client, run_id)["progress"] > 0.01, timeout_s=30)
    t0 = time.monotonic()
    r = client.post(f"/v1/runs/{run_id}/cancel")
    assert r.status_code == 202 and r.json()["cancel_requested"]
    wait_for(lambda: _state(client, run_id)["state"] == "cancelled", timeout_s=5, interval_s=0.01)
    assert time.monotonic() - t0 < 1.0
    doc = _state(client, run_id)
    # Stopped part way (how far depends on how busy the machine kept this test from polling).
    assert doc["telemetry"] is None and 0 < doc["progress"] < 1.0


def _kill_check(settings: Settings, client: Any, run_id: str, samples: int) -> None:
    db = Database(settings.database_url)
    with db.read() as conn:
        attempts = conn.execute(
            sa.select(run_attempts.c.attempt, run_attempts.c.outcome)
            .where(run_attempts.c.run_id == run_id)
            .order_by(run_attempts.c.attempt)
        ).all()
        chunks = conn.execute(
            sa.select(telemetry_chunks.c.channel, sa.func.count())
            .where(telemetry_chunks.c.run_id == run_id)
            .group_by(telemetry_chunks.c.channel)
        ).all()
        n_metrics = conn.execute(sa.select(sa.func.count()).where(run_metrics.c.run_id == run_id)).scalar_one()
    db.dispose()
    assert [(a, o) for a, o in attempts] == [(1, "lost"), (2, "succeeded")]
    per_chunk = settings.telemetry_chunk_samples
    assert len(chunks) == 39 and {n for _, n in chunks} == {-(-samples // per_chunk)}
    assert n_metrics == 1
    doc = _state(client, run_id)
    assert doc["state"] == "succeeded" and doc["attempt"] == 2 and doc["telemetry"]["samples"] == samples
    t = client.get(f"/v1/runs/{run_id}/telemetry", params={"channels": "error"}).json()["t"]
    assert t == [100.0 * k for k in range(samples)]


def test_sigkill_a_worker_mid_run_and_the_run_finishes_once(pool_env: Any) -> None:
    settings, pool, client = pool_env
    run_id = client.post("/v1/runs", json=long_run(5e6)).json()["id"]  # seconds: the kill lands mid-run
    wait_for(lambda: _state(client, run_id)["progress"] > 0.2, timeout_s=30)
    holder = _state(client, run_id)
    pid = {s.worker_id: s.process.pid for s in pool._slots}[holder_worker(settings, run_id)]
    assert holder["attempt"] == 1
    os.kill(pid, signal.SIGKILL)
    wait_for(lambda: _state(client, run_id)["state"] == "succeeded", timeout_s=60, interval_s=0.05)
    _kill_check(settings, client, run_id, 50001)
    wait_for(lambda: len(pool.processes()) == 2 and all(p.is_alive() for p in pool.processes()), timeout_s=30)
    assert pid not in {p.pid for p in pool.processes()}  # the dead worker was replaced


def holder_worker(settings: Settings, run_id: str) -> str:
    from service.storage.models import runs

    db = Database(settings.database_url)
    with db.read() as conn:
        worker_id = conn.execute(sa.select(runs.c.worker_id).where(runs.c.id == run_id)).scalar_one()
    db.dispose()
    return str(worker_id)


def test_a_dead_workers_run_is_requeued_when_its_lease_expires(databases: Any) -> None:
    """No supervisor: only the lease tells that the worker died; another worker then recovers the run."""
    url = databases.new()
    settings = make_settings(url, lease_s=1.5, worker_warmup=False)
    ctx = mp.get_context("spawn")
    stop = StopFlag(ctx)
    client = _client(settings, None)
    run_id = client.post("/v1/runs", json=long_run(5e6)).json()["id"]
    first = ctx.Process(target=worker_process_main, args=(settings, "solo-1", None, stop))
    first.start()
    try:
        wait_for(lambda: _state(client, run_id)["progress"] > 0.1, timeout_s=60)
        os.kill(first.pid, signal.SIGKILL)  # type: ignore[arg-type]
        first.join()
        killed_at = time.monotonic()
        second = ctx.Process(target=worker_process_main, args=(settings, "solo-2", None, stop))
        second.start()
        wait_for(lambda: _state(client, run_id)["attempt"] == 2, timeout_s=30, interval_s=0.05)
        assert time.monotonic() - killed_at >= 1.0  # it waited for the lease to run out
        wait_for(lambda: _state(client, run_id)["state"] == "succeeded", timeout_s=60, interval_s=0.05)
        _kill_check(settings, client, run_id, 50001)
    finally:
        stop.set()
        for p in (first, locals().get("second")):
            if p is not None and p.is_alive():
                p.join(timeout=15)
                if p.is_alive():
                    p.kill()


def _service_main(settings: Settings) -> None:
    """Stands in for ``spinaxis serve``: a process that owns a worker pool, until it is killed."""
    pool = WorkerPool(settings, 1)
    pool.start()
    while True:
        time.sleep(1)


def test_workers_stop_when_the_service_process_is_killed(databases: Any) -> None:
    """SIGKILL of the parent: its worker interrupts the run, re-queues it and exits (no orphan)."""
    url = databases.new()
    settings = make_settings(url, worker_warmup=False)
    client = _client(settings, None)
    run_id = client.post("/v1/runs", json=long_run(4e6)).json()["id"]
    service = mp.get_context("spawn").Process(target=_service_main, args=(settings,))
    service.start()
    try:
        wait_for(lambda: _state(client, run_id)["progress"] > 0.01, timeout_s=60)
        db = Database(url)
        with db.read() as conn:
            worker_pid = conn.execute(sa.select(workers.c.pid).where(workers.c.state == "busy")).scalar_one()
        os.kill(service.pid, signal.SIGKILL)  # type: ignore[arg-type]
        service.join()

        def gone() -> bool:
            try:
                os.kill(worker_pid, 0)
            except ProcessLookupError:
                return True
            return Path(f"/proc/{worker_pid}/status").read_text().find("State:\tZ") >= 0

        wait_for(gone, timeout_s=15, interval_s=0.05)
        with db.read() as conn:
            attempts = conn.execute(
                sa.select(run_attempts.c.attempt, run_attempts.c.outcome).where(run_attempts.c.run_id == run_id)
            ).all()
        db.dispose()
        assert _state(client, run_id)["state"] == "queued"
        assert [tuple(a) for a in attempts] == [(1, "interrupted")]
    finally:
        if service.is_alive():
            service.kill()


def _spin_until(flag: StopFlag) -> None:
    while not flag.is_set():
        pass


def test_the_stop_flag_survives_a_worker_killed_while_reading_it() -> None:
    """Children poll the flag in a tight loop; one is SIGKILLed mid-poll, yet set() returns at once
    and the survivor sees it (a multiprocessing.Event's lock could be left held by the dead one)."""
    ctx = mp.get_context("spawn")
    flag = StopFlag(ctx)
    victim = ctx.Process(target=_spin_until, args=(flag,))
    survivor = ctx.Process(target=_spin_until, args=(flag,))
    victim.start()
    survivor.start()
    try:
        time.sleep(1.0)  # both spinning on the flag
        os.kill(victim.pid, signal.SIGKILL)  # type: ignore[arg-type]
        victim.join(5)
        t0 = time.monotonic()
        flag.set()
        assert time.monotonic() - t0 < 0.1
        survivor.join(10)
        assert survivor.exitcode == 0 and flag.is_set()
    finally:
        for p in (victim, survivor):
            if p.is_alive():
                p.kill()
