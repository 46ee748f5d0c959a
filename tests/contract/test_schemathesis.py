"""schemathesis, a tool we did not write, drives a live server over every operation of openapi.json.

Real HTTP to ``spinaxis serve`` (uvicorn on a free 127.0.0.1 port, one local worker, the session's
SQLite or PostgreSQL), all four phases (examples, coverage, fuzzing, and stateful sequences that
follow the OpenAPI links from ``create_run`` and ``create_sweep`` to their reads), with every check
but ``positive_data_acceptance`` (a fuzzer cannot forge an opaque page token, and rules the schema
cannot state, such as this service's limits, are documented and answered with a 422 naming the
field). On top: problem+json on every 4xx/5xx (schemathesis_hooks.py). Generation is deterministic
(``--generation-deterministic``): the same schema gives the same cases on every run.

The server has an API key, sent on every request: the security the schema declares is enforced
(schemathesis's ``ignored_auth`` check probes each operation without the key and with a wrong one).

A run passes with no failure, no error (an operation from whose schema no case can be generated),
and no warning (missing test data, "API validation stricter than documented", ...).

Profiles (``SPINAXIS_CONTRACT_PROFILE``):

- ``quick`` (the default, every CI run): 10 examples per operation, all phases;
- ``deep``: 200 examples per operation, all phases::

      SPINAXIS_CONTRACT_PROFILE=deep python -m pytest tests/contract/test_schemathesis.py

``SPINAXIS_ST_MAX_EXAMPLES`` overrides the profile's count.
"""

from __future__ import annotations

import importlib.util
import json
import os
import re
import subprocess
import sys
from collections import Counter
from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.contract.openapi_dump import OPENAPI_PATH
from tests.live import ROOT, LiveServer, start_server
from tests.service._backends import Databases

pytestmark = pytest.mark.skipif(
    importlib.util.find_spec("schemathesis") is None,
    reason="schemathesis is not installed (pip install schemathesis); the API contract is not fuzzed",
)

CHECKS_NOT_RUN = "positive_data_acceptance"
PROFILES = {"quick": 10, "deep": 200}
PROFILE = os.environ.get("SPINAXIS_CONTRACT_PROFILE", "quick").strip() or "quick"


@pytest.fixture(scope="module")
def st_server(tmp_path_factory: pytest.TempPathFactory, databases: Databases) -> Iterator[tuple[LiveServer, str]]:
    """Its own server, database and API key: fuzzing creates, cancels and deletes runs at random."""
    # Small limits keep fuzzed runs and sweeps cheap (and are part of what is fuzzed: limit-exceeded).
    limits = {
        "SPINAXIS_MAX_DURATION_S": "20000",
        "SPINAXIS_MAX_TELEMETRY_SAMPLES": "50000",
        "SPINAXIS_MAX_SWEEP_MEMBERS": "20",
    }
    directory = tmp_path_factory.mktemp("schemathesis-server")
    url = databases.new()
    made = subprocess.run(
        [sys.executable, "-m", "service.cli.main", "keys", "create", "--name", "schemathesis", "--database-url", url],
        cwd=ROOT, capture_output=True, text=True, timeout=120, check=True,
    )  # fmt: skip
    key = made.stdout.strip().splitlines()[-1]
    _seed_cancelled_runs(url, key)
    server = start_server(directory, workers=1, env=limits, database_url=url)
    try:
        yield server, key
    finally:
        server.stop()


def _seed_cancelled_runs(database_url: str, key: str, count: int = 3) -> None:
    """Runs cancelled while queued, before the server starts: GET /v1/runs hands them to the fuzzer.

    Its runs finish within milliseconds on the server's worker, so without these every cancel it
    sends meets a finished run (409) or an unknown id (404), and cancel_run is never seen to succeed.
    """
    from fastapi.testclient import TestClient

    from service.api.app import create_app
    from service.kit.settings import Settings

    app = create_app(Settings(database_url=database_url, workers=0), require_workers=False)
    headers = {"Authorization": f"Bearer {key}"}
    with TestClient(app) as http:
        for _ in range(count):
            run = http.post("/v1/runs", json={"preset": "gg-free-spin"}, headers=headers).json()
            assert http.post(f"/v1/runs/{run['id']}/cancel", headers=headers).status_code == 200
    app.state.spinaxis.db.dispose()


