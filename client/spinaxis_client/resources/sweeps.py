"""``client.sweeps``: submit grid and Monte Carlo sweeps, follow them, read their members."""

from __future__ import annotations

import builtins
import csv
import io
import json
import urllib.parse
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any, Literal

from .._base import AsyncAPIResource, RequestOptions, SyncAPIResource
from .._base_model import request_json
from .._generated import MonteCarlo
from .._models import SpinaxisModel, _require_pandas
from .._polling import poll, poll_async
from .._sweep_models import AsyncSweep, Sweep, SweepFields
from ..pagination import AsyncPage, AsyncPaginator, SyncPage
from ..resources.runs import _scenario_json

__all__ = ["AsyncSweeps", "MembersFormat", "Sweeps", "member_records", "sweep_body"]

MembersFormat = Literal["records", "dataframe", "csv"]
SweepRef = str | SweepFields
GridArg = Mapping[str, Sequence[Any]] | Sequence[Mapping[str, Any]]
MonteCarloArg = Mapping[str, Any] | MonteCarlo
ProgressArg = bool | Callable[[SweepFields], Any]


class _AsyncSweepList(SpinaxisModel):
    sweeps: builtins.list[AsyncSweep]
    next_page_token: str = ""


class _SyncSweepList(SpinaxisModel):
    sweeps: builtins.list[Sweep]
    next_page_token: str = ""


def _sweep_path(sweep: SweepRef, suffix: str = "") -> str:
    sweep_id = sweep.id if isinstance(sweep, SweepFields) else sweep
    if not isinstance(sweep_id, str) or not sweep_id:
        raise ValueError(f"expected a sweep id or a Sweep, got {sweep!r}")
    return f"/v1/sweeps/{urllib.parse.quote(sweep_id, safe='')}{suffix}"


def _member_json(value: Mapping[str, Any] | SpinaxisModel) -> Any:
    """A typed request part (MonteCarlo: validated) or a dict, as JSON."""
    return request_json(value) if isinstance(value, SpinaxisModel) else dict(value)


