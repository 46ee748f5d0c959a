"""Time from POST /v1/runs to the run being claimed (state running) with an idle worker.

Starts ``spinaxis serve --workers 1`` on a fresh SQLite file, waits for the worker, then submits
short runs one at a time (gg-free-spin, 60 s simulated), waiting for each to finish and the worker
to be idle again. Two figures per run:
  server: started_at - created_at from the run itself (the claim's timestamp minus the insert's);
  client: from sending the POST until a GET first shows a state other than queued (GET polled
          back to back; an upper bound, it includes the POST's own response and the polling).

Run: python -m benchmarks.service_latency [--runs 30]
"""

from __future__ import annotations

import argparse
import datetime as dt
import statistics
import tempfile
import time
from pathlib import Path

import httpx

from benchmarks.service_common import server
from service.storage.db import upgrade

BODY = {"preset": "gg-free-spin", "overrides": {"duration_s": 60.0}}


def _ts(text: str) -> dt.datetime:
    return dt.datetime.fromisoformat(text.replace("Z", "+00:00"))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=30)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        url = f"sqlite:///{Path(tmp) / 'bench.db'}"
        upgrade(url)
        with server(url, serve_workers=1) as address, httpx.Client(base_url=address, timeout=30) as client:
            deadline = time.monotonic() + 120
            while client.get("/readyz").status_code != 200:
                assert time.monotonic() < deadline, "worker did not start"
                time.sleep(0.1)
            server_ms, client_ms = [], []
            for _ in range(args.runs + 1):
                time.sleep(0.3)  # let the worker go back to waiting on the doorbell
                t0 = time.perf_counter()
                run_id = client.post("/v1/runs", json=BODY).json()["id"]
                while (doc := client.get(f"/v1/runs/{run_id}").json())["state"] == "queued":
                    pass
                t1 = time.perf_counter()
                while doc["state"] not in ("succeeded", "failed"):
                    doc = client.get(f"/v1/runs/{run_id}").json()
                server_ms.append((_ts(doc["started_at"]) - _ts(doc["created_at"])).total_seconds() * 1000)
                client_ms.append((t1 - t0) * 1000)
    server_ms, client_ms = server_ms[1:], client_ms[1:]  # the first run is a warm-up

    def p95(xs: list[float]) -> float:
        return sorted(xs)[max(0, round(0.95 * len(xs)) - 1)]

    print(f"runs: {len(server_ms)}, one idle worker, spinaxis serve on SQLite")
    figures = (("server (created_at -> started_at)", server_ms), ("client (POST sent -> GET running)", client_ms))
    for label, xs in figures:
        print(f"{label}  median {statistics.median(xs):6.1f} ms   p95 {p95(xs):6.1f} ms")


if __name__ == "__main__":
    main()
