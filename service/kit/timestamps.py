"""Timestamps as the API writes them: RFC 3339 in UTC with microseconds and a ``Z``."""

from __future__ import annotations

import datetime as dt


def iso(value: dt.datetime | None) -> str | None:
    """``2026-12-25T06:00:00.000000Z`` of an aware UTC datetime; None stays None."""
    return None if value is None else value.isoformat(timespec="microseconds").replace("+00:00", "Z")
