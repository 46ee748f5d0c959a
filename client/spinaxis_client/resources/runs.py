"""``client.runs``: submit runs, follow them, read their results."""

from __future__ import annotations

import builtins
import urllib.parse
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal, overload

from .._base import AsyncAPIResource, RequestOptions, SyncAPIResource
from .._base_model import request_json
from .._exceptions import RunCancelledError, RunFailedError
from .._models import (
    AsyncRun,
    Run,
    RunEvent,
    RunEvents,
    RunFields,
    RunMetrics,
    SpinaxisModel,
    TelemetrySeries,
)
from .._polling import poll, poll_async
from .._sweep_models import SweepFields
from ..pagination import AsyncPage, AsyncPaginator, SyncPage

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["AsyncRuns", "Runs", "TelemetryFormat"]

TelemetryFormat = Literal["series", "records", "dataframe", "csv"]
RunRef = str | RunFields
ProgressArg = bool | Callable[[RunFields], Any]
Records = builtins.list[dict[str, float | None]]


class _RunPage(SpinaxisModel):
    runs: builtins.list[Run]
    next_page_token: str = ""


class _AsyncRunPage(SpinaxisModel):
    runs: builtins.list[AsyncRun]
    next_page_token: str = ""


def _run_path(run: RunRef, suffix: str = "") -> str:
    run_id = run.id if isinstance(run, RunFields) else run
    if not isinstance(run_id, str) or not run_id:
        raise ValueError(f"expected a run id or a Run, got {run!r}")
    return f"/v1/runs/{urllib.parse.quote(run_id, safe='')}{suffix}"


def _scenario_json(scenario: object) -> Any:
    """A scenario as JSON: a :class:`spinaxis_client.Scenario` validated and with the fields it was given
    (``pydantic.ValidationError`` before sending), another pydantic model dumped whole, a dict as is."""
    if isinstance(scenario, SpinaxisModel):
        return request_json(scenario)
    dump = getattr(scenario, "model_dump", None)
    if callable(dump):
        return dump(mode="json")
    if isinstance(scenario, Mapping):
        return dict(scenario)
    raise TypeError(f"scenario must be a dict or a pydantic model, got {type(scenario).__name__}")


def run_body(scenario: object | None, preset: str | None, overrides: Mapping[str, Any] | None) -> dict[str, Any]:
    """The body of ``POST /v1/runs`` (and of ``/v1/scenarios/validate``)."""
    if (scenario is None) == (preset is None):
        raise TypeError("give exactly one of a scenario or preset=...")
    body: dict[str, Any] = {"preset": preset} if preset is not None else {"scenario": _scenario_json(scenario)}
    if overrides:
        body["overrides"] = dict(overrides)
    return body


def _sweep_id(sweep: str | SweepFields | None) -> str | None:
    if sweep is None:
        return None
    sweep_id = sweep.id if isinstance(sweep, SweepFields) else sweep
    if not isinstance(sweep_id, str) or not sweep_id:
        raise ValueError(f"expected a sweep id or a Sweep, got {sweep!r}")
    return sweep_id


def _names(value: str | Sequence[str] | None) -> builtins.list[str] | None:
    if value is None:
        return None
    items = value.split(",") if isinstance(value, str) else builtins.list(value)
    names = [str(v).strip() for v in items if str(v).strip()]
    return names or None


def _telemetry_params(
    channels: str | Sequence[str] | None,
    start_s: float | None,
    end_s: float | None,
    max_points: int | None,
    fmt: str,
) -> dict[str, Any]:
    return {"format": fmt, "channels": _names(channels), "start_s": start_s, "end_s": end_s, "max_points": max_points}


def _convert(series: TelemetrySeries, as_: str) -> Any:
    if as_ == "series":
        return series
    if as_ == "records":
        return series.to_records()
    if as_ == "dataframe":
        return series.to_dataframe()
    raise ValueError(f"as_ must be 'series', 'records', 'dataframe' or 'csv', got {as_!r}")


def _check_format(as_: str) -> None:
    if as_ not in ("series", "records", "dataframe", "csv"):
        raise ValueError(f"as_ must be 'series', 'records', 'dataframe' or 'csv', got {as_!r}")


def _finished(run: RunFields, raise_on_failure: bool) -> None:
    if not raise_on_failure:
        return
    if run.state == "failed":
        raise RunFailedError(run)
    if run.state == "cancelled":
        raise RunCancelledError(run)