def sweep_body(
    scenario: object | None,
    preset: str | None,
    overrides: Mapping[str, Any] | None,
    grid: GridArg | None,
    monte_carlo: MonteCarloArg | None,
    name: str | None,
    extra_body: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """The body of ``POST /v1/sweeps``; ``extra_body`` adds members this client has no argument for.

    ``grid``: ``{"dotted.path": [values, ...]}`` (every combination is a member) or the API's list
    of ``{"path": ..., "values": [...]}``. ``monte_carlo``: ``{"count": N, "seed": S,
    "dispersions": [{"path": ..., "kind": "uniform" | "normal", ...}]}`` as the API takes it.
    """
    if (scenario is None) == (preset is None):
        raise TypeError("give exactly one of a scenario or preset=...")
    if (grid is None) == (monte_carlo is None):
        raise TypeError("give exactly one of grid=... or monte_carlo=...")
    body: dict[str, Any] = {"preset": preset} if preset is not None else {"scenario": _scenario_json(scenario)}
    if name is not None:
        body["name"] = name
    if overrides:
        body["overrides"] = dict(overrides)
    if grid is not None:
        if isinstance(grid, Mapping):
            body["grid"] = [{"path": str(path), "values": builtins.list(values)} for path, values in grid.items()]
        else:
            body["grid"] = [_member_json(axis) for axis in grid]
    else:
        assert monte_carlo is not None
        body["monte_carlo"] = _member_json(monte_carlo)
    body.update(extra_body or {})
    return body


def _cell(text: str) -> Any:
    """A runs.csv cell as a value: '' -> None, numbers -> int or float, JSON lists/objects decoded."""
    if text == "":
        return None
    if text[0] in "[{":
        try:
            return json.loads(text)
        except ValueError:
            return text
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def member_records(text: str) -> builtins.list[dict[str, Any]]:
    """The rows of a sweep's ``runs.csv`` as dicts of values (see :func:`_cell`), by member index."""
    return [{key: _cell(value) for key, value in row.items()} for row in csv.DictReader(io.StringIO(text))]


def _members(text: str, as_: str) -> Any:
    if as_ == "csv":
        return text
    if as_ == "records":
        return member_records(text)
    pd = _require_pandas()
    return pd.read_csv(io.StringIO(text), index_col="index")


def _check_members_format(as_: str) -> None:
    if as_ not in ("records", "dataframe", "csv"):
        raise ValueError(f"as_ must be 'records', 'dataframe' or 'csv', got {as_!r}")


class Sweeps(SyncAPIResource):
    """Sweeps of the sync client: ``client.sweeps``."""

    def _bind(self, sweep: Sweep) -> Sweep:
        return sweep._bind(self)

    def create(
        self,
        scenario: object | None = None,
        *,
        preset: str | None = None,
        overrides: Mapping[str, Any] | None = None,
        grid: GridArg | None = None,
        monte_carlo: MonteCarloArg | None = None,
        name: str | None = None,
        idempotency_key: str | None = None,
        extra_body: Mapping[str, Any] | None = None,
    ) -> Sweep:
        """Queue every member of a sweep over a base ``scenario`` or ``preset`` (with ``overrides``).

        Exactly one of ``grid`` and ``monte_carlo`` (see :func:`sweep_body`). Each member is a run
        with its own fully resolved scenario and seed. A retried request reuses one
        ``Idempotency-Key`` (yours, or one made for this call), so it never creates two sweeps.
        ``extra_body``: more members of the request, sent as given (a newer service's options).
        """
        body = sweep_body(scenario, preset, overrides, grid, monte_carlo, name, extra_body)
        return self._bind(self._client.post("/v1/sweeps", Sweep, body=body, idempotency_key=idempotency_key))

    def create_and_wait(
        self,
        scenario: object | None = None,
        *,
        preset: str | None = None,
        overrides: Mapping[str, Any] | None = None,
        grid: GridArg | None = None,
        monte_carlo: MonteCarloArg | None = None,
        name: str | None = None,
        idempotency_key: str | None = None,
        timeout: float | None = None,
        poll_interval: float | None = None,
        progress: ProgressArg = False,
    ) -> Sweep:
        """:meth:`create`, then :meth:`wait`."""
        sweep = self.create(
            scenario, preset=preset, overrides=overrides, grid=grid, monte_carlo=monte_carlo, name=name,
            idempotency_key=idempotency_key,
        )  # fmt: skip
        return sweep.wait(timeout=timeout, poll_interval=poll_interval, progress=progress)

    def get(self, sweep: SweepRef) -> Sweep:
        """The sweep: state, member counts, progress and the aggregates of its members' metrics."""
        return self._bind(self._client.get(_sweep_path(sweep), Sweep))

    def list(self, *, page_size: int | None = None) -> SyncPage[Sweep]:
        """Sweeps, newest first, without aggregates; iterating the page fetches the following pages.

        ``page_size``: sweeps a page (the service's default 50, at most 500).
        """

        def fetch(token: str | None) -> SyncPage[Sweep]:
            params = {"page_size": page_size, "page_token": token}
            page = self._client.get("/v1/sweeps", _SyncSweepList, params=params)
            return SyncPage([self._bind(s) for s in page.sweeps], page.next_page_token, fetch)

        return fetch(None)

    def cancel(self, sweep: SweepRef) -> Sweep:
        """Cancel the queued members at once; running members finish."""
        return self._bind(self._client.post(_sweep_path(sweep, "/cancel"), Sweep))

    def members(self, sweep: SweepRef, *, as_: MembersFormat = "records") -> Any:
        """One row per member, by index: ``index``, ``run_id``, ``state``, its swept parameters and its
        scalar metrics (empty until it succeeded). ``as_``: ``"records"`` (dicts of numbers, strings,
        None, decoded lists), ``"dataframe"`` (pandas, indexed by member; needs the ``pandas`` extra)
        or ``"csv"`` (the text of ``GET /v1/sweeps/{id}/runs.csv``). A member's run is
        ``client.runs.get(row["run_id"])``.
        """
        _check_members_format(as_)
        response = self._client.request(RequestOptions("GET", _sweep_path(sweep, "/runs.csv")))
        return _members(response.text, as_)

    def download_members(self, sweep: SweepRef, path: str | Path) -> Path:
        """Save the members' CSV into the file ``path``."""
        response = self._client.request(RequestOptions("GET", _sweep_path(sweep, "/runs.csv")))
        target = Path(path)
        target.write_bytes(response.content)  # as sent: UTF-8, CRLF rows
        return target

    def wait(
        self,
        sweep: SweepRef,
        *,
        timeout: float | None = None,
        poll_interval: float | None = None,
        progress: ProgressArg = False,
    ) -> Sweep:
        """Poll the sweep every ``poll_interval`` seconds (default 1) until every member finished.

        Members that failed do not raise (a Monte Carlo may draw members that are no valid
        spacecraft): read ``failed`` and :meth:`members`. ``progress=True`` shows the fraction of
        members finished (tqdm if installed, else a text line on stderr); a callable is called with
        each polled sweep. Raises :class:`WaitTimeoutError` after ``timeout`` seconds (the sweep
        goes on).
        """
        sweep_id = sweep.id if isinstance(sweep, SweepFields) else sweep
        return poll(
            lambda: self.get(sweep_id), self._client._sleep, label=sweep_id, kind="sweep", timeout=timeout,
            poll_interval=poll_interval, progress=progress,
        )  # fmt: skip


class AsyncSweeps(AsyncAPIResource):
    """Sweeps of the async client: ``client.sweeps``."""

    def _bind(self, sweep: AsyncSweep) -> AsyncSweep:
        return sweep._bind(self)

    async def create(
        self,
        scenario: object | None = None,
        *,
        preset: str | None = None,
        overrides: Mapping[str, Any] | None = None,
        grid: GridArg | None = None,
        monte_carlo: MonteCarloArg | None = None,
        name: str | None = None,
        idempotency_key: str | None = None,
        extra_body: Mapping[str, Any] | None = None,
    ) -> AsyncSweep:
        """Queue a sweep (see :meth:`Sweeps.create`)."""
        body = sweep_body(scenario, preset, overrides, grid, monte_carlo, name, extra_body)
        sweep = await self._client.post("/v1/sweeps", AsyncSweep, body=body, idempotency_key=idempotency_key)
        return self._bind(sweep)

    async def create_and_wait(
        self,
        scenario: object | None = None,
        *,
        preset: str | None = None,
        overrides: Mapping[str, Any] | None = None,
        grid: GridArg | None = None,
        monte_carlo: MonteCarloArg | None = None,
        name: str | None = None,
        idempotency_key: str | None = None,
        timeout: float | None = None,
        poll_interval: float | None = None,
        progress: ProgressArg = False,
    ) -> AsyncSweep:
        sweep = await self.create(
            scenario, preset=preset, overrides=overrides, grid=grid, monte_carlo=monte_carlo, name=name,
            idempotency_key=idempotency_key,
        )  # fmt: skip
        return await sweep.wait(timeout=timeout, poll_interval=poll_interval, progress=progress)

    async def get(self, sweep: SweepRef) -> AsyncSweep:
        return self._bind(await self._client.get(_sweep_path(sweep), AsyncSweep))

    def list(self, *, page_size: int | None = None) -> AsyncPaginator[AsyncSweep]:
        """``await`` for the first page, or ``async for`` over every sweep (newest first)."""

        async def fetch(token: str | None) -> AsyncPage[AsyncSweep]:
            params = {"page_size": page_size, "page_token": token}
            page = await self._client.get("/v1/sweeps", _AsyncSweepList, params=params)
            return AsyncPage([self._bind(s) for s in page.sweeps], page.next_page_token, fetch)

        return AsyncPaginator(fetch)

    async def cancel(self, sweep: SweepRef) -> AsyncSweep:
        return self._bind(await self._client.post(_sweep_path(sweep, "/cancel"), AsyncSweep))

    async def members(self, sweep: SweepRef, *, as_: MembersFormat = "records") -> Any:
        """The members, one row each (see :meth:`Sweeps.members`)."""
        _check_members_format(as_)
        response = await self._client.request(RequestOptions("GET", _sweep_path(sweep, "/runs.csv")))
        return _members(response.text, as_)

    async def download_members(self, sweep: SweepRef, path: str | Path) -> Path:
        response = await self._client.request(RequestOptions("GET", _sweep_path(sweep, "/runs.csv")))
        target = Path(path)
        target.write_bytes(response.content)
        return target

    async def wait(
        self,
        sweep: SweepRef,
        *,
        timeout: float | None = None,
        poll_interval: float | None = None,
        progress: ProgressArg = False,
    ) -> AsyncSweep:
        """Poll until every member finished (see :meth:`Sweeps.wait`)."""
        sweep_id = sweep.id if isinstance(sweep, SweepFields) else sweep
        return await poll_async(
            lambda: self.get(sweep_id), self._client._sleep, label=sweep_id, kind="sweep", timeout=timeout,
            poll_interval=poll_interval, progress=progress,
        )  # fmt: skip
