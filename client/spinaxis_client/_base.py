"""The request core shared by :class:`Client` and :class:`AsyncClient`: URLs, headers, retries, errors.

Retries follow the policy of the Anthropic and OpenAI SDKs: connection errors, timeouts, 408, 409,
429 and 5xx are retried (``max_retries`` times, 2 by default) after ``Retry-After`` when the server
sends one (0..60 s), else after 0.5 s doubling to 8 s with up to 25 % jitter (so a 429
``too-many-queued-runs`` waits as long as the service asks). A 401 is never retried. A 409 whose problem
type says the run's state must change first is not retried, nor is any 4xx else. Every POST carries
one ``Idempotency-Key``, the same on each of its retries, so a retried POST never creates two runs.
"""

from __future__ import annotations

import asyncio
import datetime as dt
import email.utils
import json
import os
import random
import time
import uuid
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any, Self, TypeVar

import httpx
import pydantic

from ._base_model import RESPONSE_CONTEXT
from ._constants import (
    API_KEY_ENV,
    BASE_URL_ENV,
    DEFAULT_BASE_URL,
    DEFAULT_MAX_RETRIES,
    DEFAULT_TIMEOUT,
    IDEMPOTENCY_HEADER,
    INITIAL_RETRY_DELAY,
    MAX_RETRY_AFTER,
    MAX_RETRY_DELAY,
    NON_RETRYABLE_PROBLEM_TYPES,
    RETRY_COUNT_HEADER,
    SHOULD_RETRY_HEADER,
)
from ._exceptions import (
    APIConnectionError,
    APIResponseValidationError,
    APITimeoutError,
    make_status_error,
    parse_body,
    parse_problem,
)
from ._response import RawResponseResource, record_response
from ._version import __version__

if TYPE_CHECKING:
    from ._client import AsyncClient, Client

M = TypeVar("M", bound=pydantic.BaseModel)

__all__ = ["NOT_GIVEN", "AsyncAPIClient", "BaseClient", "NotGiven", "RequestOptions", "SyncAPIClient"]


class NotGiven:
    """Sentinel for "argument not given", distinct from ``None`` (``timeout=None`` means no timeout)."""

    _instance: NotGiven | None = None

    def __new__(cls) -> NotGiven:
        if cls._instance is None:
            cls._instance = super().__new__(cls)
        return cls._instance

    def __bool__(self) -> bool:
        return False

    def __repr__(self) -> str:
        return "NOT_GIVEN"


NOT_GIVEN = NotGiven()

TimeoutTypes = float | httpx.Timeout | None
_HTTPX_DEFAULT_TIMEOUT = httpx.Timeout(5.0)


@dataclass(frozen=True)
class RequestOptions:
    """One logical request (it may be sent several times)."""

    method: str
    path: str
    params: Mapping[str, Any] | None = None
    json_data: object | None = None
    headers: Mapping[str, str] | None = None
    idempotency_key: str | None = None
    max_retries: int | None = None
    timeout: TimeoutTypes | NotGiven = NOT_GIVEN
    stream: bool = False


def normalize_base_url(url: str | httpx.URL) -> httpx.URL:
    """``http://host:8000``, also from ``http://host:8000/`` or ``http://host:8000/v1``."""
    text = str(url).strip().rstrip("/")
    if text.endswith("/v1"):
        text = text[: -len("/v1")]
    parsed = httpx.URL(text)
    if parsed.scheme not in ("http", "https") or not parsed.host:
        raise ValueError(f"base_url must be an http(s) URL such as {DEFAULT_BASE_URL!r}, got {str(url)!r}")
    return parsed


def parse_retry_after(headers: httpx.Headers | None, now: dt.datetime | None = None) -> float | None:
    """Seconds the server asks to wait: ``retry-after-ms``, ``retry-after`` in seconds or as an HTTP date."""
    if headers is None:
        return None
    ms = headers.get("retry-after-ms")
    if ms is not None:
        try:
            return float(ms) / 1000.0
        except ValueError:
            pass
    value = headers.get("retry-after")
    if value is None:
        return None
    try:
        return float(value)
    except ValueError:
        pass
    try:
        when = email.utils.parsedate_to_datetime(value)
    except (TypeError, ValueError, IndexError):
        return None
    if when.tzinfo is None:
        when = when.replace(tzinfo=dt.UTC)
    return (when - (now or dt.datetime.now(dt.UTC))).total_seconds()


def _clean_params(params: Mapping[str, Any] | None) -> dict[str, Any] | None:
    if not params:
        return None
    out: dict[str, Any] = {}
    for key, value in params.items():
        if value is None:
            continue
        if isinstance(value, bool):
            out[key] = "true" if value else "false"
        elif isinstance(value, list | tuple):
            out[key] = [str(v) for v in value]
        else:
            out[key] = value
    return out


