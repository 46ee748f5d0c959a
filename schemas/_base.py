"""Shared pydantic configuration: inputs forbid unknown fields; numbers must be finite."""

from __future__ import annotations

import datetime as dt
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, PlainSerializer


class InputModel(BaseModel):
    """Base of every request model: a misspelt field is an error, and NaN/Infinity are refused."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, validate_default=True)


class OutputModel(BaseModel):
    """Base of every response model: unknown fields are kept, so older clients read newer servers."""

    model_config = ConfigDict(extra="allow")


_GIVEN: dict[str, Any] = {"not": {"type": "null"}}


def exactly_one(a: str, b: str) -> dict[str, Any]:
    """JSON Schema for "exactly one of the fields ``a`` and ``b`` is given" (null counts as absent)."""
    return {
        "oneOf": [
            {"required": [a], "properties": {a: _GIVEN, b: {"type": "null"}}},
            {"required": [b], "properties": {b: _GIVEN, a: {"type": "null"}}},
        ]
    }


def _rfc3339_utc(value: dt.datetime) -> str:
    """UTC with microseconds and ``Z`` always, so that timestamps sort as text too."""
    if value.tzinfo is None:
        value = value.replace(tzinfo=dt.UTC)
    return value.astimezone(dt.UTC).isoformat(timespec="microseconds").replace("+00:00", "Z")


Timestamp = Annotated[dt.datetime, PlainSerializer(_rfc3339_utc, return_type=str, when_used="json")]
