"""Tables of the service (SQLAlchemy 2.0), portable between SQLite and PostgreSQL.

``runs`` is the record of every run: its state machine, attempt (fencing token), lease and
heartbeat. Results live in ``telemetry_chunks`` (per run, channel and chunk: a float64 little-endian
blob of consecutive samples with its time span), ``run_metrics`` and ``run_events``. ``run_attempts``
is the history of claims.

``owner`` (runs, sweeps, idempotency keys) is the id of the API key that made the row; NULL (or ''
for idempotency keys, whose primary key it is part of) for rows made while the service ran open.
``api_keys`` holds only the SHA-256 of each key.
"""

from __future__ import annotations

import datetime as dt
from typing import Any

import sqlalchemy as sa
from sqlalchemy.engine import Dialect
from sqlalchemy.orm import DeclarativeBase, Mapped, mapped_column
from sqlalchemy.types import TypeDecorator

NAMING = {
    "ix": "ix_%(column_0_label)s",
    "uq": "uq_%(table_name)s_%(column_0_name)s",
    "ck": "ck_%(table_name)s_%(constraint_name)s",
    "fk": "fk_%(table_name)s_%(column_0_name)s_%(referred_table_name)s",
    "pk": "pk_%(table_name)s",
}

RUN_STATES = ("queued", "running", "succeeded", "failed", "cancelled")
TERMINAL_STATES = ("succeeded", "failed", "cancelled")


class UTCDateTime(TypeDecorator[dt.datetime]):
    """Timezone-aware UTC datetimes on every backend (SQLite stores naive UTC text)."""

    impl = sa.DateTime(timezone=True)
    cache_ok = True

    def process_bind_param(self, value: dt.datetime | None, dialect: Dialect) -> dt.datetime | None:
        if value is None:
            return None
        if value.tzinfo is None:
            raise ValueError("naive datetime given to a UTC column")
        value = value.astimezone(dt.UTC)
        return value.replace(tzinfo=None) if dialect.name == "sqlite" else value

    def process_result_value(self, value: dt.datetime | None, dialect: Dialect) -> dt.datetime | None:
        if value is None:
            return None
        return value.replace(tzinfo=dt.UTC) if value.tzinfo is None else value.astimezone(dt.UTC)


class Base(DeclarativeBase):
    metadata = sa.MetaData(naming_convention=NAMING)
    type_annotation_map = {dt.datetime: UTCDateTime(), dict[str, Any]: sa.JSON(), list[Any]: sa.JSON()}


class RunRow(Base):
    __tablename__ = "runs"
    __table_args__ = (
        sa.CheckConstraint(f"state IN {RUN_STATES!r}", name="state"),
        sa.Index("ix_runs_state_seq", "state", "seq"),
        sa.Index("ix_runs_sweep_member", "sweep_id", "member_index", unique=True),
        # A sweep's members by state, covering its polls and claims (migration 0004).
        sa.Index("ix_runs_sweep_state", "sweep_id", "state", "member_index", "id"),
        sa.Index("ix_runs_owner_seq", "owner", "seq"),  # an owner's runs, newest first
        sa.Index("ix_runs_owner_state", "owner", "state"),  # an owner's queued runs (the queue limit)
        {"sqlite_autoincrement": True},
    )

    seq: Mapped[int] = mapped_column(sa.Integer, primary_key=True, autoincrement=True)
    id: Mapped[str] = mapped_column(sa.String(40), unique=True)
    state: Mapped[str] = mapped_column(sa.String(16))
    created_at: Mapped[dt.datetime]
    updated_at: Mapped[dt.datetime]
    started_at: Mapped[dt.datetime | None]
    finished_at: Mapped[dt.datetime | None]
    preset: Mapped[str | None] = mapped_column(sa.String(64))
    overrides: Mapped[dict[str, Any] | None]
    scenario: Mapped[dict[str, Any]]
    scenario_name: Mapped[str] = mapped_column(sa.String(200))
    duration_s: Mapped[float] = mapped_column(sa.Float)
    attempt: Mapped[int] = mapped_column(sa.Integer, default=0)
    lost_attempts: Mapped[int] = mapped_column(sa.Integer, default=0)
    worker_id: Mapped[str | None] = mapped_column(sa.String(100))
    lease_expires_at: Mapped[dt.datetime | None]
    heartbeat_at: Mapped[dt.datetime | None]
    progress: Mapped[float] = mapped_column(sa.Float, default=0.0)
    cancel_requested: Mapped[bool] = mapped_column(sa.Boolean, default=False)
    error: Mapped[dict[str, Any] | None]
    results_stored: Mapped[bool] = mapped_column(sa.Boolean, default=False)
    telemetry_samples: Mapped[int | None] = mapped_column(sa.Integer)
    telemetry_channels: Mapped[list[Any] | None]
    service_version: Mapped[str] = mapped_column(sa.String(40))
    sweep_id: Mapped[str | None] = mapped_column(sa.String(40))  # a sweep member: its sweep ...
    member_index: Mapped[int | None] = mapped_column(sa.Integer)  # ... its index in the sweep ...
    member_params: Mapped[dict[str, Any] | None]  # ... and the values it was given
    owner: Mapped[str | None] = mapped_column(sa.String(40))  # the API key id (NULL: made in open mode)


