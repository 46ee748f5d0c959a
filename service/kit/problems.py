"""RFC 9457 problem details: one stable ``type`` per kind of error, and the handlers that emit them.

Every error response of the API is ``application/problem+json``. Types are relative URIs
(``/problems/not-found``); ``GET /problems/{slug}`` describes each one.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import Response
from starlette.exceptions import HTTPException as StarletteHTTPException

from schemas.api import Problem
from service.storage.db import UNAVAILABLE_ERRORS, unavailable_reason

log = logging.getLogger(__name__)

PROBLEM_MEDIA_TYPE = "application/problem+json"


@dataclass(frozen=True)
class ProblemType:
    slug: str
    title: str
    status: int | None
    description: str

    @property
    def uri(self) -> str:
        return f"/problems/{self.slug}"


_TYPES = (
    ProblemType("validation-error", "Request validation failed", 422,
                "A field of the request is missing, of the wrong type or out of range; `errors` lists each "
                "bad field with its JSON path `loc`."),
    ProblemType("malformed-json", "Malformed JSON body", 400,
                "The body is not valid JSON (RFC 8259); NaN and Infinity literals are refused."),
    ProblemType("unsupported-media-type", "Unsupported media type", 415,
                "The body must be sent as application/json."),
    ProblemType("request-too-large", "Request body too large", 413,
                "The body is larger than the service accepts (SPINAXIS_MAX_REQUEST_BYTES)."),
    ProblemType("limit-exceeded", "Run exceeds a service limit", 422,
                "The scenario asks for more simulated time or telemetry than this service allows."),
    ProblemType("not-found", "Not found", 404, "No resource at this path (or no run with this id)."),
    ProblemType("method-not-allowed", "Method not allowed", 405, "The resource exists but not this method."),
    ProblemType("run-not-finished", "Run not finished", 409,
                "Results exist only once the run has finished; poll GET /v1/runs/{id}."),
    ProblemType("results-unavailable", "Run has no results", 409,
                "The run finished without results (it was cancelled, or failed before recording any)."),
    ProblemType("run-finished", "Run already finished", 409, "A finished run cannot be cancelled."),
    ProblemType("run-active", "Run is running", 409, "A running run cannot be deleted; cancel it first."),
    ProblemType("channel-not-recorded", "Channel not recorded", 422,
                "The channel exists in the catalog but this run's scenario did not record it."),
    ProblemType("window-out-of-range", "Time window outside the run", 422,
                "start_s lies after the last recorded sample of the run."),
    ProblemType("idempotency-conflict", "Request with this Idempotency-Key in progress", 409,
                "A request with the same Idempotency-Key is still being processed; retry later."),
    ProblemType("idempotency-key-mismatch", "Idempotency-Key reused with a different body", 422,
                "An Idempotency-Key may only be reused with the same request body."),
    ProblemType("invalid-idempotency-key", "Invalid Idempotency-Key", 400,
                "The Idempotency-Key header must be 1-255 printable ASCII characters."),
    ProblemType("invalid-page-token", "Invalid page token", 400,
                "The page_token was not issued by this service for this query."),
    ProblemType("unauthenticated", "Missing or invalid API key", 401,
                "Send `Authorization: Bearer KEY` with a key made by `spinaxis keys create`."),
    ProblemType("too-many-queued-runs", "Too many queued runs", 429,
                "This owner has as many queued runs as the service allows; retry after `Retry-After` seconds."),
    ProblemType("not-ready", "Service not ready", 503, "The database or the workers are not available."),
    ProblemType("database-unavailable", "Database unavailable", 503,
                "The database is locked or unreachable for the moment; retry after `Retry-After` seconds."),
    ProblemType("internal-error", "Internal server error", 500, "An unexpected error; it has been logged."),
    # The `error` of a failed run (not HTTP responses, so no status).
    ProblemType("numerical-divergence", "Numerical divergence", None,
                "The simulation diverged (a body rate exceeded scenario.max_rate_deg_s); not retried."),
    ProblemType("non-finite-state", "Non-finite state", None,
                "The simulated state became NaN or infinite; not retried."),
    ProblemType("simulation-failed", "Simulation failed", None, "The engine reported a failure; not retried."),
    ProblemType("engine-error", "Engine error", None,
                "The engine raised an unexpected exception for this scenario; not retried."),
    ProblemType("scenario-invalid", "Stored scenario no longer valid", None,
                "The run's stored scenario does not validate against this version of the schema."),
    ProblemType("time-limit-exceeded", "Run time limit exceeded", None,
                "The run took longer in wall time than its limit (SPINAXIS_RUN_TIME_LIMIT_*); not retried."),
    ProblemType("worker-lost", "Worker lost", None,
                "The workers running this run stopped heartbeating SPINAXIS_MAX_ATTEMPTS times."),
)  # fmt: skip
PROBLEM_TYPES: dict[str, ProblemType] = {t.slug: t for t in _TYPES}


class ProblemError(Exception):
    """Raise to answer with a problem; ``extensions`` become extra members (e.g. ``errors``)."""

    def __init__(
        self,
        slug: str,
        detail: str | None = None,
        *,
        status: int | None = None,
        title: str | None = None,
        headers: dict[str, str] | None = None,
        **extensions: Any,
    ) -> None:
        kind = PROBLEM_TYPES[slug]
        self.slug = slug
        self.status = status or kind.status or 500
        self.title = title or kind.title
        self.detail = detail
        self.headers = headers or {}
        self.extensions = extensions
        super().__init__(f"{slug}: {detail}")

    def body(self, instance: str | None = None) -> dict[str, Any]:
        out: dict[str, Any] = {"type": f"/problems/{self.slug}", "title": self.title, "status": self.status}
        if self.detail is not None:
            out["detail"] = self.detail
        if instance is not None:
            out["instance"] = instance
        out.update(self.extensions)
        return out


def validation_problem(issues: list[dict[str, Any]], detail: str | None = None) -> ProblemError:
    """A 422 validation-error with the bad fields."""
    if detail is None:
        detail = "; ".join(f"{'.'.join(str(p) for p in i['loc'])}: {i['msg']}" for i in issues[:5])
        if len(issues) > 5:
            detail += f"; and {len(issues) - 5} more"
    return ProblemError("validation-error", detail, errors=issues)


def run_error(slug: str, detail: str, **extensions: Any) -> dict[str, Any]:
    """The problem object stored as a failed run's ``error``."""
    kind = PROBLEM_TYPES.get(slug, PROBLEM_TYPES["simulation-failed"])
    return {"type": kind.uri, "title": kind.title, "detail": detail, **extensions}


