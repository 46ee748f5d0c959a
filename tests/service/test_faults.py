"""Faults with real processes: a locked or unreachable database, numerical blow-ups, time limits, a full disk.

Each test starts ``spinaxis serve`` (or a worker process) as a process of its own and breaks
something from another process: a SQLite ``BEGIN EXCLUSIVE``, a PostgreSQL ``LOCK TABLE`` or
``ALLOW_CONNECTIONS false`` with every backend terminated, a file-size limit on the worker, a
SIGKILL of ``spinaxis serve`` itself. The service answers 503 problem+json while the database is
unavailable and recovers by itself; a run that cannot be stored is retried, then failed, and never
succeeds with part of its data; a run that fails numerically or runs out of time fails at once and
the worker takes the next one.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import re
import resource
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import httpx
import pytest
import sqlalchemy as sa

from service.kit.settings import Settings
from service.storage.db import Database, upgrade
from service.storage.models import run_attempts, run_metrics, runs, telemetry_chunks, workers
from tests.conftest import wait_for
from tests.service._backends import PostgresServer
from tests.service.conftest import SHORT, assert_problem, long_run, make_settings
from tests.service.test_serve import serve_command, serve_environment

BUSY_MS = 300  # the busy timeout / lock_timeout of the service under test [ms]


def _limit_files(max_file_bytes: int) -> None:
    """In a child before exec: writes past ``max_file_bytes`` fail with EFBIG (Python ignores SIGXFSZ too)."""
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (max_file_bytes, max_file_bytes))


class ServiceLog(list[str]):
    """The stderr lines of a service process (collected by a thread, so the pipe never fills)."""

    def tail(self, n: int = 40) -> str:
        return "".join(self[-n:])


@contextmanager
def serve(
    db_url: str, workers: int, cwd: Path, env: dict[str, str] | None = None, *, max_file_bytes: int | None = None
) -> Iterator[tuple[httpx.Client, subprocess.Popen[str]]]:
    """``spinaxis serve --port 0``; on a failure its log is printed (pytest shows it with the failure).

    ``max_file_bytes``: no file of the service (its workers included) may grow beyond it, a full disk.
    """
    process = subprocess.Popen(
        serve_command(workers), cwd=cwd, env=serve_environment(db_url, env or {}), stderr=subprocess.PIPE, text=True,
        preexec_fn=None if max_file_bytes is None else lambda: _limit_files(max_file_bytes),
    )  # fmt: skip
    assert process.stderr is not None
    log = ServiceLog()
    found = threading.Event()

    def drain() -> None:
        assert process.stderr is not None
        for line in process.stderr:
            log.append(line)
            if re.search(r"listening on http://\S+", line):
                found.set()

    threading.Thread(target=drain, daemon=True).start()
    deadline = time.monotonic() + 60
    while not found.wait(0.1):
        assert process.poll() is None and time.monotonic() < deadline, f"serve did not start:\n{log.tail()}"
    address = next(m.group(1) for line in log if (m := re.search(r"listening on (http://\S+)", line)))
    client = httpx.Client(base_url=address, timeout=30)
    try:
        yield client, process
    except BaseException:
        print(f"--- the service's log ---\n{log.tail(200)}")
        raise
    finally:
        client.close()
        if process.poll() is None:
            process.terminate()  # a graceful stop: no worker is left behind
            try:
                process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                process.kill()
        process.wait(timeout=30)


def _stored(db: Database, run_id: str) -> tuple[list[str | None], int, int]:
    """The run's attempt outcomes in order, and its stored telemetry chunks and metrics rows."""
    with db.read() as conn:
        attempts = sa.select(run_attempts.c.outcome).where(run_attempts.c.run_id == run_id)
        outcomes = list(conn.execute(attempts.order_by(run_attempts.c.attempt)).scalars())
        chunks = conn.execute(sa.select(sa.func.count()).where(telemetry_chunks.c.run_id == run_id)).scalar_one()
        metrics = conn.execute(sa.select(sa.func.count()).where(run_metrics.c.run_id == run_id)).scalar_one()
    return outcomes, int(chunks), int(metrics)


def _state(client: httpx.Client, run_id: str) -> dict[str, Any]:
    doc: dict[str, Any] = client.get(f"/v1/runs/{run_id}").json()
    return doc


def _count_runs(url: str) -> int:
    db = Database(url)
    try:
        with db.read() as conn:
            return int(conn.execute(sa.select(sa.func.count()).select_from(runs)).scalar_one())
    finally:
        db.dispose()


