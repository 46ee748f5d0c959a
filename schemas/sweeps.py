"""Sweeps: a base scenario with a grid of values or Monte Carlo dispersions over dotted paths."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field, model_validator

from schemas._base import InputModel

MAX_MEMBERS = 100_000


class GridAxis(InputModel):
    """One swept field: every member takes one of these values (the grid is the product of axes)."""

    path: str = Field(
        min_length=1, max_length=300, description="dotted scenario path, e.g. control.scan.roll.deadzone_deg"
    )
    values: list[Any] = Field(min_length=1, max_length=10_000)


class Dispersion(InputModel):
    """A random draw per member for one field (each element of a vector field when ``per_axis``)."""

    path: str = Field(min_length=1, max_length=300, description="dotted scenario path")
    kind: Literal["uniform", "normal"]
    low: float | None = Field(default=None, description="uniform: lower bound")
    high: float | None = Field(default=None, description="uniform: upper bound")
    mean: float | None = Field(default=None, description="normal: mean (default: the base value)")
    sigma: float | None = Field(default=None, ge=0, description="normal: standard deviation")
    relative: bool = Field(
        default=False, description="the draw multiplies the base value (1 + draw) instead of replacing it"
    )
    per_axis: bool = Field(default=False, description="draw each element of a vector field independently")

    @model_validator(mode="after")
    def _parameters(self) -> Dispersion:
        if self.kind == "uniform":
            if self.low is None or self.high is None or not self.low <= self.high:
                raise ValueError("a uniform dispersion needs low <= high")
        elif self.sigma is None:
            raise ValueError("a normal dispersion needs sigma")
        return self


class MonteCarlo(InputModel):
    count: int = Field(ge=1, le=MAX_MEMBERS, description="number of members")
    seed: int = Field(default=0, ge=0, le=2**63 - 1, description="sweep seed; member i draws from (seed, i)")
    dispersions: list[Dispersion] = Field(min_length=1, max_length=200)


class SweepCreate(InputModel):
    """A sweep request: exactly one of ``preset`` / ``scenario``, and exactly one of ``grid`` / ``monte_carlo``."""

    name: str = Field(default="sweep", min_length=1, max_length=200)
    preset: str | None = None
    scenario: dict[str, Any] | None = None
    overrides: dict[str, Any] = Field(default_factory=dict)
    grid: list[GridAxis] | None = Field(default=None, max_length=20)
    monte_carlo: MonteCarlo | None = None

    @model_validator(mode="after")
    def _one_of_each(self) -> SweepCreate:
        if (self.preset is None) == (self.scenario is None):
            raise ValueError("give exactly one of preset or scenario")
        if (self.grid is None) == (self.monte_carlo is None):
            raise ValueError("give exactly one of grid or monte_carlo")
        if self.grid is not None:
            size = 1
            for axis in self.grid:
                size *= len(axis.values)
            if size > MAX_MEMBERS:
                raise ValueError(f"the grid has {size} members; at most {MAX_MEMBERS}")
        return self
