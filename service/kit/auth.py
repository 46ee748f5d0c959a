"""API keys: made by ``spinaxis keys create``, sent as ``Authorization: Bearer KEY``.

While no key exists the service is open, as it always was: every request is served and rows get no
owner. Once a key exists (revoked ones count: revoking the last key must not reopen the service),
every request outside :data:`OPEN_PATHS` / :data:`OPEN_PREFIXES` needs a valid, unrevoked key, or
gets 401 ``/problems/unauthenticated``. The check is fail-closed: a new endpoint is protected
unless it is listed here as open.

A key's id (``key_...``) is the owner of the runs and sweeps it creates. Other keys get 404 for
them (never 403, which would confirm that they exist); an admin key sees everything.
"""

from __future__ import annotations

import datetime as dt
import hashlib
import logging
import secrets
from dataclasses import dataclass
from typing import Annotated, Any

import sqlalchemy as sa
from fastapi import Depends, Request
from sqlalchemy.engine import Engine
from starlette.types import ASGIApp, Receive, Scope, Send

from service.kit.ids import new_key_id
from service.kit.problems import ProblemError, database_problem, problem_response, schema_problem
from service.storage.db import Database, utcnow
from service.storage.models import api_keys

log = logging.getLogger(__name__)
KEY_PREFIX = "sk_"
_c = api_keys.c

# Reachable without a key: liveness and readiness probes, the problem catalog, the API description,
# and the dashboard's pages and static files (they hold no data; their data calls need the key).
OPEN_PATHS = frozenset(
    {"/", "/healthz", "/readyz", "/problems", "/v1/openapi.json", "/v1/docs", "/docs/oauth2-redirect",
     "/analysis/secular", "/dashboard", "/dashboard/"}
)  # fmt: skip
OPEN_PREFIXES = ("/problems/", "/dashboard/static/")
_PAGE_PREFIXES = ("/runs/", "/sweeps/")  # the dashboard's run and sweep pages: /runs/{id}, /sweeps/{id}


def is_open_path(path: str) -> bool:
    """Whether ``path`` is served without a key even when keys exist."""
    if path in OPEN_PATHS or path.startswith(OPEN_PREFIXES):
        return True
    return path.startswith(_PAGE_PREFIXES) and path.count("/") == 2


def new_key() -> str:
    """A new secret: ``sk_`` and 32 random bytes (256 bits) in URL-safe base64."""
    return KEY_PREFIX + secrets.token_urlsafe(32)


def hash_key(key: str) -> str:
    """The stored form of a key: its SHA-256, hex.

    A fast unsalted hash is enough here, unlike for passwords: the key is 256 random bits, so no
    dictionary or brute-force search of the digest can find it, and a deterministic digest lets a
    request find its key with one indexed lookup instead of checking a slow hash against every key.
    """
    return hashlib.sha256(key.encode("utf-8")).hexdigest()


@dataclass(frozen=True)
class ApiKeyInfo:
    """What is stored about a key (never the key)."""

    id: str
    name: str
    admin: bool
    created_at: dt.datetime
    revoked_at: dt.datetime | None

    @property
    def revoked(self) -> bool:
        return self.revoked_at is not None


def _info(row: Any) -> ApiKeyInfo:
    return ApiKeyInfo(
        id=str(row.id), name=str(row.name), admin=bool(row.admin), created_at=row.created_at, revoked_at=row.revoked_at
    )


def create_key(db: Database, name: str, *, admin: bool = False) -> tuple[ApiKeyInfo, str]:
    """Store a new key's hash; returns its record and the key itself (shown once, never stored)."""
    key = new_key()
    info = ApiKeyInfo(id=new_key_id(), name=name, admin=admin, created_at=utcnow(), revoked_at=None)
    with db.write() as conn:
        conn.execute(
            api_keys.insert().values(
                id=info.id, name=name, key_hash=hash_key(key), admin=admin, created_at=info.created_at
            )
        )
    return info, key


def list_keys(db: Database) -> list[ApiKeyInfo]:
    """Every key, oldest first, revoked ones included."""
    with db.read() as conn:
        rows = conn.execute(
            sa.select(_c.id, _c.name, _c.admin, _c.created_at, _c.revoked_at).order_by(_c.created_at, _c.id)
        ).all()
    return [_info(r) for r in rows]


def revoke_key(db: Database, key_id: str) -> ApiKeyInfo | None:
    """Revoke a key (at once, for every later request); None when there is no such key."""
    with db.write() as conn:
        conn.execute(api_keys.update().where(_c.id == key_id, _c.revoked_at.is_(None)).values(revoked_at=utcnow()))
        row = conn.execute(
            sa.select(_c.id, _c.name, _c.admin, _c.created_at, _c.revoked_at).where(_c.id == key_id)
        ).first()
    return None if row is None else _info(row)


def count_keys(db: Database) -> int:
    """Keys on record, revoked ones included (any key at all closes the service)."""
    with db.read() as conn:
        return int(conn.execute(sa.select(sa.func.count()).select_from(api_keys)).scalar_one())


