"""``spinaxis serve`` as a process: stopping it loses nothing, and runs continue on the next start."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import httpx
import sqlalchemy as sa

from service.storage.db import Database
from service.storage.models import run_attempts
from tests.conftest import wait_for
from tests.service.conftest import SHORT, long_run


def serve_command(workers: int, host: str | None = None, log_level: str = "warning") -> list[str]:
    """``spinaxis serve`` on any free port with ``workers`` local workers."""
    return [sys.executable, "-m", "service.cli.main", "serve", "--port", "0", "--workers", str(workers),
            "--log-level", log_level, *(["--host", host] if host else [])]  # fmt: skip


def serve_environment(db_url: str, env: dict[str, str]) -> dict[str, str]:
    """This process's environment without its SPINAXIS_* settings, plus the database and ``env``."""
    return {
        **{k: v for k, v in os.environ.items() if not k.startswith("SPINAXIS_")},
        "SPINAXIS_DATABASE_URL": db_url,
        "SPINAXIS_MAX_DURATION_S": "5e6",
        "SPINAXIS_HEARTBEAT_S": "0.1",
        **env,
    }


@contextmanager
def serve(
    db_url: str,
    workers: int,
    cwd: Path,
    *,
    host: str | None = None,
    seen: list[str] | None = None,
    log_level: str = "warning",
    **env: str,
) -> Iterator[tuple[httpx.Client, subprocess.Popen[str]]]:
    """Start ``spinaxis serve --port 0`` and yield a client on its address (``seen``: its first stderr lines)."""
    process = subprocess.Popen(
        serve_command(workers, host, log_level),
        cwd=cwd,
        env=serve_environment(db_url, env),
        stderr=subprocess.PIPE,
        text=True,
    )
    assert process.stderr is not None
    address = None
    deadline = time.monotonic() + 60
    while address is None and time.monotonic() < deadline:
        line = process.stderr.readline()
        if seen is not None and line:
            seen.append(line)
        if not line and process.poll() is not None:
            raise AssertionError(f"serve exited with {process.returncode}")
        found = re.search(r"listening on (http://\S+)", line)
        address = found.group(1) if found else None
    assert address, "serve did not report its address"
    client = httpx.Client(base_url=address, timeout=10)
    try:
        yield client, process
    finally:
        client.close()
        if process.poll() is None:
            process.terminate()  # a graceful stop, so no worker is left behind
            try:
                process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                process.kill()
        process.wait(timeout=30)


def stop(process: subprocess.Popen[str]) -> str:
    """SIGTERM and wait: the exit status is 0 and the workers are stopped."""
    process.send_signal(signal.SIGTERM)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 0, err
    assert "spinaxis: stopped" in err
    return err


def _state(client: httpx.Client, run_id: str) -> dict[str, Any]:
    doc: dict[str, Any] = client.get(f"/v1/runs/{run_id}").json()
    return doc


def test_stop_and_restart_loses_nothing(tmp_path: Path, databases: Any) -> None:
    db_url = databases.new(migrated=False)
    # 1. An API-only service: runs are accepted and wait in the queue.
    with serve(db_url, 0, tmp_path) as (client, process):
        queued = [client.post("/v1/runs", json=SHORT).json()["id"] for _ in range(2)]
        assert client.get("/readyz").status_code == 503  # no worker alive
        stop(process)
    # 2. One worker: a long run is interrupted by the stop and goes back to the queue.
    with serve(db_url, 1, tmp_path) as (client, process):
        wait_for(lambda: all(_state(client, i)["state"] == "succeeded" for i in queued), timeout_s=60)
        wait_for(lambda: client.get("/readyz").status_code == 200, timeout_s=30)
        long_id = client.post("/v1/runs", json=long_run(5e6)).json()["id"]  # 1.7 s of engine: the stop lands mid-run
        behind = client.post("/v1/runs", json=SHORT).json()["id"]
        wait_for(lambda: _state(client, long_id)["progress"] > 0.02, timeout_s=30)
        assert _state(client, behind)["state"] == "queued"
        t0 = time.monotonic()
        stop(process)
        assert time.monotonic() - t0 < 10
    db = Database(db_url)
    with db.read() as conn:
        states: dict[str, str] = {str(i): str(s) for i, s in conn.execute(sa.text("SELECT id, state FROM runs")).all()}
        attempts = conn.execute(
            sa.select(run_attempts.c.attempt, run_attempts.c.outcome).where(run_attempts.c.run_id == long_id)
        ).all()
        workers = conn.execute(sa.text("SELECT state FROM workers")).scalars().all()
    db.dispose()
    assert states[long_id] == "queued" and states[behind] == "queued"
    assert [tuple(a) for a in attempts] == [(1, "interrupted")]
    assert set(workers) == {"stopped"}
    # 3. The next start runs both; the interrupted run restarts from the beginning.
    with serve(db_url, 2, tmp_path) as (client, process):
        wait_for(lambda: _state(client, behind)["state"] == "succeeded", timeout_s=60)
        wait_for(lambda: _state(client, long_id)["state"] == "succeeded", timeout_s=90)
        doc = _state(client, long_id)
        assert doc["attempt"] == 2 and doc["telemetry"]["samples"] == 50001
        stop(process)


def test_serve_refuses_a_busy_port_in_one_line(tmp_path: Path) -> None:
    import socket

    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen(1)
        port = busy.getsockname()[1]
        out = subprocess.run(
            [sys.executable, "-m", "service.cli.main", "serve", "--port", str(port), "--workers", "0",
             "--database-url", f"sqlite:///{tmp_path / 'x.db'}"],
            capture_output=True, text=True, timeout=60,
        )  # fmt: skip
    assert out.returncode == 2
    assert out.stderr.strip().splitlines()[-1].startswith(f"spinaxis: error: cannot listen on 127.0.0.1:{port}")