@contextmanager
def holding(script: str, *args: str) -> Iterator[subprocess.Popen[str]]:
    """Run ``script`` in another Python process until it prints ``held``; it lets go at EOF on stdin."""
    process = subprocess.Popen(
        [sys.executable, "-c", script, *args], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True
    )
    assert process.stdout is not None and process.stdin is not None
    try:
        assert process.stdout.readline().strip() == "held", "the holder process failed"
        yield process
    finally:
        if process.poll() is None:
            process.stdin.close()
            process.wait(timeout=30)


SQLITE_EXCLUSIVE = """
import sqlite3, sys
conn = sqlite3.connect(sys.argv[1], isolation_level=None)
conn.execute("BEGIN EXCLUSIVE")
print("held", flush=True)
sys.stdin.read()
conn.execute("ROLLBACK")
"""

PG_LOCK_TABLE = """
import psycopg, sys
with psycopg.connect(sys.argv[1]) as conn:
    conn.execute("LOCK TABLE runs IN ACCESS EXCLUSIVE MODE")
    print("held", flush=True)
    sys.stdin.read()
    conn.rollback()
"""


def _assert_database_unavailable(response: httpx.Response) -> None:
    body = assert_problem(response, 503, "database-unavailable")
    assert int(response.headers["retry-after"]) >= 1
    assert "retry" in body["detail"] and "locked" not in body["detail"]  # the driver's text stays in the log


@pytest.mark.usefixtures("sqlite_only")
def test_a_sqlite_write_lock_gives_503_then_recovers(tmp_path: Path) -> None:
    """Another process holds SQLite's write lock longer than the busy timeout: 503, then the same request works."""
    path = tmp_path / "locked.db"
    url = f"sqlite:///{path}"
    upgrade(url)
    env = {"SPINAXIS_SQLITE_BUSY_TIMEOUT_MS": str(BUSY_MS), "SPINAXIS_LEASE_S": "3"}
    with serve(url, 1, tmp_path, env) as (client, process):
        wait_for(lambda: client.get("/readyz").status_code == 200, timeout_s=60)
        before = client.post("/v1/runs", json=SHORT).json()["id"]
        wait_for(lambda: _state(client, before)["state"] == "succeeded", timeout_s=30)
        # A run in progress while the lock is held, its lease renewals failing for a moment, nothing
        # more. It must outlast the lock: a pass at every 0.05 s tick makes it about 6 s on this
        # machine's engine (coasting at 0.5 s it took 1.1 s and could end under the lock, its
        # deferred 0.9 MB store then racing the next request's 300 ms busy timeout); one channel keeps
        # its final write short.
        sparse = {"duration_s": 3e6, "step_s": 0.05, "telemetry.sample_interval_s": 1000.0, "telemetry.channels": ["t"]}
        running = client.post("/v1/runs", json={"preset": "celestial-scan", "overrides": sparse}).json()["id"]
        wait_for(lambda: _state(client, running)["state"] == "running", timeout_s=30)
        headers = {"Idempotency-Key": "lock-test-1"}
        with holding(SQLITE_EXCLUSIVE, str(path)):
            assert _state(client, running)["state"] == "running"
            for _ in range(3):
                _assert_database_unavailable(client.post("/v1/runs", json=SHORT, headers=headers))
            ready = assert_problem(client.get("/readyz"), 503, "not-ready")
            assert ready["checks"]["database"]["ok"] is False
            # Readers do not wait for the writer (WAL): runs and results stay readable.
            assert _state(client, before)["state"] == "succeeded"
            assert client.get(f"/v1/runs/{before}/metrics").status_code == 200
            assert process.poll() is None
        assert _count_runs(url) == 2  # the refused requests stored nothing
        created = client.post("/v1/runs", json=SHORT, headers=headers)
        assert created.status_code == 202, created.text
        assert "idempotent-replayed" not in created.headers  # the failed attempts did not consume the key
        run_id = created.json()["id"]
        wait_for(lambda: _state(client, run_id)["state"] == "succeeded", timeout_s=60)
        wait_for(lambda: client.get("/readyz").status_code == 200, timeout_s=30)
        assert _count_runs(url) == 3
        wait_for(lambda: _state(client, running)["state"] == "succeeded", timeout_s=60)
    db = Database(url)
    try:
        with db.read() as conn:
            outcomes = (
                conn.execute(sa.select(run_attempts.c.outcome).where(run_attempts.c.run_id == running)).scalars().all()
            )
            results = conn.execute(sa.select(sa.func.count()).where(run_metrics.c.run_id == running)).scalar_one()
    finally:
        db.dispose()
    assert outcomes == ["succeeded"] and results == 1  # finished once, by the attempt the lock interrupted


