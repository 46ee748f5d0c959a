"""Every limit of the service answers a problem that names what to change: body size (declared or
chunked), simulated duration, control steps, telemetry samples, sweep size, queued runs per owner."""

from __future__ import annotations

import socket
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from service.kit.auth import create_key
from service.storage.db import Database
from tests.service.conftest import SHORT, assert_problem, make_settings

GRID: dict[str, Any] = {
    "preset": "gg-free-spin",
    "overrides": {"duration_s": 60.0},
    "grid": [{"path": "orbit.altitude_m", "values": [3.5e5, 4.0e5]}],
}


@pytest.fixture
def limited(db_url: str) -> Iterator[Any]:
    """The app with small limits (and no workers: runs stay queued)."""
    from fastapi.testclient import TestClient

    from service.api.app import create_app

    settings = make_settings(
        db_url,
        max_request_bytes=4096,
        max_steps=240_000,  # gg-free-spin as it is: 12000 s / 0.05 s
        max_telemetry_samples=20_000,
        max_sweep_members=3,
        max_queued_runs_per_owner=2,
        queue_full_retry_after_s=7,
    )
    with TestClient(create_app(settings, require_workers=False)) as c:
        yield c


def _padded(size: int) -> bytes:
    """A valid run request of about ``size`` bytes (the padding is a long scenario description)."""
    head = b'{"preset": "gg-free-spin", "overrides": {"duration_s": 60.0, "description": "'
    tail = b'"}}'
    return head + b"x" * max(0, size - len(head) - len(tail)) + tail


def _chunks(body: bytes, size: int = 1000) -> Iterator[bytes]:
    for i in range(0, len(body), size):
        yield body[i : i + size]


JSON = {"Content-Type": "application/json"}


@pytest.mark.parametrize("path", ["/v1/runs", "/v1/sweeps", "/v1/scenarios/validate"])
def test_a_body_over_the_limit_is_refused_by_its_content_length(limited: Any, path: str) -> None:
    body = assert_problem(limited.post(path, content=_padded(5000), headers=JSON), 413, "request-too-large")
    assert "4096" in body["detail"]


def test_a_chunked_body_over_the_limit_is_refused_while_it_streams(limited: Any) -> None:
    """No Content-Length to check up front: the body is counted as it arrives."""
    sent: list[int] = []

    def stream() -> Iterator[bytes]:
        for chunk in _chunks(_padded(50_000)):
            sent.append(len(chunk))
            yield chunk

    response = limited.post("/v1/runs", content=stream(), headers=JSON)
    assert_problem(response, 413, "request-too-large")
    assert response.request.headers.get("transfer-encoding") == "chunked"
    assert "content-length" not in response.request.headers
    under = limited.post("/v1/runs", content=_chunks(_padded(3000)), headers=JSON)
    assert under.status_code == 202, under.text
    assert limited.get("/v1/runs").json()["runs"][0]["id"] == under.json()["id"]


def test_a_chunked_body_over_the_limit_is_refused_by_the_real_server(tmp_path: Path, databases: Any) -> None:
    """The same through uvicorn, with a hand-written HTTP/1.1 chunked request."""
    from tests.service.test_serve import serve, stop

    with serve(databases.new(migrated=False), 0, tmp_path, SPINAXIS_MAX_REQUEST_BYTES="4096") as (client, process):
        body = _padded(10_000)
        request = (
            b"POST /v1/runs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
            b"Transfer-Encoding: chunked\r\nConnection: close\r\n\r\n"
        )
        for chunk in _chunks(body):
            request += f"{len(chunk):x}\r\n".encode() + chunk + b"\r\n"
        request += b"0\r\n\r\n"
        with socket.create_connection((client.base_url.host, client.base_url.port), timeout=10) as sock:
            sock.sendall(request)
            answer = b""
            while data := sock.recv(65536):
                answer += data
        head, _, payload = answer.partition(b"\r\n\r\n")
        assert head.startswith(b"HTTP/1.1 413"), head
        assert b"application/problem+json" in head and b"/problems/request-too-large" in payload
        assert client.get("/v1/runs").json()["runs"] == []
        stop(process)


def test_simulated_duration_over_the_limit_names_the_field(client: Any) -> None:
    from engine.presets import get_preset

    scenario = {**get_preset("gg-free-spin"), "duration_s": 6e6}  # the schema allows 1e7
    body = assert_problem(client.post("/v1/runs", json={"scenario": scenario}), 422, "limit-exceeded")
    assert body["errors"][0]["loc"] == ["body", "scenario", "duration_s"]
    body = assert_problem(client.post("/v1/runs", json={"preset": "gg-free-spin", "overrides": {"duration_s": 6e6}}),
                          422, "limit-exceeded")  # fmt: skip
    assert body["errors"][0]["loc"] == ["body", "overrides", "duration_s"]


