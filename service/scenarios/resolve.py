"""A run request (preset + overrides, or a full scenario) as one validated Scenario, and the service's limits.

The resolution itself is engine.presets.resolve, the one scenario resolver (the CLI and sweeps use it
too); this module only says where in the request each error is. An override that caused an error is
reported at ``["body", "overrides", "<dotted.path>"]``, a field of an inline scenario at
``["body", "scenario", ...]``, an unknown preset at ``["body", "preset"]``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from pydantic import ValidationError

from engine.presets import get_preset, preset_names, resolve
from schemas.api import RunCreate
from schemas.overrides import OverrideError
from schemas.scenario import Scenario
from service.kit.problems import ProblemError, validation_problem
from service.kit.settings import Settings
from service.kit.validation import Loc, issues_from_pydantic

_NS = 1_000_000_000


@dataclass(frozen=True)
class ResolvedRun:
    """A validated scenario and where it came from."""

    scenario: Scenario
    scenario_json: dict[str, Any]
    preset: str | None
    overrides: dict[str, Any] | None


def _override_loc(path: str) -> Loc:
    return tuple(int(p) if p.isdigit() else p for p in path.split("."))


def _overlaps(a: Loc, b: Loc) -> bool:
    n = min(len(a), len(b))
    return a[:n] == b[:n]


def preset_scenario(name: str) -> dict[str, Any]:
    """The preset's scenario dict; a validation problem at ``body.preset`` if unknown."""
    try:
        return get_preset(name)
    except KeyError:
        raise validation_problem(
            [
                {
                    "loc": ["body", "preset"],
                    "msg": f"unknown preset '{name}' (known: {', '.join(preset_names())})",
                    "type": "unknown_preset",
                }
            ]
        ) from None


def resolve_run(request: RunCreate) -> ResolvedRun:
    """Apply the overrides to the preset or scenario and validate the result (422s name the request field)."""
    if request.scenario is not None:
        base: dict[str, Any] | None = request.scenario.model_dump(mode="json")
        source: Loc = ("body", "scenario")
    else:
        assert request.preset is not None
        preset_scenario(request.preset)  # 422 at body.preset when unknown
        base = None
        source = ("body", "preset")
    overrides = dict(request.overrides)
    override_locs = {path: _override_loc(path) for path in overrides}
    try:
        scenario = resolve(request.preset if base is None else None, overrides, base)
    except OverrideError as exc:
        issue = {"loc": ["body", "overrides", exc.path], "msg": str(exc), "type": "override_invalid"}
        raise validation_problem([issue]) from None
    except ValidationError as exc:
        issues = issues_from_pydantic(exc, Scenario, prefer=list(override_locs.values()))
        raise validation_problem([_relocate(i, override_locs, source) for i in issues]) from None
    return ResolvedRun(
        scenario=scenario,
        scenario_json=scenario.model_dump(mode="json"),
        preset=request.preset,
        overrides=overrides or None,
    )


def _relocate(issue: dict[str, Any], override_locs: dict[str, Loc], source: Loc) -> dict[str, Any]:
    """Move an issue found in the resolved scenario to the request field responsible for it."""
    loc: Loc = tuple(issue["loc"])
    dotted = ".".join(str(p) for p in loc)
    for path, oloc in override_locs.items():
        if _overlaps(loc, oloc):
            msg = issue["msg"] if loc == oloc else f"{dotted}: {issue['msg']}"
            return {**issue, "loc": ["body", "overrides", path], "msg": msg}
    if source == ("body", "scenario"):
        return {**issue, "loc": [*source, *loc]}
    return {**issue, "loc": list(source), "msg": f"{dotted or 'scenario'}: {issue['msg']}"}


def telemetry_samples(scenario: Scenario) -> int:
    """Time points the run records: one every sample interval from t = 0 to the end, inclusive."""
    duration_ns = round(scenario.duration_s * _NS)
    interval_ns = round(scenario.telemetry.sample_interval_s * _NS)
    return duration_ns // interval_ns + 1


def control_steps(scenario: Scenario) -> int:
    """Control periods the run simulates: duration_s / control.control_period_s (both whole ns)."""
    return round(scenario.duration_s * _NS) // round(scenario.control.control_period_s * _NS)


def _limit_loc(resolved: ResolvedRun, *paths: str) -> list[str | int]:
    """The request field to change: the first of ``paths`` overridden, else its place in the scenario or preset."""
    overrides = resolved.overrides or {}
    for path in paths:
        if path in overrides:
            return ["body", "overrides", path]
    if resolved.preset is None:
        return ["body", "scenario", *_override_loc(paths[0])]
    return ["body", "preset"]


def _exceeded(msg: str, loc: list[str | int]) -> ProblemError:
    return ProblemError("limit-exceeded", msg, errors=[{"loc": loc, "msg": msg, "type": "limit_exceeded"}])


def check_limits(resolved: ResolvedRun, settings: Settings) -> None:
    """Refuse runs longer, with more control steps, or with more telemetry than this service allows."""
    scenario = resolved.scenario
    if scenario.duration_s > settings.max_duration_s:
        msg = f"duration_s {scenario.duration_s:g} s exceeds this service's limit of {settings.max_duration_s:g} s"
        raise _exceeded(msg, _limit_loc(resolved, "duration_s"))
    steps = control_steps(scenario)
    if steps > settings.max_steps:
        msg = (
            f"the run would take {steps} control steps (duration_s / control.control_period_s); the limit is "
            f"{settings.max_steps} (shorten duration_s or lengthen control.control_period_s)"
        )
        raise _exceeded(msg, _limit_loc(resolved, "duration_s", "control.control_period_s"))
    samples = telemetry_samples(scenario)
    if samples > settings.max_telemetry_samples:
        msg = (
            f"the run would record {samples} telemetry samples; the limit is {settings.max_telemetry_samples} "
            "(raise telemetry.sample_interval_s or shorten duration_s)"
        )
        raise _exceeded(msg, _limit_loc(resolved, "duration_s", "telemetry.sample_interval_s"))