@contextmanager
def _postgres_service(tmp_path: Path, server: PostgresServer) -> Iterator[tuple[httpx.Client, Any, str, str]]:
    """``spinaxis serve`` with one worker on a new PostgreSQL database, and a run it has finished."""
    url = server.create()
    with serve(url, 1, tmp_path, {"SPINAXIS_SQLITE_BUSY_TIMEOUT_MS": str(BUSY_MS)}) as (client, process):
        wait_for(lambda: client.get("/readyz").status_code == 200, timeout_s=60)
        before = client.post("/v1/runs", json=SHORT).json()["id"]
        wait_for(lambda: _state(client, before)["state"] == "succeeded", timeout_s=30)
        yield client, process, url, before


def _recovers(client: httpx.Client, url: str, runs_before: int) -> None:
    created = client.post("/v1/runs", json=SHORT)
    assert created.status_code == 202, created.text
    run_id = created.json()["id"]
    wait_for(lambda: _state(client, run_id)["state"] == "succeeded", timeout_s=60)  # the worker survived too
    wait_for(lambda: client.get("/readyz").status_code == 200, timeout_s=30)
    assert _count_runs(url) == runs_before + 1


def test_a_postgres_table_lock_gives_503_then_recovers(tmp_path: Path, postgres_server: PostgresServer) -> None:
    """``LOCK TABLE runs`` held longer than the service's lock_timeout: 503 on writes and reads, then recovery."""
    with _postgres_service(tmp_path, postgres_server) as (client, process, url, before):
        libpq_url = sa.make_url(url).set(drivername="postgresql").render_as_string(hide_password=False)
        with holding(PG_LOCK_TABLE, libpq_url):
            _assert_database_unavailable(client.post("/v1/runs", json=SHORT))
            _assert_database_unavailable(client.get(f"/v1/runs/{before}"))  # the raw-cursor read path
            _assert_database_unavailable(client.get("/v1/runs"))
            assert process.poll() is None
        assert _count_runs(url) == 1
        assert _state(client, before)["state"] == "succeeded"
        _recovers(client, url, 1)


def test_postgres_refusing_connections_gives_503_then_recovers(tmp_path: Path, postgres_server: PostgresServer) -> None:
    """Every backend terminated and new connections refused: 503 and not ready, then recovery by itself."""
    import psycopg

    from tests.service._backends import ADMIN_URL

    with _postgres_service(tmp_path, postgres_server) as (client, process, url, before):
        name = sa.make_url(url).database
        with psycopg.connect(ADMIN_URL, autocommit=True) as admin:
            admin.execute(f'ALTER DATABASE "{name}" ALLOW_CONNECTIONS false')
            try:
                others = "SELECT pid FROM pg_stat_activity WHERE datname = %s AND pid <> pg_backend_pid()"
                admin.execute(f"SELECT pg_terminate_backend(pid) FROM ({others}) AS o", (name,))
                ready = assert_problem(client.get("/readyz"), 503, "not-ready")
                assert ready["checks"]["database"]["ok"] is False
                _assert_database_unavailable(client.post("/v1/runs", json=SHORT))
                _assert_database_unavailable(client.get(f"/v1/runs/{before}"))
                assert process.poll() is None
            finally:
                admin.execute(f'ALTER DATABASE "{name}" ALLOW_CONNECTIONS true')
        _recovers(client, url, 1)


def _worker_of(url: str, run_id: str) -> tuple[str, int]:
    """The worker id and pid that ran the run's (last) attempt."""
    db = Database(url)
    try:
        with db.read() as conn:
            worker_id = conn.execute(sa.select(runs.c.worker_id).where(runs.c.id == run_id)).scalar_one()
            pid = conn.execute(sa.select(workers.c.pid).where(workers.c.id == worker_id)).scalar_one()
    finally:
        db.dispose()
    return str(worker_id), int(pid)


DIVERGING = {"preset": "sun-acquisition", "overrides": {"max_rate_deg_s": 0.5}}
TIME_LIMITS = {  # 1 s of wall time per run: a short run needs milliseconds, long_run(1e7) 2 to 4 s
    "SPINAXIS_RUN_TIME_LIMIT_BASE_S": "1.0",
    "SPINAXIS_RUN_TIME_LIMIT_PER_SIM_S": "0",
    "SPINAXIS_RUN_TIME_LIMIT_CAP_S": "1.0",
    "SPINAXIS_MAX_DURATION_S": "1e7",
}


