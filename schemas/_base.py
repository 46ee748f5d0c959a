"""Shared pydantic configuration: inputs forbid unknown fields; numbers must be finite."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict


class InputModel(BaseModel):
    """Base of every request model: a misspelt field is an error, and NaN/Infinity are refused."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, validate_default=True)


class OutputModel(BaseModel):
    """Base of every response model: unknown fields are kept, so older clients read newer servers."""

    model_config = ConfigDict(extra="allow")