class BaseClient:
    """Configuration and the decisions common to the sync and async clients."""

    base_url: httpx.URL
    api_key: str | None
    timeout: TimeoutTypes
    max_retries: int

    def __init__(
        self,
        *,
        base_url: str | httpx.URL | None,
        api_key: str | None,
        timeout: TimeoutTypes | NotGiven,
        max_retries: int,
        default_headers: Mapping[str, str] | None,
        http_client_timeout: httpx.Timeout | None = None,
    ) -> None:
        if max_retries < 0:
            raise ValueError("max_retries must be 0 or more")
        self.base_url = normalize_base_url(base_url or os.environ.get(BASE_URL_ENV) or DEFAULT_BASE_URL)
        self.api_key = api_key if api_key is not None else (os.environ.get(API_KEY_ENV) or None)
        if isinstance(timeout, NotGiven):
            if http_client_timeout is not None and http_client_timeout != _HTTPX_DEFAULT_TIMEOUT:
                timeout = http_client_timeout
            else:
                timeout = DEFAULT_TIMEOUT
        self.timeout = timeout
        self.max_retries = max_retries
        self._custom_headers = dict(default_headers or {})

    @property
    def default_headers(self) -> dict[str, str]:
        headers = {"Accept": "application/json", "User-Agent": f"spinaxis-client-python/{__version__}"}
        if self.api_key:
            headers["Authorization"] = f"Bearer {self.api_key}"
        headers.update(self._custom_headers)
        return headers

    def _idempotency_key(self, options: RequestOptions) -> str | None:
        """The caller's key, else a new one for a POST (one per logical request, kept across retries)."""
        if options.idempotency_key is not None:
            return options.idempotency_key
        if options.method.upper() == "POST":
            return f"spinaxis-client-{uuid.uuid4()}"
        return None

    def _request_args(self, options: RequestOptions, retries_taken: int, idempotency_key: str | None) -> dict[str, Any]:
        headers = {**self.default_headers, **(options.headers or {})}
        headers[RETRY_COUNT_HEADER] = str(retries_taken)
        if idempotency_key is not None:
            headers[IDEMPOTENCY_HEADER] = idempotency_key
        content = None
        if options.json_data is not None:
            content = json.dumps(options.json_data, allow_nan=False, separators=(",", ":")).encode()
            headers["Content-Type"] = "application/json"
        timeout = self.timeout if isinstance(options.timeout, NotGiven) else options.timeout
        return {
            "method": options.method,
            "url": str(self.base_url) + options.path,
            "params": _clean_params(options.params),
            "content": content,
            "headers": headers,
            "timeout": timeout,
        }

    def _max_retries(self, options: RequestOptions) -> int:
        return self.max_retries if options.max_retries is None else options.max_retries

    @staticmethod
    def _should_retry(response: httpx.Response) -> bool:
        """Decide on an error response that has been read."""
        should = response.headers.get(SHOULD_RETRY_HEADER)
        if should == "true":
            return True
        if should == "false":
            return False
        status = response.status_code
        if status == 409:
            problem = parse_problem(parse_body(response))
            return problem is None or problem.type not in NON_RETRYABLE_PROBLEM_TYPES
        return status in (408, 429) or status >= 500

    @staticmethod
    def _retry_delay(retries_taken: int, headers: httpx.Headers | None = None) -> float:
        """Seconds before retry number ``retries_taken + 1``."""
        after = parse_retry_after(headers)
        if after is not None and 0 <= after <= MAX_RETRY_AFTER:
            return after
        delay = min(INITIAL_RETRY_DELAY * 2.0**retries_taken, MAX_RETRY_DELAY)
        return delay * (1.0 - 0.25 * random.random())

    @staticmethod
    def _parse(response: httpx.Response, model: type[M]) -> M:
        try:
            data = response.json()
        except ValueError:
            raise APIResponseValidationError(response, response.text, message="the response is not JSON") from None
        try:
            return model.model_validate(data, context=RESPONSE_CONTEXT)
        except pydantic.ValidationError as exc:
            raise APIResponseValidationError(
                response, data, message=f"the response is not a valid {model.__name__}: {exc}"
            ) from None