@pytest.fixture(scope="module")
def one_worker(databases: Any, tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[httpx.Client, str]]:
    """``spinaxis serve`` with one local worker and a 1 s time limit per run."""
    url = databases.new()
    with serve(url, 1, tmp_path_factory.mktemp("one-worker"), TIME_LIMITS) as (client, _):
        yield client, url


def _fails_then_the_next_succeeds(one_worker: tuple[httpx.Client, str], body: dict[str, Any]) -> dict[str, Any]:
    """Submit ``body`` then a short run; the first fails at once, the same worker process runs the second."""
    client, url = one_worker
    bad = client.post("/v1/runs", json=body).json()["id"]
    good = client.post("/v1/runs", json=SHORT).json()["id"]
    wait_for(lambda: _state(client, good)["state"] in ("succeeded", "failed"), timeout_s=60)
    failed = _state(client, bad)
    assert failed["state"] == "failed" and failed["attempt"] == 1, failed  # final: not retried
    assert _state(client, good)["state"] == "succeeded"
    assert _worker_of(url, bad) == _worker_of(url, good)  # the same worker id and pid ran both
    pending = client.get("/v1/runs", params={"state": "queued,running"}).json()["runs"]
    assert pending == []
    return failed


def test_a_numerical_blow_up_fails_the_run_and_the_worker_takes_the_next(one_worker: Any) -> None:
    failed = _fails_then_the_next_succeeds(one_worker, DIVERGING)
    assert failed["error"]["type"] == "/problems/numerical-divergence"
    assert failed["error"]["title"] == "Numerical divergence"
    assert "a body rate exceeded max_rate_deg_s = 0.5 deg/s at t = " in failed["error"]["detail"]


def test_a_run_over_its_time_limit_fails_and_the_worker_takes_the_next(one_worker: Any) -> None:
    # The longest run a scenario may ask for: 4e6 s took 0.77 s in the engine alone on one machine.
    failed = _fails_then_the_next_succeeds(one_worker, long_run(1e7))
    assert failed["error"]["type"] == "/problems/time-limit-exceeded"
    assert "wall-time limit of 1 s" in failed["error"]["detail"]
    assert failed["telemetry"] is None and failed["progress"] < 1
    assert_problem(one_worker[0].get(f"/v1/runs/{failed['id']}/telemetry"), 409, "results-unavailable")


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return "State:\tZ" not in Path(f"/proc/{pid}/status").read_text()


def test_serve_killed_with_runs_queued_and_running_loses_nothing(tmp_path: Path, databases: Any) -> None:
    """SIGKILL of ``spinaxis serve`` itself (no graceful stop): the next start finishes every run, once."""
    url = databases.new(migrated=False)
    with serve(url, 1, tmp_path) as (client, process):
        wait_for(lambda: client.get("/readyz").status_code == 200, timeout_s=60)
        running = client.post("/v1/runs", json=long_run(3e6)).json()["id"]  # seconds of wall time
        queued = [client.post("/v1/runs", json=SHORT).json()["id"] for _ in range(3)]
        # Claimed is enough: it has seconds to go. (Not its progress, which the worker's lease thread
        # publishes only as often as it gets the GIL from the engine.)
        wait_for(lambda: _state(client, running)["state"] == "running", timeout_s=30)
        _, worker_pid = _worker_of(url, running)
        process.send_signal(signal.SIGKILL)
        process.wait(timeout=10)
    wait_for(lambda: not _alive(worker_pid), timeout_s=15, interval_s=0.05)  # its worker did not outlive it
    db = Database(url)
    try:
        with db.read() as conn:
            states = {str(i): str(st) for i, st in conn.execute(sa.select(runs.c.id, runs.c.state)).all()}
        assert states == dict.fromkeys([running, *queued], "queued")  # the running one was put back
        with serve(url, 2, tmp_path) as (client, process):
            wait_for(lambda: all(_state(client, i)["state"] == "succeeded" for i in [running, *queued]), timeout_s=90)
        with db.read() as conn:
            attempts = [
                (str(r), int(a), str(o))
                for r, a, o in conn.execute(
                    sa.select(run_attempts.c.run_id, run_attempts.c.attempt, run_attempts.c.outcome)
                ).all()
            ]
            results = {
                str(r): int(n)
                for r, n in conn.execute(
                    sa.select(run_metrics.c.run_id, sa.func.count()).group_by(run_metrics.c.run_id)
                ).all()
            }
            rows = conn.execute(sa.select(sa.func.count()).select_from(runs)).scalar_one()
    finally:
        db.dispose()
    assert sorted(a for a in attempts if a[0] == running) == [(running, 1, "interrupted"), (running, 2, "succeeded")]
    assert sorted(a for a in attempts if a[0] != running) == sorted((i, 1, "succeeded") for i in queued)
    assert results == dict.fromkeys([running, *queued], 1) and rows == 4


