"""API keys, and the owner of runs, sweeps and idempotency keys.

``api_keys`` stores the SHA-256 of each key (never the key). ``runs.owner`` and ``sweeps.owner``
name the key that made the row (NULL for rows made in open mode). ``idempotency_keys.owner`` joins
its primary key, so the same Idempotency-Key from two owners names two requests; it is '' rather
than NULL in open mode because a primary-key column cannot be NULL.

Revision ID: 0003
Revises: 0002
Create Date: 2026-12-14
"""

from __future__ import annotations

from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

revision: str = "0003"
down_revision: str | None = "0002"
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None

TS = sa.DateTime(timezone=True)


def upgrade() -> None:
    op.create_table(
        "api_keys",
        sa.Column("id", sa.String(length=40), nullable=False),
        sa.Column("name", sa.String(length=200), nullable=False),
        sa.Column("key_hash", sa.String(length=64), nullable=False),
        sa.Column("admin", sa.Boolean(), nullable=False),
        sa.Column("created_at", TS, nullable=False),
        sa.Column("revoked_at", TS, nullable=True),
        sa.PrimaryKeyConstraint("id", name=op.f("pk_api_keys")),
        sa.UniqueConstraint("key_hash", name=op.f("uq_api_keys_key_hash")),
    )
    with op.batch_alter_table("runs") as batch_op:
        batch_op.add_column(sa.Column("owner", sa.String(length=40), nullable=True))
        batch_op.create_index("ix_runs_owner_seq", ["owner", "seq"], unique=False)
        batch_op.create_index("ix_runs_owner_state", ["owner", "state"], unique=False)
    with op.batch_alter_table("sweeps") as batch_op:
        batch_op.add_column(sa.Column("owner", sa.String(length=40), nullable=True))
        batch_op.create_index("ix_sweeps_owner_seq", ["owner", "seq"], unique=False)
    # Existing keys were made in open mode: they keep working there, with owner ''.
    with op.batch_alter_table("idempotency_keys") as batch_op:
        batch_op.add_column(sa.Column("owner", sa.String(length=40), server_default="", nullable=False))
        batch_op.drop_constraint("pk_idempotency_keys", type_="primary")
        batch_op.create_primary_key("pk_idempotency_keys", ["key", "method", "path", "owner"])


def downgrade() -> None:
    # Keys of two owners may share (key, method, path); only one of them can survive the old key.
    op.execute("DELETE FROM idempotency_keys WHERE owner <> ''")
    with op.batch_alter_table("idempotency_keys") as batch_op:
        batch_op.drop_constraint("pk_idempotency_keys", type_="primary")
        batch_op.create_primary_key("pk_idempotency_keys", ["key", "method", "path"])
        batch_op.drop_column("owner")
    with op.batch_alter_table("sweeps") as batch_op:
        batch_op.drop_index("ix_sweeps_owner_seq")
        batch_op.drop_column("owner")
    with op.batch_alter_table("runs") as batch_op:
        batch_op.drop_index("ix_runs_owner_state")
        batch_op.drop_index("ix_runs_owner_seq")
        batch_op.drop_column("owner")
    op.drop_table("api_keys")
