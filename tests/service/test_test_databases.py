"""The test sessions' own PostgreSQL databases: a dead session's are dropped by the next one, a live
session's and any unmarked database never (tests/service/_backends.py)."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

from tests.service._backends import ADMIN_URL, PostgresServer

REPO = Path(__file__).resolve().parents[2]

# A session of its own in a child process: two databases, then it waits to be killed.
CHILD = """
from tests.service._backends import PostgresServer
server = PostgresServer()
server.create(migrated=False)
server.create(migrated=False)
print(server.token, flush=True)
import time
time.sleep(600)
"""


def _databases() -> set[str]:
    import psycopg

    with psycopg.connect(ADMIN_URL, connect_timeout=5, autocommit=True) as conn:
        return {row[0] for row in conn.execute("SELECT datname FROM pg_database")}


def _admin(sql: str) -> None:
    import psycopg

    with psycopg.connect(ADMIN_URL, connect_timeout=5, autocommit=True) as conn:
        conn.execute(sql)


def test_a_killed_sessions_databases_are_dropped_by_the_next_and_a_live_ones_kept(
    postgres_server: PostgresServer,
) -> None:
    postgres_server.create(migrated=False)  # this session's own: alive, kept
    mine = set(postgres_server.created)
    child = subprocess.Popen([sys.executable, "-c", CHILD], cwd=REPO, stdout=subprocess.PIPE, text=True)
    unrelated: list[str] = []
    try:
        assert child.stdout is not None
        token = child.stdout.readline().strip()
        assert len(token) == 8, token
        theirs = {f"spinaxis_test_{token}_1", f"spinaxis_test_{token}_2"}
        assert theirs <= _databases()
        # Named like a session's database but not one (no mark: an older checkout's, say), and not even named so.
        unrelated = [f"spinaxis_test_{token}_9", f"spinaxis_test_{token}_extra"]
        for name in unrelated:
            _admin(f'CREATE DATABASE "{name}"')

        # While the child lives, another session leaves its databases alone.
        assert not set(PostgresServer().drop_stale()) & (theirs | mine)
        assert theirs <= _databases()

        child.kill()  # SIGKILL: no teardown runs, nothing is dropped
        child.wait(timeout=10)
        assert theirs <= _databases()
        # The server closes the dead connection, and frees its lock, within moments. Another session
        # starting meanwhile (pytest-xdist) may be the one that drops them.
        for _ in range(100):
            PostgresServer().drop_stale()
            if not theirs & _databases():
                break
            time.sleep(0.1)
        left = _databases()
        assert not theirs & left, left
        assert mine <= left and set(unrelated) <= left
    finally:
        if child.poll() is None:
            child.kill()
            child.wait(timeout=10)
        for name in unrelated:
            _admin(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)')
