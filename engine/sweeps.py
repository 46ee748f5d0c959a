"""Sweep expansion and aggregation: members from a grid or Monte Carlo dispersions, stats of metrics.

Member i of a Monte Carlo draws from ``SeedSequence(entropy=sweep_seed, spawn_key=(i, 0))``, so its
values, and the noise seed it gets, do not depend on how members are chunked or who runs them; the
member's fully resolved scenario is what gets stored, so any member re-runs bit for bit alone. With
``invalid_members="redraw"`` an invalid draw k is replaced by draw k + 1 from ``spawn_key=(i, k + 1)``.

Every member is validated here with :class:`schemas.scenario.Scenario`, the model a worker validates
a stored scenario with, so whether a member is valid is decided once, at creation.
"""

from __future__ import annotations

import itertools
import math
from array import array
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from pydantic import ValidationError

from engine.presets import resolve
from schemas.overrides import OverrideError, apply_overrides
from schemas.scenario import Scenario
from schemas.sweeps import MAX_REDRAWS, Dispersion, SweepCreate

PERCENTILES = (5, 50, 95)


@dataclass
class Member:
    """One member: its index, the values it was given, and its scenario or why it has none.

    ``redraws``: the invalid Monte Carlo draws replaced before this one (invalid_members redraw).
    """

    index: int
    params: dict[str, Any]
    scenario: Scenario | None
    error: str | None = None
    redraws: int = 0


def base_scenario(request: SweepCreate) -> dict[str, Any]:
    """The sweep's base as a complete scenario dict (every default explicit), by the one scenario resolver.

    Raises KeyError for an unknown preset, OverrideError for a bad override path, pydantic's
    ValidationError for a bad value.
    """
    scenario = request.scenario.model_dump(mode="json") if request.scenario is not None else None
    return resolve(request.preset, dict(request.overrides), scenario).model_dump(mode="json")


def member_count(request: SweepCreate) -> int:
    if request.monte_carlo is not None:
        return request.monte_carlo.count
    return math.prod(len(axis.values) for axis in request.grid or [])


def _read(data: Any, path: str) -> Any:
    node = data
    for part in path.split("."):
        node = node[int(part)] if isinstance(node, list) else node[part]
    return node


def _draw(rng: np.random.Generator, d: Dispersion, base: Any) -> Any:
    """A dispersed value: the draw replaces the base, or scales it by (1 + draw) when relative.

    For a vector field one draw serves every element unless ``per_axis``: the same uniform value,
    or the same standard-normal deviate about each element's own mean (its base value by default),
    so that an absolute normal shifts every element by the same amount.
    """

    def mean_of(b: float) -> float:
        return (0.0 if d.relative else b) if d.mean is None else d.mean

    def sample(b: float) -> float:
        if d.kind == "uniform":
            assert d.low is not None and d.high is not None  # checked by the schema
            return float(rng.uniform(d.low, d.high))
        assert d.sigma is not None
        return float(rng.normal(mean_of(b), d.sigma))

    def apply(b: float, v: float) -> float:
        return b * (1.0 + v) if d.relative else v

    if isinstance(base, list):
        if d.per_axis:
            return [apply(float(b), sample(float(b))) for b in base]
        if d.kind == "uniform":
            shared = sample(float(base[0]))
            return [apply(float(b), shared) for b in base]
        assert d.sigma is not None
        z = float(rng.standard_normal())  # rng.normal(m, s) is m + s * this deviate
        return [apply(float(b), mean_of(float(b)) + d.sigma * z) for b in base]
    return apply(float(base), sample(float(base)))


def member_seed(sweep_seed: int, index: int) -> int:
    """The noise seed of member ``index`` [-], from the sweep seed alone."""
    state = np.random.SeedSequence(entropy=sweep_seed, spawn_key=(index,)).generate_state(1, np.uint64)[0]
    return int(state) % (2**63)


def expand(request: SweepCreate, base: dict[str, Any] | None = None) -> Iterator[Member]:
    """Every member in index order (lazily: a 100 000-member sweep is never held in memory)."""
    base = base if base is not None else base_scenario(request)
    if request.grid is not None:
        paths = [axis.path for axis in request.grid]
        for index, values in enumerate(itertools.product(*(axis.values for axis in request.grid))):
            yield _member(index, dict(zip(paths, values, strict=True)), base)
        return
    mc = request.monte_carlo
    assert mc is not None
    tries = 1 + (MAX_REDRAWS if request.invalid_members == "redraw" else 0)
    for index in range(mc.count):
        for k in range(tries):
            member = _drawn_member(request, index, k, base)
            if member.scenario is not None:
                break
        yield member