def test_control_steps_over_the_limit_name_the_field(limited: Any) -> None:
    assert limited.post("/v1/scenarios/validate", json={"preset": "gg-free-spin"}).status_code == 200  # 240000 steps
    finer = {"preset": "gg-free-spin", "overrides": {"control.control_period_s": 0.025}}
    body = assert_problem(limited.post("/v1/runs", json=finer), 422, "limit-exceeded")
    assert body["errors"][0]["loc"] == ["body", "overrides", "control.control_period_s"]
    assert "480000 control steps" in body["detail"] and "240000" in body["detail"]
    longer = {"preset": "gg-free-spin", "overrides": {"duration_s": 12500.0, "control.control_period_s": 0.05}}
    body = assert_problem(limited.post("/v1/scenarios/validate", json=longer), 422, "limit-exceeded")
    assert body["errors"][0]["loc"] == ["body", "overrides", "duration_s"]
    member = {**GRID, "overrides": {"duration_s": 60.0},
              "grid": [{"path": "control.control_period_s", "values": [0.05, 0.0001]}]}  # fmt: skip
    body = assert_problem(limited.post("/v1/sweeps", json={**member, "overrides": {"duration_s": 12000.0}}), 422,
                          "limit-exceeded")  # fmt: skip
    assert "member 1" in body["detail"] and "control steps" in body["detail"]
    assert limited.get("/v1/runs").json()["runs"] == []


def test_telemetry_samples_over_the_limit_name_the_field(limited: Any) -> None:
    dense = {"preset": "gg-free-spin", "overrides": {"duration_s": 12000.0, "telemetry.sample_interval_s": 0.5}}
    body = assert_problem(limited.post("/v1/runs", json=dense), 422, "limit-exceeded")
    assert (
        body["errors"][0]["loc"] == ["body", "overrides", "duration_s"] and "24001 telemetry samples" in body["detail"]
    )
    only_interval = {"preset": "gg-free-spin", "overrides": {"telemetry.sample_interval_s": 0.5}}
    body = assert_problem(limited.post("/v1/runs", json=only_interval), 422, "limit-exceeded")
    assert body["errors"][0]["loc"] == ["body", "overrides", "telemetry.sample_interval_s"]


def test_a_sweep_over_the_member_limit_names_the_field(limited: Any) -> None:
    big = {**GRID, "grid": [{"path": "orbit.altitude_m", "values": [3.5e5, 4.0e5, 4.5e5, 5e5]}]}
    body = assert_problem(limited.post("/v1/sweeps", json=big), 422, "limit-exceeded")
    assert body["errors"][0]["loc"] == ["body", "grid"] and "at most 3" in body["detail"]
    mc = {"preset": "gg-free-spin", "overrides": {"duration_s": 60.0},
          "monte_carlo": {"count": 3, "seed": 1, "dispersions": [
              {"path": "orbit.altitude_m", "kind": "uniform", "low": 3.5e5, "high": 4e5}]}}  # fmt: skip
    # 3 members are allowed in a sweep but never fit under 2 queued runs: no wait helps, so 422, not 429.
    body = assert_problem(limited.post("/v1/sweeps", json=mc), 422, "limit-exceeded")
    assert body["errors"][0]["loc"] == ["body", "monte_carlo", "count"] and "2 queued runs" in body["detail"]


def _queue_full(response: Any) -> dict[str, Any]:
    body = assert_problem(response, 429, "too-many-queued-runs")
    assert response.headers["retry-after"] == "7"
    assert body["queued"] == 2 and body["limit"] == 2
    return body


def test_queued_runs_per_owner_are_limited_with_retry_after(limited: Any) -> None:
    """Open mode: everyone is one owner. The refused request does not consume its Idempotency-Key."""
    first = limited.post("/v1/runs", json=SHORT).json()["id"]
    limited.post("/v1/runs", json=SHORT)
    key = {"Idempotency-Key": "after-the-429"}
    _queue_full(limited.post("/v1/runs", json=SHORT, headers=key))
    _queue_full(limited.post("/v1/sweeps", json={**GRID, "grid": [{"path": "orbit.altitude_m", "values": [4e5]}]}))
    assert len(limited.get("/v1/runs").json()["runs"]) == 2
    assert limited.post(f"/v1/runs/{first}/cancel").json()["state"] == "cancelled"  # room for one
    again = limited.post("/v1/runs", json=SHORT, headers=key)
    assert again.status_code == 202 and "idempotent-replayed" not in again.headers
    _queue_full(limited.post("/v1/runs", json=SHORT))


def test_the_queue_limit_is_per_owner(limited: Any, settings: Any) -> None:
    db = Database(settings.database_url)
    keys = {who: {"Authorization": f"Bearer {create_key(db, who)[1]}"} for who in ("a", "b")}
    db.dispose()
    assert limited.post("/v1/sweeps", json=GRID, headers=keys["a"]).status_code == 202  # 2 queued members
    _queue_full(limited.post("/v1/runs", json=SHORT, headers=keys["a"]))
    _queue_full(limited.post("/v1/sweeps", json=GRID, headers=keys["a"]))
    assert limited.post("/v1/runs", json=SHORT, headers=keys["b"]).status_code == 202
    body = assert_problem(limited.post("/v1/sweeps", json=GRID, headers=keys["b"]), 429, "too-many-queued-runs")
    assert body["queued"] == 1 and "adds 2" in body["detail"]
