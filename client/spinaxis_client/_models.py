"""Response models. Every model keeps fields it does not know (``extra="allow"``), so an older client
keeps working against a newer server; nothing is validated more strictly than needed to read it.
"""

from __future__ import annotations

import datetime as dt
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, PrivateAttr

from ._constants import TERMINAL_RUN_STATES

if TYPE_CHECKING:
    import pandas as pd

    from .pagination import AsyncPaginator, SyncPage
    from .resources.runs import AsyncRuns, Runs, TelemetryFormat

__all__ = [
    "AsyncRun",
    "ChannelCatalog",
    "Health",
    "Preset",
    "PresetList",
    "PresetSummary",
    "Problem",
    "Run",
    "RunEvent",
    "RunEvents",
    "RunFields",
    "RunLinks",
    "RunList",
    "RunMetrics",
    "RunTelemetryInfo",
    "ScenarioValidation",
    "SpinaxisModel",
    "TelemetryChannel",
    "TelemetrySeries",
    "ValidationIssue",
]


class SpinaxisModel(BaseModel):
    """Base of every response model: unknown fields are kept (``model.model_extra``), never refused."""

    model_config = ConfigDict(extra="allow", populate_by_name=True, protected_namespaces=())

    def _assign(self, other: SpinaxisModel) -> None:
        """Take every value of ``other`` (a fresher copy of the same run or sweep), in place."""
        self.__dict__.update(other.__dict__)
        object.__setattr__(self, "__pydantic_extra__", dict(other.__pydantic_extra__ or {}))
        object.__setattr__(self, "__pydantic_fields_set__", set(other.__pydantic_fields_set__))


# --- problems (RFC 9457) -------------------------------------------------------------------------


class ValidationIssue(SpinaxisModel):
    """One bad field: ``loc`` is its JSON path in the request, e.g. ``["body", "scenario", "duration_s"]``."""

    loc: list[str | int] = Field(default_factory=list)
    msg: str = ""
    type: str = ""

    @property
    def location(self) -> str | None:
        """Where the field was sent: ``body``, ``query``, ``path`` or ``header`` (None if not said)."""
        if self.loc and self.loc[0] in ("body", "query", "path", "header", "cookie"):
            return str(self.loc[0])
        return None

    @property
    def path(self) -> str:
        """The field's path inside its location, dotted: ``scenario.schedule.commands[3].t_s``."""
        parts = self.loc[1:] if self.location is not None else self.loc
        out = ""
        for part in parts:
            out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
        return out


class Problem(SpinaxisModel):
    """An RFC 9457 problem: ``type`` is stable per kind of error; ``title`` and ``detail`` are for people.

    Extension members (``state``, ``t_s``, ``run_start_s``, ...) are in ``model_extra``.
    """

    type: str = "about:blank"
    title: str = ""
    status: int | None = None
    detail: str | None = None
    instance: str | None = None
    errors: list[ValidationIssue] | None = None

    @property
    def slug(self) -> str:
        """The last segment of ``type``: ``not-found`` for ``/problems/not-found``."""
        return self.type.rstrip("/").rsplit("/", 1)[-1]


# --- runs ----------------------------------------------------------------------------------------


class RunTelemetryInfo(SpinaxisModel):
    samples: int = 0
    channels: list[str] = Field(default_factory=list)


class RunLinks(SpinaxisModel):
    self: str | None = None
    cancel: str | None = None
    telemetry: str | None = None
    metrics: str | None = None
    events: str | None = None


class RunFields(SpinaxisModel):
    """A run's data: queued -> running -> succeeded | failed | cancelled (see :class:`Run` for methods)."""

    id: str
    state: str = Field(description="queued | running | succeeded | failed | cancelled")
    created_at: dt.datetime
    updated_at: dt.datetime
    started_at: dt.datetime | None = None
    finished_at: dt.datetime | None = None
    progress: float = Field(default=0.0, description="simulated-time fraction done, 0..1")
    sim_time_s: float = 0.0
    duration_s: float = 0.0
    scenario_name: str = ""
    preset: str | None = None
    overrides: dict[str, Any] | None = None
    sweep_id: str | None = Field(default=None, description="the sweep this run is a member of, if any")
    member_index: int | None = Field(default=None, description="its index in that sweep")
    attempt: int = 0
    cancel_requested: bool = False
    error: Problem | None = None
    telemetry_info: RunTelemetryInfo | None = Field(
        default=None, alias="telemetry", description="samples and channels stored (the API's `telemetry`)"
    )
    scenario: dict[str, Any] | None = None
    links: RunLinks | None = None

    @property
    def done(self) -> bool:
        """True once the run is succeeded, failed or cancelled."""
        return self.state in TERMINAL_RUN_STATES

    @property
    def succeeded(self) -> bool:
        return self.state == "succeeded"

    def _progress_note(self) -> str:
        return f"{self.state}, t = {self.sim_time_s:.0f}/{self.duration_s:.0f} s"

    def __repr_args__(self) -> Any:
        keep = ("id", "state", "progress", "scenario_name", "error")
        return [(k, v) for k, v in super().__repr_args__() if k in keep]


