"""Which database errors are outages (503, retry) and which are bugs (500): on a real SQLite file."""

from __future__ import annotations

import sqlite3
from pathlib import Path

import pytest
import sqlalchemy as sa

from service.storage.db import Database, unavailable_reason


def _error(db: Database, sql: str) -> BaseException:
    with pytest.raises(sa.exc.OperationalError) as caught, db.read() as conn:
        conn.exec_driver_sql(sql)
    return caught.value


def test_a_missing_table_or_bad_sql_is_not_an_outage(tmp_path: Path) -> None:
    db = Database(f"sqlite:///{tmp_path / 'x.db'}")
    try:
        assert unavailable_reason(_error(db, "SELECT * FROM no_such_table")) is None
        assert unavailable_reason(_error(db, "SELEC 1")) is None
    finally:
        db.dispose()


def test_a_held_lock_is_busy(tmp_path: Path) -> None:
    path = tmp_path / "y.db"
    holder = sqlite3.connect(path, isolation_level=None)
    holder.execute("CREATE TABLE t (x)")
    holder.execute("BEGIN EXCLUSIVE")
    db = Database(f"sqlite:///{path}", busy_timeout_ms=50)
    try:
        with pytest.raises(sa.exc.OperationalError) as caught, db.write() as conn:
            conn.exec_driver_sql("INSERT INTO t VALUES (1)")
        assert unavailable_reason(caught.value) == "busy"
    finally:
        holder.execute("ROLLBACK")
        holder.close()
        db.dispose()
