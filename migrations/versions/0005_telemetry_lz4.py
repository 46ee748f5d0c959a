"""Telemetry chunks compressed with LZ4 on PostgreSQL, not pglz.

PostgreSQL compresses every value above its TOAST threshold (about 2 kB) when it is stored; a
telemetry chunk is 32 kB of float64. With the default pglz, inserting one 200-minute
``celestial-scan`` member's 21 chunks (7 channels at 1 s) took 12 ms, on the database server's
CPU that the workers share; with LZ4 2.9 ms, stored in 0.456 against 0.449 MB (benchmarks/README.md,
"PostgreSQL's compression of telemetry"). SQLite stores the bytes as they are: nothing to do.

Only values written from now on are compressed with LZ4; chunks already stored stay as they are
and read the same. A server before PostgreSQL 14, or one that refuses LZ4 (built without it),
keeps pglz and the migration logs a warning; any other error fails the migration as usual. The
ALTER changes no stored row, but waits for the transactions that have the table open and holds
back those that come after it until it is done (once, at a start after the upgrade). With
``alembic upgrade --sql`` the statement is written out for PostgreSQL (14 or later assumed).

Revision ID: 0005
Revises: 0004
Create Date: 2026-12-22
"""

from __future__ import annotations

import logging
from collections.abc import Sequence

import sqlalchemy as sa
from alembic import context, op

revision: str = "0005"
down_revision: str | None = "0004"
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None

log = logging.getLogger(__name__)


# SQLSTATE feature_not_supported: "compression method lz4 not supported" (no LZ4 in the build).
_NOT_SUPPORTED = "0A000"
_ALTER = "ALTER TABLE telemetry_chunks ALTER COLUMN data SET COMPRESSION {method}"


def _postgres(minimum: tuple[int, ...], *, warn: bool = True) -> bool:
    """Whether the database is PostgreSQL of at least ``minimum`` (``warn``: say so when it is older)."""
    if op.get_context().dialect.name != "postgresql":
        return False
    if context.is_offline_mode():
        return True
    version = op.get_bind().dialect.server_version_info or (0,)
    if version < minimum:
        if warn:
            log.warning("telemetry chunks stay compressed with pglz: PostgreSQL %s has no LZ4 (14 or later)", version)
        return False
    return True


def upgrade() -> None:
    if not _postgres((14,)):
        return
    if context.is_offline_mode():
        op.execute(_ALTER.format(method="lz4"))
        return
    try:
        # A savepoint: every migration runs in one transaction (under the migration lock), which the
        # refused statement would otherwise abort.
        with op.get_bind().begin_nested():
            op.execute(_ALTER.format(method="lz4"))
    except sa.exc.DBAPIError as exc:
        code = getattr(exc.orig, "sqlstate", None) or getattr(exc.orig, "pgcode", None)  # psycopg 3, psycopg2
        if code != _NOT_SUPPORTED:
            raise
        log.warning("telemetry chunks stay compressed with pglz: %s", str(exc.orig).strip().splitlines()[0])


def downgrade() -> None:
    if _postgres((14,), warn=False):
        op.execute(_ALTER.format(method="default"))
