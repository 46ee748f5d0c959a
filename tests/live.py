"""Live servers for the test suites: a real ``spinaxis serve`` in a subprocess (:func:`start_server`), or
an app object served by uvicorn in a thread (:func:`serve_app`), on a free 127.0.0.1 port.

``start_server`` runs uvicorn and local workers on the database it is given (the session's SQLite
or PostgreSQL, the ``databases`` fixture of tests/conftest.py). The server applies the migrations
itself, prints ``listening on http://HOST:PORT`` (port 0 picks a free one) and answers ``/readyz``
with 200 once a worker has compiled the engine and registered.
"""

from __future__ import annotations

import os
import re
import signal
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import httpx

ROOT = Path(__file__).resolve().parents[1]
_LISTENING = re.compile(r"listening on (http://[\d.]+:\d+)")
# The caller's SPINAXIS_* settings do not reach the server (its database, limits and workers are
# the test's), except the choice of engine build.
_ENGINE_KNOBS = ("SPINAXIS_ENGINE", "SPINAXIS_JIT")

# Fast heartbeats and polls so that runs start and cancellations land quickly in tests.
BASE_ENV = {
    "SPINAXIS_HEARTBEAT_S": "0.1",
    "SPINAXIS_WORKER_POLL_S": "0.2",
    "SPINAXIS_RECONCILE_S": "0.5",
    "SPINAXIS_SHUTDOWN_GRACE_S": "10",
    "PYTHONUNBUFFERED": "1",
}


@dataclass
class LiveServer:
    url: str
    database_url: str
    log_path: Path
    process: subprocess.Popen[bytes]

    def log_tail(self, lines: int = 80) -> str:
        try:
            text = self.log_path.read_text(errors="replace")
        except OSError:
            return "(no server log)"
        return "\n".join(text.splitlines()[-lines:])

    def alive(self) -> bool:
        return self.process.poll() is None

    def stop(self) -> None:
        """SIGINT (graceful: uvicorn stops, workers are stopped), then SIGTERM, then SIGKILL."""
        if self.process.poll() is not None:
            return
        for sig, wait_s in ((signal.SIGINT, 30.0), (signal.SIGTERM, 10.0), (signal.SIGKILL, 10.0)):
            self.process.send_signal(sig)
            try:
                self.process.wait(timeout=wait_s)
                return
            except subprocess.TimeoutExpired:
                continue


def start_server(
    directory: Path,
    *,
    workers: int,
    database_url: str,
    env: dict[str, str] | None = None,
    ready_timeout_s: float = 300.0,
) -> LiveServer:
    """Start ``spinaxis serve`` on ``database_url`` with its log in ``directory``; return once it is ready."""
    directory.mkdir(parents=True, exist_ok=True)
    log_path = directory / "server.log"
    child_env = {k: v for k, v in os.environ.items() if not k.startswith("SPINAXIS_") or k in _ENGINE_KNOBS}
    child_env.update(BASE_ENV)
    child_env.update(env or {})
    command = [
        sys.executable,
        "-m",
        "service.cli.main",
        "serve",
        "--host",
        "127.0.0.1",
        "--port",
        "0",
        "--workers",
        str(workers),
        "--database-url",
        database_url,
        "--log-level",
        "warning",
    ]
    with log_path.open("wb") as log:
        process = subprocess.Popen(command, cwd=ROOT, env=child_env, stdout=log, stderr=subprocess.STDOUT)
    server = LiveServer(url="", database_url=database_url, log_path=log_path, process=process)
    deadline = time.monotonic() + ready_timeout_s
    try:
        while not server.url:
            match = _LISTENING.search(log_path.read_text(errors="replace"))
            if match:
                server.url = match.group(1)
            elif not server.alive() or time.monotonic() > deadline:
                raise RuntimeError("the server did not start")
            else:
                time.sleep(0.05)
        _wait_ready(server, deadline)
    except BaseException as exc:
        server.stop()
        raise RuntimeError(f"spinaxis serve is not ready ({exc}); its log:\n{server.log_tail()}") from exc
    return server


def _wait_ready(server: LiveServer, deadline: float) -> None:
    """Poll /readyz until 200 (the first worker compiles the engine: up to a minute on a cold cache)."""
    last = ""
    with httpx.Client(base_url=server.url, timeout=5.0) as http:
        while time.monotonic() < deadline:
            if not server.alive():
                raise RuntimeError(f"the server exited with code {server.process.returncode}")
            try:
                response = http.get("/readyz")
                if response.status_code == 200:
                    return
                last = response.text
            except httpx.TransportError as exc:
                last = repr(exc)
            time.sleep(0.2)
    raise RuntimeError(f"not ready in time; last /readyz: {last[:500]}")


def serve_app(app: Any) -> tuple[str, Callable[[], None]]:
    """Serve ``app`` with uvicorn in a thread on a free 127.0.0.1 port: its base URL and a stop function."""
    import uvicorn

    sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    sock.bind(("127.0.0.1", 0))
    sock.listen(128)
    port = sock.getsockname()[1]
    server = uvicorn.Server(uvicorn.Config(app, log_level="warning", access_log=False, lifespan="off"))
    thread = threading.Thread(target=server.run, kwargs={"sockets": [sock]}, name="test-uvicorn", daemon=True)
    thread.start()
    deadline = time.monotonic() + 30.0
    while not server.started:
        if time.monotonic() > deadline or not thread.is_alive():
            raise RuntimeError("uvicorn did not start")
        time.sleep(0.05)

    def stop() -> None:
        server.should_exit = True
        thread.join(timeout=15.0)
        sock.close()

    return f"http://127.0.0.1:{port}", stop
