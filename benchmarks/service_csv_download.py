"""CSV download of the full 200-minute celestial-scan telemetry, against sqlite3 + csv directly.

A: GET /v1/runs/{id}/telemetry?format=csv from the service (uvicorn, one process), streamed to a file
   by an httpx client in this process.
B: the same rows read straight from the SQLite file with the sqlite3 module (SELECT of the run's
   telemetry_chunks), decoded with numpy and written with csv.writer to a file.
B2: as B, but formatted with the service's own CSV formatter (service.storage.formats.csv_rows), so
   A/B2 is the cost of the HTTP path alone (query, streaming, uvicorn, client).
Both files are checked to be byte-identical. Also reported: the columnar JSON of the full run and a
dashboard-sized decimated JSON (4 channels, max_points=2000). Goal: A within 2x of B.

Run: python -m benchmarks.service_csv_download [--repeat 5]
"""

from __future__ import annotations

import argparse
import csv
import sqlite3
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import httpx
import numpy as np

from benchmarks.service_common import server, store_run
from schemas.telemetry import CHANNEL_NAMES, CHANNELS_BY_NAME


def direct_csv(db_path: Path, run_id: str, out: Path, *, fast: bool = False) -> int:
    """B: sqlite3 + numpy + csv.writer (B2, ``fast``: the service's formatter)."""
    con = sqlite3.connect(db_path)
    try:
        rows = con.execute(
            "SELECT channel, chunk, data FROM telemetry_chunks WHERE run_id = ? ORDER BY chunk", (run_id,)
        ).fetchall()
    finally:
        con.close()
    parts: dict[str, list[tuple[int, np.ndarray]]] = {}
    for channel, chunk, data in rows:
        parts.setdefault(channel, []).append((chunk, np.frombuffer(data, dtype="<f8")))
    names = [n for n in CHANNEL_NAMES if n in parts]
    arrays = [np.concatenate([a for _, a in sorted(parts[n], key=lambda p: p[0])]) for n in names]
    if fast:
        from engine.encoders import csv_header, csv_rows

        out.write_text(csv_header([CHANNELS_BY_NAME[n].column for n in names]) + csv_rows(arrays))
        return out.stat().st_size
    columns = [a.tolist() for a in arrays]
    with out.open("w", newline="") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow([CHANNELS_BY_NAME[n].column for n in names])
        writer.writerows(zip(*columns, strict=True))
    return out.stat().st_size


def http_download(client: httpx.Client, path: str, out: Path) -> int:
    """A: stream the response body to a file."""
    with client.stream("GET", path) as response, out.open("wb") as f:
        assert response.status_code == 200, response.read()
        for chunk in response.iter_raw():
            f.write(chunk)
    return out.stat().st_size


def timed(fn: Callable[[], int], repeat: int) -> tuple[float, int]:
    times = []
    size = 0
    fn()  # warm-up
    for _ in range(repeat):
        t0 = time.perf_counter()
        size = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), size


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        tmp_path = Path(tmp)
        db_path = tmp_path / "bench.db"
        run_id = store_run(f"sqlite:///{db_path}", {"preset": "celestial-scan"})
        with server(f"sqlite:///{db_path}") as address, httpx.Client(base_url=address, timeout=60) as client:
            a_out, b_out = tmp_path / "a.csv", tmp_path / "b.csv"
            url = f"/v1/runs/{run_id}/telemetry"
            a, a_size = timed(lambda: http_download(client, f"{url}?format=csv", a_out), args.repeat)
            b, b_size = timed(lambda: direct_csv(db_path, run_id, b_out), args.repeat)
            identical = a_out.read_bytes() == b_out.read_bytes()
            b2_out = tmp_path / "b2.csv"
            b2, _ = timed(lambda: direct_csv(db_path, run_id, b2_out, fast=True), args.repeat)
            identical = identical and b2_out.read_bytes() == a_out.read_bytes()
            j, j_size = timed(lambda: http_download(client, f"{url}?format=json", tmp_path / "a.json"), args.repeat)
            d, d_size = timed(
                lambda: http_download(
                    client, f"{url}?format=json&channels=error,thr_x,thr_y,omega_z&max_points=2000", tmp_path / "d.json"
                ),
                args.repeat,
            )
    print("rows x columns: 12001 x 39 (celestial-scan, 12000 s at 1 s)")
    print(f"A  HTTP CSV download          {a * 1000:7.0f} ms  {a_size / 1e6:6.2f} MB")
    print(f"B  sqlite3 + csv.writer       {b * 1000:7.0f} ms  {b_size / 1e6:6.2f} MB   identical bytes: {identical}")
    print(f"B2 sqlite3 + service formatter {b2 * 1000:6.0f} ms")
    print(f"A/B                           {a / b:7.2f}     (goal <= 2)")
    print(f"A/B2                          {a / b2:7.2f}     (the HTTP path's own cost)")
    print(f"   HTTP JSON, full run        {j * 1000:7.0f} ms  {j_size / 1e6:6.2f} MB")
    print(f"   HTTP JSON, 4 ch, 2000 pts  {d * 1000:7.0f} ms  {d_size / 1e3:6.1f} kB")


if __name__ == "__main__":
    main()