class SweepRow(Base):
    """A sweep: its request, resolved base scenario and member count; members are ``runs`` rows."""

    __tablename__ = "sweeps"
    __table_args__ = (sa.Index("ix_sweeps_owner_seq", "owner", "seq"), {"sqlite_autoincrement": True})

    seq: Mapped[int] = mapped_column(sa.Integer, primary_key=True, autoincrement=True)
    id: Mapped[str] = mapped_column(sa.String(40), unique=True)
    name: Mapped[str] = mapped_column(sa.String(200))
    created_at: Mapped[dt.datetime]
    updated_at: Mapped[dt.datetime]
    request: Mapped[dict[str, Any]]
    base_scenario: Mapped[dict[str, Any]]
    kind: Mapped[str] = mapped_column(sa.String(16))  # grid | monte_carlo
    seed: Mapped[int | None] = mapped_column(sa.BigInteger)
    count: Mapped[int] = mapped_column(sa.Integer)  # members created (requested minus skipped)
    cancel_requested: Mapped[bool] = mapped_column(sa.Boolean, default=False)
    service_version: Mapped[str] = mapped_column(sa.String(40))
    owner: Mapped[str | None] = mapped_column(sa.String(40))
    # Members left out at creation (invalid_members "skip"), and the first of them with their reasons.
    skipped: Mapped[int] = mapped_column(sa.Integer, default=0, server_default="0")
    skipped_members: Mapped[list[Any] | None]


class RunAttemptRow(Base):
    """One claim of a run by a worker and how it ended."""

    __tablename__ = "run_attempts"

    run_id: Mapped[str] = mapped_column(sa.String(40), sa.ForeignKey("runs.id"), primary_key=True)
    attempt: Mapped[int] = mapped_column(sa.Integer, primary_key=True)
    worker_id: Mapped[str] = mapped_column(sa.String(100))
    started_at: Mapped[dt.datetime]
    ended_at: Mapped[dt.datetime | None]
    outcome: Mapped[str | None] = mapped_column(sa.String(16))  # succeeded|failed|cancelled|lost|interrupted


class TelemetryChunkRow(Base):
    """``n`` consecutive samples of one channel: ``data`` is float64 little-endian, 8 n bytes."""

    __tablename__ = "telemetry_chunks"

    run_id: Mapped[str] = mapped_column(sa.String(40), sa.ForeignKey("runs.id"), primary_key=True)
    channel: Mapped[str] = mapped_column(sa.String(32), primary_key=True)
    chunk: Mapped[int] = mapped_column(sa.Integer, primary_key=True)
    i_start: Mapped[int] = mapped_column(sa.Integer)
    n: Mapped[int] = mapped_column(sa.Integer)
    t_start_s: Mapped[float] = mapped_column(sa.Float)
    t_end_s: Mapped[float] = mapped_column(sa.Float)
    data: Mapped[bytes] = mapped_column(sa.LargeBinary)


