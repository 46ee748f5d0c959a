"""The one exception type of the command line, and the lines it gives a validation error."""

from __future__ import annotations

from pydantic import ValidationError


class CLIError(Exception):
    """A problem with the user's input: one line per problem on stderr, exit status 2."""

    def __init__(self, *lines: str) -> None:
        super().__init__("\n".join(lines))
        self.lines: tuple[str, ...] = lines or ("error",)


def validation_lines(exc: ValidationError, what: str) -> list[str]:
    """Every error as ``field.path: reason``, in the order pydantic found them, as the API lists them
    (``what`` names the whole document when an error concerns no field)."""
    lines = []
    for error in exc.errors():
        where = ".".join(str(part) for part in error["loc"]) or what
        lines.append(f"{where}: {error['msg']}")
    return lines


def validation_error(exc: ValidationError, what: str, prefix: str = "") -> CLIError:
    """A CLIError of one line per invalid field, each starting with ``prefix``."""
    return CLIError(*(prefix + line for line in validation_lines(exc, what)))
