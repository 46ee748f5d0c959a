"""Per-application state and the FastAPI dependencies that hand it to endpoints."""

from __future__ import annotations

import threading
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Annotated

import sqlalchemy as sa
from fastapi import Depends, Header, Request

from service.jobs.queue import JobQueue
from service.kit.auth import Authenticator
from service.kit.idempotency import IDEMPOTENCY_KEY_PATTERN, IdempotencyStore
from service.kit.pagination import PageTokens
from service.kit.settings import Settings
from service.storage.db import Database
from service.storage.models import service_meta

if TYPE_CHECKING:  # built by the app factory: kit imports no domain package
    from service.runs.fastread import RunReader
    from service.sweeps.metrics_cache import SweepMetricsCache


@dataclass
class AppState:
    settings: Settings
    db: Database
    queue: JobQueue
    run_reader: RunReader = field(repr=False)
    sweep_metrics: SweepMetricsCache = field(repr=False)
    require_workers: bool = True
    _tokens: PageTokens | None = field(default=None, repr=False)
    _auth: Authenticator | None = field(default=None, repr=False)
    _lock: threading.Lock = field(default_factory=threading.Lock, repr=False)

    @property
    def idempotency(self) -> IdempotencyStore:
        return IdempotencyStore(
            self.db, ttl_s=self.settings.idempotency_ttl_s, in_flight_s=self.settings.idempotency_in_flight_s
        )

    @property
    def authenticator(self) -> Authenticator:
        with self._lock:
            if self._auth is None:
                self._auth = Authenticator(self.db.engine)
            return self._auth

    @property
    def tokens(self) -> PageTokens:
        """Page tokens keyed by SPINAXIS_PAGE_TOKEN_SECRET, else by the database's own key."""
        with self._lock:
            if self._tokens is None:
                secret = self.settings.page_token_secret
                if secret is not None:
                    key = secret.get_secret_value().encode()
                else:
                    with self.db.read() as conn:
                        value = conn.execute(
                            sa.select(service_meta.c.value).where(service_meta.c.key == "page_token_key")
                        ).scalar_one()
                    key = bytes.fromhex(value)
                self._tokens = PageTokens(key)
            return self._tokens


async def get_state(request: Request) -> AppState:
    """The application's state (async: FastAPI would run a plain function in its threadpool)."""
    state: AppState = request.app.state.spinaxis
    return state


StateDep = Annotated[AppState, Depends(get_state)]

# The Idempotency-Key of a creating POST. Documented here, checked by service.kit.idempotency.check_key
# (so that a bad key is a 400 of its own type, not a validation error).
IdempotencyKeyHeader = Annotated[
    str | None,
    Header(
        alias="Idempotency-Key",
        description="a client-generated key (UUID) making retries safe; 1-255 printable ASCII "
        "characters without surrounding spaces (else 400 invalid-idempotency-key)",
        json_schema_extra={"minLength": 1, "maxLength": 255, "pattern": IDEMPOTENCY_KEY_PATTERN},
    ),
]