def test_the_listening_socket_lets_asyncio_disable_nagle() -> None:
    """Regression: a socket made without IPPROTO_TCP made every response wait ~40 ms for a delayed ACK."""
    import asyncio
    import socket

    from service.cli.serve import _listen

    sock = _listen("127.0.0.1", 0)
    assert sock.proto == socket.IPPROTO_TCP
    seen: list[int] = []

    async def check() -> None:
        def on_connect(_reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
            peer = writer.get_extra_info("socket")
            seen.append(peer.getsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY))
            writer.close()

        srv = await asyncio.start_server(on_connect, sock=sock)
        _, w = await asyncio.open_connection(*sock.getsockname()[:2])
        await asyncio.sleep(0.1)
        w.close()
        srv.close()

    # A thread of its own: another test's library (the browser driver) may leave a loop running here.
    import threading

    runner = threading.Thread(target=lambda: asyncio.run(check()))
    runner.start()
    runner.join(timeout=30)
    assert seen and seen[0] != 0


def _cli(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("SPINAXIS_")}
    return subprocess.run(
        [sys.executable, "-m", "service.cli.main", *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=120
    )


def test_the_workers_log_at_the_level_serve_was_given(tmp_path: Path, databases: Any) -> None:
    """A worker process logs at ``--log-level``: at "warning" its per-run lines stay out of stderr
    (they once came at INFO whatever the level, and filled a pipe nobody read at 10,000 runs)."""
    claimed = re.compile(r" INFO service\.jobs\.process: run \S+ attempt 1 claimed by ")
    for level, expected in (("info", True), ("warning", False)):
        with serve(databases.new(migrated=False), 1, tmp_path, log_level=level) as (client, process):
            run_id = client.post("/v1/runs", json=SHORT).json()["id"]
            wait_for(lambda: _state(client, run_id)["state"] == "succeeded", timeout_s=60)  # noqa: B023
            err = stop(process)
        assert bool(claimed.search(err)) is expected, (level, err[-2000:])


def test_serve_without_keys_says_the_api_is_open(tmp_path: Path, databases: Any) -> None:
    seen: list[str] = []
    with serve(databases.new(migrated=False), 0, tmp_path, seen=seen) as (client, process):
        port = client.base_url.port
        assert f"spinaxis: no API keys: the API is open to anyone who can reach 127.0.0.1:{port}" in "".join(seen)
        assert client.post("/v1/runs", json=SHORT).status_code == 202  # open: no key needed
        stop(process)


def test_serve_refuses_an_open_api_beyond_loopback_in_one_line(tmp_path: Path, databases: Any) -> None:
    db_url = databases.new(migrated=False)
    env = {k: v for k, v in os.environ.items() if not k.startswith("SPINAXIS_")}
    out = subprocess.run(
        [sys.executable, "-m", "service.cli.main", "serve", "--host", "0.0.0.0", "--port", "0", "--workers", "0",
         "--database-url", db_url],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert out.returncode == 2
    assert out.stderr.count("\n") == 1, out.stderr
    assert out.stderr.startswith("spinaxis: error: no API keys: refusing to serve an open API on 0.0.0.0")


def test_keys_from_the_command_line_close_the_api(tmp_path: Path, databases: Any) -> None:
    """keys create prints the key once; serve then listens anywhere and wants it; revoke takes effect at once."""
    db_url = databases.new(migrated=False)
    made = _cli("keys", "create", "--name", "ci", "--database-url", db_url, cwd=tmp_path)
    assert made.returncode == 0, made.stderr
    key = made.stdout.strip()
    assert key.startswith("sk_") and len(key) >= 40 and made.stdout.count("\n") == 1
    admin = _cli("keys", "create", "--name", "ops", "--admin", "--database-url", db_url, cwd=tmp_path)
    listed = _cli("keys", "list", "--database-url", db_url, cwd=tmp_path)
    assert listed.returncode == 0
    assert key not in listed.stdout and admin.stdout.strip() not in listed.stdout
    lines = listed.stdout.splitlines()
    assert lines[0].split() == ["ID", "NAME", "CREATED", "ADMIN", "REVOKED"]
    assert [line.split()[1:4:2] for line in lines[1:]] == [["ci", "no"], ["ops", "yes"]]
    key_id = lines[1].split()[0]
    assert key_id.startswith("key_") and lines[1].split()[-1] == "-"
    seen: list[str] = []
    with serve(db_url, 0, tmp_path, host="0.0.0.0", seen=seen) as (client, process):
        assert "no API keys" not in "".join(seen)
        r = client.get("/v1/runs")
        assert r.status_code == 401 and r.headers["www-authenticate"].startswith("Bearer")
        assert client.get("/healthz").status_code == 200
        bearer = {"Authorization": f"Bearer {key}"}
        assert client.post("/v1/runs", json=SHORT, headers=bearer).status_code == 202
        revoked = _cli("keys", "revoke", key_id, "--database-url", db_url, cwd=tmp_path)
        assert revoked.returncode == 0 and revoked.stderr.startswith(f"spinaxis: key {key_id} (ci) revoked")
        assert client.get("/v1/runs", headers=bearer).status_code == 401
        stop(process)
    assert _cli("keys", "list", "--database-url", db_url, cwd=tmp_path).stdout.splitlines()[1].split()[-1] != "-"
    again = _cli("keys", "revoke", "key_0000000000000000000000000a", "--database-url", db_url, cwd=tmp_path)
    assert (
        again.returncode == 2 and again.stderr == "spinaxis: error: no key with id 'key_0000000000000000000000000a'\n"
    )
