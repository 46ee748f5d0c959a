"""Test databases and Redis namespaces: SQLite files, or PostgreSQL databases this session creates and drops.

``SPINAXIS_TEST_DATABASE=postgres`` runs the service tests on PostgreSQL. The session creates one
template database ``spinaxis_test_<random>`` (migrated once) and clones it for each test
(``spinaxis_test_<random>_<n>``); it drops every database it created at the end.

A session that dies before its end (SIGTERM, SIGKILL) cannot drop its databases, so each session
holds a PostgreSQL advisory lock named after its prefix for as long as it lives, on a connection to
the maintenance database (advisory locks belong to one database: sessions that share a server
share ``SPINAXIS_TEST_PG_ADMIN``). It marks each database it creates with a comment naming its
prefix, and before its first database drops the marked databases of every other session whose
lock is free: their owner is gone, since the server releases a lock when its connection closes.
A live session's databases, and any database without such a mark (an older checkout's included),
are never touched. ``SPINAXIS_TEST_PG_ADMIN`` is the server's maintenance connection (default
``postgresql://postgres@127.0.0.1:5432/postgres``).
"""

from __future__ import annotations

import itertools
import os
import re
import secrets
import warnings
from pathlib import Path
from typing import Any

import pytest

ADMIN_URL = os.environ.get("SPINAXIS_TEST_PG_ADMIN", "postgresql://postgres@127.0.0.1:5432/postgres")
REDIS_URL = os.environ.get("SPINAXIS_TEST_REDIS_URL", "redis://127.0.0.1:6379/0")


def backend() -> str:
    return os.environ.get("SPINAXIS_TEST_DATABASE", "sqlite").strip().lower() or "sqlite"


def postgres_missing() -> str | None:
    """Why PostgreSQL cannot be used (None: it can)."""
    try:
        import psycopg
    except ModuleNotFoundError:
        return "psycopg is not installed (pip install 'psycopg[binary]')"
    try:
        with psycopg.connect(ADMIN_URL, connect_timeout=3, autocommit=True) as conn:
            conn.execute("SELECT 1")
    except Exception as exc:
        return f"no PostgreSQL server at {ADMIN_URL}: {str(exc).strip().splitlines()[0]}"
    return None


def redis_missing() -> str | None:
    try:
        import dramatiq  # noqa: F401
        import redis
    except ModuleNotFoundError:
        return "dramatiq[redis] is not installed"
    try:
        redis.Redis.from_url(REDIS_URL, socket_connect_timeout=2).ping()
    except Exception as exc:
        return f"no Redis at {REDIS_URL}: {exc}"
    return None


# A session's databases: its template "spinaxis_test_<8 hex>" and the clones "<template>_<n>".
_SESSION_DB = re.compile(r"^spinaxis_test_([0-9a-f]{8})(?:_[0-9]+)?$")
_LOCK_SPACE = 0x53504158  # the first key of the sessions' advisory locks ("SPAX")


def _lock_key(token: str) -> int:
    """The second key of a session's advisory lock: its 8 hex digits as a signed 32-bit integer."""
    value = int(token, 16)
    return value - (1 << 32) if value >= 1 << 31 else value


def _mark(token: str) -> str:
    """The comment on each database of session ``token``."""
    return f"spinaxis test session {token}"


def _try_lock(conn: Any, token: str) -> bool:
    """Take the advisory lock of session ``token`` on ``conn`` if nobody holds it."""
    row = conn.execute("SELECT pg_try_advisory_lock(%s, %s)", (_LOCK_SPACE, _lock_key(token))).fetchone()
    return bool(row and row[0])


