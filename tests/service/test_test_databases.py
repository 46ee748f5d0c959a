"""The test sessions' own PostgreSQL databases: a dead session's are dropped by the next one, a live
session's and any other database never (tests/service/_backends.py)."""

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
    unrelated = ""
    try:
        assert child.stdout is not None
        token = child.stdout.readline().strip()
        assert len(token) == 8, token
        theirs = {f"spinaxis_test_{token}_1", f"spinaxis_test_{token}_2"}
        assert theirs <= _databases()
        unrelated = f"spinaxis_test_{token}_extra"  # named like them, but not a session's database
        _admin(f'CREATE DATABASE "{unrelated}"')

        # While the child lives, another session leaves its databases alone.
        assert not set(PostgresServer().drop_stale()) & (theirs | mine)
        assert theirs <= _databases()

        child.kill()  # SIGKILL: no teardown runs, nothing is dropped
        child.wait(timeout=10)
        assert theirs <= _databases()
        dropped: set[str] = set()
        for _ in range(100):  # the server closes the dead connection, and its lock, within moments
            dropped |= set(PostgresServer().drop_stale())
            if theirs <= dropped:
                break
            time.sleep(0.1)
        assert theirs <= dropped, dropped
        left = _databases()
        assert not theirs & left
        assert mine <= left and unrelated in left
    finally:
        if child.poll() is None:
            child.kill()
            child.wait(timeout=10)
        if unrelated:
            _admin(f'DROP DATABASE IF EXISTS "{unrelated}" WITH (FORCE)')
