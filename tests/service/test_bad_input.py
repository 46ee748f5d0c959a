"""Every kind of bad input gets an RFC 9457 problem with a 4xx status and a stable type; never a 500."""

from __future__ import annotations

import json
from collections.abc import Iterator
from typing import Any

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from engine.presets import get_preset
from service.kit.settings import Settings
from service.storage.db import Database
from tests.service.conftest import SHORT, assert_problem, make_settings

JSON = {"content-type": "application/json"}


@pytest.fixture(scope="module")
def module_settings(databases: Any) -> Settings:
    """One migrated database for the whole module (bad requests leave it unchanged)."""
    return make_settings(databases.new())


@pytest.fixture(scope="module")
def client(module_settings: Settings) -> Iterator[Any]:
    from fastapi.testclient import TestClient

    from service.api.app import create_app

    with TestClient(create_app(module_settings, require_workers=False)) as c:
        yield c


@pytest.fixture(scope="module")
def ids(client: Any, module_settings: Settings) -> dict[str, str]:
    """A finished run and a queued one."""
    from service.jobs.local import LocalQueue
    from service.jobs.process import WorkerContext, process_run

    done = client.post("/v1/runs", json=SHORT).json()["id"]
    two_channels = {**SHORT["overrides"], "telemetry.channels": ["error"]}  # type: ignore[dict-item]
    partial = client.post("/v1/runs", json={**SHORT, "overrides": two_channels}).json()["id"]
    db = Database(module_settings.database_url)
    queue = LocalQueue(db)
    for _ in (done, partial):
        job = queue.reserve(0.01)
        assert job is not None
        ctx = WorkerContext(db=db, settings=module_settings, worker_id="t", queue=queue)
        assert process_run(ctx, job) == "succeeded"
    db.dispose()
    queued = client.post("/v1/runs", json=SHORT).json()["id"]
    return {"done": done, "partial": partial, "queued": queued}


def _scenario(**changes: Any) -> dict[str, Any]:
    return {"scenario": {**get_preset("gg-free-spin"), "duration_s": 600.0, **changes}}


