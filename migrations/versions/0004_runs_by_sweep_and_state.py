"""An index of a sweep's members by state: its polls and claims read the index alone.

``GET /v1/sweeps/{id}`` counts the members by state and lists the succeeded ones, and a worker
claims the next queued members in member order. Through ``ix_runs_sweep_member`` each of these
visited every member's row (its scenario, kilobytes of JSON) to read its state, and a claim
stepped over all the members already done. ``ix_runs_sweep_state`` holds what they read.

Revision ID: 0004
Revises: 0003
Create Date: 2026-12-21
"""

from __future__ import annotations

from collections.abc import Sequence

from alembic import op

revision: str = "0004"
down_revision: str | None = "0003"
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None


def upgrade() -> None:
    op.create_index("ix_runs_sweep_state", "runs", ["sweep_id", "state", "member_index", "id"], unique=False)


def downgrade() -> None:
    op.drop_index("ix_runs_sweep_state", table_name="runs")
