"""Database access: one engine per process, SQLite tuned for many processes, Alembic upgrades.

SQLite runs in WAL mode with a busy timeout. The driver's own transaction handling is switched off
so that SQLAlchemy emits ``BEGIN``: reads use a deferred ``BEGIN``, writes ``BEGIN IMMEDIATE`` (they
take the write lock up front and wait for it instead of failing on a lock upgrade). On PostgreSQL
the same timeout is the ``lock_timeout``, and connecting gives up after ``CONNECT_TIMEOUT_S``: a
locked or unreachable database fails a request after a bounded wait (the API answers 503
``database-unavailable``, see :func:`unavailable_reason`) instead of holding it forever.
"""

from __future__ import annotations

import datetime as dt
import json
import logging
import sqlite3
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import sqlalchemy as sa
from sqlalchemy import event
from sqlalchemy.engine import Connection, Engine
from sqlalchemy.orm import Session

log = logging.getLogger(__name__)

_BEGIN_OPTION = "spinaxis_begin"
CONNECT_TIMEOUT_S = 5


def utcnow() -> dt.datetime:
    """The current time, timezone-aware UTC."""
    return dt.datetime.now(dt.UTC)


def is_sqlite(url: str | sa.URL) -> bool:
    return sa.make_url(url).get_backend_name() == "sqlite"


# One encoder for every JSON value written: json.dumps builds a new encoder on each call that passes
# an option, which was a third of the time of storing a run's events.
_STRICT_ENCODER = json.JSONEncoder(allow_nan=False)


def _strict_json(value: Any) -> str:
    """JSON columns never hold NaN or Infinity (they are served as stored, and JSON has neither)."""
    return _STRICT_ENCODER.encode(value)


def create_db_engine(url: str, *, busy_timeout_ms: int = 10_000) -> Engine:
    """An engine for ``url``; SQLite connections get WAL, a busy timeout and explicit BEGINs.

    ``busy_timeout_ms`` is how long a statement waits for a lock held by another connection
    (SQLite's busy timeout, PostgreSQL's ``lock_timeout``; 0: SQLite fails at once, PostgreSQL waits).
    """
    if not is_sqlite(url):
        connect_args: dict[str, Any] = {}
        parsed = sa.make_url(url)
        if parsed.get_driver_name() in ("psycopg", "psycopg2"):
            bounded = {"connect_timeout": CONNECT_TIMEOUT_S, "options": f"-c lock_timeout={int(busy_timeout_ms)}"}
            # connect_args would override the URL's own ?connect_timeout= / ?options=: those win.
            connect_args = {k: v for k, v in bounded.items() if k not in parsed.query}
        return sa.create_engine(url, pool_pre_ping=True, json_serializer=_strict_json, connect_args=connect_args)
    engine = sa.create_engine(
        url,
        connect_args={"timeout": busy_timeout_ms / 1000.0, "check_same_thread": False},
        json_serializer=_strict_json,
    )

    @event.listens_for(engine, "connect")
    def _on_connect(dbapi_connection: Any, _record: Any) -> None:
        dbapi_connection.isolation_level = None  # SQLAlchemy emits BEGIN itself (see _on_begin)
        cursor = dbapi_connection.cursor()
        try:
            cursor.execute(f"PRAGMA busy_timeout = {int(busy_timeout_ms)}")
            if sa.make_url(url).database not in (None, "", ":memory:"):
                cursor.execute("PRAGMA journal_mode = WAL")
                cursor.execute("PRAGMA synchronous = NORMAL")
            cursor.execute("PRAGMA foreign_keys = ON")
        finally:
            cursor.close()

    @event.listens_for(engine, "begin")
    def _on_begin(conn: Connection) -> None:
        mode = conn.get_execution_options().get(_BEGIN_OPTION, "DEFERRED")
        conn.exec_driver_sql(f"BEGIN {mode}")

    return engine


class Database:
    """The engine of this process plus read and write transactions."""

    def __init__(self, url: str, *, busy_timeout_ms: int = 10_000) -> None:
        self.url = url
        self.engine = create_db_engine(url, busy_timeout_ms=busy_timeout_ms)
        self._writer = self.engine.execution_options(**{_BEGIN_OPTION: "IMMEDIATE"})

    @contextmanager
    def read(self) -> Iterator[Connection]:
        """A read transaction (one consistent snapshot), rolled back at the end."""
        with self.engine.connect() as conn:
            with conn.begin():
                yield conn

    @contextmanager
    def write(self) -> Iterator[Connection]:
        """A write transaction (``BEGIN IMMEDIATE`` on SQLite): committed on success, else rolled back."""
        with self._writer.begin() as conn:
            yield conn

    @contextmanager
    def session(self) -> Iterator[Session]:
        """An ORM session on the write engine (commit explicitly)."""
        with Session(self._writer, expire_on_commit=False) as session:
            yield session

    def ping(self, *, write_timeout_ms: int | None = None) -> None:
        """Raise unless the database answers; with ``write_timeout_ms`` also unless SQLite's write lock
        can be taken within that time (another process holding it would make every write fail)."""
        with self.engine.connect() as conn:
            conn.exec_driver_sql("SELECT 1").scalar_one()
        if write_timeout_ms is None or not is_sqlite(self.url):
            return
        # On the driver connection: SQLAlchemy would BEGIN (with the long timeout) before the PRAGMA.
        raw = self.engine.raw_connection()
        try:
            cursor = raw.cursor()
            try:
                restore = int(cursor.execute("PRAGMA busy_timeout").fetchone()[0])
                cursor.execute(f"PRAGMA busy_timeout = {int(write_timeout_ms)}")
                try:
                    cursor.execute("BEGIN IMMEDIATE")  # the lock is released at once
                    cursor.execute("ROLLBACK")
                finally:
                    cursor.execute(f"PRAGMA busy_timeout = {restore}")
            finally:
                cursor.close()
        finally:
            raw.close()

    def dispose(self) -> None:
        self.engine.dispose()


