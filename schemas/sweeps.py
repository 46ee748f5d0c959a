"""Sweeps: a base scenario with a grid of values or Monte Carlo dispersions over dotted paths.

The request (:class:`SweepCreate`) and the documents the API answers with (:class:`Sweep`,
:class:`SweepList`, and the member rows of ``GET /v1/sweeps/{id}/runs.csv``, :data:`MEMBER_CSV_COLUMNS`).
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, JsonValue, model_validator

from schemas._base import InputModel, OutputModel, Timestamp, exactly_one
from schemas.scenario import Scenario

MAX_MEMBERS = 100_000
MAX_REDRAWS = 100  # redraws of one Monte Carlo member before the sweep is refused
MAX_LISTED_MEMBERS = 20  # invalid members named one by one in a refusal (the rest are counted)

InvalidMembers = Literal["refuse", "skip", "redraw"]
SweepKind = Literal["grid", "monte_carlo"]
SweepState = Literal["queued", "running", "succeeded", "failed", "cancelled"]

INVALID_MEMBERS_DESCRIPTION = """\
What to do with members whose values make no valid scenario (a draw that breaks a rule of the
scenario schema, such as principal moments of inertia that violate the triangle inequality, or a
grid value out of bounds). Every member is validated at creation with the very model a worker
validates it with, so no member fails later for this reason.

- `refuse` (default): the sweep is not created; 422 `/problems/validation-error` whose `errors`
  name each invalid member (up to 20, then a count) and the rule it breaks.
- `skip`: the sweep is created without them; the sweep document counts them (`skipped`) and lists
  them with their reason (`skipped_members`, up to 20).
- `redraw` (Monte Carlo only): an invalid member draws again, from the next stream of its own seed
  sequence (`SeedSequence(seed, spawn_key=(index, k))`, k = 1, 2, ...), so the result depends on the
  seed and the index alone; after 100 invalid draws the sweep is refused as with `refuse`. The
  member's row in runs.csv gives the number of redraws.
