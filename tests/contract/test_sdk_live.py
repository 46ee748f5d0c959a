"""The SDK against a live ``spinaxis serve`` (real HTTP, two local workers, SQLite or PostgreSQL as the
session asks): whole lives of runs.

Short runs are ``gg-free-spin`` for 600 s (601 samples, well under a second of work); the long run
for cancellation is ``celestial-scan`` for 5e6 s with sparse telemetry (10+ s of work, cancelled
within a second).
"""

from __future__ import annotations

import asyncio
import csv
import io
import time
import uuid
from pathlib import Path
from typing import Any

import pytest
from spinaxis_client import (
    AsyncClient,
    Client,
    ConflictError,
    NotFoundError,
    Run,
    RunCancelledError,
    RunFailedError,
    RunNotFinishedError,
    TelemetrySeries,
    ValidationError,
)
from sqlalchemy import make_url

from tests.contract.conftest import CLIENT_DIR, SHORT_RUN, InProcess, long_run
from tests.live import LiveServer
from tests.service._backends import expected_dialect, stored_run_state

WAIT: dict[str, Any] = {"timeout": 120.0, "poll_interval": 0.1}


def _doc(value: Any) -> Any:
    """A scenario as JSON, whether the SDK gives it as a dict (untyped in the spec) or a typed model."""
    dump = getattr(value, "model_dump", None)
    return dump(mode="json") if callable(dump) else value


def _wait_until_running(run: Run, timeout_s: float = 60.0) -> None:
    deadline = time.monotonic() + timeout_s
    while run.refresh().state == "queued":
        assert time.monotonic() < deadline, "the long run never started"
        time.sleep(0.05)
    assert run.state == "running", run


