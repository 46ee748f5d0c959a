"""The SDK's models: those of _generated.py (from openapi.json), with the methods and properties that
make them convenient, and forward compatibility where the contract's enums would refuse a newer value.

Every response model keeps fields it does not know (``extra="allow"``), so an older client keeps
working against a newer server; a state it does not know is kept as text.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pydantic import Field, PrivateAttr

from . import _generated as gen
from ._base_model import SpinaxisModel
from ._constants import TERMINAL_RUN_STATES, install_hint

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

# Taken as generated: plain documents.
RunTelemetryInfo = gen.RunTelemetryInfo
RunLinks = gen.RunLinks
RunList = gen.RunList
TelemetryChannel = gen.TelemetryChannel
ChannelCatalog = gen.ChannelCatalog
PresetSummary = gen.PresetSummary
PresetList = gen.PresetList
Preset = gen.Preset
ScenarioValidation = gen.ScenarioValidation


class RunEvent(SpinaxisModel):
    """An event: always ``t_s`` [s] and ``type``; the other fields depend on the type (``model_extra``).

    Open on purpose: every event of the contract has these two members, and a type this client does
    not know yet (a newer service's) is kept, not refused as a closed union of types would.
    """

    t_s: float
    type: str


class RunEvents(gen.RunEvents):
    events: list[RunEvent]  # type: ignore[assignment]


# --- problems (RFC 9457) -------------------------------------------------------------------------


class ValidationIssue(gen.ValidationIssue):
    """One bad field: ``loc`` is its JSON path in the request, e.g. ``["body", "scenario", "duration_s"]``."""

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


class Problem(gen.Problem):
    """An RFC 9457 problem: ``type`` is stable per kind of error; ``title`` and ``detail`` are for people.

    Extension members (``state``, ``t_s``, ``run_start_s``, ...) are in ``model_extra``. A body
    without ``type`` means ``about:blank`` (RFC 9457, 3.1), so neither member is required here.
    """

    type: str = "about:blank"
    title: str = ""
    # The issues with their path helpers (a list of the subclass: mypy's list invariance objects).
    errors: list[ValidationIssue] | None = None  # type: ignore[assignment]

    @property
    def slug(self) -> str:
        """The last segment of ``type``: ``not-found`` for ``/problems/not-found``."""
        return self.type.rstrip("/").rsplit("/", 1)[-1]


# --- runs ----------------------------------------------------------------------------------------


class RunFields(gen.Run):
    """A run's data: queued -> running -> succeeded | failed | cancelled (see :class:`Run` for methods).

    ``telemetry_info`` is the API's ``telemetry`` member (samples and channels stored).
    """

    # Open to states a newer service adds (the contract's enum would refuse them).
    state: str = Field(description="queued | running | succeeded | failed | cancelled")  # type: ignore[assignment]
    error: Problem | None = Field(default=None, description="why the run failed (a problem object)")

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


class RunMetrics(gen.RunMetrics):
    """Summary metrics of a finished run: ``run_metrics["duration_s"]`` is one metric by name."""

    def __getitem__(self, name: str) -> Any:
        # By name whether the contract types the metrics (a model) or not (a dict).
        metrics: Any = self.metrics
        if isinstance(metrics, SpinaxisModel):
            return metrics.model_dump(by_alias=True)[name]
        return metrics[name]


# --- telemetry -----------------------------------------------------------------------------------


def _require_pandas() -> Any:
    try:
        import pandas
    except ImportError:  # pragma: no cover - depends on the environment
        raise ImportError(f"a DataFrame needs pandas: {install_hint('pandas')}") from None
    return pandas


class TelemetrySeries(gen.TelemetrySeries):
    """Columnar telemetry: ``t`` [s] and one array per channel, all the same length, in time order.

    Non-finite samples are ``None``. With ``max_points`` the service keeps, per bucket, the minimum
    and maximum samples of every channel (``decimated`` is then true).
    """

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


# --- health -------------------------------------------------------------------------------------


class Health(gen.Health):
    # Open to statuses a newer service adds.
    status: str = "ok"  # type: ignore[assignment]

    @property
    def ok(self) -> bool:
        return self.status == "ok"
