"""``with_raw_response``: the status and headers of a call's response, and ``.parse()`` for its value."""

from __future__ import annotations

import pytest
from sdk_helpers import RUN_ID, Script, async_client, ok, problem, run_async, run_doc, sync_client
from spinaxis_client import APIResponse, AsyncRun, NotFoundError, Run


def test_get_returns_the_response_and_parses_to_the_run() -> None:
    client, _ = sync_client(Script(ok(run_doc(state="running"), headers={"retry-after": "2", "x-request-id": "r1"})))
    raw = client.runs.with_raw_response.get(RUN_ID)
    assert isinstance(raw, APIResponse)
    assert raw.status_code == 200 and raw.headers["x-request-id"] == "r1" and raw.headers["retry-after"] == "2"
    assert raw.url.path == f"/v1/runs/{RUN_ID}" and raw.json()["state"] == "running"
    run = raw.parse()
    assert isinstance(run, Run) and run.id == RUN_ID and run.state == "running"
    assert run.refresh().state == "running"  # bound to the client, as client.runs.get's


def test_create_shows_the_202_and_its_location() -> None:
    location = {"location": f"/v1/runs/{RUN_ID}"}
    client, _ = sync_client(Script(ok(run_doc(), 202, headers=location)))
    raw = client.runs.with_raw_response.create(preset="gg-free-spin")
    assert (raw.status_code, raw.headers["location"]) == (202, f"/v1/runs/{RUN_ID}")
    assert raw.parse().state == "queued"


def test_a_retried_call_gives_the_response_that_succeeded() -> None:
    client, sleeps = sync_client(Script(problem(503, "unavailable"), ok(run_doc(), headers={"x-attempt": "2"})))
    raw = client.runs.with_raw_response.get(RUN_ID)
    assert raw.headers["x-attempt"] == "2" and len(sleeps) == 1


def test_an_error_still_raises_its_typed_exception() -> None:
    client, _ = sync_client(Script(problem(404, "not-found", "no run")))
    with pytest.raises(NotFoundError):
        client.runs.with_raw_response.get(RUN_ID)


def test_every_resource_has_it_and_private_names_are_not_reachable() -> None:
    client, _ = sync_client(Script(ok({"presets": [{"name": "p", "scenario_name": "p", "description": "",
                                                     "duration_s": 1.0}]})))  # fmt: skip
    raw = client.presets.with_raw_response.list()
    assert raw.status_code == 200 and [p.name for p in raw.parse()] == ["p"]
    with pytest.raises(AttributeError):
        client.runs.with_raw_response._bind  # noqa: B018


def test_the_async_client_has_it_too() -> None:
    async def go() -> APIResponse[AsyncRun]:
        client, _ = async_client(Script(ok(run_doc(state="succeeded", progress=1.0), headers={"etag": "e1"})))
        return await client.runs.with_raw_response.get(RUN_ID)

    raw = run_async(go())
    assert raw.headers["etag"] == "e1" and isinstance(raw.parse(), AsyncRun) and raw.parse().done