def test_a_run_from_create_to_delete(sdk_client: Client, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    key = str(uuid.uuid4())
    run = sdk_client.runs.create(**SHORT_RUN, idempotency_key=key)
    assert run.state in ("queued", "running") and run.duration_s == 600.0
    assert sdk_client.runs.create(**SHORT_RUN, idempotency_key=key).id == run.id  # a replay, not a new run

    assert run.wait(**WAIT, progress=True) is run
    err = capsys.readouterr().err
    assert run.id in err and "100%" in err
    assert run.state == "succeeded" and run.progress == 1.0 and run.finished_at is not None
    assert run.telemetry_info is not None and run.telemetry_info.samples == 601
    assert run.scenario is not None and _doc(run.scenario)["duration_s"] == 600.0

    metrics = run.metrics()
    assert metrics.run_id == run.id and metrics["duration_s"] == 600.0 and metrics["samples"] == 601

    series = run.telemetry(["delta_x", "delta_y"])
    assert isinstance(series, TelemetrySeries)
    assert (series.points, series.decimated, len(series.t)) == (601, False, 601)
    assert series.t[0] == 0.0 and series.t[-1] == 600.0
    assert [c.name for c in series.channels] == ["delta_x", "delta_y"] and series.units["delta_x"] == "deg"

    records = run.telemetry("delta_x", start_s=100.0, end_s=200.0, as_="records")
    assert len(records) == 101 and records[0]["t"] == 100.0 and records[-1]["t"] == 200.0
    assert [r["delta_x"] for r in records] == series.data["delta_x"][100:201]

    text = run.telemetry(["delta_x", "delta_y"], as_="csv")
    rows = list(csv.reader(io.StringIO(text)))
    assert rows[0] == ["t_s", "delta_x_deg", "delta_y_deg"] and len(rows) == 602
    assert [float(r[1]) for r in rows[1:]] == pytest.approx(series.data["delta_x"], rel=0, abs=0)
    saved = run.download_telemetry(tmp_path / "run.csv", ["delta_x", "delta_y"])
    assert saved.read_text() == text

    decimated = run.telemetry("delta_x", max_points=50)
    assert decimated.decimated and 2 <= decimated.points <= 50 and decimated.source_points == 601
    assert max(v for v in decimated.data["delta_x"] if v is not None) == max(
        v for v in series.data["delta_x"] if v is not None
    )  # min/max decimation keeps the peak

    pd = pytest.importorskip("pandas", reason="the pandas extra is not installed")
    frame = run.telemetry(["delta_x", "delta_y"], as_="dataframe")
    assert isinstance(frame, pd.DataFrame) and frame.shape == (601, 2) and frame.index.name == "t"
    assert frame["delta_y"].tolist() == series.data["delta_y"]

    assert run.id in [r.id for r in sdk_client.runs.list(state="succeeded")]
    run.delete()
    with pytest.raises(NotFoundError):
        sdk_client.runs.get(run.id)
    with pytest.raises(NotFoundError):
        run.metrics()


def test_the_suite_stores_on_the_backend_it_was_asked_for(
    sdk_client: Client, sdk_server: LiveServer, inproc: InProcess
) -> None:
    """SPINAXIS_TEST_DATABASE chooses the store of the live server and the in-process app: a run
    the live server finished is a row of that database, read back there with its state."""
    for url in (sdk_server.database_url, str(inproc.settings.database_url)):
        assert make_url(url).get_backend_name() == expected_dialect(), url
    run = sdk_client.runs.create(**SHORT_RUN).wait(**WAIT)
    assert stored_run_state(sdk_server.database_url, run.id) == (expected_dialect(), "succeeded")


def test_events_and_runs_paginate(sdk_client: Client) -> None:
    scan = sdk_client.runs.create_and_wait(preset="celestial-scan", overrides={"duration_s": 3000}, **WAIT)
    everything = list(scan.events())
    paged = list(scan.events(page_size=5))
    assert len(everything) > 10 and paged == everything
    assert [e.t_s for e in everything] == sorted(e.t_s for e in everything)
    pulses = list(scan.events(type="thruster_pulse"))
    assert pulses and all(e.type == "thruster_pulse" for e in pulses)
    first = scan.events(page_size=5)
    assert len(first.items) == 5 and first.has_next_page()

    created = [sdk_client.runs.create(**SHORT_RUN) for _ in range(3)]
    listed = [r.id for r in sdk_client.runs.list(page_size=1)]
    assert len(listed) == len(set(listed))
    newest_first = [r.id for r in reversed(created)]
    assert [i for i in listed if i in newest_first] == newest_first
    for run in created:
        run.wait(**WAIT)


def test_cancelling_a_running_run(sdk_client: Client) -> None:
    run = sdk_client.runs.create(**long_run())
    _wait_until_running(run)
    with pytest.raises(RunNotFinishedError):
        run.telemetry()  # a 409 with Retry-After; not retried (the run has to finish first)
    run.cancel()
    assert run.cancel_requested and run.state in ("running", "cancelled")
    with pytest.raises(RunCancelledError) as info:
        run.wait(**WAIT)
    assert info.value.run.state == "cancelled" and run.state == "cancelled"
    with pytest.raises(ConflictError) as results:
        run.metrics()
    assert results.value.type == "/problems/results-unavailable"
    run.delete()
    with pytest.raises(NotFoundError):
        run.refresh()


def test_a_finished_run_cannot_be_cancelled(sdk_client: Client) -> None:
    run = sdk_client.runs.create_and_wait(**SHORT_RUN, **WAIT)
    started = time.monotonic()
    with pytest.raises(ConflictError) as info:
        run.cancel()
    assert info.value.type == "/problems/run-finished"
    assert time.monotonic() - started < 5.0  # refused at once, not retried


def test_a_diverging_run_raises_run_failed(sdk_client: Client) -> None:
    run = sdk_client.runs.create(preset="sun-acquisition", overrides={"max_rate_deg_s": 0.5})
    with pytest.raises(RunFailedError) as info:
        run.wait(**WAIT)
    assert info.value.problem is not None and info.value.problem.type == "/problems/numerical-divergence"
    assert "max_rate_deg_s" in str(info.value)
    assert run.state == "failed" and run.error is not None


def test_presets_scenarios_and_channels(sdk_client: Client) -> None:
    presets = {p.name: p for p in sdk_client.presets.list()}
    assert {"gg-free-spin", "celestial-scan"} <= set(presets)
    assert presets["celestial-scan"].duration_s == 12000.0
    scan = sdk_client.presets.get("celestial-scan")
    assert _doc(scan.scenario)["duration_s"] == 12000.0
    with pytest.raises(NotFoundError):
        sdk_client.presets.get("no-such-preset")
    checked = sdk_client.scenarios.validate(scan.scenario, overrides={"duration_s": 100})
    assert checked.valid and checked.telemetry_samples == 101
    with pytest.raises(ValidationError) as info:
        sdk_client.scenarios.validate(preset="gg-free-spin", overrides={"duration_s": -1})
    assert info.value.fields == ["overrides.duration_s"]
    channels = {c.name: c for c in sdk_client.channels.list()}
    assert channels["delta_x"].unit == "deg" and channels["delta_x"].column == "delta_x_deg"
    assert sdk_client.health().ok and sdk_client.readiness().ok


def test_an_async_run_from_create_to_delete(sdk_server: LiveServer, tmp_path: Path) -> None:
    async def go() -> None:
        async with AsyncClient(base_url=sdk_server.url, timeout=30.0) as client:
            run = await client.runs.create(**SHORT_RUN)
            seen: list[float] = []
            await run.wait(**WAIT, progress=lambda r: seen.append(r.progress))
            assert run.state == "succeeded" and seen[-1] == 1.0
            assert (await run.metrics())["samples"] == 601
            series = await run.telemetry(["delta_x"])
            records = await run.telemetry(["delta_x"], as_="records")
            text = await run.telemetry(["delta_x"], as_="csv")
            assert len(series.t) == len(records) == 601 == len(text.splitlines()) - 1
            path = await run.download_telemetry(tmp_path / "async.csv", ["delta_x"])
            assert path.read_text() == text
            assert [e.type async for e in run.events()] == ["mode_change"]
            assert run.id in [r.id async for r in client.runs.list(state="succeeded", page_size=2)]
            first_page = await client.runs.list(page_size=1)
            assert len(first_page.items) == 1
            presets = await client.presets.list()
            assert any(p.name == "celestial-scan" for p in presets)
            await run.delete()
            with pytest.raises(NotFoundError):
                await client.runs.get(run.id)

            long = await client.runs.create(**long_run())
            while (await long.refresh()).state == "queued":
                await asyncio.sleep(0.05)
            await long.cancel()
            with pytest.raises(RunCancelledError):
                await long.wait(**WAIT)
            await long.delete()

            failing = await client.runs.create(preset="sun-acquisition", overrides={"max_rate_deg_s": 0.5})
            with pytest.raises(RunFailedError):
                await failing.wait(**WAIT)

    asyncio.run(go())


def test_the_readme_quickstart_runs(sdk_server: LiveServer, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """client/README.md's quickstart, as written, against the live server (plotting to a PNG)."""
    pytest.importorskip("pandas", reason="the pandas extra is not installed")
    pytest.importorskip("matplotlib", reason="matplotlib is not installed")
    readme = (CLIENT_DIR / "README.md").read_text()
    quickstart = readme.split("## Quickstart", 1)[1].split("```python\n", 1)[1].split("```", 1)[0]
    assert 5 <= len(quickstart.strip().splitlines()) <= 10
    monkeypatch.setenv("SPINAXIS_URL", sdk_server.url)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    monkeypatch.chdir(tmp_path)
    namespace: dict[str, object] = {}
    exec(compile(quickstart, "client/README.md (quickstart)", "exec"), namespace)
    run = namespace["run"]
    assert isinstance(run, Run) and run.succeeded
    frame: Any = namespace["df"]
    assert list(frame.columns) == ["delta_x", "delta_y"] and len(frame) == 12001
    png = tmp_path / "delta.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000


GRID = {"orbit.altitude_m": [3.5e5, 4.0e5], "initial.spin_rate_rpm": [0.1, 0.12]}


def test_a_sweep_from_create_to_its_members(sdk_client: Client, tmp_path: Path) -> None:
    key = str(uuid.uuid4())
    sweep = sdk_client.sweeps.create(**SHORT_RUN, grid=GRID, name="altitudes", idempotency_key=key)
    assert (sweep.count, sweep.kind, sweep.name) == (4, "grid", "altitudes") and not sweep.done
    again = sdk_client.sweeps.create(**SHORT_RUN, grid=GRID, name="altitudes", idempotency_key=key)
    assert again.id == sweep.id  # a replay, not a second sweep
    assert sweep.wait(**WAIT) is sweep
    assert (sweep.state, sweep.completed, sweep.failed, sweep.progress) == ("succeeded", 4, 0, 1.0)

    rows = sweep.members()
    assert [r["index"] for r in rows] == [0, 1, 2, 3] and all(r["state"] == "succeeded" for r in rows)
    assert {(r["orbit.altitude_m"], r["initial.spin_rate_rpm"]) for r in rows} == {
        (a, w) for a in GRID["orbit.altitude_m"] for w in GRID["initial.spin_rate_rpm"]
    }
    member = sdk_client.runs.get(rows[3]["run_id"])
    assert (member.sweep_id, member.member_index, member.state) == (sweep.id, 3, "succeeded")
    assert member.scenario is not None
    assert _doc(member.scenario)["orbit"]["altitude_m"] == rows[3]["orbit.altitude_m"]
    assert member.metrics()["precession_rate_deg_per_hr"] == rows[3]["precession_rate_deg_per_hr"]
    # The aggregates are those of the members' own metrics.
    assert sweep.aggregates is not None
    for name in ("precession_rate_deg_per_hr", "spin_rate_mean_rpm"):
        values = [r[name] for r in rows]
        stats = sweep.aggregates[name]
        assert (stats.count, stats.min, stats.max) == (4.0, min(values), max(values))
    assert sweep.aggregates["duration_s"].min == sweep.aggregates["duration_s"].max == 600.0

    text = sweep.members(as_="csv")
    assert sweep.download_members(tmp_path / "members.csv").read_bytes() == text.encode()
    assert text.splitlines()[0].startswith("index,run_id,state,initial.spin_rate_rpm,orbit.altitude_m,")
    listed = sdk_client.sweeps.list().items
    assert listed[0].id == sweep.id and listed[0].aggregates is None
    members = list(sdk_client.runs.list(sweep=sweep, page_size=3))
    assert sorted(m.member_index for m in members) == list(range(4)) and {m.sweep_id for m in members} == {sweep.id}


def test_cancelling_a_sweep_cancels_its_queued_members(sdk_client: Client) -> None:
    rates = [0.1 + 0.001 * i for i in range(6)]
    sweep = sdk_client.sweeps.create(**long_run(), grid={"initial.spin_rate_rpm": rates})
    assert sweep.cancel() is sweep and sweep.cancel_requested
    sweep.wait(**WAIT)
    # Two workers took at most one member each before the cancel: the others never ran.
    assert sweep.state == "cancelled" and sweep.cancelled >= 4
    assert sweep.completed + sweep.cancelled + sweep.failed == 6
    states = [r["state"] for r in sweep.members()]
    assert states.count("cancelled") == sweep.cancelled and set(states) <= {"succeeded", "cancelled"}


def test_an_async_sweep(sdk_server: LiveServer) -> None:
    async def go() -> None:
        async with AsyncClient(base_url=sdk_server.url, timeout=30.0) as client:
            sweep = await client.sweeps.create_and_wait(
                **SHORT_RUN, monte_carlo={"count": 2, "seed": 7, "dispersions": [
                    {"path": "spacecraft.inertia_kg_m2", "kind": "normal", "sigma": 0.01, "relative": True,
                     "per_axis": True}]}, **WAIT,
            )  # fmt: skip
            assert (sweep.state, sweep.kind, sweep.seed, sweep.completed) == ("succeeded", "monte_carlo", 7, 2)
            rows = await sweep.members()
            inertias = [r["spacecraft.inertia_kg_m2"] for r in rows]
            assert all(isinstance(v, list) and len(v) == 3 for v in inertias) and inertias[0] != inertias[1]
            assert (await client.sweeps.get(sweep.id)).aggregates == sweep.aggregates

    asyncio.run(go())


def _spinaxis(args: list[str], env: dict[str, str], cwd: Path) -> Any:
    import os
    import subprocess
    import sys

    base = {k: v for k, v in os.environ.items() if k not in ("SPINAXIS_URL", "SPINAXIS_API_KEY")}
    return subprocess.run([sys.executable, "-m", "service.cli.main", *args], capture_output=True, text=True,
                          timeout=180, cwd=cwd, env={**base, **env})  # fmt: skip


def test_the_cli_sweep_finds_the_server_from_spinaxis_url(
    sdk_server: LiveServer, sdk_client: Client, tmp_path: Path
) -> None:
    """No --server: SPINAXIS_URL names the service; --json prints the final document that the API serves."""
    import json

    path = tmp_path / "sweep.json"
    path.write_text(json.dumps({"preset": "gg-free-spin", "overrides": {"duration_s": 100.0},
                                "grid": [{"path": "orbit.altitude_m", "values": [3.6e5, 3.7e5]}]}))  # fmt: skip
    done = _spinaxis(["sweep", str(path), "--wait", "--poll-s", "0.1", "--json", "--csv", "m.csv"],
                     {"SPINAXIS_URL": sdk_server.url}, tmp_path)  # fmt: skip
    assert done.returncode == 0, done.stderr
    doc = json.loads(done.stdout)
    served = sdk_client.sweeps.get(doc["id"])
    assert doc["state"] == served.state == "succeeded" and doc["completed"] == 2
    assert served.aggregates is not None
    assert doc["aggregates"] == {name: stats.model_dump(mode="json") for name, stats in served.aggregates.items()}
    assert (tmp_path / "m.csv").read_text() == sdk_client.sweeps.members(doc["id"], as_="csv")


def test_the_cli_sweep_says_every_invalid_field_and_sends_nothing(sdk_client: Client, tmp_path: Path) -> None:
    import json

    before = [s.id for s in sdk_client.sweeps.list(page_size=5)]
    path = tmp_path / "bad.json"
    path.write_text(json.dumps({"preset": "gg-free-spin", "overides": {"duration_s": 100.0},
                                "grid": [{"path": "orbit.altitude_m", "values": []}]}))  # fmt: skip
    done = _spinaxis(["sweep", str(path)], {"SPINAXIS_URL": str(sdk_client.base_url)}, tmp_path)
    assert done.returncode == 2 and done.stdout == ""
    lines = done.stderr.splitlines()
    assert len(lines) == 2, done.stderr
    assert all(line.startswith(f"spinaxis: error: {path}: not a valid sweep: ") for line in lines)
    assert any("overides" in line for line in lines) and any("grid.0.values" in line for line in lines)
    assert [s.id for s in sdk_client.sweeps.list(page_size=5)] == before


def test_a_typed_scenario_from_a_preset_runs_and_the_raw_response_shows_the_202(sdk_client: Client) -> None:
    from spinaxis_client import APIResponse
    from spinaxis_client.scenario import Scenario

    scenario = sdk_client.presets.scenario("gg-free-spin")
    assert isinstance(scenario, Scenario)
    scenario.duration_s = 120.0
    raw = sdk_client.runs.with_raw_response.create(scenario)
    assert isinstance(raw, APIResponse) and raw.status_code == 202
    run = raw.parse()
    assert raw.headers["location"] == f"/v1/runs/{run.id}"
    assert run.wait(**WAIT).succeeded and run.duration_s == 120.0
    assert run.scenario is not None and _doc(run.scenario)["spacecraft"] == _doc(scenario)["spacecraft"]

    scenario.duration_s = 120.3  # within the bounds, but off the 0.5 s step grid: the service's rule
    with pytest.raises(ValidationError) as info:
        sdk_client.runs.create(scenario)
    assert info.value.fields and all(f.startswith("scenario") for f in info.value.fields)
