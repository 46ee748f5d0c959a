"""schemathesis, a tool we did not write, drives a live server over every operation of openapi.json.

Real HTTP to ``spinaxis serve`` (uvicorn on a free 127.0.0.1 port, one local worker, the session's
SQLite or PostgreSQL), all four phases (examples, coverage, fuzzing, stateful with links inferred
from ``Location``) and every check except the two that judge how strictly *requests* are validated
(``positive_data_acceptance``: a fuzzer cannot forge an opaque page token nor know the rules the
schema cannot state, such as "exactly one of preset or scenario"; ``negative_data_rejection``:
pydantic's lax coercion of e.g. ``"yes"`` to a boolean). On top: problem+json on every 4xx/5xx
(schemathesis_hooks.py). Known service bugs are dropped there, each with a strict-xfail test.

Bounded for CI (25 examples per operation, a fixed seed, about 30 s). ``SPINAXIS_CONTRACT_FULL=1``
runs 300 examples per operation with a random seed; ``SPINAXIS_ST_MAX_EXAMPLES`` and
``SPINAXIS_ST_SEED`` set either directly.
"""

from __future__ import annotations

import importlib.util
import json
import os
import random
import re
import subprocess
import sys
from collections import Counter
from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.contract.conftest import FULL
from tests.contract.openapi_dump import OPENAPI_PATH
from tests.live import ROOT, LiveServer, start_server
from tests.service._backends import Databases

pytestmark = pytest.mark.skipif(
    importlib.util.find_spec("schemathesis") is None,
    reason="schemathesis is not installed (pip install schemathesis); the API contract is not fuzzed",
)

CHECKS_NOT_RUN = "positive_data_acceptance,negative_data_rejection"
DEFAULT_SEED = 20261214


@pytest.fixture(scope="module")
def st_server(tmp_path_factory: pytest.TempPathFactory, databases: Databases) -> Iterator[LiveServer]:
    """Its own server and database: fuzzing creates, cancels and deletes runs at random."""
    # Small limits keep fuzzed runs and sweeps cheap (and are part of what is fuzzed: limit-exceeded).
    limits = {
        "SPINAXIS_MAX_DURATION_S": "20000",
        "SPINAXIS_MAX_TELEMETRY_SAMPLES": "50000",
        "SPINAXIS_MAX_SWEEP_MEMBERS": "20",
    }
    directory = tmp_path_factory.mktemp("schemathesis-server")
    server = start_server(directory, workers=1, env=limits, database_url=databases.new(migrated=False))
    try:
        yield server
    finally:
        server.stop()


def _failures_section(output: str) -> str:
    start = output.find("FAILURES")
    end = output.find("SUMMARY")
    section = output[start:end] if start >= 0 else output
    return section[-12000:]


def test_schemathesis_finds_no_contract_violations(st_server: LiveServer, tmp_path: Path) -> None:
    examples = int(os.environ.get("SPINAXIS_ST_MAX_EXAMPLES") or (300 if FULL else 25))
    seed = int(os.environ.get("SPINAXIS_ST_SEED") or (random.randrange(2**32) if FULL else DEFAULT_SEED))
    known_log = tmp_path / "known-bugs.jsonl"
    command = [
        sys.executable,
        "-m",
        "schemathesis.cli",
        "run",
        str(OPENAPI_PATH),
        "--url",
        st_server.url,
        "--checks",
        "all",
        "--exclude-checks",
        CHECKS_NOT_RUN,
        "--max-examples",
        str(examples),
        "--seed",
        str(seed),
        "--workers",
        "1",
        "--request-timeout",
        "30",
        "--generation-database",
        "none",
        "--no-color",
    ]
    env = {
        **os.environ,
        "SCHEMATHESIS_HOOKS": "tests.contract.schemathesis_hooks",
        "SPINAXIS_ST_KNOWN_BUGS_LOG": str(known_log),
        "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]).rstrip(os.pathsep),
    }
    proc = subprocess.run(command, cwd=ROOT, env=env, capture_output=True, text=True, timeout=1800, check=False)
    output = proc.stdout + proc.stderr
    lines = known_log.read_text().splitlines() if known_log.exists() else []
    known = Counter(json.loads(line)["test"] for line in lines)
    if known:
        print("known service bugs met (see their xfail tests):", dict(known))
    assert st_server.alive(), f"the server died during the run:\n{st_server.log_tail()}"
    if proc.returncode != 0:
        pytest.fail(
            f"schemathesis (seed {seed}, {examples} examples per operation) found contract violations; "
            f"reproduce with SPINAXIS_ST_SEED={seed}:\n{_failures_section(output)}\n"
            f"(the server's log: {st_server.log_path})",
            pytrace=False,
        )
    spec = json.loads(OPENAPI_PATH.read_text())
    methods = ("get", "post", "put", "delete", "patch")
    operations = sum(1 for item in spec["paths"].values() for m in item if m in methods)
    tested = re.search(r"Tested:\s+(\d+)", output)
    assert tested is not None and int(tested.group(1)) == operations, output[-3000:]