"""


class GridAxis(InputModel):
    """One swept field: every member takes one of these values (the grid is the product of axes)."""

    path: str = Field(
        min_length=1, max_length=300, description="dotted scenario path, e.g. control.scan.roll.deadzone_deg"
    )
    values: list[JsonValue] = Field(min_length=1, max_length=10_000)


class Dispersion(InputModel):
    """A random draw per member for one numeric field (each element of a vector field when ``per_axis``).

    ``uniform`` needs ``low`` <= ``high``; ``normal`` needs ``sigma`` (and takes ``mean``, default
    the base value, or 0 when ``relative``). A 422 names the missing parameter.
    """

    model_config = {
        **InputModel.model_config,
        "json_schema_extra": {
            # The parameters each kind needs (low <= high is stated in words only).
            "oneOf": [
                {
                    "properties": {"kind": {"const": "uniform"}, "low": {"type": "number"}, "high": {"type": "number"}},
                    "required": ["low", "high"],
                },
                {
                    "properties": {"kind": {"const": "normal"}, "sigma": {"type": "number", "minimum": 0}},
                    "required": ["sigma"],
                },
            ],
            "examples": [
                {
                    "path": "spacecraft.inertia_kg_m2",
                    "kind": "normal",
                    "sigma": 0.01,
                    "relative": True,
                    "per_axis": True,
                },
                {"path": "initial.transverse_rates_deg_s", "kind": "uniform", "low": -0.01, "high": 0.01},
            ],  # fmt: skip
        },
    }

    path: str = Field(min_length=1, max_length=300, description="dotted scenario path of a number or a vector")
    kind: Literal["uniform", "normal"]
    low: float | None = Field(default=None, description="uniform: lower bound")
    high: float | None = Field(default=None, description="uniform: upper bound (>= low)")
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
    """A sweep: exactly one of ``preset`` / ``scenario``, and exactly one of ``grid`` / ``monte_carlo``.

    The overrides apply to the base (preset or scenario) before the swept values. A grid's product of
    axes has at most 100,000 members (and at most this service's SPINAXIS_MAX_SWEEP_MEMBERS).
    """

    model_config = {
        **InputModel.model_config,
        "json_schema_extra": {
            "allOf": [exactly_one("preset", "scenario"), exactly_one("grid", "monte_carlo")],
            "examples": [
                {
                    "name": "deadzone",
                    "preset": "celestial-scan",
                    "overrides": {"duration_s": 3000},
                    "grid": [{"path": "control.scan.roll.deadzone_deg", "values": [0.2, 0.3, 0.4]}],
                },
                {
                    "name": "inertia-1pct",
                    "preset": "celestial-scan",
                    "monte_carlo": {
                        "count": 100,
                        "seed": 2026,
                        "dispersions": [
                            {
                                "path": "spacecraft.inertia_kg_m2",
                                "kind": "normal",
                                "sigma": 0.01,
                                "relative": True,
                                "per_axis": True,
                            }
                        ],
                    },  # fmt: skip
                    "invalid_members": "redraw",
                },
            ],
        },
    }

    name: str = Field(default="sweep", min_length=1, max_length=200)
    preset: str | None = Field(default=None, min_length=1, max_length=64, description="name from GET /v1/presets")
    scenario: Scenario | None = Field(default=None, description="a complete base scenario (instead of a preset)")
    overrides: dict[str, JsonValue] = Field(
        default_factory=dict, max_length=1000, description="dotted path -> value, applied to the base first"
    )
    grid: list[GridAxis] | None = Field(default=None, min_length=1, max_length=20)
    monte_carlo: MonteCarlo | None = None
    invalid_members: InvalidMembers = Field(default="refuse", description=INVALID_MEMBERS_DESCRIPTION)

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
        if self.invalid_members == "redraw" and self.monte_carlo is None:
            raise ValueError("invalid_members 'redraw' needs monte_carlo (a grid value cannot be drawn again)")
        return self


# --- documents -----------------------------------------------------------------------------------


class MetricStats(OutputModel):
    """Statistics of one metric over the members that succeeded and have it (numpy's, in member order)."""

    count: float = Field(description="members with a value")
    min: float
    max: float
    mean: float
    p5: float
    p50: float
    p90: float
    p95: float


class SkippedMember(OutputModel):
    index: int = Field(ge=0, description="member index")
    reason: str = Field(description="the field and the rule its values break")


class FailureReason(OutputModel):
    """Members that failed for one reason (a problem ``type``)."""

    type: str = Field(examples=["/problems/simulation-failed"])
    title: str
    count: int = Field(ge=1)
    members: list[int] = Field(description="their indices (the first 20)")


class SweepLinks(OutputModel):
    self: str
    runs: str = Field(description="the member runs (GET /v1/runs?sweep_id=...)")
    runs_csv: str
    cancel: str


SWEEP_STATE_DESCRIPTION = """\
`queued` until a member starts, `running` while members are queued or running; then `cancelled`
(a cancel stopped members), `failed` when the sweep could not run: no member succeeded (every
member failed), or `succeeded` when at least one member succeeded. A `succeeded` sweep can have
failed members: `completed` and `failed` count them and `failures` says why.
"""


class Sweep(OutputModel):
    """A sweep: its members' counts by state, progress, why members failed, and (on GET) aggregates."""

    model_config = {
        **OutputModel.model_config,
        "json_schema_extra": {
            "examples": [
                {
                    "id": "swp_01jf3v5k9q2w8x7y6z5a4b3c2d", "name": "inertia-1pct", "kind": "monte_carlo",
                    "seed": 2026, "state": "running", "count": 100, "completed": 40, "failed": 0,
                    "cancelled": 0, "queued": 58, "running": 2, "skipped": 0, "progress": 0.4,
                    "invalid_members": "redraw", "created_at": "2026-12-25T06:00:00.000000Z",
                    "cancel_requested": False, "failures": [], "skipped_members": [],
                    "links": {"self": "/v1/sweeps/swp_01jf3v5k9q2w8x7y6z5a4b3c2d",
                              "runs": "/v1/runs?sweep_id=swp_01jf3v5k9q2w8x7y6z5a4b3c2d",
                              "runs_csv": "/v1/sweeps/swp_01jf3v5k9q2w8x7y6z5a4b3c2d/runs.csv",
                              "cancel": "/v1/sweeps/swp_01jf3v5k9q2w8x7y6z5a4b3c2d/cancel"},
                }
            ]
        },
    }  # fmt: skip

    id: str = Field(examples=["swp_01jf3v5k9q2w8x7y6z5a4b3c2d"])
    name: str
    kind: SweepKind
    seed: int | None = Field(description="the Monte Carlo seed (null for a grid)")
    state: SweepState = Field(description=SWEEP_STATE_DESCRIPTION)
    count: int = Field(ge=0, description="members created (requested minus skipped)")
    completed: int = Field(ge=0, description="members that succeeded")
    failed: int = Field(ge=0, description="members that failed (see failures)")
    cancelled: int = Field(ge=0)
    queued: int = Field(ge=0)
    running: int = Field(ge=0)
    skipped: int = Field(default=0, ge=0, description="members left out at creation (invalid_members: skip)")
    progress: float = Field(ge=0, le=1, description="finished members / count")
    invalid_members: InvalidMembers = "refuse"
    created_at: Timestamp
    cancel_requested: bool
    failures: list[FailureReason] = Field(default_factory=list, description="why members failed, by problem type")
    skipped_members: list[SkippedMember] = Field(default_factory=list, description="the first 20 skipped")
    aggregates: dict[str, MetricStats] | None = Field(
        default=None, description="per scalar metric (pulses.x, impulse_nms.y, ...) of the members that succeeded"
    )
    links: SweepLinks


class SweepList(OutputModel):
    sweeps: list[Sweep] = Field(description="newest first, without aggregates")
    next_page_token: str = Field(description="pass as page_token for the next page; empty at the end")


MEMBER_CSV_COLUMNS: tuple[str, ...] = ("index", "run_id", "state")
MEMBER_CSV_DESCRIPTION = (
    "One row per member, by index: `index`, `run_id`, `state`, then one column per swept parameter "
    "(its dotted path; `seed` and, with invalid_members redraw, `redraws` for a Monte Carlo), then one column "
    "per scalar metric of the members that succeeded (`pulses.x`, ...; empty when the member has none). "
    "Vector values are JSON; floats are written with their shortest round-trip text."
)
