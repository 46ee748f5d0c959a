"""The sweeps resource: request shapes, the members' CSV as records, wait() and its progress."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import httpx
import pytest
from sdk_helpers import Router, Script, async_client, ok, problem, run_async, sync_client
from spinaxis_client import AsyncSweep, NotFoundError, Sweep, WaitTimeoutError

SWEEP_ID = "swp_01jf3v5k9q2w8x7y6z5a4b3c2d"
SWEEP = f"/v1/sweeps/{SWEEP_ID}"


def sweep_doc(state: str = "queued", done: int = 0, count: int = 4, **extra: Any) -> dict[str, Any]:
    """A sweep document as the service sends it."""
    doc: dict[str, Any] = {
        "id": SWEEP_ID,
        "name": "altitudes",
        "kind": "grid",
        "seed": None,
        "state": state,
        "count": count,
        "completed": done,
        "failed": 0,
        "cancelled": 0,
        "queued": count - done,
        "running": 0,
        "progress": done / count,
        "created_at": "2026-01-01T00:00:00Z",
        "cancel_requested": False,
        "links": {
            "self": SWEEP,
            "runs": f"/v1/runs?sweep_id={SWEEP_ID}",
            "runs_csv": f"{SWEEP}/runs.csv",
            "cancel": f"{SWEEP}/cancel",
        },  # fmt: skip
        "aggregates": {},
    }
    doc.update(extra)
    return doc


# One metric's statistics over the members that succeeded (one member: every figure is its value).
STATS = {"count": 1, "min": 3.0, "max": 3.0, "mean": 3.0, "p5": 3.0, "p50": 3.0, "p90": 3.0, "p95": 3.0}

CSV = (
    "index,run_id,state,initial.spin_rate_rpm,orbit.altitude_m,spacecraft.inertia_kg_m2,pulses_total,final_error_deg\r\n"
    '0,run_a,succeeded,0.1,350000.0,"[100.0, 110.0, 150.0]",12,0.25\r\n'
    '1,run_b,failed,0.12,350000.0,"[100.0, 110.0, 150.0]",,\r\n'
)


def test_create_a_grid_from_a_mapping_and_a_monte_carlo_as_the_api_takes_it() -> None:
    script = Script(ok(sweep_doc(), status=202, headers={"Location": SWEEP}))
    client, _ = sync_client(script)
    sweep = client.sweeps.create(
        preset="gg-free-spin",
        overrides={"duration_s": 300},
        grid={"orbit.altitude_m": (3.5e5, 4.0e5), "initial.spin_rate_rpm": [0.1, 0.12]},
        name="altitudes",
    )
    assert isinstance(sweep, Sweep) and sweep.id == SWEEP_ID and sweep.count == 4 and not sweep.done
    mc = {"count": 3, "seed": 42, "dispersions": [{"path": "spacecraft.inertia_kg_m2", "kind": "normal",
                                                   "sigma": 0.01, "relative": True, "per_axis": True}]}  # fmt: skip
    client.sweeps.create({"name": "mine", "duration_s": 60.0}, monte_carlo=mc)
    first, second = script.bodies()
    assert first == {
        "preset": "gg-free-spin",
        "name": "altitudes",
        "overrides": {"duration_s": 300},
        "grid": [
            {"path": "orbit.altitude_m", "values": [3.5e5, 4.0e5]},
            {"path": "initial.spin_rate_rpm", "values": [0.1, 0.12]},
        ],
    }
    assert second == {"scenario": {"name": "mine", "duration_s": 60.0}, "monte_carlo": mc}
    assert [(r.method, r.url.path) for r in script.requests] == [("POST", "/v1/sweeps")] * 2
    # Every create carries its own Idempotency-Key.
    keys = script.header("Idempotency-Key")
    assert all(keys) and keys[0] != keys[1]


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"grid": {"a": [1]}}, "exactly one of a scenario or preset"),
        ({"preset": "p", "scenario": {"x": 1}, "grid": {"a": [1]}}, "exactly one of a scenario or preset"),
        ({"preset": "p"}, "exactly one of grid"),
        ({"preset": "p", "grid": {"a": [1]}, "monte_carlo": {"count": 1}}, "exactly one of grid"),
    ],
)
def test_create_needs_one_base_and_one_kind_of_sweep(kwargs: dict[str, Any], message: str) -> None:
    client, _ = sync_client(Script(ok(sweep_doc())))
    with pytest.raises(TypeError, match=message):
        client.sweeps.create(**kwargs)


def test_a_retried_create_sends_the_same_key_and_gets_one_sweep() -> None:
    script = Script(problem(503, "database-unavailable"), ok(sweep_doc(), status=202))
    client, sleeps = sync_client(script, max_retries=2)
    sweep = client.sweeps.create(preset="gg-free-spin", grid={"orbit.altitude_m": [4e5]}, idempotency_key="mine")
    assert sweep.id == SWEEP_ID and len(sleeps) == 1
    assert script.header("Idempotency-Key") == ["mine", "mine"]


def test_members_as_records_dataframe_csv_and_a_file(tmp_path: Path) -> None:
    router = Router({("GET", f"{SWEEP}/runs.csv"): lambda _: httpx.Response(200, text=CSV)})
    client, _ = sync_client(router)
    records = client.sweeps.members(SWEEP_ID)
    assert records == [
        {"index": 0, "run_id": "run_a", "state": "succeeded", "initial.spin_rate_rpm": 0.1,
         "orbit.altitude_m": 350000.0, "spacecraft.inertia_kg_m2": [100.0, 110.0, 150.0], "pulses_total": 12,
         "final_error_deg": 0.25},
        {"index": 1, "run_id": "run_b", "state": "failed", "initial.spin_rate_rpm": 0.12,
         "orbit.altitude_m": 350000.0, "spacecraft.inertia_kg_m2": [100.0, 110.0, 150.0], "pulses_total": None,
         "final_error_deg": None},
    ]  # fmt: skip
    assert client.sweeps.members(SWEEP_ID, as_="csv") == CSV
    saved = client.sweeps.download_members(SWEEP_ID, tmp_path / "members.csv")
    assert saved.read_bytes() == CSV.encode()
    with pytest.raises(ValueError, match="as_ must be"):
        client.sweeps.members(SWEEP_ID, as_="series")  # type: ignore[arg-type]
    pd = pytest.importorskip("pandas", reason="the pandas extra is not installed")
    frame = client.sweeps.members(SWEEP_ID, as_="dataframe")
    assert isinstance(frame, pd.DataFrame) and frame.index.tolist() == [0, 1]
    assert frame.loc[0, "run_id"] == "run_a" and frame.loc[1, "final_error_deg"] != frame.loc[1, "final_error_deg"]


def test_wait_polls_until_every_member_finished_and_updates_the_object() -> None:
    polls = [sweep_doc("queued"), sweep_doc("running", 2), sweep_doc("failed", 3, failed=1, queued=0)]
    routes = {
        ("POST", "/v1/sweeps"): Script(ok(sweep_doc(), status=202)),
        ("GET", SWEEP): Script(*[ok(d) for d in polls]),
    }
    client, sleeps = sync_client(Router(routes))
    sweep = client.sweeps.create(preset="gg-free-spin", grid={"orbit.altitude_m": [4e5]})
    seen: list[tuple[str, float]] = []
    assert sweep.wait(poll_interval=0.5, progress=lambda s: seen.append((s.state, s.progress))) is sweep
    # A failed member does not raise: the sweep is done, its counts say what happened.
    assert sweep.done and sweep.state == "failed" and (sweep.completed, sweep.failed) == (3, 1)
    assert seen == [("queued", 0.0), ("running", 0.5), ("failed", 0.75)] and sleeps == [0.5, 0.5]


def test_wait_gives_up_after_its_timeout_with_the_last_state(monkeypatch: pytest.MonkeyPatch) -> None:
    import spinaxis_client._polling as polling

    clock = iter([0.0, 0.4, 1.2, 5.0])
    monkeypatch.setattr(polling.time, "monotonic", lambda: next(clock))
    client, sleeps = sync_client(Script(ok(sweep_doc("running", 1))))
    with pytest.raises(WaitTimeoutError) as info:
        client.sweeps.wait(SWEEP_ID, timeout=1.0, poll_interval=0.5)
    assert isinstance(info.value.run, Sweep) and info.value.run.completed == 1
    assert str(info.value) == f"sweep {SWEEP_ID} still running (25%) after 1 s" and sleeps == [0.5]


def test_wait_shows_a_text_progress_line(capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:
    import builtins

    real_import = builtins.__import__

    def no_tqdm(name: str, *args: Any, **kwargs: Any) -> Any:
        if name.startswith("tqdm"):
            raise ImportError(name)
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_tqdm)
    client, _ = sync_client(Script(ok(sweep_doc("running", 2)), ok(sweep_doc("succeeded", 4))))
    client.sweeps.wait(SWEEP_ID, progress=True)
    err = capsys.readouterr().err
    assert SWEEP_ID in err and "50% running" in err and "100% succeeded" in err


def test_get_list_and_cancel_paths() -> None:
    routes = {
        ("GET", SWEEP): Script(ok(sweep_doc("running", 1, aggregates={"pulses_total": STATS}))),
        ("GET", "/v1/sweeps"): Script(ok({"sweeps": [{k: v for k, v in sweep_doc().items() if k != "aggregates"}]})),
        ("POST", f"{SWEEP}/cancel"): Script(ok(sweep_doc("cancelled", 1, cancelled=3, cancel_requested=True))),
    }
    router = Router(routes)
    client, _ = sync_client(router)
    sweep = client.sweeps.get(SWEEP_ID)
    assert sweep.aggregates is not None and sweep.aggregates["pulses_total"].model_dump() == STATS
    listed = client.sweeps.list(page_size=10)
    assert [s.id for s in listed] == [SWEEP_ID] and listed.items[0].aggregates is None
    assert router.requests[-1].url.params["page_size"] == "10" and not listed.has_next_page()
    assert sweep.cancel() is sweep and sweep.state == "cancelled" and sweep.cancelled == 3
    assert sweep.refresh().state == "running"  # the scripted GET again
    with pytest.raises(ValueError, match="expected a sweep id"):
        client.sweeps.get("")


def test_sweeps_list_pages_on_and_runs_list_filters_by_sweep() -> None:
    def sweeps_page(request: httpx.Request) -> httpx.Response:
        token = request.url.params.get("page_token")
        ids = {None: ["swp_c", "swp_b"], "tok1": ["swp_a"]}[token]
        docs = [{**sweep_doc(), "id": i} for i in ids]
        return ok({"sweeps": docs, "next_page_token": "tok1" if token is None else ""})

    runs_page = Script(ok({"runs": [], "next_page_token": ""}))
    router = Router({("GET", "/v1/sweeps"): sweeps_page, ("GET", "/v1/runs"): runs_page})
    client, _ = sync_client(router)
    page = client.sweeps.list(page_size=2)
    assert [s.id for s in page.items] == ["swp_c", "swp_b"] and page.has_next_page()
    assert [s.id for s in page] == ["swp_c", "swp_b", "swp_a"]
    assert [r.url.params.get("page_token") for r in router.requests] == [None, "tok1"]
    sweep = page.items[1]
    assert list(client.runs.list(sweep=sweep, state="succeeded")) == []
    params = router.requests[-1].url.params
    assert params["sweep_id"] == "swp_b" and params["state"] == "succeeded"
    client.runs.list(sweep="swp_a")
    assert router.requests[-1].url.params["sweep_id"] == "swp_a"
    client.runs.list()
    assert "sweep_id" not in router.requests[-1].url.params
    with pytest.raises(ValueError, match="expected a sweep id"):
        client.runs.list(sweep="")


def test_an_unknown_sweep_is_not_found() -> None:
    client, _ = sync_client(Script(problem(404, "not-found", "no sweep with id 'swp_x'")))
    with pytest.raises(NotFoundError, match="no sweep"):
        client.sweeps.get("swp_x")


def test_the_async_client_has_the_same_sweeps() -> None:
    routes = {
        ("POST", "/v1/sweeps"): Script(ok(sweep_doc(), status=202)),
        ("GET", SWEEP): Script(ok(sweep_doc("running", 2)), ok(sweep_doc("succeeded", 4))),
        ("GET", f"{SWEEP}/runs.csv"): lambda _: httpx.Response(200, text=CSV),
        ("GET", "/v1/sweeps"): Script(ok({"sweeps": [sweep_doc()]})),
        ("POST", f"{SWEEP}/cancel"): Script(ok(sweep_doc("succeeded", 4))),
    }

    async def go() -> None:
        client, sleeps = async_client(Router(routes))
        sweep = await client.sweeps.create(preset="gg-free-spin", grid={"orbit.altitude_m": [4e5]})
        assert isinstance(sweep, AsyncSweep)
        assert await sweep.wait(poll_interval=0.25) is sweep and sweep.state == "succeeded" and sleeps == [0.25]
        rows = await sweep.members()
        assert [r["run_id"] for r in rows] == ["run_a", "run_b"]
        assert [s.id for s in (await client.sweeps.list()).items] == [SWEEP_ID]
        assert [s.id async for s in client.sweeps.list()] == [SWEEP_ID]
        assert (await sweep.cancel()).state == "succeeded"
        body = json.loads(client_requests(routes)[0].content)
        assert body["grid"] == [{"path": "orbit.altitude_m", "values": [4e5]}]

    run_async(go())


def client_requests(routes: dict[tuple[str, str], Any]) -> list[httpx.Request]:
    script = routes[("POST", "/v1/sweeps")]
    assert isinstance(script, Script)
    return script.requests


def test_extra_body_sends_request_members_the_client_has_no_argument_for() -> None:
    from sdk_helpers import Script, ok, sync_client

    script = Script(ok(sweep_doc(), 202))
    client, _ = sync_client(script)
    client.sweeps.create(preset="gg-free-spin", grid={"orbit.altitude_m": [3.5e5]}, extra_body={"on_invalid": "skip"})
    assert script.bodies() == [{"preset": "gg-free-spin", "grid": [{"path": "orbit.altitude_m", "values": [3.5e5]}],
                                "on_invalid": "skip"}]  # fmt: skip