def problem_response(problem: ProblemError, request: Request | None = None) -> Response:
    """The problem as its schemas.api.Problem document (extension members kept, in order)."""
    instance = request.url.path if request is not None else None
    document = Problem.model_construct(**problem.body(instance))
    return Response(
        content=document.model_dump_json(exclude_unset=True, warnings=False, fallback=str),
        status_code=problem.status,
        media_type=PROBLEM_MEDIA_TYPE,
        headers=problem.headers,
    )


def _jsonable_loc(loc: Any) -> list[str | int]:
    return [p if isinstance(p, int) else str(p) for p in loc]


def request_validation_issues(exc: RequestValidationError) -> list[dict[str, Any]]:
    return [
        {"loc": _jsonable_loc(e.get("loc", ())), "msg": str(e.get("msg", "")), "type": str(e.get("type", ""))}
        for e in exc.errors()
    ]


DATABASE_RETRY_AFTER_S = 1


def database_problem(exc: BaseException) -> ProblemError | None:
    """The 503 ``database-unavailable`` for a lock timeout or an unreachable database, else None."""
    reason = unavailable_reason(exc)
    if reason is None:
        return None
    # The driver's message stays in the log: it names files, hosts and SQL.
    detail = (
        "the database is busy: another writer held its lock longer than the service waits"
        if reason == "busy"
        else "the database is unreachable or cannot store data for the moment"
    )
    return ProblemError(
        "database-unavailable",
        f"{detail}; retry after {DATABASE_RETRY_AFTER_S} s",
        headers={"Retry-After": str(DATABASE_RETRY_AFTER_S)},
    )


_MISSING_TABLE = ("no such table", "undefinedtable", "does not exist")


