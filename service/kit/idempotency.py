"""``Idempotency-Key`` for POST requests (draft-ietf-httpapi-idempotency-key-header, Stripe semantics).

The first request with a key owns it (``in_flight``) until its response is stored (``done``); the
response is stored in the same transaction as the resource it created. Then:

- same key, same body: the stored response is replayed (``Idempotent-Replayed: true``);
- same key, different body: 422 ``/problems/idempotency-key-mismatch``;
- same key while the first request is still in flight: 409 ``/problems/idempotency-conflict``;
- same key and body after the run it created was deleted: the key is free again, a new run is made.

Requests refused before execution (malformed or invalid bodies) do not consume the key. Keys are
scoped by owner (the API key id; '' in open mode), method and path, so one owner's key never
replays, blocks or reveals another's request, and pruned after ``idempotency_ttl_s``. An in-flight
key older than ``idempotency_in_flight_s`` is taken over (its request died, or is that slow): the
request that lost it can no longer store its response, and its transaction is refused with a 409.
"""

from __future__ import annotations

import dataclasses
import datetime as dt
import hashlib
import json
import logging
import re
import threading
import time
from dataclasses import dataclass
from typing import Any

import sqlalchemy as sa
from sqlalchemy.engine import Connection

from service.kit.problems import ProblemError
from service.storage.db import Database, utcnow
from service.storage.models import idempotency_keys

log = logging.getLogger(__name__)

HEADER = "Idempotency-Key"
IDEMPOTENCY_KEY_PATTERN = r"^[\x21-\x7e](?:[\x20-\x7e]{0,253}[\x21-\x7e])?$"
_KEY_RE = re.compile(IDEMPOTENCY_KEY_PATTERN)
_c = idempotency_keys.c


def check_key(key: str) -> str:
    """The key, or ProblemError(invalid-idempotency-key)."""
    if not _KEY_RE.match(key):
        raise ProblemError(
            "invalid-idempotency-key",
            "the Idempotency-Key must be 1-255 printable ASCII characters without surrounding spaces "
            "(a UUID is recommended)",
        )
    return key


def request_hash(body: Any) -> str:
    """Digest of the parsed body: the same JSON document in other formatting hashes the same."""
    canonical = json.dumps(body, sort_keys=True, separators=(",", ":"), ensure_ascii=False, allow_nan=False)
    return hashlib.sha256(canonical.encode()).hexdigest()


@dataclass(frozen=True)
class StoredResponse:
    status_code: int
    body: str
    headers: dict[str, str]


@dataclass(frozen=True)
class Created:
    """The response of a creating POST; ``replayed``: the stored response of an earlier one."""

    status_code: int
    body: str
    headers: dict[str, str]
    replayed: bool


@dataclass(frozen=True)
class KeyScope:
    key: str
    method: str
    path: str
    owner: str = ""  # the API key id of the caller ('' in open mode)
    claimed_at: dt.datetime | None = None  # when this request took the key (begin_request)

    def where(self) -> sa.ColumnElement[bool]:
        return sa.and_(_c.key == self.key, _c.method == self.method, _c.path == self.path, _c.owner == self.owner)

    def claim(self, before: dt.datetime) -> sa.ColumnElement[bool]:
        """The key's row while this request still holds it: in flight since ``claimed_at`` (without
        one, any in-flight claim made by ``before``). A retry that took a stale key over has its own."""
        since = _c.created_at == self.claimed_at if self.claimed_at is not None else _c.created_at <= before
        return sa.and_(self.where(), _c.state == "in_flight", since)


