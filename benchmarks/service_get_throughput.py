"""GET /v1/runs/{id} throughput against a bare FastAPI endpoint served by the same process.

The server is uvicorn (one process, the default h11 HTTP parser) running the service app with one
extra route, /bench/bare, that returns a constant JSON body without touching the database. A
raw asyncio keep-alive client drives each endpoint in turn, several rounds, and reports medians.
Goal: the run endpoint reaches at least half the bare endpoint's rate.

Run: python -m benchmarks.service_get_throughput [--seconds 5] [--rounds 3] [--connections 16]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
from pathlib import Path

from benchmarks.service_common import requests_per_second, server, store_run


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=5.0)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--connections", type=int, default=16)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        url = f"sqlite:///{Path(tmp) / 'bench.db'}"
        run_id = store_run(url, {"preset": "celestial-scan"})
        with server(url) as address:
            bare, run = [], []
            for _ in range(args.rounds):
                bare.append(requests_per_second(address, "/bench/bare", seconds=args.seconds,
                                                connections=args.connections))  # fmt: skip
                run.append(requests_per_second(address, f"/v1/runs/{run_id}", seconds=args.seconds,
                                               connections=args.connections))  # fmt: skip
    b, r = statistics.median(bare), statistics.median(run)
    print(f"bare endpoint        {b:8.0f} req/s  (rounds: {', '.join(f'{x:.0f}' for x in bare)})")
    print(f"GET /v1/runs/{{id}}    {r:8.0f} req/s  (rounds: {', '.join(f'{x:.0f}' for x in run)})")
    print(f"ratio                {r / b:8.2f}     (goal >= 0.5)")


if __name__ == "__main__":
    main()
