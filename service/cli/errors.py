"""The one exception type of the command line, and the one line it gives a validation error."""

from __future__ import annotations

from pydantic import ValidationError


class CLIError(Exception):
    """A problem with the user's input: printed as one line on stderr, exit status 2."""


def validation_line(exc: ValidationError, what: str) -> str:
    """The first error as ``field.path: reason`` (``what`` when it concerns the whole document)."""
    errors = exc.errors()
    first = errors[0]
    where = ".".join(str(part) for part in first["loc"]) or what
    more = f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""
    return f"{where}: {first['msg']}{more}"