def _unbound() -> RuntimeError:
    return RuntimeError("this run is not attached to a client; get it with client.runs.get(run_id)")


class Run(RunFields):
    """A run returned by :class:`spinaxis_client.Client`; its methods call the service."""

    _runs: Runs | None = PrivateAttr(default=None)

    def _bind(self, runs: Runs) -> Run:
        self._runs = runs
        return self

    @property
    def _api(self) -> Runs:
        if self._runs is None:
            raise _unbound()
        return self._runs

    def refresh(self) -> Run:
        """Fetch the run again and update this object in place."""
        self._assign(self._api.get(self.id))
        return self

    def wait(
        self,
        timeout: float | None = None,
        poll_interval: float | None = None,
        progress: bool | Callable[[RunFields], Any] = False,
        *,
        raise_on_failure: bool = True,
    ) -> Run:
        """Poll until the run finishes (see :meth:`Runs.wait`); this object is updated in place."""
        try:
            final = self._api.wait(
                self.id,
                timeout=timeout,
                poll_interval=poll_interval,
                progress=progress,
                raise_on_failure=raise_on_failure,
            )
        except Exception as exc:
            run = getattr(exc, "run", None)
            if isinstance(run, RunFields) and run.id == self.id:
                self._assign(run)
            raise
        self._assign(final)
        return self

    def cancel(self) -> Run:
        """Ask the service to cancel the run; this object is updated in place."""
        self._assign(self._api.cancel(self.id))
        return self

    def delete(self) -> None:
        """Delete the run and its data (it must not be running)."""
        self._api.delete(self.id)

    def metrics(self) -> RunMetrics:
        return self._api.metrics(self.id)

    def events(
        self,
        *,
        type: str | Sequence[str] | None = None,
        start_s: float | None = None,
        end_s: float | None = None,
        page_size: int | None = None,
    ) -> SyncPage[RunEvent]:
        return self._api.events(self.id, type=type, start_s=start_s, end_s=end_s, page_size=page_size)

    def telemetry(
        self,
        channels: str | Sequence[str] | None = None,
        *,
        start_s: float | None = None,
        end_s: float | None = None,
        max_points: int | None = None,
        as_: TelemetryFormat = "series",
    ) -> Any:
        """The run's telemetry: a TelemetrySeries, records, a DataFrame or CSV text (see :meth:`Runs.telemetry`)."""
        return self._api._telemetry(self.id, channels, start_s, end_s, max_points, as_)

    def download_telemetry(
        self,
        path: str | Path,
        channels: str | Sequence[str] | None = None,
        *,
        start_s: float | None = None,
        end_s: float | None = None,
        max_points: int | None = None,
    ) -> Path:
        """Stream the telemetry as CSV into ``path``."""
        return self._api.download_telemetry(
            self.id, path, channels=channels, start_s=start_s, end_s=end_s, max_points=max_points
        )


class AsyncRun(RunFields):
    """A run returned by :class:`spinaxis_client.AsyncClient`; its methods are coroutines."""

    _runs: AsyncRuns | None = PrivateAttr(default=None)

    def _bind(self, runs: AsyncRuns) -> AsyncRun:
        self._runs = runs
        return self

    @property
    def _api(self) -> AsyncRuns:
        if self._runs is None:
            raise _unbound()
        return self._runs

    async def refresh(self) -> AsyncRun:
        self._assign(await self._api.get(self.id))
        return self

    async def wait(
        self,
        timeout: float | None = None,
        poll_interval: float | None = None,
        progress: bool | Callable[[RunFields], Any] = False,
        *,
        raise_on_failure: bool = True,
    ) -> AsyncRun:
        try:
            final = await self._api.wait(
                self.id,
                timeout=timeout,
                poll_interval=poll_interval,
                progress=progress,
                raise_on_failure=raise_on_failure,
            )
        except Exception as exc:
            run = getattr(exc, "run", None)
            if isinstance(run, RunFields) and run.id == self.id:
                self._assign(run)
            raise
        self._assign(final)
        return self

    async def cancel(self) -> AsyncRun:
        self._assign(await self._api.cancel(self.id))
        return self

    async def delete(self) -> None:
        await self._api.delete(self.id)

    async def metrics(self) -> RunMetrics:
        return await self._api.metrics(self.id)

    def events(
        self,
        *,
        type: str | Sequence[str] | None = None,
        start_s: float | None = None,
        end_s: float | None = None,
        page_size: int | None = None,
    ) -> AsyncPaginator[RunEvent]:
        return self._api.events(self.id, type=type, start_s=start_s, end_s=end_s, page_size=page_size)

    async def telemetry(
        self,
        channels: str | Sequence[str] | None = None,
        *,
        start_s: float | None = None,
        end_s: float | None = None,
        max_points: int | None = None,
        as_: TelemetryFormat = "series",
    ) -> Any:
        return await self._api._telemetry(self.id, channels, start_s, end_s, max_points, as_)

    async def download_telemetry(
        self,
        path: str | Path,
        channels: str | Sequence[str] | None = None,
        *,
        start_s: float | None = None,
        end_s: float | None = None,
        max_points: int | None = None,
    ) -> Path:
        return await self._api.download_telemetry(
            self.id, path, channels=channels, start_s=start_s, end_s=end_s, max_points=max_points
        )