# (method, path, request kwargs, status, problem type, expected loc of the first error or None)
CASES: list[tuple[str, str, dict[str, Any], int, str, list[Any] | None]] = [
    # bodies
    ("POST", "/v1/runs", {"content": b"{not json", "headers": JSON}, 400, "malformed-json", None),
    ("POST", "/v1/runs", {"content": b"", "headers": JSON}, 400, "malformed-json", None),
    (
        "POST",
        "/v1/runs",
        {"content": b'{"preset": "gg-free-spin"} trailing', "headers": JSON},
        400,
        "malformed-json",
        None,
    ),
    (
        "POST",
        "/v1/runs",
        {"content": b'{"preset": "gg-free-spin", "overrides": {"duration_s": NaN}}', "headers": JSON},
        400,
        "malformed-json",
        None,
    ),
    (
        "POST",
        "/v1/runs",
        {"content": b'{"preset": "gg-free-spin", "overrides": {"duration_s": Infinity}}', "headers": JSON},
        400,
        "malformed-json",
        None,
    ),
    (
        "POST",
        "/v1/runs",
        {"content": b'{"preset": "gg-free-spin", "overrides": {"duration_s": 1e999}}', "headers": JSON},
        400,
        "malformed-json",
        None,
    ),
    ("POST", "/v1/runs", {"content": b"[" * 100_000, "headers": JSON}, 400, "malformed-json", None),
    ("POST", "/v1/runs", {"content": b"\xff\xfe{}", "headers": JSON}, 400, "malformed-json", None),
    (
        "POST",
        "/v1/runs",
        {"content": ('{"preset": "' + "9" * 5000 + '"}').encode(), "headers": JSON},
        422,
        "validation-error",
        ["body", "preset"],
    ),
    (
        "POST",
        "/v1/runs",
        {"content": ('{"overrides": {"seed": ' + "9" * 5000 + '}, "preset": "x"}').encode(), "headers": JSON},
        400,
        "malformed-json",
        None,
    ),
    (
        "POST",
        "/v1/runs",
        {"content": b'{"preset": "gg-free-spin"}', "headers": {"content-type": "text/plain"}},
        415,
        "unsupported-media-type",
        None,
    ),
    ("POST", "/v1/runs", {"content": b'{"preset": "gg-free-spin"}'}, 415, "unsupported-media-type", None),
    ("POST", "/v1/runs", {"data": {"preset": "gg-free-spin"}}, 415, "unsupported-media-type", None),
    (
        "POST",
        "/v1/runs",
        {"content": b'{"preset": "' + b"x" * 2_000_000 + b'"}', "headers": JSON},
        413,
        "request-too-large",
        None,
    ),
    ("POST", "/v1/runs", {"json": []}, 422, "validation-error", ["body"]),
    ("POST", "/v1/runs", {"json": "celestial-scan"}, 422, "validation-error", ["body"]),
    ("POST", "/v1/runs", {"json": {}}, 422, "validation-error", ["body", "preset"]),
    (
        "POST",
        "/v1/runs",
        {"json": {"preset": "celestial-scan", "scenario": get_preset("celestial-scan")}},
        422,
        "validation-error",
        ["body", "preset"],
    ),
    ("POST", "/v1/runs", {"json": {"preset": "nope"}}, 422, "validation-error", ["body", "preset"]),
    ("POST", "/v1/runs", {"json": {"preset": 5}}, 422, "validation-error", ["body", "preset"]),
    ("POST", "/v1/runs", {"json": {"preset": "gg-free-spin", "extra": 1}}, 422, "validation-error", ["body", "extra"]),
    (
        "POST",
        "/v1/runs",
        {"json": {"preset": "gg-free-spin", "overrides": {"orbit.nope": 1}}},
        422,
        "validation-error",
        ["body", "overrides", "orbit.nope"],
    ),
    (
        "POST",
        "/v1/runs",
        {"json": {"preset": "gg-free-spin", "overrides": {"orbit..x": 1}}},
        422,
        "validation-error",
        ["body", "overrides", "orbit..x"],
    ),
    (
        "POST",
        "/v1/runs",
        {"json": {"preset": "gg-free-spin", "overrides": {"orbit.altitude_m": "high"}}},
        422,
        "validation-error",
        ["body", "overrides", "orbit.altitude_m"],
    ),
    (
        "POST",
        "/v1/runs",
        {"json": {"preset": "gg-free-spin", "overrides": {"duration_s": 600.3}}},
        422,
        "validation-error",
        ["body", "overrides", "duration_s"],
    ),
    (
        "POST",
        "/v1/runs",
        {"json": {"preset": "gg-free-spin", "overrides": {"spacecraft.inertia_kg_m2": [1, 1, 5]}}},
        422,
        "validation-error",
        ["body", "overrides", "spacecraft.inertia_kg_m2"],
    ),
    (
        "POST",
        "/v1/runs",
        {
            "json": {
                "preset": "gg-free-spin",
                "overrides": {"schedule.commands": [{"t_s": 99999, "command": "mode", "mode": "free"}]},
            }
        },
        422,
        "validation-error",
        ["body", "overrides", "schedule.commands"],
    ),
    ("POST", "/v1/runs", {"json": _scenario(step_s=0.35)}, 422, "validation-error", ["body", "scenario", "duration_s"]),
    (
        "POST",
        "/v1/runs",
        {"json": _scenario(step_s=0.5, control={"control_period_s": 0.3})},
        422,
        "validation-error",
        ["body", "scenario", "step_s"],
    ),
    (
        "POST",
        "/v1/runs",
        {"json": _scenario(telemetry={"sample_interval_s": 0.7})},
        422,
        "validation-error",
        ["body", "scenario", "telemetry", "sample_interval_s"],
    ),
    (
        "POST",
        "/v1/runs",
        {"json": _scenario(schedule={"commands": [{"t_s": 9e5, "command": "mode", "mode": "free"}]})},
        422,
        "validation-error",
        ["body", "scenario", "schedule", "commands", 0, "t_s"],
    ),
    (
        "POST",
        "/v1/runs",
        {"json": _scenario(spacecraft={"inertia_kg_m2": [1.0, 1.0, 5.0]})},
        422,
        "validation-error",
        ["body", "scenario", "spacecraft", "inertia_kg_m2"],
    ),
    (
        "POST",
        "/v1/runs",
        {"json": _scenario(spacecraft={"inertia_kg_m2": [1.0, -1.0, 1.0]})},
        422,
        "validation-error",
        ["body", "scenario", "spacecraft", "inertia_kg_m2", 1],
    ),
    (
        "POST",
        "/v1/runs",
        {"json": _scenario(telemetry={"channels": ["error", "nope"]})},
        422,
        "validation-error",
        ["body", "scenario", "telemetry", "channels"],
    ),
    (
        "POST",
        "/v1/runs",
        {"json": _scenario(unknown_field=1)},
        422,
        "validation-error",
        ["body", "scenario", "unknown_field"],
    ),
    (
        "POST",
        "/v1/runs",
        {"json": {"preset": "gg-free-spin", "overrides": {"duration_s": 6e6}}},
        422,
        "limit-exceeded",
        ["body", "overrides", "duration_s"],
    ),
    (
        "POST",
        "/v1/runs",
        {"json": {"preset": "gg-free-spin", "overrides": {"duration_s": 5e5, "telemetry.sample_interval_s": 0.5}}},
        422,
        "limit-exceeded",
        ["body", "overrides", "duration_s"],
    ),
    (
        "POST",
        "/v1/runs",
        {"json": SHORT, "headers": {"Idempotency-Key": "x" * 256}},
        400,
        "invalid-idempotency-key",
        None,
    ),
    (
        "POST",
        "/v1/runs",
        {"json": SHORT, "headers": {"Idempotency-Key": " padded "}},
        400,
        "invalid-idempotency-key",
        None,
    ),
    ("POST", "/v1/scenarios/validate", {"content": b"nope", "headers": JSON}, 400, "malformed-json", None),
    (
        "POST",
        "/v1/scenarios/validate",
        {"json": {"preset": "gg-free-spin", "overrides": {"duration_s": -1}}},
        422,
        "validation-error",
        ["body", "overrides", "duration_s"],
    ),
    (
        "POST",
        "/v1/scenarios/validate",
        {"content": b"{}", "headers": {"content-type": "application/xml"}},
        415,
        "unsupported-media-type",
        None,
    ),
    # ids and routes
    ("GET", "/v1/runs/run_00000000000000000000000000", {}, 404, "not-found", None),
    ("GET", "/v1/runs/not-a-run-id", {}, 404, "not-found", None),
    ("GET", "/v1/runs/%00%ff", {}, 404, "not-found", None),
    ("GET", "/v1/runs/" + "a" * 5000, {}, 404, "not-found", None),
    ("POST", "/v1/runs/nope/cancel", {}, 404, "not-found", None),
    ("DELETE", "/v1/runs/nope", {}, 404, "not-found", None),
    ("GET", "/v1/runs/nope/telemetry", {}, 404, "not-found", None),
    ("GET", "/v1/runs/nope/metrics", {}, 404, "not-found", None),
    ("GET", "/v1/runs/nope/events", {}, 404, "not-found", None),
    ("GET", "/v1/no/such/route", {}, 404, "not-found", None),
    ("GET", "/problems/no-such-type", {}, 404, "not-found", None),
    ("PUT", "/v1/runs", {}, 405, "method-not-allowed", None),
    ("PATCH", "/v1/runs/{done}", {}, 405, "method-not-allowed", None),
    # list parameters
    ("GET", "/v1/runs?page_size=-1", {}, 422, "validation-error", ["query", "page_size"]),
    ("GET", "/v1/runs?page_size=abc", {}, 422, "validation-error", ["query", "page_size"]),
    ("GET", "/v1/runs?page_size=1e3", {}, 422, "validation-error", ["query", "page_size"]),
    ("GET", "/v1/runs?state=bogus", {}, 422, "validation-error", ["query", "state", 0]),
    ("GET", "/v1/runs?page_token=garbage", {}, 400, "invalid-page-token", None),
    ("GET", "/v1/runs?page_token=" + "A" * 1990, {}, 400, "invalid-page-token", None),
    ("GET", "/v1/runs?page_token=" + "A" * 3000, {}, 422, "validation-error", ["query", "page_token"]),
    ("GET", "/v1/runs/{done}/events?page_token=%%%", {}, 400, "invalid-page-token", None),
    ("GET", "/v1/runs/{done}/events?page_size=-5", {}, 422, "validation-error", ["query", "page_size"]),
    ("GET", "/v1/runs/{done}/events?start_s=nan", {}, 422, "validation-error", ["query", "start_s"]),
    # telemetry parameters
    ("GET", "/v1/runs/{done}/telemetry?format=xml", {}, 422, "validation-error", ["query", "format"]),
    ("GET", "/v1/runs/{done}/telemetry?channels=bogus", {}, 422, "validation-error", ["query", "channels", 0]),
    ("GET", "/v1/runs/{done}/telemetry?channels=error,,%00", {}, 422, "validation-error", ["query", "channels", 0]),
    ("GET", "/v1/runs/{done}/telemetry?start_s=abc", {}, 422, "validation-error", ["query", "start_s"]),
    ("GET", "/v1/runs/{done}/telemetry?start_s=nan", {}, 422, "validation-error", ["query", "start_s"]),
    ("GET", "/v1/runs/{done}/telemetry?end_s=inf", {}, 422, "validation-error", ["query", "end_s"]),
    ("GET", "/v1/runs/{done}/telemetry?start_s=-1", {}, 422, "validation-error", ["query", "start_s"]),
    ("GET", "/v1/runs/{done}/telemetry?start_s=10&end_s=5", {}, 422, "validation-error", ["query", "end_s"]),
    ("GET", "/v1/runs/{done}/telemetry?start_s=1e6", {}, 422, "window-out-of-range", None),
    ("GET", "/v1/runs/{done}/telemetry?start_s=601", {}, 422, "window-out-of-range", None),
    ("GET", "/v1/runs/{done}/telemetry?max_points=1", {}, 422, "validation-error", ["query", "max_points"]),
    ("GET", "/v1/runs/{done}/telemetry?max_points=0", {}, 422, "validation-error", ["query", "max_points"]),
    ("GET", "/v1/runs/{done}/telemetry?max_points=ten", {}, 422, "validation-error", ["query", "max_points"]),
    ("GET", "/v1/runs/{done}/telemetry?max_points=10", {}, 422, "validation-error", ["query", "max_points"]),
    # state conflicts
    ("GET", "/v1/runs/{queued}/telemetry", {}, 409, "run-not-finished", None),
    ("GET", "/v1/runs/{queued}/metrics", {}, 409, "run-not-finished", None),
    ("GET", "/v1/runs/{queued}/events", {}, 409, "run-not-finished", None),
    ("POST", "/v1/runs/{done}/cancel", {}, 409, "run-finished", None),
]