def _section(output: str, title: str) -> str:
    """The ``=== TITLE ===`` section of the CLI's output ('' when absent)."""
    match = re.search(rf"=+ {title} =+\n(.*?)(?:\n=+ [A-Z]+ =+\n|\Z)", output, re.S)
    return match.group(1).strip() if match else ""


def schemathesis_command(url: str, key: str, examples: int) -> list[str]:
    return [
        sys.executable, "-m", "schemathesis.cli", "run", str(OPENAPI_PATH), "--url", url,
        "--header", f"Authorization: Bearer {key}",
        "--checks", "all", "--exclude-checks", CHECKS_NOT_RUN,
        "--phases", "examples,coverage,fuzzing,stateful",
        "--max-examples", str(examples), "--generation-deterministic",
        "--workers", "1", "--request-timeout", "30", "--no-color",
    ]  # fmt: skip


def test_schemathesis_finds_no_contract_violations(st_server: tuple[LiveServer, str], tmp_path: Path) -> None:
    server, key = st_server
    if PROFILE not in PROFILES:
        pytest.fail(f"SPINAXIS_CONTRACT_PROFILE={PROFILE!r}: one of {', '.join(PROFILES)}", pytrace=False)
    examples = int(os.environ.get("SPINAXIS_ST_MAX_EXAMPLES") or PROFILES[PROFILE])
    known_log = tmp_path / "known-bugs.jsonl"
    env = {
        **os.environ,
        "SCHEMATHESIS_HOOKS": "tests.contract.schemathesis_hooks",
        "SPINAXIS_ST_KNOWN_BUGS_LOG": str(known_log),
        "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]).rstrip(os.pathsep),
    }
    command = schemathesis_command(server.url, key, examples)
    proc = subprocess.run(command, cwd=ROOT, env=env, capture_output=True, text=True, timeout=3600, check=False)
    output = proc.stdout + proc.stderr
    (tmp_path / "schemathesis.txt").write_text(output)
    lines = known_log.read_text().splitlines() if known_log.exists() else []
    known = Counter(json.loads(line)["test"] for line in lines)
    if known:
        print("known service bugs met (see their regression tests):", dict(known))
    cases = re.search(r"(\d+) generated", output)
    print(f"schemathesis ({PROFILE}, {examples} examples per operation): {cases.group(0) if cases else '?'} cases")
    assert server.alive(), f"the server died during the run:\n{server.log_tail()}"
    if proc.returncode != 0:
        failures = _section(output, "FAILURES") or _section(output, "ERRORS") or output[-6000:]
        pytest.fail(
            f"schemathesis ({PROFILE}, {examples} examples per operation) found contract violations:\n"
            f"{failures[-12000:]}\n(the server's log: {server.log_path})",
            pytrace=False,
        )
    warnings = _section(output, "WARNINGS")
    assert not warnings, f"schemathesis warned:\n{warnings}"
    spec = json.loads(OPENAPI_PATH.read_text())
    methods = ("get", "post", "put", "delete", "patch")
    operations = sum(1 for item in spec["paths"].values() for m in item if m in methods)
    tested = re.search(r"Tested:\s+(\d+)", output)
    assert tested is not None and int(tested.group(1)) == operations, output[-3000:]
    for phase in ("Examples", "Coverage", "Fuzzing", "Stateful"):
        assert re.search(rf"✅ {phase}\b", output), f"the {phase} phase did not pass:\n{output[-3000:]}"
