"""Migrations on an empty database, model/migration agreement, SQLite tuning, ``spinaxis db``."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import sqlalchemy as sa
from alembic import command
from alembic.autogenerate import compare_metadata
from alembic.migration import MigrationContext

from service.storage.db import MIGRATION_LOCK_KEY, Database, alembic_config, current_revision, head_revision, upgrade
from service.storage.models import Base
from tests.service._backends import Databases, PostgresServer

ROOT = Path(__file__).resolve().parents[2]
TABLES = {
    "runs", "run_attempts", "telemetry_chunks", "run_metrics", "run_events", "idempotency_keys", "workers",
    "service_meta", "sweeps", "api_keys", "alembic_version",
}  # fmt: skip


def test_upgrade_creates_every_table_at_head(databases: Databases) -> None:
    url = databases.new(migrated=False)
    upgrade(url)
    engine = sa.create_engine(url)
    assert set(sa.inspect(engine).get_table_names()) == TABLES
    with engine.connect() as conn:
        assert current_revision(conn) == head_revision()
        key = conn.exec_driver_sql("SELECT value FROM service_meta WHERE key = 'page_token_key'").scalar_one()
    assert len(bytes.fromhex(key)) == 32
    engine.dispose()


def test_models_match_the_migrations(db_url: str) -> None:
    engine = sa.create_engine(db_url)
    with engine.connect() as conn:
        diff = compare_metadata(MigrationContext.configure(conn), Base.metadata)
    engine.dispose()
    assert diff == []


def test_downgrade_then_upgrade_again(db_url: str) -> None:
    command.downgrade(alembic_config(db_url), "base")
    engine = sa.create_engine(db_url)
    assert set(sa.inspect(engine).get_table_names()) == {"alembic_version"}
    engine.dispose()
    upgrade(db_url)
    engine = sa.create_engine(db_url)
    assert set(sa.inspect(engine).get_table_names()) == TABLES
    engine.dispose()


def test_0003_keeps_the_rows_of_open_mode_and_scopes_idempotency_keys_by_owner(databases: Databases) -> None:
    """Rows made before keys existed get no owner; an Idempotency-Key may then repeat across owners."""
    url = databases.new(migrated=False)
    upgrade(url, "0002")
    engine = sa.create_engine(url)
    now = "2026-12-14 10:00:00"
    with engine.begin() as conn:
        conn.execute(
            sa.text(
                "INSERT INTO runs (id, state, created_at, updated_at, scenario, scenario_name, duration_s, attempt, "
                "lost_attempts, progress, cancel_requested, results_stored, service_version) VALUES "
                "('run_old', 'queued', :now, :now, '{}', 'old', 60.0, 0, 0, 0.0, false, false, 'x')"
            ),
            {"now": now},
        )
        conn.execute(
            sa.text(
                "INSERT INTO idempotency_keys (key, method, path, request_hash, state, created_at) "
                "VALUES ('k1', 'POST', '/v1/runs', 'h', 'done', :now)"
            ),
            {"now": now},
        )
    upgrade(url)
    with engine.begin() as conn:
        assert conn.execute(sa.text("SELECT owner FROM runs WHERE id = 'run_old'")).scalar_one() is None
        assert conn.execute(sa.text("SELECT owner FROM idempotency_keys WHERE key = 'k1'")).scalar_one() == ""
        conn.execute(
            sa.text(
                "INSERT INTO idempotency_keys (key, method, path, owner, request_hash, state, created_at) "
                "VALUES ('k1', 'POST', '/v1/runs', 'key_a', 'h2', 'in_flight', :now)"
            ),
            {"now": now},
        )
        with pytest.raises(sa.exc.IntegrityError):  # still one row per (key, method, path, owner)
            with conn.begin_nested():
                conn.execute(
                    sa.text(
                        "INSERT INTO idempotency_keys (key, method, path, owner, request_hash, state, created_at) "
                        "VALUES ('k1', 'POST', '/v1/runs', 'key_a', 'h3', 'in_flight', :now)"
                    ),
                    {"now": now},
                )
    engine.dispose()
    command.downgrade(alembic_config(url), "0002")  # the rows of other owners cannot keep the old key
    engine = sa.create_engine(url)
    with engine.connect() as conn:
        rows = conn.execute(sa.text("SELECT key, request_hash FROM idempotency_keys")).all()
        assert [tuple(r) for r in rows] == [("k1", "h")]
        assert "api_keys" not in sa.inspect(conn).get_table_names()
    engine.dispose()


@pytest.mark.usefixtures("sqlite_only")
def test_sqlite_connections_use_wal_and_a_busy_timeout(db_url: str) -> None:
    db = Database(db_url, busy_timeout_ms=4321)
    with db.read() as conn:
        assert conn.exec_driver_sql("PRAGMA journal_mode").scalar_one() == "wal"
        assert conn.exec_driver_sql("PRAGMA busy_timeout").scalar_one() == 4321
        assert conn.exec_driver_sql("PRAGMA foreign_keys").scalar_one() == 1
    db.dispose()


@pytest.mark.usefixtures("sqlite_only")
def test_writes_take_the_write_lock_up_front(db_url: str) -> None:
    """A write transaction is BEGIN IMMEDIATE: a second writer waits (busy timeout), it cannot sneak in."""
    fast = Database(db_url, busy_timeout_ms=50)
    with fast.write() as conn:
        conn.exec_driver_sql("UPDATE service_meta SET value = value WHERE key = 'x'")
        other = Database(db_url, busy_timeout_ms=50)
        try:
            with other.write():
                raise AssertionError("second writer got the lock")
        except sa.exc.OperationalError as exc:
            assert "locked" in str(exc)
        with other.read() as reader:  # readers are not blocked (WAL)
            assert reader.exec_driver_sql("SELECT count(*) FROM runs").scalar_one() == 0
        other.dispose()
    fast.dispose()


def test_cli_db_upgrade_defaults_to_a_file_in_the_working_directory(tmp_path: Path) -> None:
    env = {k: v for k, v in os.environ.items() if not k.startswith("SPINAXIS_")}
    out = subprocess.run(
        [sys.executable, "-m", "service.cli.main", "db", "upgrade"],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert f"revision {head_revision()}" in out.stdout
    assert (tmp_path / "spinaxis.db").exists()
    current = subprocess.run(
        [sys.executable, "-m", "service.cli.main", "db", "current"],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert current.returncode == 0 and f"current {head_revision()}" in current.stdout


def test_cli_db_upgrade_refuses_a_bad_url_in_one_line(tmp_path: Path) -> None:
    out = subprocess.run(
        [sys.executable, "-m", "service.cli.main", "db", "upgrade", "--database-url", "nosuchdb://x"],
        cwd=tmp_path, capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert out.returncode == 2
    assert out.stderr.startswith("spinaxis: error: ") and out.stderr.count("\n") == 1, out.stderr


@pytest.mark.usefixtures("sqlite_only")
def test_a_sweeps_polls_and_claims_read_the_sweep_state_index(db_url: str) -> None:
    """The statements of a sweep's poll (service/sweeps/service.py, metrics_cache.py) and of a
    worker's sibling claim (service/sweeps/batch.py) seek ix_runs_sweep_state (migration 0004),
    the poll's without reading the members' rows."""
    from service.storage.models import runs

    c = runs.c
    statements = {
        "counts": (sa.select(c.state, sa.func.count()).where(c.sweep_id == "swp").group_by(c.state), True),
        "succeeded": (sa.select(c.id, c.member_index).where(c.sweep_id == "swp", c.state == "succeeded"), True),
        "claim": (
            sa.select(c.id, c.attempt, c.scenario)
            .where(c.sweep_id == "swp", c.state == "queued")
            .order_by(c.member_index)
            .limit(8),
            False,
        ),
    }
    engine = sa.create_engine(db_url)
    with engine.connect() as conn:
        for name, (statement, covering) in statements.items():
            sql = str(statement.compile(engine, compile_kwargs={"literal_binds": True}))
            plan = " ".join(str(row[-1]) for row in conn.exec_driver_sql(f"EXPLAIN QUERY PLAN {sql}"))
            index = "USING COVERING INDEX ix_runs_sweep_state" if covering else "USING INDEX ix_runs_sweep_state"
            assert index in plan and "TEMP B-TREE" not in plan, (name, plan)
    engine.dispose()


def test_workers_starting_together_on_postgres_migrate_once(postgres_server: PostgresServer) -> None:
    """Every `spinaxis worker` upgrades at start: four at once on a new database all succeed (without
    the advisory lock, at least one of four failed on the tables the others were creating)."""
    url = postgres_server.create(migrated=False)
    code = f"from service.storage.db import upgrade; upgrade({url!r})"
    procs = [
        subprocess.Popen([sys.executable, "-c", code], cwd=ROOT, stderr=subprocess.PIPE, text=True) for _ in range(4)
    ]
    outcomes = [(p.wait(timeout=120), p.stderr.read() if p.stderr else "") for p in procs]
    assert [rc for rc, _ in outcomes] == [0, 0, 0, 0], [err[-400:] for rc, err in outcomes if rc]
    engine = sa.create_engine(url)
    try:
        with engine.connect() as conn:
            assert current_revision(conn) == head_revision()
            held = sa.text(
                "SELECT count(*) FROM pg_locks l JOIN pg_database d ON d.oid = l.database"
                " WHERE l.locktype = 'advisory' AND d.datname = current_database()"
                " AND ((l.classid::bigint << 32) | l.objid::bigint) = :key"
            )
            locks = conn.execute(held, {"key": MIGRATION_LOCK_KEY}).scalar_one()
    finally:
        engine.dispose()
    assert locks == 0  # released by every process


def test_a_migration_waits_for_the_lock_and_the_lock_goes_with_its_transaction(
    postgres_server: PostgresServer,
) -> None:
    """While another transaction holds the migration lock, upgrade() waits (and says so); once that
    transaction ends the upgrade runs. A lock tied to a transaction cannot outlive it behind a
    pooler in transaction mode, as a session lock would."""
    url = postgres_server.create(migrated=False)
    code = (
        "import logging, sys; logging.basicConfig(level=logging.INFO, stream=sys.stderr); "
        f"from service.storage.db import upgrade; upgrade({url!r})"
    )
    engine = sa.create_engine(url)
    try:
        with engine.connect() as holder:
            holder.execute(sa.text("SELECT pg_advisory_xact_lock(:key)"), {"key": MIGRATION_LOCK_KEY})
            proc = subprocess.Popen([sys.executable, "-c", code], cwd=ROOT, stderr=subprocess.PIPE, text=True)
            deadline = time.monotonic() + 60.0
            waiting = sa.text("SELECT count(*) FROM pg_locks WHERE locktype = 'advisory' AND NOT granted")
            while holder.execute(waiting).scalar_one() == 0:
                assert proc.poll() is None and time.monotonic() < deadline, "upgrade() did not wait for the lock"
                time.sleep(0.05)
            with engine.connect() as probe:
                assert current_revision(probe) is None  # nothing migrated while the lock is held
            holder.rollback()  # the transaction ends, and its lock with it
            _, err = proc.communicate(timeout=120)
        assert proc.returncode == 0, err[-400:]
        assert "waiting for another process to finish migrating" in err
        with engine.connect() as conn:
            assert current_revision(conn) == head_revision()
    finally:
        engine.dispose()


# A server built without LZ4 refuses the method with SQLSTATE 0A000; an event trigger of the test's
# own database answers 0005's ALTER the same way (the connecting role is a superuser).
_REFUSE_LZ4 = """
CREATE FUNCTION refuse_lz4() RETURNS event_trigger LANGUAGE plpgsql AS $$ BEGIN
  RAISE EXCEPTION 'compression method lz4 not supported' USING ERRCODE = 'feature_not_supported';
