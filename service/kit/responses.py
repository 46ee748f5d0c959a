"""Responses serialised through the schemas/ models (pydantic-core writes the JSON)."""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel
from starlette.responses import Response


class CSVResponse(Response):
    """A CSV body (its media type is what the OpenAPI document states for the route)."""

    media_type = "text/csv"


def model_response(
    document: BaseModel, status_code: int = 200, headers: dict[str, str] | None = None, exclude: Any = None
) -> Response:
    """``document`` as its model's JSON (fields in the model's order; non-finite floats as null; ``exclude``
    as pydantic's, for fields a route leaves out).

    Documents built from stored rows with ``model_construct`` carry their stored JSON (a run's
    scenario, a problem) as plain objects: ``warnings=False`` lets those serialise as they are.
    """
    body = document.model_dump_json(warnings=False, exclude=exclude)
    return Response(body, status_code=status_code, media_type="application/json", headers=headers)
