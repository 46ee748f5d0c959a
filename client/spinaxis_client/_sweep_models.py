"""Sweep response models: a grid or Monte Carlo sweep, its member counts and aggregate metrics."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pydantic import Field, PrivateAttr

from . import _generated as gen
from ._constants import TERMINAL_RUN_STATES

if TYPE_CHECKING:
    from .resources.sweeps import AsyncSweeps, MembersFormat, Sweeps

__all__ = ["AsyncSweep", "Sweep", "SweepFields", "SweepLinks", "SweepList"]


SweepLinks = gen.SweepLinks


class SweepFields(gen.Sweep):
    """A sweep's data (see :class:`Sweep` for methods).

    ``state``: queued | running while members are unfinished; then succeeded, failed or cancelled.
    ``aggregates``: per summary metric of the members that succeeded, its statistics
    (``GET /v1/sweeps/{id}``; a list of sweeps leaves them out: None).
    """

    # Open to states a newer service adds (the contract's enum would refuse them).
    state: str = Field(description="queued | running | succeeded | failed | cancelled")  # type: ignore[assignment]

    @property
    def done(self) -> bool:
        """True once every member is finished (the sweep is succeeded, failed or cancelled)."""
        return self.state in TERMINAL_RUN_STATES

    def _progress_note(self) -> str:
        return f"{self.state}, {self.completed} succeeded, {self.failed} failed of {self.count}"

    def __repr_args__(self) -> Any:
        keep = ("id", "name", "state", "count", "completed", "failed")
        return [(k, v) for k, v in super().__repr_args__() if k in keep]


class SweepList(gen.SweepList):
    """A page of ``GET /v1/sweeps`` (``next_page_token`` is empty on the last page)."""

    sweeps: list[SweepFields]  # type: ignore[assignment]


def _unbound() -> RuntimeError:
    return RuntimeError("this sweep is not attached to a client; get it with client.sweeps.get(sweep_id)")


class Sweep(SweepFields):
    """A sweep returned by :class:`spinaxis_client.Client`; its methods call the service."""

    _sweeps: Sweeps | None = PrivateAttr(default=None)

    def _bind(self, sweeps: Sweeps) -> Sweep:
        self._sweeps = sweeps
        return self

    @property
    def _api(self) -> Sweeps:
        if self._sweeps is None:
            raise _unbound()
        return self._sweeps

    def refresh(self) -> Sweep:
        """Fetch the sweep again (aggregates included) and update this object in place."""
        self._assign(self._api.get(self.id))
        return self

    def wait(
        self,
        timeout: float | None = None,
        poll_interval: float | None = None,
        progress: bool | Callable[[SweepFields], Any] = False,
    ) -> Sweep:
        """Poll until every member finished (see :meth:`Sweeps.wait`); this object is updated in place."""
        try:
            final = self._api.wait(self.id, timeout=timeout, poll_interval=poll_interval, progress=progress)
        except Exception as exc:
            last = getattr(exc, "run", None)
            if isinstance(last, SweepFields) and last.id == self.id:
                self._assign(last)
            raise
        self._assign(final)
        return self

    def cancel(self) -> Sweep:
        """Cancel the queued members (running ones finish); this object is updated in place."""
        self._assign(self._api.cancel(self.id))
        return self

    def members(self, *, as_: MembersFormat = "records") -> Any:
        """One row per member: index, run_id, state, its swept parameters, its scalar metrics
        (see :meth:`Sweeps.members`)."""
        return self._api.members(self.id, as_=as_)

    def download_members(self, path: str | Path) -> Path:
        """Save the members' CSV (``runs.csv``) into ``path``."""
        return self._api.download_members(self.id, path)


class AsyncSweep(SweepFields):
    """A sweep returned by :class:`spinaxis_client.AsyncClient`; its methods are coroutines."""

    _sweeps: AsyncSweeps | None = PrivateAttr(default=None)

    def _bind(self, sweeps: AsyncSweeps) -> AsyncSweep:
        self._sweeps = sweeps
        return self

    @property
    def _api(self) -> AsyncSweeps:
        if self._sweeps is None:
            raise _unbound()
        return self._sweeps

    async def refresh(self) -> AsyncSweep:
        self._assign(await self._api.get(self.id))
        return self

    async def wait(
        self,
        timeout: float | None = None,
        poll_interval: float | None = None,
        progress: bool | Callable[[SweepFields], Any] = False,
    ) -> AsyncSweep:
        try:
            final = await self._api.wait(self.id, timeout=timeout, poll_interval=poll_interval, progress=progress)
        except Exception as exc:
            last = getattr(exc, "run", None)
            if isinstance(last, SweepFields) and last.id == self.id:
                self._assign(last)
            raise
        self._assign(final)
        return self

    async def cancel(self) -> AsyncSweep:
        self._assign(await self._api.cancel(self.id))
        return self

    async def members(self, *, as_: MembersFormat = "records") -> Any:
        return await self._api.members(self.id, as_=as_)

    async def download_members(self, path: str | Path) -> Path:
        return await self._api.download_members(self.id, path)