@dataclass(frozen=True)
class Principal:
    """Who is asking: a key (``key_id``), or anyone while the service is open (``key_id`` None)."""

    key_id: str | None
    admin: bool

    @property
    def owner(self) -> str | None:
        """The owner of the rows this principal creates (None in open mode)."""
        return self.key_id

    @property
    def sees_all(self) -> bool:
        """Admin keys, and everyone in open mode."""
        return self.admin or self.key_id is None

    def sees(self, owner: str | None) -> bool:
        return self.sees_all or owner == self.key_id

    def only_own(self, column: sa.ColumnElement[Any]) -> sa.ColumnElement[bool] | None:
        """The WHERE clause that keeps this principal's rows (None: it sees them all)."""
        return None if self.sees_all else column == self.key_id

    @property
    def idempotency_owner(self) -> str:
        return self.key_id or ""


OPEN = Principal(key_id=None, admin=False)


def _unauthenticated(detail: str) -> ProblemError:
    return ProblemError("unauthenticated", detail, headers={"WWW-Authenticate": 'Bearer realm="spinaxis"'})


def bearer_token(value: str | None) -> str | None:
    """The token of ``Authorization: Bearer TOKEN`` (None when absent); 401 for another form."""
    if value is None:
        return None
    scheme, _, token = value.strip().partition(" ")
    token = token.strip()
    if scheme.lower() != "bearer" or not token or " " in token:
        raise _unauthenticated("the Authorization header must be `Bearer KEY`")
    return token


class Authenticator:
    """Answers "who is this request?" against ``api_keys``: one indexed SELECT per request.

    The SELECTs are compiled once and run on a pooled DBAPI connection, like the hot run read
    (service.runs.fastread): through SQLAlchemy's connection and transaction layers the open-mode
    check alone cost ~130 us per request on SQLite, this way ~15 us (PostgreSQL: ~360 us, ~190 us).
    """

    def __init__(self, engine: Engine) -> None:
        self.engine = engine
        # Keys are never deleted (revoking keeps the row), so once any exists the service stays
        # closed: no need to ask again.
        self._closed = False
        self._any_sql = "SELECT 1 FROM api_keys LIMIT 1"
        self._lookup_sql, self._positional = self._compile(
            sa.select(_c.id, _c.admin, _c.revoked_at).where(_c.key_hash == sa.bindparam("key_hash"))
        )

    def _compile(self, statement: sa.Select[Any]) -> tuple[str, bool]:
        compiled = statement.compile(dialect=self.engine.dialect)
        return str(compiled), compiled.positiontup is not None

    def _first(self, sql: str, params: Any) -> Any:
        raw = self.engine.raw_connection()
        try:
            cursor = raw.cursor()
            try:
                if params is None:
                    cursor.execute(sql)
                else:
                    cursor.execute(sql, params)
                return cursor.fetchone()
            finally:
                cursor.close()
        finally:
            raw.close()  # back to the pool (which ends the read transaction)

    def closed(self) -> bool:
        """Whether keys are required (any key exists)."""
        if not self._closed:
            self._closed = self._first(self._any_sql, None) is not None
        return self._closed

    def authenticate(self, authorization: str | None) -> Principal:
        """The principal of a request with this ``Authorization`` header, or ProblemError(unauthenticated)."""
        if not self.closed():
            return OPEN
        token = bearer_token(authorization)
        if token is None:
            raise _unauthenticated("this service requires an API key: send `Authorization: Bearer KEY`")
        # Lookup by digest: timing reveals at most how much of a SHA-256 matched, which does not help
        # to find a key.
        digest = hash_key(token)
        row = self._first(self._lookup_sql, (digest,) if self._positional else {"key_hash": digest})
        if row is None:
            raise _unauthenticated("the API key is not valid")
        key_id, admin, revoked_at = row
        if revoked_at is not None:
            raise _unauthenticated("the API key has been revoked")
        return Principal(key_id=str(key_id), admin=bool(admin))


_SCOPE_KEY = "spinaxis_principal"


class AuthMiddleware:
    """Authenticates every HTTP request outside the open paths before any route runs.

    A middleware rather than a per-router dependency so that no endpoint can be added without it.
    The lookup runs on the event loop: it is one indexed SELECT, cheaper than a threadpool hop.
    """

    def __init__(self, app: ASGIApp, authenticator: Authenticator) -> None:
        self.app = app
        self.authenticator = authenticator

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http" or is_open_path(scope["path"]):
            await self.app(scope, receive, send)
            return
        header = None
        for name, value in scope.get("headers", ()):
            if name == b"authorization":
                header = value.decode("latin-1")
                break
        try:
            principal = self.authenticator.authenticate(header)
        except ProblemError as problem:
            await problem_response(problem, Request(scope))(scope, receive, send)
            return
        except Exception as exc:
            # Outside the routes, so the app's handlers never see it: answer the same 503 they
            # would for a database that is locked or unreachable, rather than a bare 500.
            unavailable = database_problem(exc) or schema_problem(exc, self.authenticator.engine)
            if unavailable is None:
                raise
            log.warning("database unavailable while checking the API key on %s: %s", scope["path"], exc)
            await problem_response(unavailable, Request(scope))(scope, receive, send)
            return
        scope.setdefault("state", {})[_SCOPE_KEY] = principal
        await self.app(scope, receive, send)


async def get_principal(request: Request) -> Principal:
    """The caller, as AuthMiddleware found it (async: no threadpool hop)."""
    principal = request.scope.get("state", {}).get(_SCOPE_KEY)
    if not isinstance(principal, Principal):
        # An open path asked for a principal: a bug of the route table, not a reason to serve data.
        raise RuntimeError(f"{request.url.path} is an open path; it cannot serve owned data")
    return principal


PrincipalDep = Annotated[Principal, Depends(get_principal)]