class IdempotencyStore:
    def __init__(self, db: Database, *, ttl_s: float, in_flight_s: float) -> None:
        self.db = db
        self.ttl_s = ttl_s
        self.in_flight_s = in_flight_s

    def begin(self, scope: KeyScope, digest: str) -> StoredResponse | None:
        """Own the key (None) or get the response to replay; raise the 409/422 problems."""
        return self._claim(scope, digest)[0]

    def _claim(self, scope: KeyScope, digest: str) -> tuple[StoredResponse | None, dt.datetime | None]:
        # SQLite serializes writers (BEGIN IMMEDIATE); on PostgreSQL two first requests can both
        # see no row, and the second INSERT fails on the primary key: read again, it is there now.
        for _ in range(2):
            try:
                return self._begin(scope, digest)
            except sa.exc.IntegrityError:
                continue
        return self._begin(scope, digest)

    def begin_request(
        self, key: str | None, method: str, path: str, owner: str, body: Any
    ) -> tuple[KeyScope | None, StoredResponse | None]:
        """:meth:`begin` for a request with ``key`` (None: none, nothing to own) and parsed ``body``:
        the scope now owned, or the response to replay."""
        if key is None:
            return None, None
        scope = KeyScope(check_key(key), method, path, owner)
        stored, claimed_at = self._claim(scope, request_hash(body))
        return dataclasses.replace(scope, claimed_at=claimed_at), stored

    def _begin(self, scope: KeyScope, digest: str) -> tuple[StoredResponse | None, dt.datetime | None]:
        """(None, the claim's time) when this request now owns the key; (the response, None) to replay."""
        now = utcnow()
        with self.db.write() as conn:
            conn.execute(idempotency_keys.delete().where(_c.created_at < now - dt.timedelta(seconds=self.ttl_s)))
            row = conn.execute(sa.select(idempotency_keys).where(scope.where())).mappings().first()
            if row is None:
                conn.execute(
                    idempotency_keys.insert().values(
                        key=scope.key,
                        method=scope.method,
                        path=scope.path,
                        owner=scope.owner,
                        request_hash=digest,
                        state="in_flight",
                        created_at=now,
                    )
                )
                return None, now
            if row["request_hash"] != digest:
                raise ProblemError(
                    "idempotency-key-mismatch",
                    "this Idempotency-Key was used with a different request body; use a new key",
                )
            if row["state"] == "in_flight":
                if row["created_at"] < now - dt.timedelta(seconds=self.in_flight_s):
                    conn.execute(idempotency_keys.update().where(scope.where()).values(created_at=now))
                    return None, now
                raise ProblemError(
                    "idempotency-conflict",
                    "a request with this Idempotency-Key is still in progress; retry shortly",
                    headers={"Retry-After": "1"},
                )
            stored = StoredResponse(
                status_code=int(row["status_code"]),
                body=str(row["response_body"]),
                headers=dict(row["response_headers"] or {}),
            )
            return stored, None

    @staticmethod
    def complete(conn: Connection, scope: KeyScope, response: StoredResponse) -> None:
        """Store the response (inside the transaction that created the resource).

        Only while this request still holds the key: a request slower than ``in_flight_s`` may have
        lost it to a retry, which then creates the resource itself. This one is refused (409) and its
        transaction rolls back, so the key's one request creates one resource.
        """
        done = conn.execute(
            idempotency_keys.update()
            .where(scope.claim(utcnow()))
            .values(
                state="done",
                status_code=response.status_code,
                response_body=response.body,
                response_headers=response.headers,
                completed_at=utcnow(),
            )
        )
        if done.rowcount != 1:
            raise ProblemError(
                "idempotency-conflict",
                "this request took longer than its Idempotency-Key is held in flight, and a retry with the "
                "same key took it over: that request's response stands; retry to get it",
                headers={"Retry-After": "1"},
            )

    def forget(self, scope: KeyScope) -> None:
        """Free a key whose request is done (the resource it created is gone)."""
        with self.db.write() as conn:
            conn.execute(idempotency_keys.delete().where(scope.where(), _c.state == "done"))

    def abandon(self, scope: KeyScope) -> None:
        """Free the key after the request failed before storing a response.

        If the database refuses that too (the outage that failed the request), a thread keeps
        trying once a second for ``in_flight_s``: the client's retry then finds the key free as
        soon as the database is back, instead of a 409 until the in-flight key is stale.
        """
        before = utcnow()
        try:
            self._abandon(scope, before)
        except sa.exc.OperationalError as exc:
            log.warning("could not free Idempotency-Key %r now (%s); retrying in the background", scope.key, exc)
            threading.Thread(
                target=self._abandon_later, args=(scope, before), name="idempotency-abandon", daemon=True
            ).start()

    def _abandon(self, scope: KeyScope, before: dt.datetime) -> None:
        # Only the claim this request made, not one a retry made when it took a stale key over.
        with self.db.write() as conn:
            conn.execute(idempotency_keys.delete().where(scope.claim(before)))

    def _abandon_later(self, scope: KeyScope, before: dt.datetime) -> None:
        deadline = time.monotonic() + self.in_flight_s
        while time.monotonic() < deadline:
            time.sleep(1.0)
            try:
                self._abandon(scope, before)
                return
            except sa.exc.OperationalError:
                continue
