"""Query parameters that list names from a fixed set: repeated (``?a=x&a=y``) or comma-separated (``?a=x,y``).

Each value must be names of the set joined by single commas, nothing else: the OpenAPI document
states it as a pattern (:func:`names_pattern`), and anything else is a 422 naming the parameter and
the unknown names.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from typing import Annotated, Any

from pydantic import AfterValidator, WithJsonSchema


def names_pattern(names: Sequence[str]) -> str:
    """The regular expression of a comma-separated list of ``names`` (ECMA 262 and Python alike)."""
    one = "|".join(re.escape(n) for n in sorted(names, key=len, reverse=True))
    return f"^(?:{one})(?:,(?:{one}))*$"


def names_item(names: Sequence[str], what: str) -> Any:
    """The type of one value of such a parameter (``what``: the names' kind, for the error message)."""
    known = frozenset(names)

    def check(value: str) -> str:
        bad = [n for n in value.split(",") if n not in known]
        if bad:
            shown = ", ".join(repr(n) for n in bad[:5])
            raise ValueError(f"unknown {what} {shown}; one of {', '.join(names)} (comma-separated)")
        return value

    schema = {"type": "string", "pattern": names_pattern(names)}
    return Annotated[str, AfterValidator(check), WithJsonSchema(schema)]


def split_names(raw: Sequence[str] | None) -> list[str] | None:
    """The names of validated values, first occurrence first; None when the parameter is absent."""
    if not raw:
        return None
    return list(dict.fromkeys(name for item in raw for name in item.split(",")))
