"""``with_raw_response``: any call of a resource, with the HTTP response it came from.

::

    raw = client.runs.with_raw_response.get(run_id)
    raw.status_code, raw.headers["location"], raw.headers.get("retry-after")
    run = raw.parse()  # what client.runs.get(run_id) returns

As in the Stainless SDKs: errors still raise (4xx/5xx are typed exceptions); the response is that of
the call's last request (``wait()`` polls several times; ``list()`` returns its first page).
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from typing import Any, Generic, TypeVar

import httpx

__all__ = ["APIResponse", "RawResponseResource", "record_response"]

T = TypeVar("T")

_recorded: ContextVar[list[httpx.Response] | None] = ContextVar("spinaxis_raw_responses", default=None)


def record_response(response: httpx.Response) -> None:
    """Called by the request core with every successful response (kept only inside a raw call)."""
    kept = _recorded.get()
    if kept is not None:
        kept.append(response)


@contextmanager
def _recording() -> Iterator[list[httpx.Response]]:
    kept: list[httpx.Response] = []
    token = _recorded.set(kept)
    try:
        yield kept
    finally:
        _recorded.reset(token)


class APIResponse(Generic[T]):
    """The HTTP response of a call and what the call returned (:meth:`parse`)."""

    def __init__(self, http_response: httpx.Response, parsed: T) -> None:
        self.http_response = http_response
        self._parsed = parsed

    @property
    def status_code(self) -> int:
        return self.http_response.status_code

    @property
    def headers(self) -> httpx.Headers:
        return self.http_response.headers

    @property
    def url(self) -> httpx.URL:
        return self.http_response.request.url

    @property
    def content(self) -> bytes:
        """The body as sent (a download's body went to its file: httpx.ResponseNotRead here)."""
        return self.http_response.content

    def json(self) -> Any:
        return self.http_response.json()

    def parse(self) -> T:
        """What the call returns without ``with_raw_response``."""
        return self._parsed

    def __repr__(self) -> str:
        return f"<APIResponse [{self.status_code}] {self.http_response.request.method} {self.url}>"


def _last(kept: list[httpx.Response], name: str) -> httpx.Response:
    if not kept:
        raise RuntimeError(f"{name}() sent no request")
    return kept[-1]


class RawResponseResource:
    """``resource.with_raw_response``: the resource's methods, each returning an :class:`APIResponse`."""

    def __init__(self, resource: object) -> None:
        self._resource = resource

    def __getattr__(self, name: str) -> Callable[..., Any]:
        method = getattr(self._resource, name)
        if name.startswith("_") or not callable(method):
            raise AttributeError(name)
        if inspect.iscoroutinefunction(method):

            async def call_async(*args: Any, **kwargs: Any) -> APIResponse[Any]:
                with _recording() as kept:
                    parsed = await method(*args, **kwargs)
                return APIResponse(_last(kept, name), parsed)

            return call_async

        def call(*args: Any, **kwargs: Any) -> APIResponse[Any]:
            with _recording() as kept:
                parsed = method(*args, **kwargs)
            return APIResponse(_last(kept, name), parsed)

        return call