class PostgresServer:
    """Creates this session's databases (and only drops those, or those of sessions that died)."""

    def __init__(self) -> None:
        self.token = secrets.token_hex(4)
        self.prefix = f"spinaxis_test_{self.token}"
        self.created: list[str] = []
        self._n = itertools.count(1)
        self._template: str | None = None
        self._owner: Any = None  # the connection that holds this session's lock

    def _claim(self) -> None:
        """Hold this session's lock (until drop_all), then drop the databases of dead sessions."""
        import psycopg

        if self._owner is not None:
            try:
                self._owner.execute("SELECT 1")
            except psycopg.Error as exc:
                raise RuntimeError(
                    f"lost the connection that holds test session {self.prefix}'s lock ({exc}): another session "
                    "may take its databases for a dead session's"
                ) from exc
            return
        # Keepalives: a connection the network dropped is noticed, and reported by the check above.
        owner = psycopg.connect(ADMIN_URL, connect_timeout=5, autocommit=True, keepalives=1, keepalives_idle=30)
        try:
            while not _try_lock(owner, self.token):
                self.token = secrets.token_hex(4)  # a live session's name: take another (nothing made yet)
                self.prefix = f"spinaxis_test_{self.token}"
        except BaseException:
            owner.close()
            raise
        self._owner = owner
        try:
            self.drop_stale()
        except Exception as exc:  # pragma: no cover - cleaning up after others never fails a test
            warnings.warn(f"could not look for stale test databases: {exc}", stacklevel=1)

    def drop_stale(self) -> list[str]:
        """Drop the marked databases of the sessions whose lock nobody holds; returns their names."""
        import psycopg

        with psycopg.connect(ADMIN_URL, connect_timeout=5, autocommit=True) as conn:
            rows = conn.execute("SELECT datname, shobj_description(oid, 'pg_database') FROM pg_database").fetchall()
            by_token: dict[str, list[str]] = {}
            for name, comment in rows:
                match = _SESSION_DB.match(name)
                if match and match.group(1) != self.token and comment == _mark(match.group(1)):
                    by_token.setdefault(match.group(1), []).append(name)
            dropped: list[str] = []
            for token, stale in by_token.items():
                if not _try_lock(conn, token):
                    continue  # its session is alive
                try:
                    for name in sorted(stale, reverse=True):  # the clones, then their template
                        conn.execute(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)')
                        dropped.append(name)
                except Exception as exc:  # pragma: no cover - e.g. a prepared transaction holds one
                    warnings.warn(f"could not drop stale test database: {exc}", stacklevel=1)
                finally:
                    conn.execute("SELECT pg_advisory_unlock(%s, %s)", (_LOCK_SPACE, _lock_key(token)))
        return dropped

    def _admin(self, sql: str) -> None:
        import psycopg

        with psycopg.connect(ADMIN_URL, connect_timeout=5, autocommit=True) as conn:
            conn.execute(sql)

    def url(self, name: str) -> str:
        import sqlalchemy as sa

        admin = sa.make_url(ADMIN_URL)
        return admin.set(drivername="postgresql+psycopg", database=name).render_as_string(hide_password=False)

    def create(self, *, migrated: bool = True) -> str:
        """A new database of this session: a clone of the migrated template, or empty."""
        from service.storage.db import upgrade

        self._claim()
        if migrated and self._template is None:
            self._template = self.prefix
            self._make(self._template, "")
            upgrade(self.url(self._template))
        name = f"{self.prefix}_{next(self._n)}"
        assert name.startswith("spinaxis_test_")
        self._make(name, f' TEMPLATE "{self._template}"' if migrated else "")
        return self.url(name)

    def _make(self, name: str, template: str) -> None:
        self._admin(f'CREATE DATABASE "{name}"{template}')
        self.created.append(name)
        self._admin(f"COMMENT ON DATABASE \"{name}\" IS '{_mark(self.token)}'")

    def drop_all(self) -> None:
        for name in reversed(self.created):
            assert name.startswith(self.prefix)
            try:
                self._admin(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)')
            except Exception as exc:  # pragma: no cover - reported, never hides a test failure
                warnings.warn(f"could not drop test database {name}: {exc}", stacklevel=1)
        self.created.clear()
        if self._owner is not None:
            self._owner.close()  # releases the lock: nothing of this session is left
            self._owner = None


class Databases:
    """Fresh migrated database URLs of the selected backend."""

    def __init__(self, kind: str, tmp: Path, server: PostgresServer | None) -> None:
        self.kind = kind
        self.tmp = tmp
        self.server = server
        self._n = itertools.count(1)

    @property
    def is_postgres(self) -> bool:
        return self.kind == "postgres"

    def new(self, *, migrated: bool = True) -> str:
        if self.server is not None:
            return self.server.create(migrated=migrated)
        from service.storage.db import upgrade

        url = f"sqlite:///{self.tmp / f'db{next(self._n)}.db'}"
        if migrated:
            upgrade(url)
        return url


def selected_backend() -> str:
    """SPINAXIS_TEST_DATABASE (sqlite by default), or a usage error for anything else."""
    kind = backend()
    if kind not in ("sqlite", "postgres"):
        raise pytest.UsageError(f"SPINAXIS_TEST_DATABASE must be sqlite or postgres, not {kind!r}")
    return kind


def expected_dialect() -> str:
    """The SQLAlchemy dialect name of the backend under test."""
    return "postgresql" if backend() == "postgres" else "sqlite"


def stored_run_state(database_url: str, run_id: str) -> tuple[str, str]:
    """(dialect name, state) of run ``run_id`` read straight from the database at ``database_url``."""
    import sqlalchemy as sa

    from service.storage.models import runs

    engine = sa.create_engine(database_url)
    try:
        with engine.connect() as conn:
            state = conn.execute(sa.select(runs.c.state).where(runs.c.id == run_id)).scalar_one()
    finally:
        engine.dispose()
    return engine.dialect.name, str(state)