class RunMetricsRow(Base):
    __tablename__ = "run_metrics"

    run_id: Mapped[str] = mapped_column(sa.String(40), sa.ForeignKey("runs.id"), primary_key=True)
    attempt: Mapped[int] = mapped_column(sa.Integer)
    metrics: Mapped[dict[str, Any]]


class RunEventRow(Base):
    __tablename__ = "run_events"
    __table_args__ = (sa.Index("ix_run_events_run_type", "run_id", "type", "seq"),)

    run_id: Mapped[str] = mapped_column(sa.String(40), sa.ForeignKey("runs.id"), primary_key=True)
    seq: Mapped[int] = mapped_column(sa.Integer, primary_key=True)
    t_s: Mapped[float] = mapped_column(sa.Float)
    type: Mapped[str] = mapped_column(sa.String(64))
    data: Mapped[dict[str, Any]]


class IdempotencyKeyRow(Base):
    """The first response to a POST with an ``Idempotency-Key`` (Stripe / IETF draft semantics)."""

    __tablename__ = "idempotency_keys"

    key: Mapped[str] = mapped_column(sa.String(255), primary_key=True)
    method: Mapped[str] = mapped_column(sa.String(8), primary_key=True)
    path: Mapped[str] = mapped_column(sa.String(200), primary_key=True)
    # Part of the key: the same Idempotency-Key from two owners names two requests. '' in open
    # mode, not NULL: a primary key column cannot be NULL.
    owner: Mapped[str] = mapped_column(sa.String(40), primary_key=True, server_default="")
    request_hash: Mapped[str] = mapped_column(sa.String(64))
    state: Mapped[str] = mapped_column(sa.String(12))  # in_flight | done
    status_code: Mapped[int | None] = mapped_column(sa.Integer)
    response_body: Mapped[str | None] = mapped_column(sa.Text)
    response_headers: Mapped[dict[str, Any] | None]
    created_at: Mapped[dt.datetime] = mapped_column(index=True)
    completed_at: Mapped[dt.datetime | None]


class ApiKeyRow(Base):
    """An API key: its public id (the owner of what it creates), a name, and the SHA-256 of the secret."""

    __tablename__ = "api_keys"

    id: Mapped[str] = mapped_column(sa.String(40), primary_key=True)
    name: Mapped[str] = mapped_column(sa.String(200))
    key_hash: Mapped[str] = mapped_column(sa.String(64), unique=True)
    admin: Mapped[bool] = mapped_column(sa.Boolean, default=False)
    created_at: Mapped[dt.datetime]
    revoked_at: Mapped[dt.datetime | None]


class WorkerRow(Base):
    """A worker process and its last heartbeat (for /readyz and for operators)."""

    __tablename__ = "workers"

    id: Mapped[str] = mapped_column(sa.String(100), primary_key=True)
    hostname: Mapped[str] = mapped_column(sa.String(255))
    pid: Mapped[int] = mapped_column(sa.Integer)
    state: Mapped[str] = mapped_column(sa.String(16))  # starting | idle | busy | stopped
    started_at: Mapped[dt.datetime]
    heartbeat_at: Mapped[dt.datetime] = mapped_column(index=True)
    current_run_id: Mapped[str | None] = mapped_column(sa.String(40))
    runs_done: Mapped[int] = mapped_column(sa.Integer, default=0)


class ServiceMetaRow(Base):
    """Key/value facts about this installation (e.g. the page-token key)."""

    __tablename__ = "service_meta"

    key: Mapped[str] = mapped_column(sa.String(64), primary_key=True)
    value: Mapped[str] = mapped_column(sa.Text)


def _table(model: type[Base]) -> sa.Table:
    table = model.__table__
    assert isinstance(table, sa.Table)
    return table


runs = _table(RunRow)
run_attempts = _table(RunAttemptRow)
telemetry_chunks = _table(TelemetryChunkRow)
run_metrics = _table(RunMetricsRow)
run_events = _table(RunEventRow)
idempotency_keys = _table(IdempotencyKeyRow)
workers = _table(WorkerRow)
service_meta = _table(ServiceMetaRow)
sweeps = _table(SweepRow)
api_keys = _table(ApiKeyRow)