def _raw(text: str) -> dict[str, Any]:
    return {"content": text.encode(), "headers": JSON}


def _nested(depth: int, inner: str = "1") -> str:
    return "[" * depth + inner + "]" * depth


def _override(path: str, value_json: str) -> dict[str, Any]:
    return _raw(f'{{"preset": "gg-free-spin", "overrides": {{"{path}": {value_json}}}}}')


_FULL = json.dumps(_scenario())  # {"scenario": {...}}, the gg-free-spin preset in full

# More of the list: deep nesting, huge numbers, NaN/Infinity, unknown fields, bad ids and
# media types, channels and windows a run does not have.
MORE_CASES: list[tuple[str, str, dict[str, Any], int, str, list[Any] | None]] = [
    # Deeply nested bodies: never a RecursionError (parsing, validation, the idempotency digest).
    ("POST", "/v1/runs", _raw(_nested(10_000)), 400, "malformed-json", None),
    ("POST", "/v1/runs", _raw('{"a":' * 10_000 + "1" + "}" * 10_000), 400, "malformed-json", None),
    ("POST", "/v1/runs", _override("name", _nested(10_000)), 400, "malformed-json", None),
    ("POST", "/v1/runs", _raw('{"scenario": {"name": ' + _nested(10_000) + "}}"), 400, "malformed-json", None),
    ("POST", "/v1/scenarios/validate", _raw(_nested(10_000)), 400, "malformed-json", None),
    ("POST", "/v1/runs", _raw(_nested(900)), 422, "validation-error", ["body"]),
    ("POST", "/v1/runs", _override("name", _nested(900)), 422, "validation-error", None),  # loc: 500 levels deep
    (
        "POST",
        "/v1/runs",
        {"content": _nested(900).encode(), "headers": {**JSON, "Idempotency-Key": "deep"}},
        422,
        "validation-error",
        ["body"],
    ),
    (
        "POST",
        "/v1/scenarios/validate",
        _override("orbit", '{"a":' * 900 + "1" + "}" * 900),
        422,
        "validation-error",
        None,
    ),
    # Huge numbers: floats beyond float64 are malformed JSON; huge integers fail validation.
    ("POST", "/v1/runs", _override("duration_s", "1e400"), 400, "malformed-json", None),
    ("POST", "/v1/runs", _override("orbit.altitude_m", "-1E+309"), 400, "malformed-json", None),
    ("POST", "/v1/runs", _override("duration_s", str(10**400)), 422, "validation-error",
     ["body", "overrides", "duration_s"]),
    ("POST", "/v1/runs", _override("seed", str(10**400)), 422, "validation-error", ["body", "overrides", "seed"]),
    ("POST", "/v1/runs", _override("seed", str(-(10**400))), 422, "validation-error", ["body", "overrides", "seed"]),
    ("POST", "/v1/runs", _override("spacecraft.inertia_kg_m2", f"[1, 2, {10**400}]"), 422, "validation-error",
     ["body", "overrides", "spacecraft.inertia_kg_m2"]),
    ("POST", "/v1/runs", _override("orbit.altitude_m", "1e308"), 422, "validation-error",
     ["body", "overrides", "orbit.altitude_m"]),
    ("POST", "/v1/runs", _raw(_FULL.replace('"duration_s": 600.0', f'"duration_s": {10**400}')), 422,
     "validation-error", ["body", "scenario", "duration_s"]),
    ("POST", "/v1/runs", _raw(_FULL.replace('"duration_s": 600.0', '"duration_s": 1e999')), 400, "malformed-json",
     None),
    # NaN and Infinity: as literals (not JSON), and as strings in number fields (not finite).
    ("POST", "/v1/runs", _override("orbit.altitude_m", "-Infinity"), 400, "malformed-json", None),
    ("POST", "/v1/runs", _override("spacecraft.inertia_kg_m2", "[NaN, 1, 1]"), 400, "malformed-json", None),
    ("POST", "/v1/runs", _raw(_FULL.replace('"step_s": 0.5', '"step_s": NaN')), 400, "malformed-json", None),
    ("POST", "/v1/runs", _override("duration_s", '"NaN"'), 422, "validation-error",
     ["body", "overrides", "duration_s"]),
    ("POST", "/v1/runs", _override("orbit.altitude_m", '"Infinity"'), 422, "validation-error",
     ["body", "overrides", "orbit.altitude_m"]),
    ("POST", "/v1/runs", _override("initial.spin_rate_rpm", '"-inf"'), 422, "validation-error",
     ["body", "overrides", "initial.spin_rate_rpm"]),
    ("POST", "/v1/runs", _override("spacecraft.inertia_kg_m2", '["nan", 1, 1]'), 422, "validation-error",
     ["body", "overrides", "spacecraft.inertia_kg_m2"]),
    ("POST", "/v1/runs", _raw(_FULL.replace('"step_s": 0.5', '"step_s": "nan"')), 422, "validation-error",
     ["body", "scenario", "step_s"]),
    # Unknown fields, at any depth.
    ("POST", "/v1/runs", {"json": _scenario(orbit={"altitude_m": 4e5, "color": "red"})}, 422, "validation-error",
     ["body", "scenario", "orbit", "color"]),
    ("POST", "/v1/runs", {"json": {**SHORT, "Preset": "x"}}, 422, "validation-error", ["body", "Preset"]),
    ("POST", "/v1/scenarios/validate", {"json": {"preset": "gg-free-spin", "unknown": True}}, 422,
     "validation-error", ["body", "unknown"]),
    # Strings that are not text.
    ("POST", "/v1/runs", _override("name", r'"\u0000\ud800"'), 422,
     "validation-error", ["body", "overrides", "name"]),
    ("POST", "/v1/runs", _override("name", json.dumps("x" * 100_000)), 422, "validation-error",
     ["body", "overrides", "name"]),
    # Media types.
    ("POST", "/v1/runs", {"content": b'{"preset": "gg-free-spin"}',
                          "headers": {"content-type": "application/x-www-form-urlencoded"}}, 415,
     "unsupported-media-type", None),
    ("POST", "/v1/runs", {"content": b'{"preset": "gg-free-spin"}',
                          "headers": {"content-type": "multipart/form-data; boundary=x"}}, 415,
     "unsupported-media-type", None),
    ("POST", "/v1/runs", {"content": b'{"preset": "gg-free-spin"}', "headers": {"content-type": "text/json"}}, 415,
     "unsupported-media-type", None),
    ("POST", "/v1/runs", {"content": b'{"preset": "gg-free-spin"}', "headers": {"content-type": "application/jsonx"}},
     415, "unsupported-media-type", None),
    ("POST", "/v1/runs", {"content": b'{"preset": "gg-free-spin"}', "headers": {"content-type": "*/*"}}, 415,
     "unsupported-media-type", None),
    ("POST", "/v1/runs", {"content": b"{}", "headers": {**JSON, "content-length": "abc"}}, 400, "malformed-json",
     None),
    # Ids.
    ("GET", "/v1/runs/RUN_00000000000000000000000000", {}, 404, "not-found", None),
    ("GET", "/v1/runs/run_%20", {}, 404, "not-found", None),
    ("GET", "/v1/runs/{done}%00", {}, 404, "not-found", None),
    ("GET", "/v1/runs/{done}x/telemetry", {}, 404, "not-found", None),
    ("DELETE", "/v1/runs/run_00000000000000000000000000", {}, 404, "not-found", None),
    ("POST", "/v1/runs/run_00000000000000000000000000/cancel", {}, 404, "not-found", None),
    ("GET", "/v1/sweeps/nope", {}, 404, "not-found", None),
    ("GET", "/v1/sweeps/swp_00000000000000000000000000", {}, 404, "not-found", None),
    ("GET", "/v1/presets/no-such-preset", {}, 404, "not-found", None),
    # Query parameters: channels the run did not record or that do not exist, windows outside the run.
    ("GET", "/v1/runs/{partial}/telemetry?channels=delta_x", {}, 422, "channel-not-recorded", None),
    ("GET", "/v1/runs/{partial}/telemetry?channels=error,delta_x&format=csv", {}, 422, "channel-not-recorded", None),
    ("GET", "/v1/runs/{done}/telemetry?channels=ERROR", {}, 422, "validation-error", ["query", "channels", 0]),
    ("GET", "/v1/runs/{done}/telemetry?channels=error&channels=nope", {}, 422, "validation-error",
     ["query", "channels", 1]),
    ("GET", "/v1/runs/{done}/telemetry?format=csv&start_s=601", {}, 422, "window-out-of-range", None),
    ("GET", "/v1/runs/{done}/telemetry?start_s=1e300", {}, 422, "window-out-of-range", None),
    ("GET", "/v1/runs/{done}/telemetry?start_s=1e400", {}, 422, "validation-error", ["query", "start_s"]),
    ("GET", "/v1/runs/{done}/telemetry?end_s=-0.5", {}, 422, "validation-error", ["query", "end_s"]),
    ("GET", "/v1/runs/{done}/telemetry?max_points=" + "9" * 30, {}, 422, "validation-error", ["query", "max_points"]),
    ("GET", "/v1/runs/{done}/events?end_s=-inf", {}, 422, "validation-error", ["query", "end_s"]),
    ("GET", "/v1/runs/{done}/events?page_size=" + "9" * 5000, {}, 422, "validation-error", ["query", "page_size"]),
    ("GET", "/v1/runs?page_size=" + "9" * 5000, {}, 422, "validation-error", ["query", "page_size"]),
    ("GET", "/v1/runs?state=queued&state=" + "x" * 3000, {}, 422, "validation-error", ["query", "state", 1]),
]  # fmt: skip
CASES += MORE_CASES


