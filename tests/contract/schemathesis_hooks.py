"""Hooks of the schemathesis run in test_schemathesis.py (the CLI loads this file via SCHEMATHESIS_HOOKS).

- ``problem_details_on_errors``: every 4xx/5xx is ``application/problem+json`` with ``type``,
  ``title`` and the response's ``status`` (RFC 9457).
- ``filter_failure``: drops the failures of known service bugs, each of which has a strict-xfail
  regression test in test_service_bugs.py, so this run keeps failing on anything new. Dropped
  failures are appended to ``$SPINAXIS_ST_KNOWN_BUGS_LOG`` (JSON lines) for the report.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from typing import Any, NamedTuple

import schemathesis

PROBLEM_MEDIA_TYPE = "application/problem+json"


@schemathesis.check
def problem_details_on_errors(_ctx: Any, response: Any, case: Any) -> bool | None:
    """RFC 9457 on every error: media type, a string ``type`` and ``title``, ``status`` equal to the HTTP status."""
    status = response.status_code
    if status < 400 or case.method.upper() == "HEAD":
        return None
    content_type = (response.headers.get("content-type") or [""])[0]
    media_type = content_type.split(";", 1)[0].strip().lower()
    if media_type != PROBLEM_MEDIA_TYPE:
        raise AssertionError(f"a {status} answered with Content-Type {content_type!r}, not {PROBLEM_MEDIA_TYPE}")
    try:
        body = response.json()
    except ValueError as exc:
        raise AssertionError(f"the {status} problem body is not JSON: {exc}") from None
    if not isinstance(body, dict):
        raise AssertionError(f"the {status} problem body is not an object: {body!r:.200}")
    for member in ("type", "title"):
        if not isinstance(body.get(member), str) or not body[member]:
            raise AssertionError(f"the {status} problem has no string {member!r}: {body!r:.300}")
    if body.get("status") != status:
        raise AssertionError(f"the problem's status {body.get('status')!r} is not the HTTP status {status}")
    return None


class KnownBug(NamedTuple):
    test: str
    what: str
    matches: Callable[[Any, Any, Any], bool]


# Failures of bugs that have a strict-xfail test in test_service_bugs.py (none open now).
KNOWN_BUGS: tuple[KnownBug, ...] = ()


@schemathesis.hook
def filter_failure(_context: Any, failure: Any, case: Any, response: Any) -> bool:
    for bug in KNOWN_BUGS:
        if bug.matches(failure, case, response):
            log = os.environ.get("SPINAXIS_ST_KNOWN_BUGS_LOG")
            if log:
                entry = {"test": bug.test, "what": bug.what, "failure": type(failure).__name__}
                with open(log, "a", encoding="utf-8") as out:
                    out.write(json.dumps(entry) + "\n")
            return False
    return True
