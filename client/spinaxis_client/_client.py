"""``Client`` and ``AsyncClient``: the entry points of the SDK."""

from __future__ import annotations

from collections.abc import Mapping
from functools import cached_property

import httpx

from ._base import NOT_GIVEN, AsyncAPIClient, NotGiven, RequestOptions, SyncAPIClient, TimeoutTypes
from ._constants import DEFAULT_MAX_RETRIES
from ._exceptions import ServiceUnavailableError
from ._models import Health
from .resources.channels import AsyncChannels, Channels
from .resources.presets import AsyncPresets, Presets
from .resources.runs import AsyncRuns, Runs
from .resources.scenarios import AsyncScenarios, Scenarios
from .resources.sweeps import AsyncSweeps, Sweeps

__all__ = ["AsyncClient", "Client"]


def _unavailable(exc: ServiceUnavailableError) -> Health:
    body = exc.body if isinstance(exc.body, dict) else {}
    return Health(status="unavailable", checks=dict(body.get("checks") or {}))


class Client(SyncAPIClient):
    """The spinaxis API.

    ``base_url`` defaults to ``$SPINAXIS_URL``, else ``http://127.0.0.1:8000``; ``api_key`` to
    ``$SPINAXIS_API_KEY`` (sent as ``Authorization: Bearer``). ``timeout`` is in seconds or an
    ``httpx.Timeout`` (``None``: wait forever); ``max_retries`` applies to every request.
    ``http_client`` lets you bring your own ``httpx.Client`` (proxies, transports, test clients);
    it is then yours to close.
    """

    def __init__(
        self,
        *,
        base_url: str | httpx.URL | None = None,
        api_key: str | None = None,
        timeout: TimeoutTypes | NotGiven = NOT_GIVEN,
        max_retries: int = DEFAULT_MAX_RETRIES,
        default_headers: Mapping[str, str] | None = None,
        http_client: httpx.Client | None = None,
    ) -> None:
        super().__init__(
            base_url=base_url,
            api_key=api_key,
            timeout=timeout,
            max_retries=max_retries,
            default_headers=default_headers,
            http_client=http_client,
        )

    @cached_property
    def runs(self) -> Runs:
        return Runs(self)

    @cached_property
    def sweeps(self) -> Sweeps:
        return Sweeps(self)

    @cached_property
    def presets(self) -> Presets:
        return Presets(self)

    @cached_property
    def scenarios(self) -> Scenarios:
        return Scenarios(self)

    @cached_property
    def channels(self) -> Channels:
        return Channels(self)

    def health(self) -> Health:
        """Liveness: the service process answers."""
        return self.get("/healthz", Health)

    def readiness(self) -> Health:
        """Readiness: database migrated and workers alive (``status`` is ``unavailable`` otherwise)."""
        try:
            return self._parse(self.request(RequestOptions("GET", "/readyz", max_retries=0)), Health)
        except ServiceUnavailableError as exc:
            return _unavailable(exc)

    def with_options(
        self,
        *,
        base_url: str | httpx.URL | None = None,
        api_key: str | None = None,
        timeout: TimeoutTypes | NotGiven = NOT_GIVEN,
        max_retries: int | None = None,
        default_headers: Mapping[str, str] | None = None,
    ) -> Client:
        """A copy with some options changed, sharing this client's connections."""
        return Client(
            base_url=base_url or self.base_url,
            api_key=api_key if api_key is not None else self.api_key,
            timeout=self.timeout if isinstance(timeout, NotGiven) else timeout,
            max_retries=self.max_retries if max_retries is None else max_retries,
            default_headers={**self._custom_headers, **(default_headers or {})},
            http_client=self._http,
        )

    def __repr__(self) -> str:
        return f"Client(base_url={str(self.base_url)!r})"


class AsyncClient(AsyncAPIClient):
    """The spinaxis API for asyncio; the same options and resources as :class:`Client`."""

    def __init__(
        self,
        *,
        base_url: str | httpx.URL | None = None,
        api_key: str | None = None,
        timeout: TimeoutTypes | NotGiven = NOT_GIVEN,
        max_retries: int = DEFAULT_MAX_RETRIES,
        default_headers: Mapping[str, str] | None = None,
        http_client: httpx.AsyncClient | None = None,
    ) -> None:
        super().__init__(
            base_url=base_url,
            api_key=api_key,
            timeout=timeout,
            max_retries=max_retries,
            default_headers=default_headers,
            http_client=http_client,
        )

    @cached_property
    def runs(self) -> AsyncRuns:
        return AsyncRuns(self)

    @cached_property
    def sweeps(self) -> AsyncSweeps:
        return AsyncSweeps(self)

    @cached_property
    def presets(self) -> AsyncPresets:
        return AsyncPresets(self)

    @cached_property
    def scenarios(self) -> AsyncScenarios:
        return AsyncScenarios(self)

    @cached_property
    def channels(self) -> AsyncChannels:
        return AsyncChannels(self)

    async def health(self) -> Health:
        return await self.get("/healthz", Health)

    async def readiness(self) -> Health:
        try:
            return self._parse(await self.request(RequestOptions("GET", "/readyz", max_retries=0)), Health)
        except ServiceUnavailableError as exc:
            return _unavailable(exc)

    def with_options(
        self,
        *,
        base_url: str | httpx.URL | None = None,
        api_key: str | None = None,
        timeout: TimeoutTypes | NotGiven = NOT_GIVEN,
        max_retries: int | None = None,
        default_headers: Mapping[str, str] | None = None,
    ) -> AsyncClient:
        return AsyncClient(
            base_url=base_url or self.base_url,
            api_key=api_key if api_key is not None else self.api_key,
            timeout=self.timeout if isinstance(timeout, NotGiven) else timeout,
            max_retries=self.max_retries if max_retries is None else max_retries,
            default_headers={**self._custom_headers, **(default_headers or {})},
            http_client=self._http,
        )

    def __repr__(self) -> str:
        return f"AsyncClient(base_url={str(self.base_url)!r})"
