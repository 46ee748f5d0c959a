"""A Monte Carlo sweep of the 200-minute celestial-scan preset through the service, with 1 and 2 workers.

For each worker count: a fresh database, ``spinaxis serve --workers N`` as a subprocess, one
``POST /v1/sweeps`` of ``--members`` members (inertia dispersed 1 % per axis, own noise seed each),
polled until every member finished. Reported: wall time, ns per member-step (wall x workers /
(members x steps)), member-runs per second per core, peak RSS of the worker processes, database size.

    python benchmarks/scale_montecarlo.py --members 1000 --workers 1,2
    python benchmarks/scale_montecarlo.py --members 1000 --workers 2 --database postgres
    python benchmarks/scale_montecarlo.py --members 200 --sample-interval-s 10   # lighter telemetry
    python benchmarks/scale_montecarlo.py --members 200 --channels ''            # all 39 channels
    python benchmarks/scale_montecarlo.py --members 1000 --workers 2 --noise     # noisy sensors
"""

from __future__ import annotations

import argparse
import json
import os
import re
import secrets
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

import httpx

REPO = Path(__file__).resolve().parent.parent
PG_ADMIN = os.environ.get("SPINAXIS_TEST_PG_ADMIN", "postgresql://postgres@127.0.0.1:5432/postgres")


# What a Monte Carlo of the control system is judged on (Figs. 5-8): 7 channels of 39.
MC_CHANNELS = "t,ref_error,delta_x,delta_y,spin_rate_error,thr_x,thr_y"

# --noise: every sensor noisy (each member draws its own noise from its own seed).
NOISE = {
    "sensors.fine_sun.noise_deg": 0.01,
    "sensors.coarse_sun.noise_deg": 0.5,
    "sensors.gyros.noise_deg_s": 1e-4,
    "sensors.gyros.drift_deg_s_per_sqrt_s": 1e-6,
}


def sweep_body(
    members: int, sample_interval_s: float | None, channels: str | None = None, noise: bool = False
) -> dict[str, Any]:
    overrides: dict[str, Any] = dict(NOISE) if noise else {}
    if sample_interval_s is not None:
        overrides["telemetry.sample_interval_s"] = sample_interval_s
    if channels:
        overrides["telemetry.channels"] = channels.split(",")
    return {
        "name": "scale-montecarlo",
        "preset": "celestial-scan",
        "overrides": overrides,
        "monte_carlo": {
            "count": members,
            "seed": 2026,
            "dispersions": [
                {
                    "path": "spacecraft.inertia_kg_m2",
                    "kind": "normal",
                    "sigma": 0.01,
                    "relative": True,
                    "per_axis": True,
                },
            ],  # fmt: skip
        },
    }


def _children(pid: int) -> list[int]:
    out = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:
                continue
            if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
                out.append(int(entry.name))
    return out


