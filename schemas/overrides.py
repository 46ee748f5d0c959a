"""Dotted-path overrides of a scenario (``orbit.altitude_m = 400000``), checked against the schema."""

from __future__ import annotations

import copy
import json
from collections.abc import Mapping
from typing import Any

from pydantic import BaseModel


class OverrideError(ValueError):
    """An override names a field that does not exist, or cannot be applied."""

    def __init__(self, path: str, message: str) -> None:
        super().__init__(f"{path}: {message}")
        self.path = path


def _model_of(annotation: Any) -> type[BaseModel] | None:
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    return None


def _check_path(model: type[BaseModel], parts: list[str], path: str) -> None:
    """Refuse a path that does not name a field of the schema (list items are addressed by index)."""
    current: type[BaseModel] | None = model
    for depth, part in enumerate(parts):
        if current is None:
            if part.isdigit():
                # Inside a list: its items may be of several kinds (schedule commands), so the rest of
                # the path is checked by the schema's own validation, which forbids unknown fields.
                return
            raise OverrideError(path, f"'{'.'.join(parts[:depth])}' has no field '{part}'")
        field = current.model_fields.get(part)
        if field is None:
            known = ", ".join(sorted(current.model_fields))
            raise OverrideError(path, f"unknown field '{part}' (known: {known})")
        current = _model_of(field.annotation)


def _default_json(model: type[BaseModel] | None, name: str) -> Any:
    """The JSON form of a field's default (so an override inside it keeps its siblings), else {}."""
    if model is None or name not in model.model_fields:
        return {}
    field = model.model_fields[name]
    if field.is_required():
        return {}
    value = field.get_default(call_default_factory=True)
    if isinstance(value, BaseModel):
        return value.model_dump(mode="json")
    if isinstance(value, tuple | list):
        return [copy.deepcopy(v) for v in value]  # JSON form: lists, so an item can be set
    return copy.deepcopy(value) if value is not None else {}


def apply_overrides(data: Mapping[str, Any], overrides: Mapping[str, Any], model: type[BaseModel]) -> dict[str, Any]:
    """Return a deep copy of ``data`` with each ``path -> value`` set; nested dicts merge.

    A missing intermediate object starts from its schema default, so ``control.scan.roll.deadzone_deg``
    changes the deadzone and keeps the rest of the roll law.
    """
    out: dict[str, Any] = copy.deepcopy(dict(data))
    for path, value in _flatten(overrides).items():
        parts = path.split(".")
        if not all(parts):
            raise OverrideError(path, "empty path segment")
        _check_path(model, parts, path)
        node: Any = out
        current: type[BaseModel] | None = model
        for depth, part in enumerate(parts[:-1]):
            if not isinstance(node, dict | list):
                raise OverrideError(path, f"'{'.'.join(parts[:depth])}' is a value, not an object or a list")
            if isinstance(node, list):
                idx = int(part)
                if not 0 <= idx < len(node):
                    raise OverrideError(path, f"index {idx} out of range")
                node = node[idx]
                current = None
                continue
            nxt = node.get(part)
            if nxt is None:
                nxt = _default_json(current, part)
                node[part] = nxt
            elif isinstance(nxt, tuple):
                nxt = list(nxt)
                node[part] = nxt
            current = _model_of(current.model_fields[part].annotation) if current is not None else None
            node = nxt
        last = parts[-1]
        if not isinstance(node, dict | list):
            raise OverrideError(path, f"'{'.'.join(parts[:-1])}' is a value, not an object or a list")
        if isinstance(node, list):
            idx = int(last)
            if not 0 <= idx < len(node):
                raise OverrideError(path, f"index {idx} out of range")
            node[idx] = value
        else:
            node[last] = copy.deepcopy(value)
    return out


def _flatten(overrides: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Nested objects as dotted paths, so {"orbit": {"altitude_m": 4e5}} merges into the orbit."""
    out: dict[str, Any] = {}
    for key, value in overrides.items():
        path = f"{prefix}{key}"
        if isinstance(value, Mapping) and value:
            out.update(_flatten(value, path + "."))
        else:
            out[path] = value
    return out


def parse_assignment(text: str) -> tuple[str, Any]:
    """``path=value`` from the command line; the value is JSON when it parses, else a string."""
    if "=" not in text:
        raise OverrideError(text, "expected path=value")
    path, raw = text.split("=", 1)
    path = path.strip()
    if not path:
        raise OverrideError(text, "empty path")
    try:
        value = json.loads(raw)
    except json.JSONDecodeError:
        value = raw
    return path, value