class Runs(SyncAPIResource):
    """Runs of the sync client: ``client.runs``."""

    def _bind(self, run: Run) -> Run:
        return run._bind(self)

    def create(
        self,
        scenario: object | None = None,
        *,
        preset: str | None = None,
        overrides: Mapping[str, Any] | None = None,
        idempotency_key: str | None = None,
    ) -> Run:
        """Queue a run of a full ``scenario`` (dict or pydantic model) or of a ``preset`` by name.

        ``overrides`` are dotted paths (``{"duration_s": 600}``). A retried request reuses one
        ``Idempotency-Key`` (yours, or one made for this call), so it never creates two runs.
        """
        body = run_body(scenario, preset, overrides)
        return self._bind(self._client.post("/v1/runs", Run, body=body, idempotency_key=idempotency_key))

    def create_and_wait(
        self,
        scenario: object | None = None,
        *,
        preset: str | None = None,
        overrides: Mapping[str, Any] | None = None,
        idempotency_key: str | None = None,
        timeout: float | None = None,
        poll_interval: float | None = None,
        progress: ProgressArg = False,
    ) -> Run:
        """:meth:`create`, then :meth:`wait`."""
        run = self.create(scenario, preset=preset, overrides=overrides, idempotency_key=idempotency_key)
        return run.wait(timeout=timeout, poll_interval=poll_interval, progress=progress)

    def get(self, run: RunRef) -> Run:
        """The run: state, progress, timestamps, error and its resolved scenario."""
        return self._bind(self._client.get(_run_path(run), Run))

    def list(
        self,
        *,
        state: str | Sequence[str] | None = None,
        sweep: str | SweepFields | None = None,
        page_size: int | None = None,
    ) -> SyncPage[Run]:
        """Runs, newest first; iterating the page fetches the following pages as needed.

        ``state``: only runs in these states; ``sweep``: only the members of that sweep (id or Sweep).
        """
        params = {"state": _names(state), "sweep_id": _sweep_id(sweep), "page_size": page_size}

        def fetch(token: str | None) -> SyncPage[Run]:
            page = self._client.get("/v1/runs", _RunPage, params={**params, "page_token": token})
            return SyncPage([self._bind(r) for r in page.runs], page.next_page_token, fetch)

        return fetch(None)

    def cancel(self, run: RunRef) -> Run:
        """Cancel a queued run at once, or ask the worker to stop a running one (within a second)."""
        return self._bind(self._client.post(_run_path(run, "/cancel"), Run))

    def delete(self, run: RunRef) -> None:
        """Delete a run that is not running, with its telemetry, metrics and events."""
        self._client.request(RequestOptions("DELETE", _run_path(run)))

    def metrics(self, run: RunRef) -> RunMetrics:
        """Summary metrics of a finished run."""
        return self._client.get(_run_path(run, "/metrics"), RunMetrics)

    def events(
        self,
        run: RunRef,
        *,
        type: str | Sequence[str] | None = None,
        start_s: float | None = None,
        end_s: float | None = None,
        page_size: int | None = None,
    ) -> SyncPage[RunEvent]:
        """Events in time order; iterating the page fetches the following pages as needed."""
        path = _run_path(run, "/events")
        params = {"type": _names(type), "start_s": start_s, "end_s": end_s, "page_size": page_size}

        def fetch(token: str | None) -> SyncPage[RunEvent]:
            page = self._client.get(path, RunEvents, params={**params, "page_token": token})
            return SyncPage(page.events, page.next_page_token, fetch)

        return fetch(None)

    @overload
    def telemetry(
        self,
        run: RunRef,
        channels: str | Sequence[str] | None = ...,
        *,
        start_s: float | None = ...,
        end_s: float | None = ...,
        max_points: int | None = ...,
        as_: Literal["series"] = ...,
    ) -> TelemetrySeries: ...

    @overload
    def telemetry(
        self,
        run: RunRef,
        channels: str | Sequence[str] | None = ...,
        *,
        start_s: float | None = ...,
        end_s: float | None = ...,
        max_points: int | None = ...,
        as_: Literal["records"],
    ) -> Records: ...

    @overload
    def telemetry(
        self,
        run: RunRef,
        channels: str | Sequence[str] | None = ...,
        *,
        start_s: float | None = ...,
        end_s: float | None = ...,
        max_points: int | None = ...,
        as_: Literal["dataframe"],
    ) -> pd.DataFrame: ...

    @overload
    def telemetry(
        self,
        run: RunRef,
        channels: str | Sequence[str] | None = ...,
        *,
        start_s: float | None = ...,
        end_s: float | None = ...,
        max_points: int | None = ...,
        as_: Literal["csv"],
    ) -> str: ...

    def telemetry(
        self,
        run: RunRef,
        channels: str | Sequence[str] | None = None,
        *,
        start_s: float | None = None,
        end_s: float | None = None,
        max_points: int | None = None,
        as_: TelemetryFormat = "series",
    ) -> TelemetrySeries | Records | pd.DataFrame | str:
        """A time window [``start_s``, ``end_s``] of some ``channels`` (default: all recorded).

        ``max_points`` decimates on the server, keeping each bucket's extremes. ``as_``:
        ``"series"`` (a :class:`TelemetrySeries`), ``"records"`` (one dict per sample),
        ``"dataframe"`` (pandas, indexed by ``t`` [s]; needs the ``pandas`` extra) or ``"csv"``
        (the CSV text, columns named ``name_unit``).
        """
        return self._telemetry(run, channels, start_s, end_s, max_points, as_)

    def _telemetry(
        self,
        run: RunRef,
        channels: str | Sequence[str] | None,
        start_s: float | None,
        end_s: float | None,
        max_points: int | None,
        as_: str,
    ) -> Any:
        _check_format(as_)
        fmt = "csv" if as_ == "csv" else "json"
        params = _telemetry_params(channels, start_s, end_s, max_points, fmt)
        response = self._client.request(RequestOptions("GET", _run_path(run, "/telemetry"), params=params))
        if as_ == "csv":
            return response.text
        return _convert(self._client._parse(response, TelemetrySeries), as_)

    def download_telemetry(
        self,
        run: RunRef,
        path: str | Path,
        channels: str | Sequence[str] | None = None,
        *,
        start_s: float | None = None,
        end_s: float | None = None,
        max_points: int | None = None,
    ) -> Path:
        """Stream the telemetry as CSV into the file ``path`` (memory stays flat for long runs)."""
        target = Path(path)
        params = _telemetry_params(channels, start_s, end_s, max_points, "csv")
        response = self._client.request(RequestOptions("GET", _run_path(run, "/telemetry"), params=params, stream=True))
        try:
            with target.open("wb") as out:
                for chunk in response.iter_bytes():
                    out.write(chunk)
        finally:
            response.close()
        return target

    def wait(
        self,
        run: RunRef,
        *,
        timeout: float | None = None,
        poll_interval: float | None = None,
        progress: ProgressArg = False,
        raise_on_failure: bool = True,
    ) -> Run:
        """Poll the run every ``poll_interval`` seconds (default 1) until it finishes, and return it.

        ``progress=True`` shows a bar of the server's progress (tqdm if installed, else a text
        line on stderr); a callable is called with each polled run instead. Raises
        :class:`RunFailedError` or :class:`RunCancelledError` (unless ``raise_on_failure=False``)
        and :class:`WaitTimeoutError` after ``timeout`` seconds (the run goes on).
        """
        run_id = run.id if isinstance(run, RunFields) else run
        current = poll(
            lambda: self.get(run_id), self._client._sleep, label=run_id, kind="run", timeout=timeout,
            poll_interval=poll_interval, progress=progress,
        )  # fmt: skip
        _finished(current, raise_on_failure)
        return current


