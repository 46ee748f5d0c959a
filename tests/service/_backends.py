"""Test databases and Redis namespaces: SQLite files, or PostgreSQL databases this session creates and drops.

``SPINAXIS_TEST_DATABASE=postgres`` runs the service tests on PostgreSQL. The session creates one
template database ``spinaxis_test_<random>`` (migrated once) and clones it for each test
(``spinaxis_test_<random>_<n>``); it drops every database it created at the end and never touches
any other. ``SPINAXIS_TEST_PG_ADMIN`` is the server's maintenance connection (default
``postgresql://postgres@127.0.0.1:5432/postgres``).
"""

from __future__ import annotations

import itertools
import os
import secrets
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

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


class PostgresServer:
    """Creates this session's databases (and only drops those)."""

    def __init__(self) -> None:
        self.prefix = f"spinaxis_test_{secrets.token_hex(4)}"
        self.created: list[str] = []
        self._n = itertools.count(1)
        self._template: str | None = None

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
        from service.db import upgrade

        if migrated and self._template is None:
            self._template = self.prefix
            self._admin(f'CREATE DATABASE "{self._template}"')
            self.created.append(self._template)
            upgrade(self.url(self._template))
        name = f"{self.prefix}_{next(self._n)}"
        assert name.startswith("spinaxis_test_")
        template = f' TEMPLATE "{self._template}"' if migrated else ""
        self._admin(f'CREATE DATABASE "{name}"{template}')
        self.created.append(name)
        return self.url(name)

    def drop_all(self) -> None:
        for name in reversed(self.created):
            assert name.startswith(self.prefix)
            try:
                self._admin(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)')
            except Exception as exc:  # pragma: no cover - reported, never hides a test failure
                warnings.warn(f"could not drop test database {name}: {exc}", stacklevel=1)
        self.created.clear()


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
        from service.db import upgrade

        url = f"sqlite:///{self.tmp / f'db{next(self._n)}.db'}"
        if migrated:
            upgrade(url)
        return url


@contextmanager
def session_databases(tmp: Path) -> Iterator[Databases]:
    """One pytest session's databases of the backend under test (SPINAXIS_TEST_DATABASE=sqlite|postgres,
    SQLite files under ``tmp``); skips without a PostgreSQL server, and drops what it created."""
    kind = backend()
    if kind not in ("sqlite", "postgres"):
        raise pytest.UsageError(f"SPINAXIS_TEST_DATABASE must be sqlite or postgres, not {kind!r}")
    if kind == "sqlite":
        yield Databases(kind, tmp, None)
        return
    missing = postgres_missing()
    if missing is not None:
        pytest.skip(f"PostgreSQL needed: {missing}")
    server = PostgresServer()
    try:
        yield Databases(kind, tmp, server)
    finally:
        server.drop_all()


def expected_dialect() -> str:
    """The SQLAlchemy dialect name of the backend under test."""
    return "postgresql" if backend() == "postgres" else "sqlite"


def stored_run_state(database_url: str, run_id: str) -> tuple[str, str]:
    """(dialect name, state) of run ``run_id`` read straight from the database at ``database_url``."""
    import sqlalchemy as sa

    from service.models import runs

    engine = sa.create_engine(database_url)
    try:
        with engine.connect() as conn:
            state = conn.execute(sa.select(runs.c.state).where(runs.c.id == run_id)).scalar_one()
    finally:
        engine.dispose()
    return engine.dialect.name, str(state)
