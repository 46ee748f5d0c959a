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


def test_sweep_refuses_an_invalid_file_in_one_line(tmp_path: Path) -> None:
    path = tmp_path / "bad.json"
    path.write_text(json.dumps({"preset": "gg-free-spin"}))
    done = subprocess.run([sys.executable, "-m", "service.cli.main", "sweep", str(path)],
                          capture_output=True, text=True, timeout=60)  # fmt: skip
    assert done.returncode == 2
    assert done.stderr.startswith("spinaxis: error:") and len(done.stderr.strip().splitlines()) == 1


def test_sweep_submits_to_a_server_and_waits(tmp_path: Path, databases: object) -> None:
    from tests.service.test_serve import serve

    url = databases.new()  # type: ignore[attr-defined]
    path = tmp_path / "sweep.json"
    path.write_text(json.dumps({"preset": "gg-free-spin", "overrides": {"duration_s": 200.0},
                                "grid": [{"path": "orbit.altitude_m", "values": [3.6e5, 3.8e5]}]}))  # fmt: skip
    with serve(url, 1, tmp_path) as (client, _process):
        done = subprocess.run(
            [sys.executable, "-m", "service.cli.main", "sweep", str(path), "--server", str(client.base_url),
             "--wait", "--poll-s", "0.2", "--csv", str(tmp_path / "runs.csv")],
            capture_output=True, text=True, timeout=120,
        )  # fmt: skip
    assert done.returncode == 0, done.stderr
    doc = json.loads(done.stdout)
    assert doc["state"] == "succeeded" and doc["completed"] == 2 and doc["aggregates"]
    assert len((tmp_path / "runs.csv").read_text().splitlines()) == 3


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