def _file_limited_worker(settings: Settings, worker_id: str, stop: Any, max_file_bytes: int) -> None:
    """A worker process that may not grow any file beyond ``max_file_bytes`` (a full disk, for it).

    The engine is loaded first: were it compiled under the limit, its cache writes would fail, and
    the heartbeats of a worker compiling for a minute would fill the database's room on their own.
    """
    from service.jobs.pool import warm_up, worker_process_main

    warm_up()
    _limit_files(max_file_bytes)
    worker_process_main(settings, worker_id, None, stop)


def _telemetry_csv(client: Any, run_id: str) -> bytes:
    r = client.get(f"/v1/runs/{run_id}/telemetry", params={"format": "csv"})
    assert r.status_code == 200, r.text
    return bytes(r.content)


@pytest.mark.usefixtures("sqlite_only")
def test_a_worker_that_cannot_write_telemetry_never_succeeds_a_run(tmp_path: Path) -> None:
    """Every write beyond the file-size limit fails: the big run is retried, then failed; nothing else changes."""
    from fastapi.testclient import TestClient

    from service.api.app import create_app
    from service.jobs.local import LocalQueue
    from service.jobs.process import WorkerContext, process_run

    path = tmp_path / "full.db"
    url = f"sqlite:///{path}"
    upgrade(url)
    settings = make_settings(url, lease_s=1.0, max_attempts=2, worker_warmup=False)
    client = TestClient(create_app(settings, require_workers=False))
    # Two small runs, stored by the worker function in this process.
    kept = [client.post("/v1/runs", json=SHORT).json()["id"] for _ in range(2)]
    db = Database(url)
    queue = LocalQueue(db)
    for _ in kept:
        job = queue.reserve(0.01)
        assert job is not None
        assert process_run(WorkerContext(db=db, settings=settings, worker_id="setup", queue=queue), job) == "succeeded"
    db.dispose()
    csv_before = {i: _telemetry_csv(client, i) for i in kept}
    import sqlite3

    with sqlite3.connect(path, isolation_level=None) as raw:  # empties the WAL: the limit below is then tight
        raw.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    sizes = [p.stat().st_size for p in tmp_path.iterdir() if p.name.startswith("full.db")]
    limit = max(sizes) + 256 * 1024  # room for heartbeats and leases; not for megabytes of telemetry

    # 12 001 samples x 39 channels x 8 bytes: about 4 MB of telemetry.
    dense = {"duration_s": 1.2e5, "telemetry.sample_interval_s": 10.0}
    big = client.post("/v1/runs", json={"preset": "gg-free-spin", "overrides": dense})
    assert big.status_code == 202, big.text
    big_id = big.json()["id"]
    ctx = mp.get_context("spawn")
    stop = ctx.Event()
    limited = ctx.Process(target=_file_limited_worker, args=(settings, "limited", stop, limit))
    limited.start()
    try:
        wait_for(lambda: client.get(f"/v1/runs/{big_id}").json()["state"] == "failed", timeout_s=90, interval_s=0.1)
        assert limited.is_alive()  # the worker survived its failed writes
    finally:
        stop.set()
        limited.join(timeout=30)
        if limited.is_alive():
            limited.kill()
    doc = client.get(f"/v1/runs/{big_id}").json()
    db = Database(url)
    assert doc["error"]["type"] == "/problems/worker-lost" and doc["attempt"] == 2, doc
    assert doc["telemetry"] is None
    assert_problem(client.get(f"/v1/runs/{big_id}/telemetry"), 409, "results-unavailable")
    outcomes, chunks, metrics = _stored(db, big_id)
    with db.read() as conn:
        integrity = conn.exec_driver_sql("PRAGMA integrity_check").scalar_one()
    db.dispose()
    assert outcomes == ["lost", "lost"] and chunks == 0 and metrics == 0
    assert integrity == "ok"
    assert {i: _telemetry_csv(client, i) for i in kept} == csv_before  # the stored runs are intact
    assert os.path.getsize(path) < limit