@pytest.mark.parametrize(("method", "path", "kwargs", "status", "slug", "loc"), CASES,
                         ids=[f"{c[0]} {c[1][:60]} -> {c[4]}" for c in CASES])  # fmt: skip
def test_bad_input_gets_a_problem(
    client: Any, ids: dict[str, str], method: str, path: str, kwargs: dict[str, Any], status: int, slug: str,
    loc: list[Any] | None,
) -> None:  # fmt: skip
    r = client.request(method, path.format(**ids), **kwargs)
    body = assert_problem(r, status, slug)
    if loc is not None:
        assert body["errors"], body
        assert body["errors"][0]["loc"] == loc, body["errors"]
        assert all(set(e) == {"loc", "msg", "type"} for e in body["errors"])
    assert body.get("instance", path.format(**ids).split("?")[0]).startswith("/")


@pytest.mark.usefixtures("ids")
def test_bad_requests_do_not_create_runs(client: Any) -> None:
    before = client.get("/v1/runs").json()["runs"]
    for _, path, kwargs, *_ in CASES:
        if path == "/v1/runs":
            client.post(path, **kwargs)
    assert client.get("/v1/runs").json()["runs"] == before


JSON_VALUES = st.recursive(
    st.none() | st.booleans() | st.integers(-(10**20), 10**20) | st.floats(allow_nan=False, allow_infinity=False)
    | st.text(max_size=20),
    lambda children: st.lists(children, max_size=4) | st.dictionaries(st.text(max_size=12), children, max_size=4),
    max_leaves=20,
)  # fmt: skip
OVERRIDE_PATHS = st.sampled_from(
    ["duration_s", "step_s", "seed", "orbit.altitude_m", "orbit", "spacecraft.inertia_kg_m2", "spacecraft",
     "schedule.commands", "schedule.commands.0.t_s", "telemetry.channels", "telemetry.sample_interval_s",
     "control.scan.roll.deadzone_deg", "initial.transverse_rates_deg_s.1", "name", "x.y"]
) | st.text(max_size=30)  # fmt: skip


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    body=st.one_of(
        JSON_VALUES,
        st.fixed_dictionaries({"preset": st.sampled_from(["gg-free-spin", "celestial-scan", "x"]),
                               "overrides": st.dictionaries(OVERRIDE_PATHS, JSON_VALUES, max_size=3)}),
    )
)  # fmt: skip
@pytest.mark.usefixtures("ids")
def test_fuzzed_bodies_never_cause_a_server_error(client: Any, body: Any) -> None:
    for path in ("/v1/scenarios/validate", "/v1/runs"):
        r = client.post(path, content=json.dumps(body).encode(), headers=JSON)
        assert r.status_code < 500, r.text
        if r.status_code >= 400:
            assert r.headers["content-type"].startswith("application/problem+json")
            problem = r.json()
            assert problem["status"] == r.status_code and problem["type"].startswith("/problems/")


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    params=st.dictionaries(
        st.sampled_from(["format", "channels", "start_s", "end_s", "max_points", "page_size", "page_token", "state"]),
        st.text(max_size=12) | st.integers(-5, 10**6).map(str) | st.floats().map(str),
        max_size=4,
    )
)
def test_fuzzed_query_parameters_never_cause_a_server_error(client: Any, ids: dict[str, str], params: Any) -> None:
    for path in (f"/v1/runs/{ids['done']}/telemetry", f"/v1/runs/{ids['done']}/events", "/v1/runs"):
        r = client.get(path, params=params)
        assert r.status_code < 500, r.text
        if r.status_code >= 400:
            assert r.headers["content-type"].startswith("application/problem+json")