def _cpu_s(pid: int) -> float:
    """User + system CPU time of a live process so far [s]."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return 0.0
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _hwm_kib(pid: int) -> int:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1])
    except OSError:
        pass
    return 0


def _database(kind: str, tmp: Path) -> tuple[str, Any]:
    if kind == "sqlite":
        path = tmp / f"bench-{secrets.token_hex(3)}.db"

        def size() -> int:
            return sum(p.stat().st_size for p in tmp.glob(path.name + "*"))

        return f"sqlite:///{path}", (size, lambda: None)
    import psycopg
    import sqlalchemy as sa

    name = f"spinaxis_bench_{secrets.token_hex(4)}"
    with psycopg.connect(PG_ADMIN, autocommit=True) as conn:
        conn.execute(f'CREATE DATABASE "{name}"')
    url = sa.make_url(PG_ADMIN).set(drivername="postgresql+psycopg", database=name).render_as_string(False)

    def pg_size() -> int:
        with psycopg.connect(PG_ADMIN, autocommit=True) as conn:
            row = conn.execute("SELECT pg_database_size(%s)", (name,)).fetchone()
            return int(row[0]) if row else 0

    def drop() -> None:
        with psycopg.connect(PG_ADMIN, autocommit=True) as conn:
            conn.execute(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)')

    return url, (pg_size, drop)


def _descendants(pid: int) -> list[int]:
    out = []
    for child in _children(pid):
        out += [child, *_descendants(child)]
    return out


def run_once(
    workers: int,
    members: int,
    kind: str,
    sample_interval_s: float | None,
    channels: str | None,
    queue: str = "local",
    noise: bool = False,
) -> dict[str, Any]:
    with tempfile.TemporaryDirectory(prefix="spinaxis-scale-") as tmpdir:
        tmp = Path(tmpdir)
        url, (size, drop) = _database(kind, tmp)
        env = {**{k: v for k, v in os.environ.items() if not k.startswith("SPINAXIS_")},
               "SPINAXIS_DATABASE_URL": url, "SPINAXIS_MAX_SWEEP_MEMBERS": str(max(members, 10_000)),
               "SPINAXIS_MAX_QUEUED_RUNS_PER_OWNER": str(max(members, 10_000))}  # fmt: skip
        remote = None
        if queue == "dramatiq":
            env.update(SPINAXIS_QUEUE="dramatiq", SPINAXIS_REDIS_NAMESPACE=f"spinaxis-bench-{secrets.token_hex(4)}")
        proc = subprocess.Popen(
            [sys.executable, "-m", "service.cli.main", "serve", "--port", "0",
             "--workers", "0" if remote or queue == "dramatiq" else str(workers), "--log-level", "warning"],
            cwd=tmp, env=env, stderr=subprocess.PIPE, text=True,
        )  # fmt: skip
        if queue == "dramatiq":
            remote = subprocess.Popen(
                [sys.executable, "-m", "service.cli.main", "worker", "--processes", str(workers), "--threads", "1"],
                cwd=tmp, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
            )  # fmt: skip
        try:
            assert proc.stderr is not None
            address = None
            while address is None:
                line = proc.stderr.readline()
                if not line:
                    raise SystemExit(f"serve exited: {proc.wait()}")
                found = re.search(r"listening on (http://\S+)", line)
                address = found.group(1) if found else None
            # Drained from here on: a pipe nobody reads blocks the service's writes to it once full.
            threading.Thread(target=proc.stderr.read, daemon=True).start()
            client = httpx.Client(base_url=address, timeout=600)
            while client.get("/readyz").status_code != 200:  # workers warmed up and alive
                time.sleep(0.2)
            if remote is not None:  # the API is ready before the workers: wait for them to register
                while client.get("/readyz").json()["checks"]["workers"]["alive"] < workers:
                    time.sleep(0.2)
            t0 = time.perf_counter()
            response = client.post("/v1/sweeps", json=sweep_body(members, sample_interval_s, channels, noise))
            assert response.status_code == 202, response.text
            submit_s = time.perf_counter() - t0
            location = response.headers["Location"]
            hwm: dict[int, int] = {}
            cpu: dict[int, float] = {}
            api_cpu0 = _cpu_s(proc.pid)

            def worker_pids() -> list[int]:
                return _descendants(remote.pid) if remote is not None else _children(proc.pid)

            worker_cpu0 = {child: _cpu_s(child) for child in worker_pids()}
            api_hwm = 0
            while True:
                doc = client.get(location, params={}).json()
                for child in worker_pids():
                    hwm[child] = max(hwm.get(child, 0), _hwm_kib(child))
                    cpu[child] = _cpu_s(child) - worker_cpu0.get(child, 0.0)
                api_cpu = _cpu_s(proc.pid) - api_cpu0
                api_hwm = max(api_hwm, _hwm_kib(proc.pid))
                if doc["state"] not in ("queued", "running"):
                    break
                time.sleep(0.5)
            wall = time.perf_counter() - t0
            member = client.get(f"/v1/runs/{client.get(location + '/runs.csv').text.splitlines()[1].split(',')[1]}")
            scenario = member.json()["scenario"]
            steps = scenario["duration_s"] / scenario["step_s"]
            failures: list[dict[str, Any]] = []
            for line in client.get(location + "/runs.csv").text.splitlines()[1:]:
                index, run_id, state = line.split(",")[:3]
                if state != "succeeded" and len(failures) < 5:
                    error = client.get(f"/v1/runs/{run_id}").json().get("error") or {}
                    failures.append({"index": int(index), "state": state, "type": error.get("type"),
                                     "detail": error.get("detail")})  # fmt: skip
            db_bytes = size()
            client.close()
        finally:
            for p in (remote, proc):
                if p is not None:
                    p.terminate()
                    p.wait(timeout=60)
            drop()
    return {
        "workers": workers,
        "members": members,
        "database": kind,
        "queue": queue,
        "noise": noise,
        "state": doc["state"],
        "completed": doc["completed"],
        "failed": doc["failed"],
        "submit_s": round(submit_s, 2),
        "wall_s": round(wall, 2),
        "steps_per_member": steps,
        "ns_per_member_step": round(wall * workers / (members * steps) * 1e9, 1),
        "member_runs_per_s": round(members / wall, 2),
        "member_runs_per_s_per_core": round(members / wall / workers, 2),  # a worker process per core
        # Per core of the machine: a worker's storing thread and the API use the cores too.
        "member_runs_per_s_per_machine_core": round(members / wall / (os.cpu_count() or 1), 2),
        "peak_rss_mib_per_worker": round(max(hwm.values(), default=0) / 1024, 1),
        "peak_rss_mib_all_workers": round(sum(hwm.values()) / 1024, 1),
        "peak_rss_mib_api": round(api_hwm / 1024, 1),
        "database_mib": round(db_bytes / 2**20, 1),
        "cpu_s_workers": round(sum(cpu.values()), 2),
        "cpu_s_api": round(api_cpu, 2),
        "telemetry_samples_per_member": member.json()["telemetry"]["samples"],
        "failures": failures,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--members", type=int, default=1000)
    parser.add_argument("--workers", default="1,2", help="comma-separated worker counts")
    parser.add_argument("--database", choices=("sqlite", "postgres"), default="sqlite")
    parser.add_argument(
        "--queue", choices=("local", "dramatiq"), default="local", help="dramatiq: Redis at SPINAXIS_REDIS_URL"
    )
    parser.add_argument("--sample-interval-s", type=float, default=None, help="override the preset's 1 s")
    parser.add_argument("--channels", default=MC_CHANNELS, help="recorded channels, comma-separated ('' = all 39)")
    parser.add_argument("--noise", action="store_true", help="noisy sun sensors and gyros (NOISE)")
    args = parser.parse_args()
    for n in [int(w) for w in args.workers.split(",")]:
        result = run_once(
            n, args.members, args.database, args.sample_interval_s, args.channels or None, args.queue, args.noise
        )
        result["channels"] = len(args.channels.split(",")) if args.channels else 39
        print(json.dumps(result), flush=True)


if __name__ == "__main__":
    main()
