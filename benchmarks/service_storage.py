"""Telemetry storage: bytes per simulated hour, and the chunk size against read patterns.

For each chunk size (samples per blob) a fresh SQLite file stores N celestial-scan runs (200 min,
1 s sampling, all 39 channels) through the real worker function, then:
  size:    database growth per run (page_count x page_size after a WAL checkpoint) per simulated hour,
           against the raw payload (39 channels x 8 bytes x samples);
  window:  median time to read a 10-minute window of 2 channels (TelemetryReader.window + read);
  full:    median time to read every channel of a run (the CSV download's reads, without formatting);
  write:   median time of the results transaction (telemetry + metrics + events + final state).

Run: python -m benchmarks.service_storage [--runs 3] [--chunks 1024,4096,16384]
"""

from __future__ import annotations

import argparse
import sqlite3
import statistics
import tempfile
import time
from pathlib import Path

from benchmarks.service_common import store_run
from schemas.telemetry import CHANNEL_NAMES
from service.storage.db import Database
from service.storage.telemetry import TelemetryReader

SCAN = {"preset": "celestial-scan"}
HOURS = 12000.0 / 3600.0


def db_bytes(path: Path) -> int:
    con = sqlite3.connect(path)
    try:
        con.execute("PRAGMA wal_checkpoint(TRUNCATE)")
        pages = con.execute("PRAGMA page_count").fetchone()[0]
        size = con.execute("PRAGMA page_size").fetchone()[0]
    finally:
        con.close()
    return int(pages * size)


def measure(chunk: int, runs: int, tmp: Path) -> dict[str, float]:
    path = tmp / f"c{chunk}.db"
    url = f"sqlite:///{path}"
    from service.storage.db import upgrade

    upgrade(url)
    empty = db_bytes(path)
    ids, writes = [], []
    for _ in range(runs):
        t0 = time.perf_counter()
        ids.append(store_run(url, SCAN, chunk_samples=chunk))
        writes.append(time.perf_counter() - t0)  # includes the 0.06 s simulation and the API call
    grown = (db_bytes(path) - empty) / runs
    db = Database(url)
    window_t, full_t = [], []
    for _ in range(15):
        with db.read() as conn:
            reader = TelemetryReader(conn, ids[0])
            t0 = time.perf_counter()
            w = reader.window(6000.0, 6600.0)
            reader.read(["error", "thr_x"], w)
            window_t.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            w = reader.window(0.0, 12000.0)
            reader.read(list(CHANNEL_NAMES[1:]), w)
            full_t.append(time.perf_counter() - t0)
    db.dispose()
    return {
        "chunk": chunk,
        "bytes_per_run": grown,
        "window_ms": statistics.median(window_t) * 1000,
        "full_ms": statistics.median(full_t) * 1000,
        "store_ms": statistics.median(writes) * 1000,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--chunks", default="1024,4096,16384")
    args = parser.parse_args()
    raw = 39 * 8 * 12001
    print(f"celestial-scan: 12001 samples x 39 channels = {raw / 1e6:.2f} MB raw float64 per run ({HOURS:.2f} h)")
    print(f"{'chunk':>6} {'MB/run':>8} {'MB/sim-hour':>12} {'overhead':>9} {'10-min window':>14} {'full read':>10} "
          f"{'submit+run+store':>17}")  # fmt: skip
    with tempfile.TemporaryDirectory() as tmp:
        for chunk in (int(c) for c in args.chunks.split(",")):
            m = measure(chunk, args.runs, Path(tmp))
            print(
                f"{chunk:>6} {m['bytes_per_run'] / 1e6:>8.2f} {m['bytes_per_run'] / HOURS / 1e6:>12.2f} "
                f"{m['bytes_per_run'] / raw - 1:>8.1%} {m['window_ms']:>11.2f} ms {m['full_ms']:>7.1f} ms "
                f"{m['store_ms']:>14.0f} ms"
            )


if __name__ == "__main__":
    main()
