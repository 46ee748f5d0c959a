"""Fakes for the SDK unit tests: scripted httpx.MockTransport handlers and API-shaped documents."""

from __future__ import annotations

import asyncio
import json
from collections.abc import Callable, Iterable
from typing import Any

import httpx
from spinaxis_client import AsyncClient, Client

BASE_URL = "http://api.test"
RUN_ID = "run_01jf3v5k9q2w8x7y6z5a4b3c2d"

Reply = httpx.Response | Exception | Callable[[httpx.Request], httpx.Response]


def run_doc(run_id: str = RUN_ID, state: str = "queued", progress: float = 0.0, **extra: Any) -> dict[str, Any]:
    """A Run document as the service sends it."""
    doc: dict[str, Any] = {
        "id": run_id,
        "state": state,
        "created_at": "2026-01-01T00:00:00Z",
        "updated_at": "2026-01-01T00:00:01Z",
        "started_at": None,
        "finished_at": None,
        "progress": progress,
        "sim_time_s": progress * 600.0,
        "duration_s": 600.0,
        "scenario_name": "gg-free-spin",
        "preset": "gg-free-spin",
        "overrides": {"duration_s": 600},
        "attempt": 0,
        "cancel_requested": False,
        "error": None,
        "telemetry": None,
        "links": {
            "self": f"/v1/runs/{run_id}",
            "cancel": f"/v1/runs/{run_id}/cancel",
            "telemetry": f"/v1/runs/{run_id}/telemetry",
            "metrics": f"/v1/runs/{run_id}/metrics",
            "events": f"/v1/runs/{run_id}/events",
        },
    }
    doc.update(extra)
    return doc


def metrics_doc(**changes: Any) -> dict[str, Any]:
    """A run's summary metrics with every member the service sends (a 600 s free spin: no control)."""
    doc: dict[str, Any] = {
        "duration_s": 600.0, "samples": 601, "acquisition_time_s": None, "final_pointing_error_deg": 1.5,
        "max_pointing_error_deg": 1.5, "final_sun_error_deg": 1.5, "spin_rate_mean_rpm": 0.109,
        "spin_rate_reference_rpm": 0.109, "spin_rate_variation_pct": 0.0, "precession_rate_deg_per_hr": 0.0,
        "predicted_precession_rate_deg_per_hr": 0.0, "secular_torque_nm": 0.0, "propellant_kg": 0.0,
        "total_impulse_nms": 0.0, "pulses": {"x": 0, "y": 0, "z": 0}, "impulse_nms": {"x": 0.0, "y": 0.0, "z": 0.0},
        "eclipse_fraction": 0.0, "control_intervals": [], "control_interval_count": 0,
        "max_error_after_interval_deg": None, "min_efficiency": None,
    }  # fmt: skip
    doc.update(changes)
    return doc


def problem(
    status: int, slug: str, detail: str | None = None, headers: dict[str, str] | None = None, **ext: Any
) -> httpx.Response:
    """An RFC 9457 problem response."""
    body: dict[str, Any] = {"type": f"/problems/{slug}", "title": slug.replace("-", " ").capitalize(), "status": status}
    if detail is not None:
        body["detail"] = detail
    body.update(ext)
    return httpx.Response(
        status, content=json.dumps(body), headers={"content-type": "application/problem+json", **(headers or {})}
    )


def ok(doc: Any, status: int = 200, headers: dict[str, str] | None = None) -> httpx.Response:
    return httpx.Response(status, json=doc, headers=headers)


def series_doc(run_id: str = RUN_ID, n: int = 3, channels: Iterable[str] = ("delta_x", "delta_y")) -> dict[str, Any]:
    names = list(channels)
    return {
        "run_id": run_id,
        "channels": [{"name": c, "unit": "deg", "column": f"{c}_deg", "description": c} for c in names],
        "start_s": 0.0,
        "end_s": float(n - 1),
        "points": n,
        "source_points": n,
        "decimated": False,
        "buckets": None,
        "t": [float(i) for i in range(n)],
        "data": {c: [float(i) * (k + 1) if i != 1 else None for i in range(n)] for k, c in enumerate(names)},
    }


class Script:
    """A transport handler that answers with the scripted replies in order and records each request.

    A reply is a response, an exception to raise (``httpx.ConnectError(...)``), or a function of
    the request. The last reply repeats once the script is used up.
    """

    def __init__(self, *replies: Reply) -> None:
        if not replies:
            raise ValueError("script at least one reply")
        self.replies = list(replies)
        self.requests: list[httpx.Request] = []

    def __call__(self, request: httpx.Request) -> httpx.Response:
        request.read()
        self.requests.append(request)
        reply = self.replies[min(len(self.requests) - 1, len(self.replies) - 1)]
        if isinstance(reply, Exception):
            raise reply
        if callable(reply) and not isinstance(reply, httpx.Response):
            return reply(request)
        return reply

    def header(self, name: str) -> list[str | None]:
        return [r.headers.get(name) for r in self.requests]

    def bodies(self) -> list[Any]:
        return [json.loads(r.content) if r.content else None for r in self.requests]


class Router:
    """A transport handler dispatching on ``(method, path)``; each route is a Script or a function."""

    def __init__(self, routes: dict[tuple[str, str], Callable[[httpx.Request], httpx.Response]]) -> None:
        self.routes = routes
        self.requests: list[httpx.Request] = []

    def __call__(self, request: httpx.Request) -> httpx.Response:
        request.read()
        self.requests.append(request)
        handler = self.routes.get((request.method, request.url.path))
        if handler is None:
            return problem(404, "not-found", f"{request.method} {request.url.path}")
        return handler(request)


def sync_client(handler: Callable[[httpx.Request], httpx.Response], **options: Any) -> tuple[Client, list[float]]:
    """A Client on a MockTransport; sleeps are recorded, not slept."""
    sleeps: list[float] = []
    http = httpx.Client(transport=httpx.MockTransport(handler))
    client = Client(base_url=options.pop("base_url", BASE_URL), http_client=http, **options)
    client._sleep = sleeps.append  # type: ignore[method-assign,assignment]
    return client, sleeps


def async_client(handler: Callable[[httpx.Request], httpx.Response], **options: Any) -> tuple[AsyncClient, list[float]]:
    sleeps: list[float] = []
    http = httpx.AsyncClient(transport=httpx.MockTransport(handler))
    client = AsyncClient(base_url=options.pop("base_url", BASE_URL), http_client=http, **options)

    async def fake_sleep(seconds: float) -> None:
        sleeps.append(seconds)

    client._sleep = fake_sleep  # type: ignore[method-assign]
    return client, sleeps


def run_async(coro: Any) -> Any:
    return asyncio.run(coro)