def schema_problem(exc: BaseException, engine: Any) -> ProblemError | None:
    """The 503 ``not-ready`` for a database the migrations have not brought to this code's schema.

    Only for a missing table, and only when the database's revision is not this code's head (at
    the head, a missing table is a bug: None, and the caller answers 500).
    """
    from service.storage.db import current_revision, head_revision

    orig = getattr(exc, "orig", None) or exc
    text = f"{type(orig).__name__} {orig}".lower()
    if not any(sign in text for sign in _MISSING_TABLE):
        return None
    try:
        with engine.connect() as conn:
            current = current_revision(conn)
        head = head_revision()
    except Exception:  # noqa: BLE001 - the original error is what the caller reports
        return None
    if current == head:
        return None
    return ProblemError(
        "not-ready",
        f"the database is at schema revision {current or 'none (never migrated)'} and this server needs "
        f"{head}: run `spinaxis db upgrade` on it (`spinaxis serve` migrates before it starts)",
    )


_HTTP_SLUGS = {404: "not-found", 405: "method-not-allowed", 413: "request-too-large", 415: "unsupported-media-type"}


def install_problem_handlers(app: FastAPI) -> None:
    """Route every error (ours, FastAPI's, Starlette's, unexpected ones) through problem+json."""

    async def on_problem(request: Request, exc: Exception) -> Response:
        assert isinstance(exc, ProblemError)
        return problem_response(exc, request)

    async def on_validation(request: Request, exc: Exception) -> Response:
        assert isinstance(exc, RequestValidationError)
        return problem_response(validation_problem(request_validation_issues(exc)), request)

    async def on_http(request: Request, exc: Exception) -> Response:
        assert isinstance(exc, StarletteHTTPException)
        slug = _HTTP_SLUGS.get(exc.status_code)
        headers = dict(exc.headers or {})
        if slug is None:
            slug = "internal-error" if exc.status_code >= 500 else "validation-error"
            problem = ProblemError(slug, str(exc.detail), status=exc.status_code, headers=headers)
        else:
            detail = None if exc.detail in ("Not Found", "Method Not Allowed") else str(exc.detail)
            problem = ProblemError(slug, detail or f"{request.method} {request.url.path}", headers=headers)
        return problem_response(problem, request)

    async def on_database(request: Request, exc: Exception) -> Response:
        problem = database_problem(exc)
        if problem is None:  # pragma: no cover - every registered class has a reason
            return await on_unexpected(request, exc)
        log.warning("database unavailable on %s %s: %s", request.method, request.url.path, exc)
        return problem_response(problem, request)

    async def on_unexpected(request: Request, exc: Exception) -> Response:
        # Also what a middleware outside the routes raises (Starlette sends those here, not to
        # the handlers by class), so a database failure there is a 503 as well.
        if database_problem(exc) is not None:
            return await on_database(request, exc)
        unmigrated = schema_problem(exc, request.app.state.spinaxis.db.engine)
        if unmigrated is not None:
            log.error("%s %s: %s", request.method, request.url.path, unmigrated.detail)
            return problem_response(unmigrated, request)
        log.exception("unhandled error on %s %s", request.method, request.url.path, exc_info=exc)
        return problem_response(ProblemError("internal-error", "unexpected error; see the service log"), request)

    app.add_exception_handler(ProblemError, on_problem)
    app.add_exception_handler(RequestValidationError, on_validation)
    app.add_exception_handler(StarletteHTTPException, on_http)
    for error in UNAVAILABLE_ERRORS:
        app.add_exception_handler(error, on_database)
    app.add_exception_handler(Exception, on_unexpected)


def problem_openapi(*statuses: int, database: bool = True) -> dict[int | str, dict[str, Any]]:
    """OpenAPI ``responses`` entries documenting problem answers.

    ``database``: also 503 ``database-unavailable`` and ``not-ready`` (a database not migrated to
    this code's schema), which any operation that touches the database may answer.
    """
    documented = [(status, [t for t in _TYPES if t.status == status]) for status in statuses]
    if database and 503 not in statuses:
        documented.append((503, [PROBLEM_TYPES["database-unavailable"], PROBLEM_TYPES["not-ready"]]))
    out: dict[int | str, dict[str, Any]] = {}
    for status, kinds in documented:
        out[status] = {
            "content": {PROBLEM_MEDIA_TYPE: {"schema": {"$ref": "#/components/schemas/Problem"}}},
            "description": "; ".join(f"`{t.uri}`: {t.title}" for t in kinds) or "problem",
        }
    return out