def _run_rows(settings: Settings) -> int:
    import sqlalchemy as sa

    from service.storage.models import runs

    db = Database(settings.database_url)
    try:
        with db.read() as conn:
            return int(conn.execute(sa.select(sa.func.count()).select_from(runs)).scalar_one())
    finally:
        db.dispose()


def _locations(doc: Any, prefix: tuple[str | int, ...] = ()) -> list[tuple[str | int, ...]]:
    """Every key and list index of ``doc``, as paths from the root."""
    out: list[tuple[str | int, ...]] = []
    items: Any = doc.items() if isinstance(doc, dict) else enumerate(doc) if isinstance(doc, list) else ()
    for key, value in items:
        out.append((*prefix, key))
        out.extend(_locations(value, (*prefix, key)))
    return out


# Values a near-valid scenario gets at one place: extremes, wrong types, empty and oversized things.
EDGE_VALUES: st.SearchStrategy[Any] = st.sampled_from(
    [0, -1, -0.0, 0.5, 1e-300, 5e-324, 1e308, -1e308, 2**63, -(2**63) - 1, 10**400, True, None, "", "x" * 300,
     "0", "1e3", "nan", "inf", [], {}, [0.0, 0.0, 0.0], [1e308, 1e308, 1e308], [-1.0, 1.0, 1.0], [1.0] * 10_001,
     {"unknown": 1}, [[[]]]]
) | JSON_VALUES  # fmt: skip
PRESET_NAMES = ["gg-free-spin", "sun-acquisition", "celestial-scan", "offset-scan", "mission"]


