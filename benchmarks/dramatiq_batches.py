"""How sweep members are batched over Dramatiq, and what the messages of runs a batch took cost.

Starts the API (`spinaxis serve --workers 0`, SQLite) and `spinaxis worker --processes 2` over the
Redis at SPINAXIS_REDIS_URL, runs one Monte Carlo sweep of `celestial-scan` (7 channels), then
reads the batches from `run_attempts` (attempts started by one worker within 50 ms) and, from the
workers' log, the messages whose runs a batch had already taken (`attempt 1: None`) and the time
between consecutive ones. A new sweep is one message per group of members, so there should be none.

    python benchmarks/dramatiq_batches.py --members 300
"""

from __future__ import annotations

import argparse
import datetime as dt
import os
import re
import secrets
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import httpx
import sqlalchemy as sa

from benchmarks.scale_montecarlo import MC_CHANNELS, sweep_body
from benchmarks.service_common import server

_LOG_TIME = re.compile(r"^\[(\d{4}-\d\d-\d\d \d\d:\d\d:\d\d,\d{3})\] \[PID (\d+)\].*attempt 1: None$")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--members", type=int, default=300)
    args = parser.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="spinaxis-dq-"))
    url = f"sqlite:///{tmp / 'dq.db'}"
    env = {**{k: v for k, v in os.environ.items() if not k.startswith("SPINAXIS_") or k == "SPINAXIS_REDIS_URL"},
           "SPINAXIS_DATABASE_URL": url, "SPINAXIS_QUEUE": "dramatiq",
           "SPINAXIS_REDIS_NAMESPACE": f"spinaxis-dq-{secrets.token_hex(3)}"}  # fmt: skip
    log_path = tmp / "workers.log"
    with server(url, serve_workers=0, env=env) as address, log_path.open("w") as log:
        workers = subprocess.Popen([sys.executable, "-m", "service.cli.main", "worker", "--processes", "2",
                                    "--threads", "1"], cwd=tmp, env=env, stdout=log, stderr=log)  # fmt: skip
        try:
            client = httpx.Client(base_url=address, timeout=60)
            while client.get("/readyz").json()["checks"]["workers"]["alive"] < 2:
                time.sleep(0.2)
            t0 = time.perf_counter()
            body = sweep_body(args.members, None, MC_CHANNELS)
            location = client.post("/v1/sweeps", json=body).headers["Location"]
            while client.get(location).json()["state"] in ("queued", "running"):
                time.sleep(0.3)
            wall = time.perf_counter() - t0
        finally:
            workers.terminate()
            workers.wait(timeout=60)
    engine = sa.create_engine(url)
    with engine.connect() as conn:
        rows = conn.execute(sa.text("SELECT worker_id, started_at FROM run_attempts ORDER BY started_at")).all()
    batches: list[list[dt.datetime]] = []
    last: dict[str, dt.datetime] = {}
    for worker_id, started in rows:
        started = started if isinstance(started, dt.datetime) else dt.datetime.fromisoformat(str(started))
        if worker_id in last and (started - last[worker_id]).total_seconds() < 0.05 and batches:
            batches[-1].append(started)
        else:
            batches.append([started])
        last[worker_id] = started
    dropped: dict[str, list[dt.datetime]] = {}
    for line in log_path.read_text().splitlines():
        found = _LOG_TIME.match(line)
        if found:
            when = dt.datetime.strptime(found.group(1), "%Y-%m-%d %H:%M:%S,%f")
            dropped.setdefault(found.group(2), []).append(when)
    gaps = [
        (b - a).total_seconds() * 1000
        for times in dropped.values()
        for a, b in zip(times, times[1:], strict=False)
        if b > a
    ]
    gaps = [g for g in gaps if g < 100]  # consecutive drops, not the gap across a batch
    print(f"wall {wall:.2f} s; {len(rows)} attempts in {len(batches)} batches of {[len(b) for b in batches]}")
    spacing = f"; median {statistics.median(gaps):.1f} ms apart" if gaps else ""
    print(f"dropped messages (their runs already taken by a batch): {sum(map(len, dropped.values()))}{spacing}")


if __name__ == "__main__":
    main()