END $$;
CREATE EVENT TRIGGER refuse_lz4 ON ddl_command_start WHEN TAG IN ('ALTER TABLE') EXECUTE FUNCTION refuse_lz4();
"""
_COMPRESSION = sa.text(
    "SELECT attcompression FROM pg_attribute WHERE attrelid = 'telemetry_chunks'::regclass AND attname = 'data'"
)


def test_telemetry_chunks_on_postgres_are_compressed_with_lz4(postgres_server: PostgresServer) -> None:
    """0005: chunks written after it are LZ4-compressed (pglz cost 4 times the CPU for about the same
    size) and read back bit for bit; its downgrade returns the column to the server's default."""
    from service.storage.results import prepare_results, write_results
    from service.storage.telemetry import TelemetryReader

    url = postgres_server.create(migrated=True)
    n = 12_001
    t = np.arange(n) * 1.0  # [s] compresses well
    omega = np.cos(np.arange(n) * 1e-3)  # smooth, barely compressible, as the measured channels
    prepared = prepare_results(
        "run_lz4", telemetry={"t": t, "omega_z": omega}, events=[], metrics={}, chunk_samples=4096
    )
    engine = sa.create_engine(url)
    try:
        with engine.begin() as conn:
            assert conn.execute(_COMPRESSION).scalar_one() == "l"
            conn.execute(
                sa.text(
                    "INSERT INTO runs (id, state, created_at, updated_at, scenario, scenario_name, duration_s, "
                    "attempt, lost_attempts, progress, cancel_requested, results_stored, service_version) VALUES "
                    "('run_lz4', 'succeeded', now(), now(), '{}', 'lz4', 12000.0, 1, 0, 1.0, false, true, 'x')"
                )
            )
            write_results(conn, "run_lz4", 1, prepared)
        with engine.connect() as conn:
            methods = conn.execute(
                sa.text("SELECT channel, pg_column_compression(data) FROM telemetry_chunks WHERE run_id = 'run_lz4'")
            ).all()
            reader = TelemetryReader(conn, "run_lz4")
            back = reader.read(["t", "omega_z"], reader.window(0.0, float(n)))
        assert {m for ch, m in methods if ch == "t"} == {"lz4"}, methods
        assert {m for _, m in methods} <= {"lz4", None}  # None: stored as is, not worth compressing
        np.testing.assert_array_equal(back["t"], t)
        np.testing.assert_array_equal(back["omega_z"], omega)
        command.downgrade(alembic_config(url), "0004")
        with engine.connect() as conn:
            assert conn.execute(_COMPRESSION).scalar_one() == ""
    finally:
        engine.dispose()


