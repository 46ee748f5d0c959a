"""Request and response models of the REST API (/v1), shared by the service and the SDK.

Inputs derive from :class:`InputModel` (unknown fields and NaN refused); outputs from
:class:`OutputModel` (unknown fields kept, so an older SDK reads a newer server).
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, JsonValue, model_validator

from schemas._base import InputModel, OutputModel, Timestamp, exactly_one
from schemas.metrics import Metrics
from schemas.scenario import ModeName, Scenario
from schemas.telemetry import Channel

RunState = Literal["queued", "running", "succeeded", "failed", "cancelled"]
RUN_STATES: tuple[str, ...] = ("queued", "running", "succeeded", "failed", "cancelled")
TelemetryFormat = Literal["csv", "json"]

PAGE_SIZE_DEFAULT = 50
PAGE_SIZE_MAX = 500
EVENTS_PAGE_SIZE_DEFAULT = 1000
EVENTS_PAGE_SIZE_MAX = 10000


# --- problems (RFC 9457) -------------------------------------------------------------------------


class ValidationIssue(OutputModel):
    """One bad field: ``loc`` is its JSON path in the request (``["body", "scenario", "duration_s"]``)."""

    loc: list[str | int]
    msg: str
    type: str


class Problem(OutputModel):
    """An RFC 9457 problem: ``type`` is stable per kind of error; ``title`` and ``detail`` are for people."""

    type: str = Field(examples=["/problems/not-found"])
    title: str
    status: int | None = Field(default=None, description="the HTTP status (absent in a run's `error`)")
    detail: str | None = None
    instance: str | None = None
    errors: list[ValidationIssue] | None = Field(default=None, description="validation errors, one per field")


# --- runs ----------------------------------------------------------------------------------------


class RunCreate(InputModel):
    """A run: a preset by name with dotted-path overrides, or a complete scenario (overrides apply to either)."""

    model_config = {
        **InputModel.model_config,
        "json_schema_extra": {
            "examples": [
                {"preset": "celestial-scan"},
                {"preset": "gg-free-spin", "overrides": {"duration_s": 600, "orbit.altitude_m": 400000}},
            ],
            # _one_source, in the schema too (null counts as absent).
            **exactly_one("preset", "scenario"),
        },
    }

    preset: str | None = Field(default=None, min_length=1, max_length=64, description="name from GET /v1/presets")
    overrides: dict[str, JsonValue] = Field(
        default_factory=dict, max_length=1000, description='dotted path -> value, e.g. {"duration_s": 600}'
    )
    scenario: Scenario | None = Field(default=None, description="a complete scenario (instead of a preset)")

    @model_validator(mode="after")
    def _one_source(self) -> RunCreate:
        if (self.preset is None) == (self.scenario is None):
            raise ValueError("give exactly one of 'preset' or 'scenario'")
        return self


class RunTelemetryInfo(OutputModel):
    """What a finished run stored."""

    samples: int = Field(description="time points stored")
    channels: list[str] = Field(description="channels stored, in catalog order (always starts with t)")


class RunLinks(OutputModel):
    self: str
    cancel: str
    telemetry: str
    metrics: str
    events: str


class Run(OutputModel):
    """A run and where it is in its life: queued -> running -> succeeded | failed | cancelled."""

    id: str = Field(examples=["run_01jf3v5k9q2w8x7y6z5a4b3c2d"])
    state: RunState
    created_at: Timestamp
    updated_at: Timestamp
    started_at: Timestamp | None = None
    finished_at: Timestamp | None = None
    progress: float = Field(ge=0, le=1, description="simulated-time fraction done")
    sim_time_s: float = Field(description="simulated time reached [s]")
    duration_s: float = Field(description="simulated duration of the run [s]")
    scenario_name: str
    preset: str | None = None
    overrides: dict[str, JsonValue] | None = Field(default=None, description="the request's overrides, if any")
    sweep_id: str | None = Field(
        default=None, description="the sweep this run is a member of (null for a run of its own)",
        examples=["swp_01jf3v5k9q2w8x7y6z5a4b3c2d"],
    )  # fmt: skip
    member_index: int | None = Field(default=None, ge=0, description="its index in the sweep (null when no member)")
    attempt: int = Field(description="number of times a worker claimed this run")
    cancel_requested: bool = False
    error: Problem | None = Field(default=None, description="why the run failed (a problem object)")
    telemetry: RunTelemetryInfo | None = None
    scenario: Scenario | None = Field(
        default=None,
        description="the fully resolved scenario (GET /v1/runs/{id}; null in lists); POST it to repeat the run",
    )
    links: RunLinks


class RunList(OutputModel):
    """A page of runs, newest first."""

    runs: list[Run] = Field(description="without their scenario (GET /v1/runs/{id} has it)")
    next_page_token: str = Field(description="pass as page_token for the next page; empty at the end")


class RunMetrics(OutputModel):
    run_id: str
    metrics: Metrics


# The event types the engine records (engine/core/layout.py EVENT_NAMES; a test keeps the two equal).
EventTypeName = Literal[
    "mode_change", "armed", "control_start", "control_end", "eclipse_entry", "eclipse_exit", "thruster_pulse",
    "acquisition_complete", "ground_update", "offset_change", "sunrise_detected",
]  # fmt: skip
EVENT_TYPES: tuple[str, ...] = EventTypeName.__args__  # type: ignore[attr-defined]


class ModeChangeEvent(OutputModel):
    """The flight software changed control mode."""

    t_s: float = Field(description="simulated time [s]")
    type: Literal["mode_change"]
    mode: ModeName = Field(description="the new mode")


class ThrusterPulseEvent(OutputModel):
    """A thruster pulse began."""

    t_s: float = Field(description="simulated time [s]")
    type: Literal["thruster_pulse"]
    axis: Literal["x", "y", "z"]
    sign: Literal[-1, 1]
    width_s: float = Field(ge=0, description="valve-open time [s]")


class OffsetChangeEvent(OutputModel):
    """The commanded offset angle changed."""

    t_s: float = Field(description="simulated time [s]")
    type: Literal["offset_change"]
    offset_deg: float = Field(description="the new offset [deg]")


class PlainEvent(OutputModel):
    """An event that carries only its time and type."""

    t_s: float = Field(description="simulated time [s]")
    type: Literal[
        "armed", "control_start", "control_end", "eclipse_entry", "eclipse_exit", "acquisition_complete",
        "ground_update", "sunrise_detected",
    ]  # fmt: skip


RunEvent = Annotated[ModeChangeEvent | ThrusterPulseEvent | OffsetChangeEvent | PlainEvent, Field(discriminator="type")]


class RunEvents(OutputModel):
    """A page of a run's events, in time order."""

    run_id: str
    events: list[RunEvent]
    next_page_token: str = Field(description="pass as page_token for the next page; empty at the end")


