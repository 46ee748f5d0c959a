"""The problem catalog: ``GET /problems`` and ``GET /problems/{slug}`` (RFC 9457 ``type`` URIs resolve here)."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter

from service.kit.problems import PROBLEM_TYPES, ProblemError, problem_openapi

router = APIRouter(tags=["problems"])


@router.get("/problems", summary="Problem types")
def list_problem_types() -> dict[str, Any]:
    """Every problem ``type`` the service answers with (or stores as a run's ``error``)."""
    return {
        "problems": [
            {"type": t.uri, "title": t.title, "status": t.status, "description": t.description}
            for t in PROBLEM_TYPES.values()
        ]
    }


@router.get("/problems/{slug}", summary="Describe a problem type", responses=problem_openapi(404, database=False))
def get_problem_type(slug: str) -> dict[str, Any]:
    kind = PROBLEM_TYPES.get(slug)
    if kind is None:
        raise ProblemError("not-found", f"no problem type {slug!r}")
    return {"type": kind.uri, "title": kind.title, "status": kind.status, "description": kind.description}