def _dbapi_operational_errors() -> tuple[type[Exception], ...]:
    errors: list[type[Exception]] = [sqlite3.OperationalError]
    try:
        import psycopg
    except ModuleNotFoundError:  # pragma: no cover - psycopg is optional (PostgreSQL only)
        pass
    else:
        errors.append(psycopg.OperationalError)
    return tuple(errors)


# Raw DB-API errors too: the hot read of GET /v1/runs/{id} runs on a driver cursor, unwrapped.
UNAVAILABLE_ERRORS: tuple[type[Exception], ...] = (
    sa.exc.OperationalError,
    sa.exc.TimeoutError,  # no pooled connection free in time
    *_dbapi_operational_errors(),
)


_NOT_TRANSIENT = ("no such table", "no such column", "syntax error", "has no column named")


def unavailable_reason(exc: BaseException) -> str | None:
    """``busy`` (a lock held too long), ``unavailable`` (unreachable, full, I/O error), or None.

    DB-API OperationalError is "an error related to the database's operation, not necessarily
    under the control of the programmer": a lock timeout, a lost connection, a full disk. All of
    them pass, so the request may be retried.
    """
    if isinstance(exc, sa.exc.DBAPIError) and exc.connection_invalidated:
        return "unavailable"
    if not isinstance(exc, UNAVAILABLE_ERRORS):
        return None
    orig = exc.orig if isinstance(exc, sa.exc.DBAPIError) else exc
    text = str(orig).lower()
    if any(bug in text for bug in _NOT_TRANSIENT):
        return None  # SQLite reports a missing table or bad SQL as OperationalError too: a bug, not an outage
    if "locked" in text or "busy" in text or "lock timeout" in text or type(orig).__name__ == "LockNotAvailable":
        return "busy"
    return "unavailable"


def alembic_config(url: str) -> Any:
    """An Alembic ``Config`` built in code: works from an installed package and any directory."""
    from alembic.config import Config

    import migrations

    cfg = Config()
    location = Path(next(iter(migrations.__path__))).resolve()  # a package dir, installed or not
    cfg.set_main_option("script_location", str(location))
    cfg.set_main_option("sqlalchemy.url", url.replace("%", "%%"))
    cfg.attributes["configure_logger"] = False
    return cfg


# Advisory lock key held while migrations run ("spinaxis" in ASCII).
MIGRATION_LOCK_KEY = 0x7370696E61786973


def upgrade(url: str, revision: str = "head") -> None:
    """Apply the migrations up to ``revision`` (creates the database file if needed).

    On PostgreSQL every migration runs in one transaction that first takes a transaction-level
    advisory lock: every `spinaxis worker` and `serve` upgrades at start, and several starting
    together would otherwise create the same tables at once (4 processes on a new database: at least
    one failed in each of 5 tries). The others wait, then find the database at head. The lock goes
    with the transaction, so a pooler in transaction mode (PgBouncer) or a process that dies cannot
    leave it held. SQLite serialises the writers itself.
    """
    from alembic import command

    if is_sqlite(url):
        command.upgrade(alembic_config(url), revision)
        return
    engine = create_db_engine(url, busy_timeout_ms=0)  # lock_timeout 0: wait for the lock
    try:
        with engine.begin() as conn:
            key = {"key": MIGRATION_LOCK_KEY}
            if not conn.execute(sa.text("SELECT pg_try_advisory_xact_lock(:key)"), key).scalar_one():
                log.info("waiting for another process to finish migrating the database")
                conn.execute(sa.text("SELECT pg_advisory_xact_lock(:key)"), key)
            cfg = alembic_config(url)
            cfg.attributes["connection"] = conn  # migrations/env.py runs them in this transaction
            command.upgrade(cfg, revision)
    finally:
        engine.dispose()


def head_revision() -> str:
    """The newest migration revision shipped with this code."""
    from alembic.script import ScriptDirectory

    script = ScriptDirectory.from_config(alembic_config("sqlite://"))
    head = script.get_current_head()
    if head is None:  # pragma: no cover - the package always ships migrations
        raise RuntimeError("no migrations found")
    return head


def current_revision(conn: Connection) -> str | None:
    """The revision the database is at (None: never migrated)."""
    from alembic.migration import MigrationContext

    return MigrationContext.configure(conn).get_current_revision()
