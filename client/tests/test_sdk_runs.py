"""The runs resource: request shapes, auto-pagination, telemetry formats, wait() and its progress."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import httpx
import pydantic
import pytest
import spinaxis_client._polling as polling
from sdk_helpers import (
    RUN_ID,
    Router,
    Script,
    async_client,
    metrics_doc,
    ok,
    problem,
    run_async,
    run_doc,
    series_doc,
    sync_client,
)
from spinaxis_client import (
    AsyncRun,
    NotFoundError,
    Run,
    RunCancelledError,
    RunFailedError,
    RunNotFinishedError,
    TelemetrySeries,
    WaitTimeoutError,
)

RUN = f"/v1/runs/{RUN_ID}"


# --- create ---------------------------------------------------------------------------------------


def test_create_from_a_preset_with_overrides() -> None:
    script = Script(ok(run_doc(), status=202, headers={"Location": RUN}))
    client, _ = sync_client(script)
    run = client.runs.create(preset="gg-free-spin", overrides={"duration_s": 600})
    assert isinstance(run, Run) and run.state == "queued"
    request = script.requests[0]
    assert (request.method, request.url.path) == ("POST", "/v1/runs")
    assert json.loads(request.content) == {"preset": "gg-free-spin", "overrides": {"duration_s": 600}}


def test_create_from_a_scenario_dict_or_model() -> None:
    class Scenario(pydantic.BaseModel):
        name: str
        duration_s: float

    script = Script(ok(run_doc(), status=202))
    client, _ = sync_client(script)
    client.runs.create({"name": "mine", "duration_s": 60.0})
    client.runs.create(Scenario(name="model", duration_s=30.0), overrides={"seed": 3})
    assert script.bodies() == [
        {"scenario": {"name": "mine", "duration_s": 60.0}},
        {"scenario": {"name": "model", "duration_s": 30.0}, "overrides": {"seed": 3}},
    ]


@pytest.mark.parametrize("kwargs", [{}, {"scenario": {"duration_s": 1}, "preset": "gg-free-spin"}])
def test_create_needs_exactly_one_source(kwargs: dict[str, Any]) -> None:
    client, _ = sync_client(Script(ok(run_doc())))
    with pytest.raises(TypeError, match="exactly one"):
        client.runs.create(**kwargs)


def test_create_refuses_a_scenario_of_another_type() -> None:
    client, _ = sync_client(Script(ok(run_doc())))
    with pytest.raises(TypeError):
        client.runs.create(42)


# --- get, cancel, delete, metrics -----------------------------------------------------------------


def test_get_cancel_delete_metrics_paths() -> None:
    router = Router(
        {
            ("GET", RUN): lambda r: ok(run_doc(state="running", progress=0.25)),
            ("POST", f"{RUN}/cancel"): lambda r: ok(run_doc(state="running", cancel_requested=True), status=202),
            ("DELETE", RUN): lambda r: httpx.Response(204),
            ("GET", f"{RUN}/metrics"): lambda r: ok({"run_id": RUN_ID, "metrics": metrics_doc()}),
        }
    )
    client, _ = sync_client(router)
    run = client.runs.get(RUN_ID)
    assert run.progress == 0.25 and run.sim_time_s == 150.0
    run.cancel()
    assert run.cancel_requested  # updated in place
    assert client.runs.metrics(run)["final_pointing_error_deg"] == 1.5
    client.runs.delete(RUN_ID)
    assert [(r.method, r.url.path) for r in router.requests] == [
        ("GET", RUN),
        ("POST", f"{RUN}/cancel"),
        ("GET", f"{RUN}/metrics"),
        ("DELETE", RUN),
    ]


def test_run_ids_are_escaped_in_paths() -> None:
    script = Script(problem(404, "not-found"))
    client, _ = sync_client(script)
    with pytest.raises(NotFoundError):
        client.runs.get("../presets")
    assert script.requests[0].url.raw_path == b"/v1/runs/..%2Fpresets"


def test_an_unbound_run_says_how_to_get_a_bound_one() -> None:
    run = Run.model_validate(run_doc())
    with pytest.raises(RuntimeError, match="client.runs.get"):
        run.refresh()


# --- pagination -----------------------------------------------------------------------------------


def _paged_runs(pages: list[list[str]]) -> Router:
    def handler(request: httpx.Request) -> httpx.Response:
        token = request.url.params.get("page_token")
        index = int(token.removeprefix("tok")) if token else 0
        next_token = f"tok{index + 1}" if index + 1 < len(pages) else ""
        return ok({"runs": [run_doc(run_id=i) for i in pages[index]], "next_page_token": next_token})

    return Router({("GET", "/v1/runs"): handler})


def test_list_iterates_over_every_page() -> None:
    router = _paged_runs([["run_a", "run_b"], ["run_c", "run_d"], ["run_e"]])
    client, _ = sync_client(router)
    page = client.runs.list(state=["succeeded", "failed"], page_size=2)
    assert [r.id for r in page.items] == ["run_a", "run_b"] and page.has_next_page()
    assert [r.id for r in page] == ["run_a", "run_b", "run_c", "run_d", "run_e"]
    params = [r.url.params for r in router.requests]
    assert [p.get("page_token") for p in params] == [None, "tok1", "tok2"]  # the first page is not fetched again
    assert all(p.get_list("state") == ["succeeded", "failed"] and p["page_size"] == "2" for p in params)


def test_pages_one_by_one() -> None:
    client, _ = sync_client(_paged_runs([["run_a"], ["run_b"]]))
    pages = list(client.runs.list().iter_pages())
    assert [[r.id for r in p.items] for p in pages] == [["run_a"], ["run_b"]]
    assert not pages[-1].has_next_page()
    with pytest.raises(RuntimeError, match="last page"):
        pages[-1].get_next_page()
    listed = client.runs.list().items[0]
    assert isinstance(listed, Run) and listed._runs is not None  # bound: listed runs have methods


def test_events_iterate_over_every_page() -> None:
    def handler(request: httpx.Request) -> httpx.Response:
        token = request.url.params.get("page_token")
        if not token:
            events = [{"t_s": 0.0, "type": "mode", "mode": "scan"}]
            return ok({"run_id": RUN_ID, "events": events, "next_page_token": "p2"})
        return ok({"run_id": RUN_ID, "events": [{"t_s": 5.0, "type": "pulse"}], "next_page_token": ""})

    router = Router({("GET", f"{RUN}/events"): handler})
    client, _ = sync_client(router)
    events = list(client.runs.events(RUN_ID, type="mode,pulse", start_s=0.0, page_size=1))
    assert [(e.t_s, e.type) for e in events] == [(0.0, "mode"), (5.0, "pulse")]
    assert events[0].mode == "scan"  # type: ignore[attr-defined]
    assert router.requests[0].url.params.get_list("type") == ["mode", "pulse"]


def test_async_list_is_awaitable_and_async_iterable() -> None:
    client, _ = async_client(_paged_runs([["run_a", "run_b"], ["run_c"]]))

    async def go() -> None:
        first = await client.runs.list(page_size=2)
        assert [r.id for r in first.items] == ["run_a", "run_b"]
        assert [r.id async for r in client.runs.list(page_size=2)] == ["run_a", "run_b", "run_c"]
        pages = [p async for p in first.iter_pages()]
        assert len(pages) == 2 and isinstance(pages[1].items[0], AsyncRun)

    run_async(go())


# --- telemetry ------------------------------------------------------------------------------------


def _telemetry_router(csv_text: str = "t_s,delta_x_deg\n0.0,0.0\n1.0,nan\n") -> Router:
    def handler(request: httpx.Request) -> httpx.Response:
        if request.url.params["format"] == "csv":
            return httpx.Response(200, text=csv_text, headers={"content-type": "text/csv; charset=utf-8"})
        return ok(series_doc())

    return Router({("GET", f"{RUN}/telemetry"): handler})


def test_telemetry_as_series_and_records() -> None:
    router = _telemetry_router()
    client, _ = sync_client(router)
    series = client.runs.telemetry(RUN_ID, ["delta_x", "delta_y"], start_s=0.0, end_s=2.0, max_points=100)
    assert isinstance(series, TelemetrySeries)
    assert series.units == {"t": "s", "delta_x": "deg", "delta_y": "deg"}
    params = router.requests[0].url.params
    assert params.get_list("channels") == ["delta_x", "delta_y"]
    assert (params["format"], params["start_s"], params["end_s"], params["max_points"]) == ("json", "0.0", "2.0", "100")
    records = client.runs.telemetry(RUN_ID, "delta_x,delta_y", as_="records")
    assert records == [
        {"t": 0.0, "delta_x": 0.0, "delta_y": 0.0},
        {"t": 1.0, "delta_x": None, "delta_y": None},
        {"t": 2.0, "delta_x": 2.0, "delta_y": 4.0},
    ]


def test_telemetry_as_a_dataframe() -> None:
    pd = pytest.importorskip("pandas", reason="the pandas extra is not installed")
    client, _ = sync_client(_telemetry_router())
    frame = client.runs.telemetry(RUN_ID, as_="dataframe")
    assert isinstance(frame, pd.DataFrame)
    assert frame.index.name == "t" and list(frame.index) == [0.0, 1.0, 2.0]
    assert list(frame.columns) == ["delta_x", "delta_y"]
    assert frame["delta_y"].iloc[2] == 4.0 and pd.isna(frame["delta_x"].iloc[1])
    assert frame.attrs["units"]["delta_x"] == "deg" and frame.attrs["run_id"] == RUN_ID


def test_telemetry_as_csv_and_to_a_file(tmp_path: Path) -> None:
    router = _telemetry_router()
    client, _ = sync_client(router)
    assert client.runs.telemetry(RUN_ID, as_="csv") == "t_s,delta_x_deg\n0.0,0.0\n1.0,nan\n"
    target = client.runs.download_telemetry(RUN_ID, tmp_path / "run.csv", channels=["delta_x"])
    assert target.read_text() == "t_s,delta_x_deg\n0.0,0.0\n1.0,nan\n"
    assert router.requests[-1].url.params["format"] == "csv"


def test_telemetry_refuses_an_unknown_format_before_sending() -> None:
    router = _telemetry_router()
    client, _ = sync_client(router)
    with pytest.raises(ValueError, match="as_"):
        client.runs.telemetry(RUN_ID, as_="parquet")  # type: ignore[call-overload]
    assert router.requests == []


def test_telemetry_of_an_unfinished_run_raises_run_not_finished() -> None:
    script = Script(problem(409, "run-not-finished", "run is running (40%)", headers={"Retry-After": "1"}))
    client, _ = sync_client(script)
    with pytest.raises(RunNotFinishedError):
        client.runs.telemetry(RUN_ID)
    assert len(script.requests) == 1


def test_async_telemetry_formats(tmp_path: Path) -> None:
    client, _ = async_client(_telemetry_router())

    async def go() -> None:
        series = await client.runs.telemetry(RUN_ID)
        assert series.points == 3
        assert (await client.runs.telemetry(RUN_ID, as_="records"))[2]["delta_y"] == 4.0
        assert (await client.runs.telemetry(RUN_ID, as_="csv")).startswith("t_s,")
        path = await client.runs.download_telemetry(RUN_ID, tmp_path / "a.csv")
        assert path.read_text().startswith("t_s,delta_x_deg")

    run_async(go())


# --- wait -----------------------------------------------------------------------------------------


def _states(*docs: dict[str, Any]) -> Script:
    return Script(*(ok(d) for d in docs))


def test_wait_polls_until_done_and_reports_progress() -> None:
    script = _states(
        run_doc(state="queued"),
        run_doc(state="running", progress=0.4),
        run_doc(state="running", progress=0.8),
        run_doc(state="succeeded", progress=1.0),
    )
    client, sleeps = sync_client(script)
    seen: list[tuple[str, float]] = []
    run = client.runs.wait(RUN_ID, poll_interval=0.5, progress=lambda r: seen.append((r.state, r.progress)))
    assert run.succeeded and run.done
    assert seen == [("queued", 0.0), ("running", 0.4), ("running", 0.8), ("succeeded", 1.0)]
    assert sleeps == [0.5, 0.5, 0.5]


def test_run_wait_updates_the_run_in_place() -> None:
    script = Script(
        ok(run_doc(), status=202),
        ok(run_doc(state="running", progress=0.5)),
        ok(run_doc(state="succeeded", progress=1)),
    )
    client, _ = sync_client(script)
    run = client.runs.create(preset="gg-free-spin")
    assert run.wait(poll_interval=0) is run
    assert run.state == "succeeded" and run.progress == 1.0


def test_wait_raises_run_failed_with_the_runs_problem() -> None:
    error = {"type": "/problems/numerical-divergence", "title": "Numerical divergence", "detail": "rate > 0.5 deg/s"}
    client, _ = sync_client(_states(run_doc(state="running"), run_doc(state="failed", error=error)))
    run = client.runs.get(RUN_ID)
    with pytest.raises(RunFailedError) as info:
        run.wait(poll_interval=0)
    assert info.value.problem is not None and info.value.problem.type == "/problems/numerical-divergence"
    assert "rate > 0.5 deg/s" in str(info.value)
    assert run.state == "failed"  # the run object saw the final state too


def test_wait_raises_run_cancelled_unless_asked_not_to() -> None:
    client, _ = sync_client(_states(run_doc(state="cancelled")))
    with pytest.raises(RunCancelledError):
        client.runs.wait(RUN_ID)
    assert client.runs.wait(RUN_ID, raise_on_failure=False).state == "cancelled"


def test_wait_times_out_with_the_last_state(monkeypatch: pytest.MonkeyPatch) -> None:
    clock = [100.0]
    monkeypatch.setattr(polling.time, "monotonic", lambda: clock[0])
    client, sleeps = sync_client(_states(run_doc(state="running", progress=0.3)))

    def advance(seconds: float) -> None:
        sleeps.append(seconds)
        clock[0] += seconds

    client._sleep = advance  # type: ignore[method-assign]
    with pytest.raises(WaitTimeoutError) as info:
        client.runs.wait(RUN_ID, timeout=2.5, poll_interval=1.0)
    assert isinstance(info.value, TimeoutError)
    assert info.value.run.progress == 0.3
    assert sleeps == [1.0, 1.0, 0.5]


def test_wait_shows_a_tqdm_bar(capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("tqdm", reason="the tqdm extra is not installed")
    client, _ = sync_client(_states(run_doc(state="running", progress=0.5), run_doc(state="succeeded", progress=1.0)))
    client.runs.wait(RUN_ID, poll_interval=0, progress=True)
    err = capsys.readouterr().err
    assert RUN_ID in err and "100%" in err and "succeeded" in err


def test_wait_shows_a_text_bar_without_tqdm(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "tqdm.auto", None)  # import fails as if tqdm were not installed
    client, _ = sync_client(_states(run_doc(state="running", progress=0.5), run_doc(state="succeeded", progress=1.0)))
    client.runs.wait(RUN_ID, poll_interval=0, progress=True)
    err = capsys.readouterr().err
    assert "[" + "#" * 15 + "-" * 15 + "]  50% running" in err
    assert "[" + "#" * 30 + "] 100% succeeded" in err and err.endswith("\n")


def test_async_wait_and_create_and_wait() -> None:
    script = Script(
        ok(run_doc(), status=202),
        ok(run_doc(state="running", progress=0.5)),
        ok(run_doc(state="succeeded", progress=1.0)),
    )
    client, sleeps = async_client(script)

    async def go() -> AsyncRun:
        return await client.runs.create_and_wait(preset="gg-free-spin", poll_interval=0.2)

    run = run_async(go())
    assert isinstance(run, AsyncRun) and run.succeeded
    assert sleeps == [0.2]


def test_async_wait_raises_run_failed() -> None:
    client, _ = async_client(_states(run_doc(state="failed", error={"type": "/problems/engine-error", "title": "E"})))

    async def go() -> None:
        run = await client.runs.get(RUN_ID)
        with pytest.raises(RunFailedError):
            await run.wait()

    run_async(go())