@st.composite
def near_valid_scenarios(draw: st.DrawFn) -> dict[str, Any]:
    """A preset's full scenario, then one to three mutations: scale a number, replace, delete, add a key,
    cut a list."""
    import copy

    def value() -> Any:
        return copy.deepcopy(draw(EDGE_VALUES))  # sampled lists and dicts are shared: never mutate them

    scenario = copy.deepcopy(get_preset(draw(st.sampled_from(PRESET_NAMES))))
    for _ in range(draw(st.integers(1, 3))):
        where = draw(st.sampled_from([(), *_locations(scenario)]))
        parent: Any = scenario
        for part in where[:-1]:
            parent = parent[part]
        kind = draw(st.sampled_from(["nudge", "nudge", "nudge", "replace", "delete", "add-key", "truncate"]))
        if not where:
            scenario[draw(st.text(min_size=1, max_size=12))] = value()
        elif kind == "nudge" and type(parent[where[-1]]) in (int, float) and abs(parent[where[-1]]) < 1e300:
            parent[where[-1]] *= draw(st.sampled_from([0, -1, 0.5, 0.999, 1.001, 2, 10, 1e6]))
        elif kind == "replace":
            parent[where[-1]] = value()
        elif kind == "delete":
            del parent[where[-1]]
        elif kind == "add-key" and isinstance(parent[where[-1]], dict):
            parent[where[-1]][draw(st.text(min_size=1, max_size=12))] = value()
        elif kind == "truncate" and isinstance(parent[where[-1]], list | str):
            parent[where[-1]] = parent[where[-1]][: draw(st.integers(0, 2))]
        else:
            parent[where[-1]] = value()
    return scenario


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(scenario=near_valid_scenarios(), as_preset=st.booleans())
@pytest.mark.usefixtures("ids")
def test_near_valid_scenarios_never_cause_a_server_error_nor_a_half_run(
    client: Any, module_settings: Settings, scenario: dict[str, Any], as_preset: bool
) -> None:
    """Mutated presets: a 4xx problem that stores no run, or a 202 whose run reads back whole."""
    body: dict[str, Any]
    if as_preset:  # the same mutations as overrides of the preset they came from
        body = {"preset": "gg-free-spin", "overrides": {k: v for k, v in scenario.items() if k != "name"}}
    else:
        body = {"scenario": scenario}
    content = json.dumps(body).encode()
    checked = client.post("/v1/scenarios/validate", content=content, headers=JSON)
    assert checked.status_code < 500, checked.text
    before = _run_rows(module_settings)
    r = client.post("/v1/runs", content=content, headers=JSON)
    assert r.status_code < 500, r.text
    event(f"POST /v1/runs -> {r.status_code}")  # --hypothesis-show-statistics: both branches are taken
    after = _run_rows(module_settings)
    if r.status_code >= 400:
        assert r.headers["content-type"].startswith("application/problem+json")
        problem = r.json()
        assert problem["status"] == r.status_code and problem["type"].startswith("/problems/") and problem["detail"]
        assert after == before, "a refused request stored a run"
        return
    assert r.status_code == 202, r.text
    assert after == before + 1
    run = client.get(r.headers["location"])
    assert run.status_code == 200 and run.json()["state"] == "queued"
    assert run.json()["scenario"]["duration_s"] > 0
    assert client.delete(r.headers["location"]).status_code == 204  # keep the queue of the module short


