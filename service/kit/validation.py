"""Pydantic errors as ``{loc, msg, type}`` issues, with a useful ``loc`` for model-level errors.

A model validator (``Scenario._time_grid``) reports at the model's own location (``()``), so its
message is searched for dotted field paths (``control.control_period_s``, ``schedule.commands[3]``)
that exist in the schema below that location; the first one found becomes the issue's ``loc``.
"""

from __future__ import annotations

import re
import types
from collections.abc import Sequence
from typing import Annotated, Any, Union, get_args, get_origin

from pydantic import BaseModel, ValidationError

Loc = tuple[str | int, ...]

_PATH_RE = re.compile(r"(?<![\w.\[])([A-Za-z_]\w*(?:\.[A-Za-z_]\w*|\[\d+\])*)")
_MISSING = object()


def _step(annotation: Any, part: str | int) -> Any:
    """The annotation reached from ``annotation`` by one path element, or _MISSING."""
    origin = get_origin(annotation)
    if origin is Annotated:
        return _step(get_args(annotation)[0], part)
    if origin in (Union, types.UnionType):
        for arg in get_args(annotation):
            found = _step(arg, part)
            if found is not _MISSING:
                return found
        return _MISSING
    if isinstance(part, int):
        if origin in (list, set, frozenset, Sequence):
            return get_args(annotation)[0]
        if origin is tuple:
            args = get_args(annotation)
            if len(args) == 2 and args[1] is Ellipsis:
                return args[0]
            return args[part] if 0 <= part < len(args) else _MISSING
        return _MISSING
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        field = annotation.model_fields.get(part)
        return _MISSING if field is None else field.annotation
    return _MISSING


def resolve(model: type[BaseModel], loc: Sequence[str | int]) -> Any:
    """The annotation at ``loc`` inside ``model`` (union members are searched), or None."""
    current: Any = model
    for part in loc:
        current = _step(current, part)
        if current is _MISSING:
            return None
    return current


def _is_model(annotation: Any) -> bool:
    if annotation is None:
        return False
    origin = get_origin(annotation)
    if origin is Annotated:
        return _is_model(get_args(annotation)[0])
    if origin in (Union, types.UnionType):
        return any(_is_model(a) for a in get_args(annotation))
    return isinstance(annotation, type) and issubclass(annotation, BaseModel)


def _parse_path(text: str) -> Loc:
    parts: list[str | int] = []
    for name, index in re.findall(r"([A-Za-z_]\w*)|\[(\d+)\]", text):
        parts.append(name if name else int(index))
    return tuple(parts)


def paths_in_message(model: type[BaseModel], loc: Loc, message: str) -> list[Loc]:
    """Field paths below ``loc`` named in ``message``, in order of appearance, most specific first.

    ``"schedule.commands[2]: t_s 700 s is after ..."`` gives ``schedule.commands.2.t_s``: a name
    right after a path followed by ``:`` is read as a field of that path.
    """
    found: list[Loc] = []
    previous: Loc | None = None
    previous_end = -1
    for match in _PATH_RE.finditer(message):
        rel = _parse_path(match.group(1))
        joined = None
        if previous is not None and message[previous_end : match.start()].strip() == ":":
            joined = previous + rel
        if joined is not None and previous is not None and resolve(model, loc + joined) is not None:
            found[found.index(previous)] = joined
            previous, previous_end = joined, match.end()
            continue
        if resolve(model, loc + rel) is not None and rel not in found:
            found.append(rel)
            previous, previous_end = rel, match.end()
        else:
            previous = None
    return [loc + p for p in found]


# Depth of a too-deeply nested value's path kept in its error.
MAX_REPORTED_DEPTH = 8
# pydantic's error types for a value nested too deeply (before 2.14, and since).
_TOO_DEEP = frozenset({"recursion_loop", "recursion_depth_exceeded"})


def issues_from_pydantic(
    exc: ValidationError, model: type[BaseModel], prefix: Loc = (), *, prefer: Sequence[Loc] = ()
) -> list[dict[str, Any]]:
    """One ``{loc, msg, type}`` per pydantic error; ``loc`` is ``prefix`` + the path inside ``model``.

    ``prefer``: paths to choose, when a model-level message names several fields (e.g. overrides).
    """
    issues: list[dict[str, Any]] = []
    for err in exc.errors(include_url=False, include_input=False):
        loc: Loc = tuple(err.get("loc", ()))
        msg = str(err.get("msg", ""))
        kind = str(err.get("type", ""))
        if kind in _TOO_DEEP:
            # pydantic's message speaks of a cyclic reference and its loc runs hundreds deep; its
            # type changed name in 2.14: the API keeps one.
            kind = "recursion_loop"
            msg, loc = f"nested too deeply (path cut at {MAX_REPORTED_DEPTH} levels)", loc[:MAX_REPORTED_DEPTH]
        elif kind == "value_error":
            msg = msg.removeprefix("Value error, ")
            if _is_model(resolve(model, loc)):
                candidates = paths_in_message(model, loc, msg)
                preferred = [c for c in candidates if any(_overlaps(c, p) for p in prefer)]
                if preferred or candidates:
                    loc = (preferred or candidates)[0]
        issues.append({"loc": [*prefix, *loc], "msg": msg, "type": kind})
    return issues


def _overlaps(a: Loc, b: Loc) -> bool:
    n = min(len(a), len(b))
    return a[:n] == b[:n]
