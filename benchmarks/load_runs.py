"""Load: many runs submitted at once with Idempotency-Keys (some re-sent), while other clients poll.

``spinaxis serve --workers N`` on a fresh database (a subprocess); ``--clients`` concurrent
submitters POST ``--runs`` short runs, each with its own Idempotency-Key, and re-send a fraction of
them with the same key (at the same moment, or after the first answer); ``--pollers`` clients GET
``/v1/runs/{id}`` of accepted runs meanwhile. Once every accepted run has finished, the database is
checked: one run per key, as many run rows as accepted runs, each run succeeded by exactly one
attempt with one set of results. Reported: accepted, completed, duplicates, 5xx, bodies saying
"database is locked", other errors, p50/p99 latency of POST and GET, wall time.

    python benchmarks/load_runs.py --runs 500 --clients 32 --workers 2
    python benchmarks/load_runs.py --runs 500 --clients 32 --workers 2 --database postgres
    python benchmarks/load_runs.py --runs 60 --clients 8 --json        # what tests/service/test_load.py runs

A 409 idempotency-conflict (the same key still in flight) and a 503 are retried after their
Retry-After, as a client should; every 5xx is counted all the same.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import random
import re
import secrets
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import uuid
from collections import Counter, defaultdict
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import httpx

REPO = Path(__file__).resolve().parent.parent
PG_ADMIN = os.environ.get("SPINAXIS_TEST_PG_ADMIN", "postgresql://postgres@127.0.0.1:5432/postgres")
LOCKED = "database is locked"


def run_body(index: int, duration_s: float) -> dict[str, Any]:
    """A short run; the name makes every body differ (a re-sent one must match its first exactly)."""
    return {
        "preset": "gg-free-spin",
        "overrides": {"duration_s": duration_s, "telemetry.sample_interval_s": 10.0, "name": f"load-{index}"},
    }


@dataclass
class Figures:
    """What one load run measured; :meth:`problems` lists the broken invariants."""

    runs: int
    clients: int
    pollers: int
    workers: int
    database: str
    resent: int = 0
    accepted: int = 0
    completed: int = 0
    failed_runs: int = 0
    duplicates: int = 0
    run_rows: int = 0
    runs_not_once: int = 0
    server_errors: int = 0
    locked_bodies: int = 0
    other_errors: dict[str, int] = field(default_factory=dict)
    retried_409: int = 0
    retried_503: int = 0
    post_count: int = 0
    get_count: int = 0
    post_p50_ms: float = 0.0
    post_p99_ms: float = 0.0
    get_p50_ms: float = 0.0
    get_p99_ms: float = 0.0
    submit_s: float = 0.0
    wall_s: float = 0.0

    def problems(self) -> list[str]:
        out = []
        if self.accepted != self.runs:
            out.append(f"{self.accepted} of {self.runs} runs accepted")
        if self.completed != self.accepted:
            out.append(f"{self.completed} of {self.accepted} accepted runs succeeded")
        if self.duplicates:
            out.append(f"{self.duplicates} duplicate run(s) for a key")
        if self.run_rows != self.accepted:
            out.append(f"{self.run_rows} run rows for {self.accepted} accepted runs")
        if self.runs_not_once:
            out.append(f"{self.runs_not_once} run(s) not finished by exactly one attempt with one result")
        if self.server_errors:
            out.append(f"{self.server_errors} 5xx response(s)")
        if self.locked_bodies:
            out.append(f"{self.locked_bodies} response(s) saying {LOCKED!r}")
        if self.other_errors:
            out.append(f"other error responses: {self.other_errors}")
        return out


class Recorder:
    """Latencies and statuses of every request (one event loop: no lock needed)."""

    def __init__(self) -> None:
        self.latency: dict[str, list[float]] = defaultdict(list)
        self.statuses: Counter[tuple[str, int]] = Counter()
        self.locked = 0

    async def request(self, client: httpx.AsyncClient, method: str, url: str, **kwargs: Any) -> httpx.Response:
        t0 = time.perf_counter()
        response = await client.request(method, url, **kwargs)
        self.latency[method].append(time.perf_counter() - t0)
        self.statuses[(method, response.status_code)] += 1
        if LOCKED in response.text:
            self.locked += 1
        return response


def _percentile_ms(values: list[float], q: float) -> float:
    if not values:
        return 0.0
    if len(values) == 1:
        return values[0] * 1000
    return statistics.quantiles(values, n=1000, method="inclusive")[round(q * 1000) - 1] * 1000


async def _submit(
    rec: Recorder, client: httpx.AsyncClient, body: dict[str, Any], key: str, seen: list[str], errors: Counter[str]
) -> None:
    """POST until the run is accepted (retrying 409 in-flight and 503 after Retry-After); note its id."""
    for _ in range(50):
        r = await rec.request(client, "POST", "/v1/runs", json=body, headers={"Idempotency-Key": key})
        if r.status_code == 202:
            seen.append(r.json()["id"])
            return
        if r.status_code in (409, 503):
            errors[f"retried {r.status_code}"] += 1
            await asyncio.sleep(min(float(r.headers.get("retry-after", "1")), 1.0) * random.uniform(0.2, 1.0))
            continue
        errors[f"POST {r.status_code} {r.text[:200]}"] += 1
        return
    errors["POST gave up after 50 tries"] += 1


async def _load(
    address: str,
    runs: int,
    clients: int,
    pollers: int,
    resend: float,
    duration_s: float,
    timeout_s: float,
    poll_interval_s: float,
) -> tuple[Recorder, dict[str, list[str]], Counter[str], float]:
    rec = Recorder()
    errors: Counter[str] = Counter()
    ids_by_key: dict[str, list[str]] = defaultdict(list)
    to_poll: list[str] = []  # accepted runs not seen finished yet
    rng = random.Random(2026)
    limits = httpx.Limits(max_connections=clients + pollers, max_keepalive_connections=clients + pollers)
    async with httpx.AsyncClient(base_url=address, timeout=60.0, limits=limits) as client:
        gate = asyncio.Semaphore(clients)
        done_submitting = asyncio.Event()

        async def one(index: int) -> None:
            key = str(uuid.uuid4())
            body = run_body(index, duration_s)
            seen = ids_by_key[key]
            async with gate:
                if rng.random() < resend / 2:  # the same request twice at once (a client's retry racing it)
                    await asyncio.gather(*(_submit(rec, client, body, key, seen, errors) for _ in range(2)))
                else:
                    await _submit(rec, client, body, key, seen, errors)
                    if rng.random() < resend / 2:  # re-sent after the answer (a lost response)
                        await _submit(rec, client, body, key, seen, errors)
            to_poll.extend(set(seen))

        async def poll() -> None:
            while not done_submitting.is_set() or to_poll:
                if not to_poll:
                    await asyncio.sleep(poll_interval_s)
                    continue
                run_id = rng.choice(to_poll)
                r = await rec.request(client, "GET", f"/v1/runs/{run_id}")
                if r.status_code != 200:
                    errors[f"GET {r.status_code} {r.text[:200]}"] += 1
                elif r.json()["state"] not in ("queued", "running") and run_id in to_poll:
                    to_poll.remove(run_id)  # finished: poll the others
                await asyncio.sleep(poll_interval_s)

        t0 = time.perf_counter()
        poll_tasks = [asyncio.create_task(poll()) for _ in range(pollers)]
        await asyncio.gather(*(one(i) for i in range(runs)))
        submit_s = time.perf_counter() - t0
        done_submitting.set()
        deadline = time.monotonic() + timeout_s
        while True:  # every accepted run finished?
            r = await rec.request(client, "GET", "/v1/runs", params={"state": "queued,running", "page_size": 1})
            if r.status_code == 200 and not r.json()["runs"]:
                break
            if time.monotonic() > deadline:
                errors["runs still queued or running at the timeout"] += 1
                break
            await asyncio.sleep(0.2)
        to_poll.clear()
        await asyncio.gather(*poll_tasks)
    return rec, ids_by_key, errors, submit_s


def _check_database(url: str, run_ids: set[str]) -> tuple[int, int, int, int]:
    """(run rows, succeeded, failed, runs not finished by exactly one attempt with one result)."""
    import sqlalchemy as sa

    from service.storage.db import Database
    from service.storage.models import run_attempts, run_metrics, runs

    db = Database(url)
    try:
        with db.read() as conn:
            rows = int(conn.execute(sa.select(sa.func.count()).select_from(runs)).scalar_one())
            states = Counter(str(s) for s in conn.execute(sa.select(runs.c.state)).scalars())
            attempts = Counter(
                str(r) for r in conn.execute(
                    sa.select(run_attempts.c.run_id).where(run_attempts.c.outcome == "succeeded")
                ).scalars()
            )  # fmt: skip
            results = Counter(str(r) for r in conn.execute(sa.select(run_metrics.c.run_id)).scalars())
    finally:
        db.dispose()
    not_once = sum(1 for i in run_ids if attempts[i] != 1 or results[i] != 1)
    return rows, states["succeeded"], states["failed"], not_once


@contextmanager
def database(kind: str, tmp: Path, url: str | None = None) -> Iterator[str]:
    """A fresh, empty database URL (``spinaxis serve`` migrates it); PostgreSQL ones are dropped after."""
    if url is not None:  # the caller's (the tests make and drop their own)
        yield url
        return
    if kind == "sqlite":
        yield f"sqlite:///{tmp / 'load.db'}"
        return
    import psycopg
    import sqlalchemy as sa

    name = f"spinaxis_bench_{secrets.token_hex(4)}"
    with psycopg.connect(PG_ADMIN, autocommit=True) as conn:
        conn.execute(f'CREATE DATABASE "{name}"')
    try:
        yield sa.make_url(PG_ADMIN).set(drivername="postgresql+psycopg", database=name).render_as_string(False)
    finally:
        with psycopg.connect(PG_ADMIN, autocommit=True) as conn:
            conn.execute(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)')


@contextmanager
def serve(url: str, workers: int, cwd: Path, env: dict[str, str] | None = None) -> Iterator[tuple[str, list[str]]]:
    """``spinaxis serve`` on a free port until its workers are ready; yields its address and its log."""
    environment = {**{k: v for k, v in os.environ.items() if not k.startswith("SPINAXIS_")},
                   "SPINAXIS_DATABASE_URL": url, **(env or {})}  # fmt: skip
    process = subprocess.Popen(
        [sys.executable, "-m", "service.cli.main", "serve", "--port", "0", "--workers", str(workers),
         "--log-level", "warning"],
        cwd=cwd, env=environment, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    log: list[str] = []
    found = threading.Event()

    def drain() -> None:  # keeps the pipe from filling while the service runs
        assert process.stderr is not None
        for line in process.stderr:
            log.append(line)
            if "listening on" in line:
                found.set()

    threading.Thread(target=drain, daemon=True).start()
    try:
        deadline = time.monotonic() + 180
        while not found.wait(0.1):
            if process.poll() is not None or time.monotonic() > deadline:
                raise RuntimeError("serve did not start:\n" + "".join(log[-30:]))
        address = next(m.group(1) for line in log if (m := re.search(r"listening on (http://\S+)", line)))
        while httpx.get(address + "/readyz", timeout=10).status_code != 200:  # workers warmed up
            if time.monotonic() > deadline:
                raise RuntimeError("serve not ready:\n" + "".join(log[-30:]))
            time.sleep(0.2)
        yield address, log
    finally:
        process.terminate()
        try:
            process.wait(timeout=60)
        except subprocess.TimeoutExpired:
            process.kill()


def run_load(
    *,
    runs: int,
    clients: int,
    workers: int,
    pollers: int | None = None,
    resend: float = 0.2,
    kind: str = "sqlite",
    duration_s: float = 600.0,
    timeout_s: float = 600.0,
    poll_interval_s: float = 0.02,
    env: dict[str, str] | None = None,
    url: str | None = None,
) -> Figures:
    """Start a service on a fresh ``kind`` database (or on the empty one at ``url``), load it, check it."""
    pollers = max(1, clients // 4) if pollers is None else pollers
    figures = Figures(runs=runs, clients=clients, pollers=pollers, workers=workers, database=kind)
    with tempfile.TemporaryDirectory(prefix="spinaxis-load-") as tmpdir, database(kind, Path(tmpdir), url) as db_url:
        with serve(db_url, workers, Path(tmpdir), env) as (address, _log):
            t0 = time.perf_counter()
            rec, ids_by_key, errors, figures.submit_s = asyncio.run(
                _load(address, runs, clients, pollers, resend, duration_s, timeout_s, poll_interval_s)
            )
            figures.wall_s = time.perf_counter() - t0
        run_ids = {i for ids in ids_by_key.values() for i in ids}
        figures.resent = sum(1 for ids in ids_by_key.values() if len(ids) > 1)
        figures.accepted = len(run_ids)
        figures.duplicates = sum(len(set(ids)) - 1 for ids in ids_by_key.values() if ids)
        checked = _check_database(db_url, run_ids)
        figures.run_rows, figures.completed, figures.failed_runs, figures.runs_not_once = checked
    figures.server_errors = sum(n for (_, status), n in rec.statuses.items() if status >= 500)
    figures.locked_bodies = rec.locked
    figures.retried_409 = errors.pop("retried 409", 0)
    figures.retried_503 = errors.pop("retried 503", 0)
    figures.other_errors = dict(errors)
    figures.post_count, figures.get_count = len(rec.latency["POST"]), len(rec.latency["GET"])
    figures.post_p50_ms = _percentile_ms(rec.latency["POST"], 0.50)
    figures.post_p99_ms = _percentile_ms(rec.latency["POST"], 0.99)
    figures.get_p50_ms = _percentile_ms(rec.latency["GET"], 0.50)
    figures.get_p99_ms = _percentile_ms(rec.latency["GET"], 0.99)
    return figures


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=500)
    parser.add_argument("--clients", type=int, default=32, help="concurrent submitters")
    parser.add_argument("--pollers", type=int, default=None, help="concurrent status pollers (default clients/4)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--resend", type=float, default=0.2, help="fraction of runs POSTed twice with their key")
    parser.add_argument("--duration-s", type=float, default=600.0, help="simulated time of each run [s]")
    parser.add_argument("--poll-interval-s", type=float, default=0.02, help="pause of each poller between GETs")
    parser.add_argument("--database", choices=("sqlite", "postgres"), default="sqlite")
    parser.add_argument("--timeout-s", type=float, default=1800.0, help="give up waiting for the runs after this")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = parser.parse_args(argv)
    figures = run_load(
        runs=args.runs, clients=args.clients, workers=args.workers, pollers=args.pollers, resend=args.resend,
        kind=args.database, duration_s=args.duration_s, timeout_s=args.timeout_s, poll_interval_s=args.poll_interval_s,
    )  # fmt: skip
    if args.json:
        print(json.dumps(asdict(figures), indent=2))
    else:
        f = figures
        print(f"{f.runs} runs, {f.clients} clients + {f.pollers} pollers, {f.workers} workers, {f.database}")
        print(f"accepted {f.accepted} (re-sent {f.resent}), completed {f.completed}, failed {f.failed_runs}, "
              f"duplicates {f.duplicates}, run rows {f.run_rows}, not exactly once {f.runs_not_once}")  # fmt: skip
        print(f"5xx {f.server_errors}, '{LOCKED}' {f.locked_bodies}, retried 409 {f.retried_409}, "
              f"retried 503 {f.retried_503}, other errors {f.other_errors or 0}")  # fmt: skip
        print(f"POST x{f.post_count}: p50 {f.post_p50_ms:.1f} ms, p99 {f.post_p99_ms:.1f} ms; "
              f"GET x{f.get_count}: p50 {f.get_p50_ms:.1f} ms, p99 {f.get_p99_ms:.1f} ms")  # fmt: skip
        print(f"submitted in {f.submit_s:.1f} s, all finished in {f.wall_s:.1f} s")
    problems = figures.problems()
    for problem in problems:
        print(f"FAILED: {problem}", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