@pytest.mark.usefixtures("sqlite_only")
def test_an_api_that_cannot_write_answers_503_and_stores_no_half_run(tmp_path: Path) -> None:
    """The service's files may not grow: submissions get 503 database-unavailable, reads keep working."""
    import sqlite3

    path = tmp_path / "api-full.db"
    url = f"sqlite:///{path}"
    upgrade(url)
    with sqlite3.connect(path, isolation_level=None) as raw:
        raw.execute("PRAGMA journal_mode = WAL")
        raw.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    limit = max(p.stat().st_size for p in tmp_path.iterdir() if p.name.startswith(path.name)) + 64 * 1024
    with serve(url, 0, tmp_path, max_file_bytes=limit) as (client, process):
        statuses: list[int] = []
        accepted: list[str] = []
        for _ in range(200):  # each run row and its WAL frames take a few KiB: the limit is met soon
            r = client.post("/v1/runs", json=SHORT)
            statuses.append(r.status_code)
            if r.status_code == 202:
                accepted.append(r.json()["id"])
            else:
                body = assert_problem(r, 503, "database-unavailable")
                assert "retry" in body["detail"]
                break
        assert statuses[-1] == 503 and accepted, statuses
        _assert_database_unavailable(client.post("/v1/runs", json=SHORT))  # and it stays so
        for run_id in accepted:  # what was accepted is intact and readable
            assert _state(client, run_id)["state"] == "queued"
        assert process.poll() is None
    assert _count_runs(url) == len(accepted)  # no half-stored run


PG_DISK_FULL = """
CREATE FUNCTION spinaxis_test_disk_full() RETURNS trigger AS $$
BEGIN
    IF NEW.chunk >= 1 THEN  -- the first chunk of each channel goes in: the failure comes midway
        RAISE EXCEPTION 'could not extend file: No space left on device' USING ERRCODE = 'disk_full';
    END IF;
    RETURN NEW;
END $$ LANGUAGE plpgsql;
CREATE TRIGGER spinaxis_test_disk_full BEFORE INSERT ON telemetry_chunks
    FOR EACH ROW EXECUTE FUNCTION spinaxis_test_disk_full();
"""


def test_postgres_full_during_a_telemetry_write_never_succeeds_a_run(
    tmp_path: Path, postgres_server: PostgresServer
) -> None:
    """PostgreSQL answers disk_full midway through a run's telemetry: retried, failed, nothing stored; then it heals."""
    import psycopg

    url = postgres_server.create()
    libpq_url = sa.make_url(url).set(drivername="postgresql").render_as_string(hide_password=False)
    dense = {"preset": "gg-free-spin", "overrides": {"duration_s": 1.2e5, "telemetry.sample_interval_s": 10.0}}
    env = {"SPINAXIS_LEASE_S": "1", "SPINAXIS_MAX_ATTEMPTS": "2"}
    with serve(url, 1, tmp_path, env) as (client, process):
        kept = [client.post("/v1/runs", json=SHORT).json()["id"] for _ in range(2)]
        wait_for(lambda: all(_state(client, i)["state"] == "succeeded" for i in kept), timeout_s=60)
        csv_before = {i: _telemetry_csv(client, i) for i in kept}
        with psycopg.connect(libpq_url, autocommit=True) as conn:
            conn.execute(PG_DISK_FULL)
        big = client.post("/v1/runs", json=dense).json()["id"]
        wait_for(lambda: _state(client, big)["state"] == "failed", timeout_s=60, interval_s=0.1)
        doc = _state(client, big)
        assert doc["error"]["type"] == "/problems/worker-lost" and doc["attempt"] == 2, doc
        assert doc["telemetry"] is None
        assert_problem(client.get(f"/v1/runs/{big}/telemetry"), 409, "results-unavailable")
        assert {i: _telemetry_csv(client, i) for i in kept} == csv_before
        with psycopg.connect(libpq_url, autocommit=True) as conn:
            conn.execute("DROP TRIGGER spinaxis_test_disk_full ON telemetry_chunks")
        healed = client.post("/v1/runs", json=dense).json()["id"]  # the same worker, space again
        wait_for(lambda: _state(client, healed)["state"] == "succeeded", timeout_s=60)
        assert _state(client, healed)["telemetry"]["samples"] == 12001
        assert process.poll() is None
    db = Database(url)
    try:
        outcomes, chunks, metrics = _stored(db, big)
    finally:
        db.dispose()
    assert outcomes == ["lost", "lost"] and chunks == 0 and metrics == 0