@settings(max_examples=200, deadline=None)
@given(scenario=near_valid_scenarios())
def test_the_scenario_schema_accepts_only_what_it_can_store_and_read_back(scenario: dict[str, Any]) -> None:
    """Validation either refuses with located errors or gives a scenario that is strict JSON and a fixed point."""
    from pydantic import ValidationError

    from schemas.scenario import Scenario

    try:
        model = Scenario.model_validate(scenario)
    except ValidationError as exc:
        assert exc.errors() and all(isinstance(e["loc"], tuple) for e in exc.errors())
        return
    stored = json.dumps(model.model_dump(mode="json"), allow_nan=False)  # as the run row keeps it
    again = Scenario.model_validate(json.loads(stored))
    assert again == model
    assert json.dumps(again.model_dump(mode="json"), allow_nan=False) == stored


def test_a_too_deeply_nested_value_is_named_so_with_a_short_path(client: Any) -> None:
    r = client.request("POST", "/v1/runs", **_override("name", _nested(900)))
    (error,) = assert_problem(r, 422, "validation-error")["errors"]
    assert error["type"] == "recursion_loop" and error["msg"].startswith("nested too deeply")
    from service.kit.validation import MAX_REPORTED_DEPTH

    assert error["loc"][:3] == ["body", "overrides", "name"] and len(error["loc"]) == 1 + MAX_REPORTED_DEPTH