class SyncAPIClient(BaseClient):
    """Sends requests with an ``httpx.Client``, retrying as described in the module docstring."""

    _http: httpx.Client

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
        if http_client is not None and not isinstance(http_client, httpx.Client):
            raise TypeError(f"http_client must be an httpx.Client, got {type(http_client).__name__}")
        super().__init__(
            base_url=base_url,
            api_key=api_key,
            timeout=timeout,
            max_retries=max_retries,
            default_headers=default_headers,
            http_client_timeout=http_client.timeout if http_client is not None else None,
        )
        self._owns_http = http_client is None
        self._http = http_client if http_client is not None else httpx.Client(follow_redirects=True)

    def _sleep(self, seconds: float) -> None:
        time.sleep(seconds)

    def request(self, options: RequestOptions) -> httpx.Response:
        """Send ``options`` (retrying) and return the successful response; raise the typed error otherwise."""
        max_retries = self._max_retries(options)
        key = self._idempotency_key(options)
        retries_taken = 0
        while True:
            request = self._http.build_request(**self._request_args(options, retries_taken, key))
            try:
                response = self._http.send(request, stream=options.stream)
            except httpx.TimeoutException as exc:
                if retries_taken < max_retries:
                    self._sleep(self._retry_delay(retries_taken))
                    retries_taken += 1
                    continue
                raise APITimeoutError(request) from exc
            except httpx.TransportError as exc:
                if retries_taken < max_retries:
                    self._sleep(self._retry_delay(retries_taken))
                    retries_taken += 1
                    continue
                raise APIConnectionError(request, message=f"connection error: {exc}") from exc
            if not response.is_error:
                record_response(response)
                return response
            response.read()
            response.close()
            if retries_taken < max_retries and self._should_retry(response):
                self._sleep(self._retry_delay(retries_taken, response.headers))
                retries_taken += 1
                continue
            raise make_status_error(response, api_key_sent=bool(self.api_key))

    def get(self, path: str, model: type[M], *, params: Mapping[str, Any] | None = None) -> M:
        return self._parse(self.request(RequestOptions("GET", path, params=params)), model)

    def post(self, path: str, model: type[M], *, body: object | None = None, idempotency_key: str | None = None) -> M:
        options = RequestOptions("POST", path, json_data=body, idempotency_key=idempotency_key)
        return self._parse(self.request(options), model)

    def close(self) -> None:
        """Close the HTTP connections (only when this client created its ``httpx.Client``)."""
        if self._owns_http:
            self._http.close()

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.close()


class AsyncAPIClient(BaseClient):
    """Sends requests with an ``httpx.AsyncClient``, retrying like :class:`SyncAPIClient`."""

    _http: httpx.AsyncClient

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
        if http_client is not None and not isinstance(http_client, httpx.AsyncClient):
            raise TypeError(f"http_client must be an httpx.AsyncClient, got {type(http_client).__name__}")
        super().__init__(
            base_url=base_url,
            api_key=api_key,
            timeout=timeout,
            max_retries=max_retries,
            default_headers=default_headers,
            http_client_timeout=http_client.timeout if http_client is not None else None,
        )
        self._owns_http = http_client is None
        self._http = http_client if http_client is not None else httpx.AsyncClient(follow_redirects=True)

    async def _sleep(self, seconds: float) -> None:
        await asyncio.sleep(seconds)

    async def request(self, options: RequestOptions) -> httpx.Response:
        max_retries = self._max_retries(options)
        key = self._idempotency_key(options)
        retries_taken = 0
        while True:
            request = self._http.build_request(**self._request_args(options, retries_taken, key))
            try:
                response = await self._http.send(request, stream=options.stream)
            except httpx.TimeoutException as exc:
                if retries_taken < max_retries:
                    await self._sleep(self._retry_delay(retries_taken))
                    retries_taken += 1
                    continue
                raise APITimeoutError(request) from exc
            except httpx.TransportError as exc:
                if retries_taken < max_retries:
                    await self._sleep(self._retry_delay(retries_taken))
                    retries_taken += 1
                    continue
                raise APIConnectionError(request, message=f"connection error: {exc}") from exc
            if not response.is_error:
                record_response(response)
                return response
            await response.aread()
            await response.aclose()
            if retries_taken < max_retries and self._should_retry(response):
                await self._sleep(self._retry_delay(retries_taken, response.headers))
                retries_taken += 1
                continue
            raise make_status_error(response, api_key_sent=bool(self.api_key))

    async def get(self, path: str, model: type[M], *, params: Mapping[str, Any] | None = None) -> M:
        return self._parse(await self.request(RequestOptions("GET", path, params=params)), model)

    async def post(
        self, path: str, model: type[M], *, body: object | None = None, idempotency_key: str | None = None
    ) -> M:
        options = RequestOptions("POST", path, json_data=body, idempotency_key=idempotency_key)
        return self._parse(await self.request(options), model)

    async def close(self) -> None:
        if self._owns_http:
            await self._http.aclose()

    async def __aenter__(self) -> Self:
        return self

    async def __aexit__(self, *exc_info: object) -> None:
        await self.close()


class SyncAPIResource:
    """A group of endpoints (``client.runs``) of the sync client."""

    def __init__(self, client: Client) -> None:
        self._client = client

    @cached_property
    def with_raw_response(self) -> RawResponseResource:
        """The same methods, returning an :class:`APIResponse` (status, headers, and ``.parse()``)."""
        return RawResponseResource(self)


class AsyncAPIResource:
    """A group of endpoints of the async client."""

    def __init__(self, client: AsyncClient) -> None:
        self._client = client

    @cached_property
    def with_raw_response(self) -> RawResponseResource:
        """The same methods as coroutines returning an :class:`APIResponse`."""
        return RawResponseResource(self)
