"""Helpers of the service benchmarks: a stored run, a server subprocess, a keep-alive load generator."""

from __future__ import annotations

import asyncio
import os
import re
import subprocess
import sys
import threading
import time
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path

from fastapi import FastAPI
from fastapi.responses import Response

REPO = Path(__file__).resolve().parent.parent


def bench_app() -> FastAPI:
    """The service app plus a bare endpoint (``/bench/bare``) in the same process (uvicorn --factory)."""
    from service.api.app import create_app
    from service.kit.settings import Settings

    app = create_app(Settings(), require_workers=False)

    @app.get("/bench/bare")
    async def bare() -> Response:
        return Response('{"id": "bare", "state": "succeeded"}', media_type="application/json")

    return app


def store_run(db_url: str, body: Mapping[str, object], chunk_samples: int = 4096) -> str:
    """Migrate ``db_url``, submit ``body`` through the API and run it in this process; returns its id."""
    import warnings

    warnings.filterwarnings("ignore", message=".*httpx2.*")
    from fastapi.testclient import TestClient

    from service.api.app import create_app
    from service.jobs.local import LocalQueue
    from service.jobs.process import WorkerContext, process_run
    from service.kit.settings import Settings
    from service.storage.db import Database, upgrade

    upgrade(db_url)
    settings = Settings(database_url=db_url, workers=0, telemetry_chunk_samples=chunk_samples)
    client = TestClient(create_app(settings, require_workers=False))
    response = client.post("/v1/runs", json=body)
    assert response.status_code == 202, response.text
    db = Database(db_url)
    queue = LocalQueue(db)
    job = queue.reserve(0.01)
    assert job is not None
    outcome = process_run(WorkerContext(db=db, settings=settings, worker_id="bench", queue=queue), job)
    assert outcome == "succeeded", outcome
    db.dispose()
    return str(response.json()["id"])


@contextmanager
def server(db_url: str, *, serve_workers: int | None = None, env: dict[str, str] | None = None) -> Iterator[str]:
    """A server on a free port: ``spinaxis serve`` with workers, or the bench app (uvicorn) without."""
    environment = {**os.environ, "SPINAXIS_DATABASE_URL": db_url, **(env or {})}
    if serve_workers is None:
        import socket

        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            port = s.getsockname()[1]
        cmd = [sys.executable, "-m", "uvicorn", "--factory", "benchmarks.service_common:bench_app",
               "--port", str(port), "--log-level", "warning", "--no-access-log"]  # fmt: skip
        address = f"http://127.0.0.1:{port}"
    else:
        cmd = [sys.executable, "-m", "service.cli.main", "serve", "--port", "0",
               "--workers", str(serve_workers), "--log-level", "warning"]  # fmt: skip
        address = ""
    process = subprocess.Popen(cmd, cwd=REPO, env=environment, stderr=subprocess.PIPE, text=True)
    try:
        if serve_workers is not None:
            assert process.stderr is not None
            while not address:
                line = process.stderr.readline()
                if not line:
                    raise RuntimeError("serve exited")
                found = re.search(r"listening on (http://\S+)", line)
                address = found.group(1) if found else ""
        # Drained from here on: a pipe nobody reads blocks the service's writes to it once full.
        threading.Thread(target=process.stderr.read, daemon=True).start()
        _wait_up(address)
        yield address
    finally:
        process.terminate()
        process.wait(timeout=60)


def _wait_up(address: str, timeout_s: float = 60.0) -> None:
    import httpx

    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        try:
            if httpx.get(address + "/healthz", timeout=1).status_code == 200:
                return
        except httpx.HTTPError:
            pass
        time.sleep(0.05)
    raise RuntimeError(f"{address} did not come up")


async def _one_connection(host: str, port: int, request: bytes, stop_at: float, counts: list[int]) -> None:
    reader, writer = await asyncio.open_connection(host, port)
    n = 0
    try:
        while time.perf_counter() < stop_at:
            writer.write(request)
            head = await reader.readuntil(b"\r\n\r\n")
            match = re.search(rb"content-length: (\d+)", head, re.IGNORECASE)
            assert match and head.startswith(b"HTTP/1.1 200"), head[:200]
            await reader.readexactly(int(match.group(1)))
            n += 1
    finally:
        writer.close()
    counts.append(n)


def requests_per_second(address: str, path: str, *, seconds: float = 5.0, connections: int = 16) -> float:
    """Requests/s of GET ``path`` over ``connections`` keep-alive connections (raw HTTP/1.1, asyncio)."""
    host, port = address.removeprefix("http://").split(":")
    request = f"GET {path} HTTP/1.1\r\nHost: {host}\r\nAccept: */*\r\n\r\n".encode()

    async def run(duration: float) -> float:
        counts: list[int] = []
        t0 = time.perf_counter()
        stop_at = t0 + duration
        await asyncio.gather(*(_one_connection(host, int(port), request, stop_at, counts) for _ in range(connections)))
        return sum(counts) / (time.perf_counter() - t0)

    asyncio.run(run(1.0))  # warm-up
    return asyncio.run(run(seconds))
