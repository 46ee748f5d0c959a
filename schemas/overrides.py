"""Dotted-path overrides of a scenario (``orbit.altitude_m = 400000``), checked against the schema."""

from __future__ import annotations

import copy
import json
import re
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
        try:
            _apply_one(out, path, value, model)
        except OverrideError:
            raise
        except (TypeError, ValueError, KeyError, IndexError, AttributeError) as exc:
            # A path that indexes into a scalar or a defaulted tuple (``orbit.altitude_m.0``).
            raise OverrideError(path, f"cannot be applied to this scenario ({type(exc).__name__}: {exc})") from None
    return out


def _apply_one(out: dict[str, Any], path: str, value: Any, model: type[BaseModel]) -> None:
    """Set ``path`` to ``value`` in ``out`` (in place)."""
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


# --- the JSON Schema of overrides ----------------------------------------------------------------

REF = "#/components/schemas/{model}"


def _sub_model(prop: dict[str, Any], defs: dict[str, Any]) -> str | None:
    """The name of the object model a property holds (directly or through allOf), else None."""
    ref = prop.get("$ref") or next((p["$ref"] for p in prop.get("allOf", []) if "$ref" in p), None)
    if ref is None:
        return None
    name = str(ref).rsplit("/", 1)[-1]
    return name if defs.get(name, {}).get("type") == "object" and "properties" in defs[name] else None


def _is_vector(schema: dict[str, Any]) -> bool:
    return schema.get("type") == "array" and "prefixItems" in schema


def override_schema(model: type[BaseModel]) -> tuple[dict[str, Any], dict[str, Any]]:
    """The JSON Schema of ``overrides`` for ``model``, and the components it refers to.

    Keys are dotted paths: every leaf field with its own schema; every object field with the
    ``Partial<Model>`` of its model (any subset of its fields, nested the same way, merged into the
    base); an element of a vector field (``spacecraft.inertia_kg_m2.0``); and an item of a list
    field or a field of it (``schedule.commands.0.t_s``: checked when the scenario is).
    """
    full = model.model_json_schema(ref_template=REF)
    defs: dict[str, Any] = full.get("$defs", {})
    properties: dict[str, Any] = {}
    vectors: list[str] = []
    lists: list[str] = []
    components: dict[str, Any] = {}

    def partial(name: str) -> str:
        key = f"Partial{name}"
        if key not in components:
            components[key] = {}  # reserved first: the models nest, never recursively
            sub = defs[name]
            props = {k: _value_schema(v) for k, v in sub["properties"].items()}
            components[key] = {
                "type": "object", "properties": props, "additionalProperties": False,
                "description": f"any of the fields of {name}, merged into the base scenario's",
                **({"minProperties": 1} if sub.get("required") else {}),
            }  # fmt: skip
        return key

    def _value_schema(prop: dict[str, Any]) -> dict[str, Any]:
        name = _sub_model(prop, defs)
        return {"$ref": REF.format(model=partial(name))} if name else prop

    def walk(props: dict[str, Any], prefix: str) -> None:
        for key, prop in props.items():
            path = prefix + key
            name = _sub_model(prop, defs)
            if name is not None:
                properties[path] = {"$ref": REF.format(model=partial(name))}
                walk(defs[name]["properties"], path + ".")
                continue
            properties[path] = prop
            if _is_vector(prop):
                vectors.append(path)
            elif prop.get("type") == "array":
                lists.append(path)

    walk(full["properties"], "")
    patterns: dict[str, Any] = {}
    if vectors:
        patterns["^(?:" + "|".join(re.escape(v) for v in vectors) + r")\.[0-9]+$"] = {"type": "number"}
    if lists:
        patterns["^(?:" + "|".join(re.escape(v) for v in lists) + r")\.[0-9]+(?:\.[a-z_]+)?$"] = {}
    schema = {
        "type": "object",
        "description": 'dotted path -> value, applied in order, e.g. {"duration_s": 600, '
        '"control.scan.roll.deadzone_deg": 0.2}; an object value sets some fields of that object',
        "properties": properties,
        "patternProperties": patterns,
        "additionalProperties": False,
        "maxProperties": 1000,
    }
    return schema, components


def leaf_paths(model: type[BaseModel]) -> dict[str, dict[str, Any]]:
    """Every leaf field of ``model`` as a dotted path, with its JSON Schema (what a grid axis may sweep)."""
    properties = override_schema(model)[0]["properties"]
    return {path: prop for path, prop in properties.items() if "$ref" not in prop or "Partial" not in prop["$ref"]}


def numeric_paths(model: type[BaseModel]) -> list[str]:
    """The leaf fields holding a number or a vector of numbers (what a dispersion may draw)."""

    def numeric(prop: dict[str, Any]) -> bool:
        if prop.get("type") in ("number", "integer"):
            return True
        return _is_vector(prop) and all(p.get("type") in ("number", "integer") for p in prop["prefixItems"])

    return [path for path, prop in leaf_paths(model).items() if numeric(prop)]
