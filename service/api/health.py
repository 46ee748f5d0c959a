"""/healthz (the process answers) and /readyz (database reachable, writable and migrated, workers alive)."""

from __future__ import annotations

import logging

from fastapi import APIRouter
from fastapi.responses import Response

from schemas.api import Health, Problem
from service.jobs.workers import live_workers
from service.kit.deps import StateDep
from service.kit.problems import PROBLEM_MEDIA_TYPE, PROBLEM_TYPES, problem_openapi
from service.kit.responses import model_response
from service.storage.db import current_revision, head_revision

log = logging.getLogger(__name__)
router = APIRouter(tags=["health"])

# The longest /readyz waits for SQLite's write lock: a lock held longer (up to the busy timeout)
# already means writes are stalling, and probes time out after about a second.
READY_WRITE_WAIT_MS = 1000


@router.get("/healthz", response_model=Health, summary="Liveness")
def get_liveness() -> Response:
    """200 while the process answers (no database access)."""
    return model_response(Health(status="ok", checks={}))


@router.get("/readyz", response_model=Health, summary="Readiness", responses=problem_openapi(503))
def get_readiness(state: StateDep) -> Response:
    """200 when the database answers at the current schema and (if required) a worker is alive.

    On SQLite the database must also be writable: another process holding the write lock longer
    than the busy timeout fails every write, so the service is not ready meanwhile.
    """
    checks: dict[str, object] = {}
    ok = True
    try:
        state.db.ping(write_timeout_ms=min(READY_WRITE_WAIT_MS, state.settings.sqlite_busy_timeout_ms))
        with state.db.read() as conn:
            current = current_revision(conn)
        head = head_revision()
        checks["database"] = {"ok": True, "revision": current, "head": head}
        if current != head:
            ok = False
            checks["database"] = {"ok": False, "revision": current, "head": head, "error": "migrations not applied"}
        alive = live_workers(state.db, state.settings.worker_alive_s)
        checks["workers"] = {
            "ok": bool(alive) or not state.require_workers,
            "alive": len(alive),
            "busy": sum(1 for w in alive if w["state"] == "busy"),
        }
        ok = ok and bool(checks["workers"]["ok"])  # type: ignore[index]
    except Exception as exc:  # the point of the check: any failure means not ready
        log.warning("readiness check failed: %s", exc)
        checks["database"] = {"ok": False, "error": f"{type(exc).__name__}: {exc}"[:500]}
        ok = False
    if ok:
        return model_response(Health(status="ok", checks=checks))  # type: ignore[arg-type]
    kind = PROBLEM_TYPES["not-ready"]
    body = Problem(
        type=kind.uri,
        title=kind.title,
        status=503,
        detail="; ".join(f"{k} not ready" for k, v in checks.items() if isinstance(v, dict) and not v.get("ok")),
        checks=checks,  # type: ignore[call-arg]
    )
    return Response(body.model_dump_json(exclude_none=True, warnings=False), status_code=503,
                    media_type=PROBLEM_MEDIA_TYPE, headers={"Retry-After": "5"})  # fmt: skip
