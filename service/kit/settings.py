"""Service settings, read from ``SPINAXIS_*`` environment variables (pydantic-settings)."""

from __future__ import annotations

import os
from typing import Literal

from pydantic import Field, SecretStr, field_validator
from pydantic_settings import BaseSettings, SettingsConfigDict


def default_worker_count() -> int:
    """One local worker process per CPU."""
    return max(1, os.cpu_count() or 1)


class Settings(BaseSettings):
    """Everything the API and the workers need; one instance is shared by both (it pickles)."""

    model_config = SettingsConfigDict(env_prefix="SPINAXIS_", extra="ignore", validate_default=True)

    database_url: str = Field(
        default="sqlite:///./spinaxis.db",
        description="SQLAlchemy URL; the default is a file in the working directory",
    )
    host: str = Field(default="127.0.0.1", description="address `spinaxis serve` listens on")
    port: int = Field(default=8000, ge=0, le=65535, description="port `spinaxis serve` listens on (0: any free)")
    workers: int = Field(
        default_factory=default_worker_count, ge=0, le=256, description="local worker processes (0: API only)"
    )

    # Limits on what one request or run may ask for.
    max_duration_s: float = Field(default=864000.0, gt=0, description="longest simulated duration a run may ask [s]")
    max_steps: int = Field(
        default=200_000_000,
        ge=1,
        description="most control steps one run may ask (duration_s / control.control_period_s)",
    )
    max_telemetry_samples: int = Field(
        default=1_000_000, ge=1, description="most telemetry samples (time points) one run may record"
    )
    max_sweep_members: int = Field(default=10_000, ge=1, le=100_000, description="most members one sweep may have")
    max_request_bytes: int = Field(default=1_048_576, ge=1024, description="largest accepted request body [bytes]")
    max_queued_runs_per_owner: int = Field(
        default=10_000, ge=1, description="queued runs one API key (or everyone, in open mode) may have at once"
    )
    queue_full_retry_after_s: int = Field(
        default=30, ge=1, le=3600, description="Retry-After of a 429 too-many-queued-runs [s]"
    )

    # Queue and workers.
    lease_s: float = Field(default=30.0, gt=0, description="a run whose heartbeat stops this long is re-queued [s]")
    heartbeat_s: float = Field(
        default=0.25, gt=0, description="interval of lease renewal, progress writes and cancel checks [s]"
    )
    max_attempts: int = Field(
        default=3, ge=1, le=100, description="attempts lost to dead workers before a run is failed"
    )
    worker_poll_s: float = Field(default=1.0, gt=0, description="idle worker poll interval when not woken [s]")
    reconcile_s: float = Field(default=1.0, gt=0, description="how often workers look for expired leases [s]")
    worker_warmup: bool = Field(default=True, description="compile the engine once when a worker starts")
    worker_alive_s: float = Field(default=10.0, gt=0, description="a worker silent longer than this is not alive [s]")
    shutdown_grace_s: float = Field(default=15.0, ge=0, description="time workers get to stop on shutdown [s]")

    sweep_batch_members: int = Field(
        default=64, ge=1, le=10_000, description="queued members of one sweep a worker runs together in one task"
    )
    sweep_batch_bytes: int = Field(
        default=256 * 2**20,
        ge=2**20,
        description="engine buffer memory of the members run together in one task [bytes]",
    )

    # Queue backend.
    queue: Literal["local", "dramatiq"] = Field(
        default="local",
        description="local: `spinaxis serve` workers poll the database; dramatiq: Redis + `spinaxis worker`",
    )
    redis_url: str = Field(default="redis://127.0.0.1:6379/0", description="Redis of the dramatiq queue")
    redis_namespace: str = Field(
        default="spinaxis", min_length=1, max_length=100, description="prefix of every Redis key of the queue"
    )
    dramatiq_queue_name: str = Field(default="spinaxis-runs", min_length=1, max_length=100)
    dramatiq_max_retries: int = Field(
        default=2, ge=0, le=20, description="broker retries of a job, for infrastructure errors only"
    )
    run_time_limit_base_s: float = Field(default=60.0, gt=0, description="time limit of a run: this base [s] ...")
    run_time_limit_per_sim_s: float = Field(
        default=0.001, ge=0, description="... plus this many wall seconds per simulated second [s/s] ..."
    )
    run_time_limit_cap_s: float = Field(default=21600.0, gt=0, description="... at most this [s]")
    dramatiq_heartbeat_timeout_s: float = Field(
        default=60.0, gt=0, description="Redis: messages of a worker silent this long are redelivered [s]"
    )
    dramatiq_redeliver_after_s: float = Field(
        default=60.0,
        ge=0,
        description="a run queued this long that no Redis message names is sent again (Redis restarted, "
        "a send failed after the commit, Dramatiq gave up on the message) [s]; 0: never",
    )

    # Storage.
    telemetry_chunk_samples: int = Field(
        default=4096, ge=16, le=1_000_000, description="samples per stored telemetry blob (per channel)"
    )
    sqlite_busy_timeout_ms: int = Field(default=10_000, ge=0, description="SQLite busy timeout [ms]")
    idempotency_ttl_s: float = Field(default=86400.0, gt=0, description="how long idempotency keys are kept [s]")
    idempotency_in_flight_s: float = Field(
        default=60.0, gt=0, description="an in-flight key older than this is considered abandoned [s]"
    )
    page_token_secret: SecretStr | None = Field(
        default=None, description="key that signs page tokens; default: a random key stored in the database"
    )

    @field_validator("database_url")
    @classmethod
    def _url_not_empty(cls, v: str) -> str:
        if not v.strip():
            raise ValueError("database_url must not be empty")
        return v.strip()