# --- telemetry -----------------------------------------------------------------------------------


class TelemetryChannel(OutputModel):
    name: str = Field(examples=["omega_z"])
    unit: str = Field(description="UCUM code of the unit; 1 when dimensionless", examples=["deg/s"])
    column: str = Field(
        description="CSV header: name_suffix, the suffix being the unit as an identifier (deg/s -> deg_s, "
        "% -> pct, N.m -> N_m); the bare name when dimensionless",
        examples=["omega_z_deg_s"],
    )
    description: str

    @classmethod
    def of(cls, channel: Channel) -> TelemetryChannel:
        """The document of a catalog channel (schemas.telemetry)."""
        return cls(name=channel.name, unit=channel.ucum, column=channel.column, description=channel.description)


class ChannelCatalog(OutputModel):
    """Every telemetry channel, in catalog order."""

    channels: list[TelemetryChannel]


class TelemetrySeries(OutputModel):
    """Columnar telemetry: ``t`` [s] and one array per channel, all the same length, in time order.

    With ``max_points`` the window is cut into buckets and, per bucket, every channel's minimum and
    maximum samples are kept (the union of those samples, at their true times), so peaks and pulses
    survive decimation. Non-finite values are ``null``.
    """

    run_id: str
    channels: list[TelemetryChannel]
    start_s: float
    end_s: float
    points: int
    source_points: int = Field(description="samples in the window before decimation")
    decimated: bool
    buckets: int | None = Field(
        default=None, description="when decimated: buckets of ceil(source_points / buckets) samples each"
    )
    t: list[float | None]
    data: dict[str, list[float | None]]


# --- presets and scenarios -----------------------------------------------------------------------


class PresetSummary(OutputModel):
    name: str
    scenario_name: str
    description: str
    duration_s: float


class PresetList(OutputModel):
    presets: list[PresetSummary]


class Preset(OutputModel):
    name: str
    scenario: Scenario = Field(description="the preset's resolved scenario")


class ScenarioValidation(OutputModel):
    valid: bool = True
    scenario: Scenario = Field(description="the fully resolved scenario (defaults filled in)")
    telemetry_samples: int = Field(description="time points the run would record")


# --- health --------------------------------------------------------------------------------------


class Health(OutputModel):
    status: Literal["ok", "unavailable"]
    checks: dict[str, JsonValue] = Field(default_factory=dict)


# --- problem catalog and the root --------------------------------------------------------------


class ProblemTypeInfo(OutputModel):
    """One problem ``type`` the service answers with (or stores as a run's ``error``)."""

    type: str = Field(examples=["/problems/not-found"])
    title: str
    status: int | None = Field(description="its HTTP status (null: only stored as a run's error)")
    description: str


class ProblemTypeList(OutputModel):
    problems: list[ProblemTypeInfo]


class ServiceRoot(OutputModel):
    """``GET /`` for API clients: where the API, its documentation and the dashboard are."""

    service: Literal["spinaxis"] = "spinaxis"
    version: str
    api: str = Field(examples=["/v1"])
    openapi: str = Field(examples=["/v1/openapi.json"])
    docs: str = Field(examples=["/v1/docs"])
    dashboard: str = Field(examples=["/dashboard/"])
