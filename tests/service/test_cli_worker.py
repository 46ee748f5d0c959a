"""The image's entry commands start from a plain environment: ``spinaxis serve|worker|sweep --help``."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest


@pytest.mark.parametrize("command", ["serve", "worker", "sweep", "db"])
def test_entry_commands_answer_help(command: str) -> None:
    done = subprocess.run([sys.executable, "-m", "service.cli.main", command, "--help"],
                          capture_output=True, text=True, timeout=60)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert command in done.stdout


def test_worker_help_names_processes_and_threads() -> None:
    out = subprocess.run([sys.executable, "-m", "service.cli.main", "worker", "--help"],
                         capture_output=True, text=True, timeout=60).stdout  # fmt: skip
    assert "--processes" in out and "--threads" in out


def test_worker_execs_dramatiq_with_one_thread_prefetch_1_and_single_threaded_numerics(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    """`spinaxis worker` replaces itself with Dramatiq's CLI: the command line and environment it
    hands over give one thread per process and prefetch 1, as Dramatiq itself reads them."""
    import argparse
    import os

    from service.cli import worker

    captured: dict[str, object] = {}

    def fake_exec(file: str, argv: list[str], env: dict[str, str]) -> None:
        captured.update(file=file, argv=argv, env=env)

    monkeypatch.setattr(os, "execvpe", fake_exec)
    monkeypatch.setenv("SPINAXIS_DATABASE_URL", f"sqlite:///{tmp_path / 'w.db'}")
    args = argparse.Namespace(processes="3", threads="1", database_url=None, redis_url=None, no_migrate=True)
    assert worker.run_worker(args) == 0
    argv, env = captured["argv"], captured["env"]
    assert isinstance(argv, list) and isinstance(env, dict)
    assert argv[1:4] == ["-m", "dramatiq", worker.BROKER_MODULE]
    assert argv[argv.index("--processes") + 1] == "3" and argv[argv.index("--threads") + 1] == "1"
    assert argv[argv.index("--queues") + 1] == "spinaxis-runs"
    probe = (
        "import dramatiq.worker as w, numba; print(w.QUEUE_PREFETCH, w.DELAY_QUEUE_PREFETCH, numba.get_num_threads())"
    )
    out = subprocess.run([sys.executable, "-c", probe], env=env, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["1", "1", "1"]
    for name in ("--processes", "--threads"):
        bad = argparse.Namespace(**{**vars(args), name.strip("-"): "0"})
        with pytest.raises(worker.CLIError, match=f"{name}: must be in"):
            worker.run_worker(bad)


@pytest.mark.parametrize(
    ("body", "says"),
    [
        ({"preset": "gg-free-spin"}, "sweep: Value error, give exactly one of grid or monte_carlo"),
        (
            {"preset": "gg-free-spin", "grid": [{"path": "initial.spin_rate_rpm", "values": []}]},
            "grid.0.values: List should have at least 1 item after validation, not 0",
        ),
    ],
)
def test_sweep_refuses_an_invalid_file_in_one_line(tmp_path: Path, body: dict[str, object], says: str) -> None:
    """One line on stderr naming the file, the field and the reason; nothing is sent."""
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(body))
    done = subprocess.run([sys.executable, "-m", "service.cli.main", "sweep", str(path),
                           "--server", "http://127.0.0.1:1"], capture_output=True, text=True, timeout=60)  # fmt: skip
    assert done.returncode == 2 and done.stdout == ""
    assert done.stderr == f"spinaxis: error: {path}: not a valid sweep: {says}\n", done.stderr


def _sweep_and_wait(tmp_path: Path, databases: object, grid: dict[str, object]) -> subprocess.CompletedProcess[str]:
    """``spinaxis sweep FILE --wait --csv runs.csv`` of a 200 s free-spin grid against a fresh server."""
    from tests.service.test_serve import serve

    url = databases.new()  # type: ignore[attr-defined]
    path = tmp_path / "sweep.json"
    path.write_text(json.dumps({"preset": "gg-free-spin", "overrides": {"duration_s": 200.0}, "grid": [grid]}))
    with serve(url, 1, tmp_path) as (client, _process):
        return subprocess.run(
            [sys.executable, "-m", "service.cli.main", "sweep", str(path), "--server", str(client.base_url),
             "--wait", "--poll-s", "0.2", "--csv", str(tmp_path / "runs.csv")],
            capture_output=True, text=True, timeout=120,
        )  # fmt: skip


def test_sweep_submits_to_a_server_and_waits(tmp_path: Path, databases: object) -> None:
    done = _sweep_and_wait(tmp_path, databases, {"path": "orbit.altitude_m", "values": [3.6e5, 3.8e5]})
    assert done.returncode == 0, done.stderr
    doc = json.loads(done.stdout)
    assert doc["state"] == "succeeded" and doc["completed"] == 2 and doc["aggregates"]
    assert len((tmp_path / "runs.csv").read_text().splitlines()) == 3


def test_sweep_that_does_not_succeed_exits_1_after_its_document_and_csv(tmp_path: Path, databases: object) -> None:
    """Every member diverges at once (a body rate above max_rate_deg_s), so the sweep could not run:
    the final document and the CSV are written, then one line says so and the exit status is 1."""
    done = _sweep_and_wait(tmp_path, databases, {"path": "max_rate_deg_s", "values": [1e-6, 2e-6]})
    assert done.returncode == 1, done.stderr
    doc = json.loads(done.stdout)
    assert doc["state"] == "failed" and doc["completed"] == 0 and doc["failed"] == 2
    assert doc["failures"][0]["type"] == "/problems/numerical-divergence" and doc["failures"][0]["members"] == [0, 1]
    rows = (tmp_path / "runs.csv").read_text().splitlines()
    assert len(rows) == 3 and rows[2].split(",")[2] == "failed"
    last = done.stderr.strip().splitlines()[-1]
    assert last == f"spinaxis: sweep {doc['id']} failed: 2 failed and 0 cancelled of 2 members", done.stderr


def test_sweep_with_a_member_the_schema_refuses_is_refused_in_one_line(tmp_path: Path, databases: object) -> None:
    """A grid value out of range (the schema caps the spin rate at 60 rpm) is refused at creation."""
    done = _sweep_and_wait(tmp_path, databases, {"path": "initial.spin_rate_rpm", "values": [0.1, 100]})
    assert done.returncode == 2 and done.stdout == ""
    assert "the server refused the sweep (422)" in done.stderr and "member 1: initial.spin_rate_rpm" in done.stderr


def test_sweep_sends_its_api_key_and_says_in_one_line_when_refused(tmp_path: Path, databases: object) -> None:
    import os

    from tests.service.test_serve import serve

    url = databases.new()  # type: ignore[attr-defined]
    made = subprocess.run([sys.executable, "-m", "service.cli.main", "keys", "create", "--name", "cli",
                           "--database-url", url], capture_output=True, text=True, timeout=60)  # fmt: skip
    assert made.returncode == 0, made.stderr
    key = made.stdout.strip().splitlines()[-1]
    path = tmp_path / "sweep.json"
    path.write_text(json.dumps({"preset": "gg-free-spin", "overrides": {"duration_s": 100.0},
                                "grid": [{"path": "orbit.altitude_m", "values": [3.6e5]}]}))  # fmt: skip
    env = {k: v for k, v in os.environ.items() if k != "SPINAXIS_API_KEY"}
    with serve(url, 1, tmp_path) as (client, _process):
        command = [sys.executable, "-m", "service.cli.main", "sweep", str(path), "--server", str(client.base_url)]
        refused = subprocess.run(command, capture_output=True, text=True, timeout=60, env=env)
        done = subprocess.run([*command, "--wait", "--poll-s", "0.2"], capture_output=True, text=True, timeout=120,
                              env={**env, "SPINAXIS_API_KEY": key})  # fmt: skip
        listed = client.get("/v1/sweeps", headers={"Authorization": f"Bearer {key}"}).json()["sweeps"]
    assert refused.returncode != 0 and len(refused.stderr.strip().splitlines()) == 1
    assert "(401)" in refused.stderr and refused.stdout == ""
    assert done.returncode == 0, done.stderr
    doc = json.loads(done.stdout)
    assert doc["state"] == "succeeded" and [s["id"] for s in listed] == [doc["id"]]  # stored under the key's owner


def test_keys_create_if_none_makes_the_first_key_only(databases: object) -> None:
    url = databases.new()  # type: ignore[attr-defined]
    command = [sys.executable, "-m", "service.cli.main", "keys", "create", "--name", "admin", "--admin",
               "--if-none", "--database-url", url]  # fmt: skip
    first = subprocess.run(command, capture_output=True, text=True, timeout=60)
    again = subprocess.run(command, capture_output=True, text=True, timeout=60)
    listed = subprocess.run([sys.executable, "-m", "service.cli.main", "keys", "list", "--database-url", url],
                            capture_output=True, text=True, timeout=60)  # fmt: skip
    assert first.returncode == 0 and first.stdout.startswith("sk_")
    assert again.returncode == 0 and again.stdout == "" and "none created" in again.stderr
    assert listed.stdout.count("key_") == 1
