"""The problem catalog: ``GET /problems`` and ``GET /problems/{slug}`` (RFC 9457 ``type`` URIs resolve here)."""

from __future__ import annotations

from fastapi import APIRouter
from fastapi.responses import Response

from schemas.api import ProblemTypeInfo, ProblemTypeList
from service.kit.problems import PROBLEM_TYPES, ProblemError, ProblemType, problem_openapi
from service.kit.responses import model_response

router = APIRouter(tags=["problems"])


def _info(kind: ProblemType) -> ProblemTypeInfo:
    return ProblemTypeInfo(type=kind.uri, title=kind.title, status=kind.status, description=kind.description)


@router.get("/problems", response_model=ProblemTypeList, summary="Problem types")
def list_problem_types() -> Response:
    """Every problem ``type`` the service answers with (or stores as a run's ``error``)."""
    return model_response(ProblemTypeList(problems=[_info(t) for t in PROBLEM_TYPES.values()]))


@router.get("/problems/{slug}", response_model=ProblemTypeInfo, summary="Describe a problem type",
            responses=problem_openapi(404, database=False))  # fmt: skip
def get_problem_type(slug: str) -> Response:
    """One problem type: its title, HTTP status (null: only a run's stored ``error``) and meaning."""
    kind = PROBLEM_TYPES.get(slug)
    if kind is None:
        raise ProblemError("not-found", f"no problem type {slug!r}")
    return model_response(_info(kind))