class RunList(SpinaxisModel):
    runs: list[dict[str, Any]] = Field(default_factory=list)
    next_page_token: str = ""


class RunMetrics(SpinaxisModel):
    """Summary metrics of a finished run (``metrics`` is keyed by metric name)."""

    run_id: str
    metrics: dict[str, Any] = Field(default_factory=dict)

    def __getitem__(self, name: str) -> Any:
        return self.metrics[name]


class RunEvent(SpinaxisModel):
    """An event: always ``t_s`` and ``type``; the other fields depend on the type (``model_extra``)."""

    t_s: float
    type: str


class RunEvents(SpinaxisModel):
    run_id: str
    events: list[RunEvent] = Field(default_factory=list)
    next_page_token: str = ""


# --- telemetry -----------------------------------------------------------------------------------


class TelemetryChannel(SpinaxisModel):
    name: str
    unit: str = ""
    column: str = ""
    description: str = ""


class ChannelCatalog(SpinaxisModel):
    channels: list[TelemetryChannel] = Field(default_factory=list)


def _require_pandas() -> Any:
    try:
        import pandas
    except ImportError:  # pragma: no cover - depends on the environment
        raise ImportError("telemetry as a DataFrame needs pandas: pip install 'spinaxis-client[pandas]'") from None
    return pandas


class TelemetrySeries(SpinaxisModel):
    """Columnar telemetry: ``t`` [s] and one array per channel, all the same length, in time order.

    Non-finite samples are ``None``. With ``max_points`` the service keeps, per bucket, the minimum
    and maximum samples of every channel (``decimated`` is then true).
    """

    run_id: str
    channels: list[TelemetryChannel] = Field(default_factory=list)
    start_s: float | None = None
    end_s: float | None = None
    points: int = 0
    source_points: int = 0
    decimated: bool = False
    buckets: int | None = None
    t: list[float | None] = Field(default_factory=list)
    data: dict[str, list[float | None]] = Field(default_factory=dict)

    @property
    def units(self) -> dict[str, str]:
        """Unit of each channel (``t`` is in seconds)."""
        return {"t": "s", **{c.name: c.unit for c in self.channels}}

    def to_records(self) -> list[dict[str, float | None]]:
        """One dict per sample: ``{"t": ..., "delta_x": ..., ...}``."""
        names = list(self.data)
        columns = [self.data[n] for n in names]
        return [{"t": t, **dict(zip(names, row, strict=True))} for t, *row in zip(self.t, *columns, strict=True)]

    def to_dataframe(self) -> pd.DataFrame:
        """A pandas DataFrame indexed by ``t`` [s], one float column per channel (None -> NaN).

        ``df.attrs`` holds ``units`` (per column), ``run_id`` and ``decimated``.
        """
        pd = _require_pandas()
        frame = pd.DataFrame({"t": self.t, **self.data}, dtype="float64").set_index("t")
        frame.attrs.update({"run_id": self.run_id, "units": self.units, "decimated": self.decimated})
        return frame


# --- presets, scenarios, health ------------------------------------------------------------------


class PresetSummary(SpinaxisModel):
    name: str
    scenario_name: str = ""
    description: str = ""
    duration_s: float = 0.0


class PresetList(SpinaxisModel):
    presets: list[PresetSummary] = Field(default_factory=list)


class Preset(SpinaxisModel):
    name: str
    scenario: dict[str, Any] = Field(default_factory=dict)


class ScenarioValidation(SpinaxisModel):
    valid: bool = True
    scenario: dict[str, Any] = Field(default_factory=dict)
    telemetry_samples: int = 0


class Health(SpinaxisModel):
    status: Literal["ok", "unavailable"] | str = "ok"
    checks: dict[str, Any] = Field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.status == "ok"