class AsyncRuns(AsyncAPIResource):
    """Runs of the async client: ``client.runs``."""

    def _bind(self, run: AsyncRun) -> AsyncRun:
        return run._bind(self)

    async def create(
        self,
        scenario: object | None = None,
        *,
        preset: str | None = None,
        overrides: Mapping[str, Any] | None = None,
        idempotency_key: str | None = None,
    ) -> AsyncRun:
        """Queue a run (see :meth:`Runs.create`)."""
        body = run_body(scenario, preset, overrides)
        return self._bind(await self._client.post("/v1/runs", AsyncRun, body=body, idempotency_key=idempotency_key))

    async def create_and_wait(
        self,
        scenario: object | None = None,
        *,
        preset: str | None = None,
        overrides: Mapping[str, Any] | None = None,
        idempotency_key: str | None = None,
        timeout: float | None = None,
        poll_interval: float | None = None,
        progress: ProgressArg = False,
    ) -> AsyncRun:
        run = await self.create(scenario, preset=preset, overrides=overrides, idempotency_key=idempotency_key)
        return await run.wait(timeout=timeout, poll_interval=poll_interval, progress=progress)

    async def get(self, run: RunRef) -> AsyncRun:
        return self._bind(await self._client.get(_run_path(run), AsyncRun))

    def list(
        self,
        *,
        state: str | Sequence[str] | None = None,
        sweep: str | SweepFields | None = None,
        page_size: int | None = None,
    ) -> AsyncPaginator[AsyncRun]:
        """``await`` for the first page, or ``async for`` over every run (newest first)."""
        params = {"state": _names(state), "sweep_id": _sweep_id(sweep), "page_size": page_size}

        async def fetch(token: str | None) -> AsyncPage[AsyncRun]:
            page = await self._client.get("/v1/runs", _AsyncRunPage, params={**params, "page_token": token})
            return AsyncPage([self._bind(r) for r in page.runs], page.next_page_token, fetch)

        return AsyncPaginator(fetch)

    async def cancel(self, run: RunRef) -> AsyncRun:
        return self._bind(await self._client.post(_run_path(run, "/cancel"), AsyncRun))

    async def delete(self, run: RunRef) -> None:
        await self._client.request(RequestOptions("DELETE", _run_path(run)))

    async def metrics(self, run: RunRef) -> RunMetrics:
        return await self._client.get(_run_path(run, "/metrics"), RunMetrics)

    def events(
        self,
        run: RunRef,
        *,
        type: str | Sequence[str] | None = None,
        start_s: float | None = None,
        end_s: float | None = None,
        page_size: int | None = None,
    ) -> AsyncPaginator[RunEvent]:
        path = _run_path(run, "/events")
        params = {"type": _names(type), "start_s": start_s, "end_s": end_s, "page_size": page_size}

        async def fetch(token: str | None) -> AsyncPage[RunEvent]:
            page = await self._client.get(path, RunEvents, params={**params, "page_token": token})
            return AsyncPage(page.events, page.next_page_token, fetch)

        return AsyncPaginator(fetch)

    @overload
    async def telemetry(
        self,
        run: RunRef,
        channels: str | Sequence[str] | None = ...,
        *,
        start_s: float | None = ...,
        end_s: float | None = ...,
        max_points: int | None = ...,
        as_: Literal["series"] = ...,
    ) -> TelemetrySeries: ...

    @overload
    async def telemetry(
        self,
        run: RunRef,
        channels: str | Sequence[str] | None = ...,
        *,
        start_s: float | None = ...,
        end_s: float | None = ...,
        max_points: int | None = ...,
        as_: Literal["records"],
    ) -> Records: ...

    @overload
    async def telemetry(
        self,
        run: RunRef,
        channels: str | Sequence[str] | None = ...,
        *,
        start_s: float | None = ...,
        end_s: float | None = ...,
        max_points: int | None = ...,
        as_: Literal["dataframe"],
    ) -> pd.DataFrame: ...

    @overload
    async def telemetry(
        self,
        run: RunRef,
        channels: str | Sequence[str] | None = ...,
        *,
        start_s: float | None = ...,
        end_s: float | None = ...,
        max_points: int | None = ...,
        as_: Literal["csv"],
    ) -> str: ...

    async def telemetry(
        self,
        run: RunRef,
        channels: str | Sequence[str] | None = None,
        *,
        start_s: float | None = None,
        end_s: float | None = None,
        max_points: int | None = None,
        as_: TelemetryFormat = "series",
    ) -> TelemetrySeries | Records | pd.DataFrame | str:
        """The run's telemetry (see :meth:`Runs.telemetry`)."""
        return await self._telemetry(run, channels, start_s, end_s, max_points, as_)

    async def _telemetry(
        self,
        run: RunRef,
        channels: str | Sequence[str] | None,
        start_s: float | None,
        end_s: float | None,
        max_points: int | None,
        as_: str,
    ) -> Any:
        _check_format(as_)
        fmt = "csv" if as_ == "csv" else "json"
        params = _telemetry_params(channels, start_s, end_s, max_points, fmt)
        response = await self._client.request(RequestOptions("GET", _run_path(run, "/telemetry"), params=params))
        if as_ == "csv":
            return response.text
        return _convert(self._client._parse(response, TelemetrySeries), as_)

    async def download_telemetry(
        self,
        run: RunRef,
        path: str | Path,
        channels: str | Sequence[str] | None = None,
        *,
        start_s: float | None = None,
        end_s: float | None = None,
        max_points: int | None = None,
    ) -> Path:
        target = Path(path)
        params = _telemetry_params(channels, start_s, end_s, max_points, "csv")
        options = RequestOptions("GET", _run_path(run, "/telemetry"), params=params, stream=True)
        response = await self._client.request(options)
        try:
            with target.open("wb") as out:
                async for chunk in response.aiter_bytes():
                    out.write(chunk)
        finally:
            await response.aclose()
        return target

    async def wait(
        self,
        run: RunRef,
        *,
        timeout: float | None = None,
        poll_interval: float | None = None,
        progress: ProgressArg = False,
        raise_on_failure: bool = True,
    ) -> AsyncRun:
        """Poll until the run finishes (see :meth:`Runs.wait`)."""
        run_id = run.id if isinstance(run, RunFields) else run
        current = await poll_async(
            lambda: self.get(run_id), self._client._sleep, label=run_id, kind="run", timeout=timeout,
            poll_interval=poll_interval, progress=progress,
        )  # fmt: skip
        _finished(current, raise_on_failure)
        return current
