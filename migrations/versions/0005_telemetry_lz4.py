"""Telemetry chunks compressed with LZ4 on PostgreSQL, not pglz.

PostgreSQL compresses every value above its TOAST threshold (about 2 kB) when it is stored; a
telemetry chunk is 32 kB of float64. With the default pglz, inserting one 200-minute
``celestial-scan`` member's 21 chunks (7 channels at 1 s) took 12 ms, on the database server's
CPU that the workers share; with LZ4 2.9 ms, stored in 0.456 against 0.449 MB (benchmarks/README.md,
"PostgreSQL's compression of telemetry"). SQLite stores the bytes as they are: nothing to do.

Only values written from now on are compressed with LZ4; chunks already stored stay as they are
and read the same. A server before PostgreSQL 14, or one built without LZ4, keeps pglz.

Revision ID: 0005
Revises: 0004
Create Date: 2026-12-22
"""

from __future__ import annotations

import logging
from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

revision: str = "0005"
down_revision: str | None = "0004"
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None

log = logging.getLogger(__name__)


def _postgres_14() -> bool:
    bind = op.get_bind()
    return bind.dialect.name == "postgresql" and (bind.dialect.server_version_info or (0,)) >= (14,)


def upgrade() -> None:
    if not _postgres_14():
        return
    try:
        # A savepoint: every migration runs in one transaction (under the migration lock), which a
        # failed statement would otherwise abort.
        with op.get_bind().begin_nested():
            op.execute("ALTER TABLE telemetry_chunks ALTER COLUMN data SET COMPRESSION lz4")
    except sa.exc.DBAPIError as exc:
        log.warning("telemetry chunks stay compressed with pglz: %s", str(exc.orig).strip().splitlines()[0])


def downgrade() -> None:
    if _postgres_14():
        op.execute("ALTER TABLE telemetry_chunks ALTER COLUMN data SET COMPRESSION default")