def test_a_server_that_refuses_lz4_keeps_pglz_and_migrates_on(
    postgres_server: PostgresServer, caplog: pytest.LogCaptureFixture
) -> None:
    """0005 refused as a server without LZ4 refuses it: a warning, and the migration's one
    transaction goes on to head (the refused ALTER inside a savepoint)."""
    url = postgres_server.create(migrated=False)
    upgrade(url, "0004")
    engine = sa.create_engine(url)
    try:
        with engine.begin() as conn:
            conn.exec_driver_sql(_REFUSE_LZ4)
        with caplog.at_level("WARNING"):
            upgrade(url, "0005")  # the trigger refuses every ALTER TABLE, later migrations' too
        assert "telemetry chunks stay compressed with pglz: compression method lz4 not supported" in caplog.text
        with engine.begin() as conn:
            assert current_revision(conn) == "0005"
            assert conn.execute(_COMPRESSION).scalar_one() == ""
            conn.exec_driver_sql("DROP EVENT TRIGGER refuse_lz4")
        upgrade(url)
        with engine.begin() as conn:
            assert current_revision(conn) == head_revision()
    finally:
        engine.dispose()


def test_any_other_error_of_0005_fails_the_upgrade(postgres_server: PostgresServer) -> None:
    """Only the refusal of LZ4 is forgiven: a timeout (here the ALTER waits behind a reader) fails
    the upgrade and migrates nothing, so that the next start tries again."""
    url = postgres_server.create(migrated=False)
    upgrade(url, "0004")
    engine = sa.create_engine(url)
    try:
        with engine.connect() as reader:
            reader.execute(sa.text("SELECT count(*) FROM telemetry_chunks")).scalar_one()  # holds its lock
            with pytest.raises(sa.exc.OperationalError, match="statement timeout"):
                upgrade(url + "?options=-c%20statement_timeout%3D1000")
            reader.rollback()
        with engine.connect() as conn:
            assert current_revision(conn) == "0004"
            assert conn.execute(_COMPRESSION).scalar_one() == ""
        upgrade(url)
        with engine.connect() as conn:
            assert current_revision(conn) == head_revision()
            assert conn.execute(_COMPRESSION).scalar_one() == "l"
    finally:
        engine.dispose()


def test_0005_offline_writes_the_alter_for_postgres(tmp_path: Path) -> None:
    """`alembic upgrade --sql` for PostgreSQL writes 0005's statement; for SQLite nothing."""
    from contextlib import redirect_stdout
    from io import StringIO

    for url, expected in (("postgresql+psycopg://u@h/db", True), (f"sqlite:///{tmp_path / 'x.db'}", False)):
        out = StringIO()
        with redirect_stdout(out):
            command.upgrade(alembic_config(url), "0004:0005", sql=True)
        assert ("ALTER TABLE telemetry_chunks ALTER COLUMN data SET COMPRESSION lz4" in out.getvalue()) is expected
