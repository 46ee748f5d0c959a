"""Strict JSON request bodies: size limit, media type, RFC 8259 only (no NaN/Infinity), then pydantic.

Bodies are parsed here rather than by FastAPI so that each failure gets its own problem type
(413, 415, 400 malformed-json, 422 validation-error with JSON paths).
"""

from __future__ import annotations

import email.message
import json
import math
from typing import Any, TypeVar

from fastapi import Request
from pydantic import BaseModel, ValidationError

from service.kit.problems import ProblemError, validation_problem
from service.kit.validation import issues_from_pydantic

M = TypeVar("M", bound=BaseModel)


def _is_json_media_type(value: str | None) -> bool:
    if not value:
        return False
    message = email.message.Message()
    message["content-type"] = value
    if message.get_content_maintype() != "application":
        return False
    subtype = message.get_content_subtype()
    return subtype == "json" or subtype.endswith("+json")


def _refuse_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a JSON number")


def _finite_float(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(f"number {text[:40]} is out of range of a float64")
    return value


def parse_json(raw: bytes) -> Any:
    """Parse RFC 8259 JSON; raise ProblemError(malformed-json) with the reason."""
    if not raw.strip():
        raise ProblemError("malformed-json", "the request body is empty; send a JSON object")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ProblemError("malformed-json", f"the body is not UTF-8 (byte {exc.start})") from None
    try:
        return json.loads(text, parse_constant=_refuse_constant, parse_float=_finite_float)
    except json.JSONDecodeError as exc:
        raise ProblemError("malformed-json", f"{exc.msg} at line {exc.lineno} column {exc.colno}") from None
    except RecursionError:
        raise ProblemError("malformed-json", "the JSON document is nested too deeply") from None
    except ValueError as exc:  # NaN/Infinity literals, float overflow, too-long integers
        raise ProblemError("malformed-json", str(exc)) from None


async def read_body(request: Request, max_bytes: int) -> bytes:
    """The raw body, refusing more than ``max_bytes`` (by Content-Length, or while streaming)."""
    declared = request.headers.get("content-length")
    if declared is not None:
        try:
            declared_n = int(declared)
        except ValueError:
            raise ProblemError("malformed-json", "invalid Content-Length header", status=400) from None
        if declared_n > max_bytes:
            raise ProblemError("request-too-large", f"the body is {declared_n} bytes; the limit is {max_bytes}")
    chunks: list[bytes] = []
    size = 0
    async for chunk in request.stream():
        size += len(chunk)
        if size > max_bytes:
            raise ProblemError("request-too-large", f"the body exceeds the limit of {max_bytes} bytes")
        chunks.append(chunk)
    return b"".join(chunks)


async def read_json(request: Request, max_bytes: int) -> Any:
    """The parsed JSON body of ``request`` (415 unless the media type is JSON)."""
    content_type = request.headers.get("content-type")
    if not _is_json_media_type(content_type):
        raise ProblemError(
            "unsupported-media-type",
            f"send the body as application/json (got {content_type or 'no Content-Type'})",
        )
    return parse_json(await read_body(request, max_bytes))


def validate_body(model: type[M], data: Any) -> M:
    """``model`` from parsed JSON; errors become a validation problem with ``loc`` under ``body``."""
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        raise validation_problem(issues_from_pydantic(exc, model, prefix=("body",))) from None
