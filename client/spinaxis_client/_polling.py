"""The poll loops behind ``wait()`` of runs and sweeps: fetch until done, a progress display, a deadline."""

from __future__ import annotations

import time
from collections.abc import Awaitable, Callable
from typing import Any, Protocol, TypeVar

from ._constants import DEFAULT_POLL_INTERVAL
from ._exceptions import WaitTimeoutError
from ._progress import make_progress

__all__ = ["poll", "poll_async"]


class _Polled(Protocol):
    id: str
    state: str
    progress: float

    @property
    def done(self) -> bool: ...

    def _progress_note(self) -> str: ...


P = TypeVar("P", bound=_Polled)


def _interval(poll_interval: float | None) -> float:
    interval = DEFAULT_POLL_INTERVAL if poll_interval is None else float(poll_interval)
    if interval < 0:
        raise ValueError("poll_interval must be 0 or more seconds")
    return interval


def _pause(current: _Polled, interval: float, deadline: float | None, timeout: float | None, kind: str) -> float:
    """Seconds to sleep before the next poll, or WaitTimeoutError once the deadline has passed."""
    if deadline is None:
        return interval
    remaining = deadline - time.monotonic()
    if remaining <= 0:
        assert timeout is not None
        raise WaitTimeoutError(current, timeout, kind=kind)  # type: ignore[arg-type]
    return min(interval, remaining)


def poll(
    fetch: Callable[[], P],
    sleep: Callable[[float], Any],
    *,
    label: str,
    kind: str,
    timeout: float | None,
    poll_interval: float | None,
    progress: bool | Callable[[Any], Any],
) -> P:
    """``fetch()`` every ``poll_interval`` seconds (default 1) until the result is done; returns it."""
    interval = _interval(poll_interval)
    deadline = None if timeout is None else time.monotonic() + timeout
    bar = make_progress(progress, label)
    current: P | None = None
    try:
        while True:
            current = fetch()
            if bar is not None:
                bar.update(current)
            if current.done:
                return current
            sleep(_pause(current, interval, deadline, timeout, kind))
    finally:
        if bar is not None:
            bar.close(current)


async def poll_async(
    fetch: Callable[[], Awaitable[P]],
    sleep: Callable[[float], Awaitable[Any]],
    *,
    label: str,
    kind: str,
    timeout: float | None,
    poll_interval: float | None,
    progress: bool | Callable[[Any], Any],
) -> P:
    """:func:`poll` with a coroutine ``fetch`` and ``sleep``."""
    interval = _interval(poll_interval)
    deadline = None if timeout is None else time.monotonic() + timeout
    bar = make_progress(progress, label)
    current: P | None = None
    try:
        while True:
            current = await fetch()
            if bar is not None:
                bar.update(current)
            if current.done:
                return current
            await sleep(_pause(current, interval, deadline, timeout, kind))
    finally:
        if bar is not None:
            bar.close(current)