def _drawn_member(request: SweepCreate, index: int, k: int, base: dict[str, Any]) -> Member:
    """Monte Carlo member ``index`` from draw ``k`` of its seed sequence (k = 0 unless redrawn)."""
    mc = request.monte_carlo
    assert mc is not None
    rng = np.random.default_rng(np.random.SeedSequence(entropy=mc.seed, spawn_key=(index, k)))
    params: dict[str, Any] = {}
    try:
        for d in mc.dispersions:
            params[d.path] = _draw(rng, d, _read(base, d.path))
    except (KeyError, IndexError, ValueError, TypeError) as exc:
        return Member(index, params, None, f"cannot disperse: {exc}", redraws=k)
    params["seed"] = member_seed(mc.seed, index)
    if request.invalid_members == "redraw":
        params["redraws"] = k
    member = _member(index, params, base)
    member.redraws = k
    return member


def _member(index: int, params: dict[str, Any], base: dict[str, Any]) -> Member:
    try:
        scenario = Scenario.model_validate(apply_overrides(base, _swept(params), Scenario))
    except OverrideError as exc:
        return Member(index, params, None, str(exc))
    except ValidationError as exc:
        err = exc.errors()[0]
        loc = ".".join(str(p) for p in err["loc"])
        return Member(index, params, None, f"{loc}: {err['msg']}")
    return Member(index, params, scenario)


def _swept(params: dict[str, Any]) -> dict[str, Any]:
    """The member's values as overrides: the bookkeeping ``redraws`` is no scenario field."""
    return {k: v for k, v in params.items() if k != "redraws"}


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def check_paths(request: SweepCreate, base: dict[str, Any]) -> None:
    """Refuse a sweep whose swept paths do not exist, or whose dispersed fields are not numbers
    or vectors of numbers (before anything is queued). Raises OverrideError naming the path."""
    if request.grid is not None:
        paths = [(a.path, False) for a in request.grid]
    else:
        assert request.monte_carlo is not None  # the schema: exactly one of grid and monte_carlo
        paths = [(d.path, True) for d in request.monte_carlo.dispersions]
    for path, dispersed in paths:
        try:
            value = _read(base, path)
        except (KeyError, IndexError, ValueError, TypeError):
            raise OverrideError(path, "no such field in the scenario") from None
        if dispersed and not (_is_number(value) or (isinstance(value, list) and value and all(map(_is_number, value)))):
            raise OverrideError(path, "a dispersion needs a number or a vector of numbers here")


def scalar_metrics(metrics: dict[str, Any]) -> dict[str, float]:
    """The numeric summary metrics of one run, flattened one level (pulses.x, impulse_nms.y, ...)."""
    out: dict[str, float] = {}
    for key, value in metrics.items():
        if isinstance(value, bool):
            continue
        if isinstance(value, int | float) and math.isfinite(float(value)):
            out[key] = float(value)
        elif isinstance(value, dict):
            for sub, v in value.items():
                if isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(float(v)):
                    out[f"{key}.{sub}"] = float(v)
    return out


def aggregate(rows: list[dict[str, float]], percentiles: tuple[int, ...] = PERCENTILES) -> dict[str, dict[str, float]]:
    """count, min, max, mean and the ``percentiles`` (p5, p50, p95) of every metric over the members that have it.

    The statistics of each metric are those of the 1-D array of its values in member order, as numpy
    computes them (:func:`aggregate_members`).
    """
    return aggregate_members([(tuple(row), array("d", row.values())) for row in rows], percentiles)


def aggregate_members(
    members: Sequence[tuple[tuple[str, ...], array]], percentiles: tuple[int, ...] = PERCENTILES
) -> dict[str, dict[str, float]]:
    """:func:`aggregate` of members given as (metric names, their values as an ``array('d')``), in member order.

    The members are laid out as one matrix, metric by member, filled a block of members with the
    same metric names at a time, each block from the members' bytes: no dict or list per member (a
    poll of a 10,000-member sweep spent 20-55 ms building dicts and 16 ms in np.array on them).
    """
    groups: dict[tuple[str, ...], list[int]] = {}
    for i, (keys, vals) in enumerate(members):
        if vals.typecode != "d" or len(vals) != len(keys):
            raise ValueError(f"member {i}: expected array('d') of {len(keys)} values")
        groups.setdefault(keys, []).append(i)
    names = sorted({k for keys in groups for k in keys})
    col = {name: j for j, name in enumerate(names)}
    values = np.zeros((len(names), len(members)))
    present = np.zeros((len(names), len(members)), dtype=bool)
    for keys, idx in groups.items():
        at = np.ix_([col[k] for k in keys], idx)
        block = np.frombuffer(b"".join([members[i][1] for i in idx]), dtype=np.float64)
        values[at] = block.reshape(len(idx), len(keys)).T
        present[at] = True
    out: dict[str, dict[str, float]] = {}
    for j, name in enumerate(names):
        v = values[j, present[j]]
        if v.size == 0:
            continue
        stats = {"count": float(v.size), "min": float(v.min()), "max": float(v.max()), "mean": float(v.mean())}
        for p, q in zip(percentiles, np.percentile(v, percentiles), strict=True):
            stats[f"p{p}"] = float(q)
        out[name] = stats
    return out
