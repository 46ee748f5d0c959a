"""Sweep members run together in one task: each stored as if run alone; wall-time limits of runs."""

from __future__ import annotations

import json
from typing import Any

import pytest
import sqlalchemy as sa

from engine.run import simulate
from schemas.scenario import Scenario
from service.jobs.local import LocalQueue
from service.jobs.process import WorkerContext, process_run
from service.jobs.queue import Job
from service.storage.db import Database
from service.storage.models import run_attempts, runs, telemetry_chunks
from service.storage.results import json_safe
from service.storage.telemetry import chunk_rows
from tests.service.conftest import SHORT, make_settings

SWEEP = {
    "name": "batch",
    "preset": "celestial-scan",
    "overrides": {"duration_s": 400.0},
    "monte_carlo": {
        "count": 5,
        "seed": 7,
        "dispersions": [
            {"path": "spacecraft.inertia_kg_m2", "kind": "normal", "sigma": 0.01, "relative": True, "per_axis": True},
            {"path": "initial.transverse_rates_deg_s", "kind": "uniform", "low": -0.01, "high": 0.01, "per_axis": True},
        ],  # fmt: skip
    },
}


def _app(db_url: str, **overrides: Any) -> tuple[Any, Database, Any]:
    from fastapi.testclient import TestClient

    from service.api.app import create_app

    settings = make_settings(db_url, **overrides)
    return TestClient(create_app(settings, require_workers=False)), Database(db_url), settings


def _members(db: Database, sweep_id: str) -> list[dict[str, Any]]:
    with db.read() as conn:
        rows = conn.execute(sa.select(runs).where(runs.c.sweep_id == sweep_id).order_by(runs.c.member_index))
        return [dict(r) for r in rows.mappings()]


def _next(db: Database, settings: Any) -> tuple[str | None, Job]:
    queue = LocalQueue(db)
    job = queue.reserve(0.01)
    assert job is not None, "no queued run"
    return process_run(WorkerContext(db=db, settings=settings, worker_id="w-batch", queue=queue), job), job


def test_one_task_runs_the_queued_members_and_each_is_stored_as_if_alone(db_url: str) -> None:
    client, db, settings = _app(db_url)
    with client:
        sweep_id = client.post("/v1/sweeps", json=SWEEP).json()["id"]
        outcome, first = _next(db, settings)
        assert outcome == "succeeded"
        members = _members(db, sweep_id)
        assert [m["state"] for m in members] == ["succeeded"] * 5  # one task ran all five
        assert len({m["worker_id"] for m in members}) == 1
        with db.read() as conn:
            attempts = conn.execute(sa.select(run_attempts.c.run_id, run_attempts.c.outcome)).all()
            assert sorted(attempts) == sorted((m["id"], "succeeded") for m in members)  # one attempt each
            for m in members:
                # Bit for bit what a plain single run of the member's stored scenario records.
                alone = simulate(Scenario.model_validate(m["scenario"]))
                assert alone.status == "succeeded"
                want = {
                    (r["channel"], r["chunk"]): r["data"]
                    for r in chunk_rows(m["id"], alone.telemetry, settings.telemetry_chunk_samples)
                }
                got = conn.execute(
                    sa.select(telemetry_chunks.c.channel, telemetry_chunks.c.chunk, telemetry_chunks.c.data).where(
                        telemetry_chunks.c.run_id == m["id"]
                    )
                ).all()
                assert {(c, k): bytes(d) for c, k, d in got} == want
                metrics = client.get(f"/v1/runs/{m['id']}/metrics").json()["metrics"]
                expected = json.loads(json.dumps(json_safe(alone.metrics)))
                for d in (metrics, expected):
                    d.pop("loop_wall_s")  # wall time, the one field that differs between runs
                assert metrics == expected
        # The messages of the siblings still arrive (a broker delivers each); they find nothing to do.
        for m in members:
            if m["id"] != first.run_id:
                assert process_run(WorkerContext(db=db, settings=settings, worker_id="w2", queue=LocalQueue(db)),
                                   Job(m["id"], 1)) is None  # fmt: skip
        doc = client.get(f"/v1/sweeps/{sweep_id}").json()
        assert doc["state"] == "succeeded" and doc["completed"] == 5
    db.dispose()


def test_the_batch_size_setting_bounds_the_members_of_one_task(db_url: str) -> None:
    client, db, settings = _app(db_url, sweep_batch_members=2)
    with client:
        sweep_id = client.post("/v1/sweeps", json=SWEEP).json()["id"]
        done = []
        for _ in range(3):
            assert _next(db, settings)[0] == "succeeded"
            done.append(sum(m["state"] == "succeeded" for m in _members(db, sweep_id)))
        assert done == [2, 4, 5]
    db.dispose()


def test_a_plain_run_is_never_batched_with_a_sweep(db_url: str) -> None:
    client, db, settings = _app(db_url)
    with client:
        run_id = client.post("/v1/runs", json=SHORT).json()["id"]
        sweep_id = client.post("/v1/sweeps", json=SWEEP).json()["id"]
        assert _next(db, settings)[0] == "succeeded"
        assert client.get(f"/v1/runs/{run_id}").json()["state"] == "succeeded"
        assert {m["state"] for m in _members(db, sweep_id)} == {"queued"}
    db.dispose()


@pytest.mark.parametrize("sweep", [False, True], ids=["run", "sweep"])
def test_a_run_over_its_wall_time_limit_fails_with_a_clear_problem(db_url: str, sweep: bool) -> None:
    client, db, settings = _app(db_url, run_time_limit_base_s=1e-6, run_time_limit_per_sim_s=0.0)
    with client:
        if sweep:
            ids = [m["id"] for m in _members(db, client.post("/v1/sweeps", json=SWEEP).json()["id"])]
        else:
            ids = [client.post("/v1/runs", json={"preset": "celestial-scan"}).json()["id"]]
        assert _next(db, settings)[0] == "failed"
        for run_id in ids:
            doc = client.get(f"/v1/runs/{run_id}").json()
            assert doc["state"] == "failed"
            assert doc["error"]["type"].endswith("/time-limit-exceeded")
            assert "wall-time limit of 1e-06 s" in doc["error"]["detail"]
            assert client.get(f"/v1/runs/{run_id}/metrics").status_code == 409  # nothing half-stored
        # The worker function is not harmed: the next run (with a sane limit) succeeds.
        settings_ok = make_settings(db_url)
        client.post("/v1/runs", json=SHORT)
        assert _next(db, settings_ok)[0] == "succeeded"
    db.dispose()


GRID = {
    "name": "durations",
    "preset": "celestial-scan",
    "grid": [{"path": "duration_s", "values": [400.0, 400.0, 4000.0, 400.0]}],
}


def test_siblings_are_claimed_while_their_own_buffers_fit_the_budget(db_url: str) -> None:
    from engine.setup import buffer_bytes_for

    small, large = buffer_bytes_for(400.0, 0.05, 1.0), buffer_bytes_for(4000.0, 0.05, 1.0)
    assert large > 4 * small
    # room for three small members (twice over each), not for the large third member behind them
    client, db, settings = _app(db_url, sweep_batch_bytes=2 * small * 3 + small)
    with client:
        sweep_id = client.post("/v1/sweeps", json=GRID).json()["id"]
        assert _next(db, settings)[0] == "succeeded"
        assert [m["state"] for m in _members(db, sweep_id)] == ["succeeded", "succeeded", "queued", "queued"]
    db.dispose()


def test_a_batch_that_raises_is_rerun_member_by_member_and_only_the_bad_one_fails(
    db_url: str, monkeypatch: Any
) -> None:
    """The batch yields its first member, then raises: that member is kept, the rest run alone."""
    import engine.batch
    import engine.run

    real = engine.run.simulate
    alone: list[float] = []

    def broken_batch(scenarios: Any, **_k: Any) -> Any:
        yield real(scenarios[0])
        raise RuntimeError("batch kernel broke")

    def one_bad(scenario: Any, **kwargs: Any) -> Any:
        alone.append(scenario.duration_s)
        if scenario.duration_s == 4000.0:
            raise ValueError("this member cannot run")
        return real(scenario, **kwargs)

    monkeypatch.setattr(engine.batch, "simulate_each", broken_batch)
    monkeypatch.setattr(engine.run, "simulate", one_bad)
    client, db, settings = _app(db_url)
    with client:
        sweep_id = client.post("/v1/sweeps", json=GRID).json()["id"]
        assert _next(db, settings)[0] == "succeeded"
        members = _members(db, sweep_id)
        assert [m["state"] for m in members] == ["succeeded", "succeeded", "failed", "succeeded"]
        assert members[2]["error"]["type"].endswith("/engine-error")
        assert "ValueError: this member cannot run" in members[2]["error"]["detail"]
        assert len(alone) == 3 and 4000.0 in alone  # the first member was not run again
    db.dispose()


def test_a_member_that_cannot_be_stored_is_requeued_and_the_others_are_stored(db_url: str, monkeypatch: Any) -> None:
    from service.jobs import process as worker

    real = worker._store

    def refuse_third(ctx: Any, claim: Any, *args: Any) -> bool:
        if claim.scenario["duration_s"] == 4000.0:
            raise RuntimeError("storage refused")
        return bool(real(ctx, claim, *args))

    monkeypatch.setattr(worker, "_store", refuse_third)
    client, db, settings = _app(db_url)
    with client:
        sweep_id = client.post("/v1/sweeps", json=GRID).json()["id"]
        assert _next(db, settings)[0] == "succeeded"
        members = _members(db, sweep_id)
        assert [m["state"] for m in members] == ["succeeded", "succeeded", "queued", "succeeded"]
        assert members[2]["lost_attempts"] == 1 and not members[2]["results_stored"]
    db.dispose()


class _Messages:
    """A queue that records what a broker would be sent: single jobs, and groups in one message."""

    def __init__(self) -> None:
        self.single: list[Job] = []
        self.groups: list[list[Job]] = []

    def enqueue(self, job: Job) -> None:
        self.single.append(job)

    def enqueue_group(self, jobs: list[Job]) -> None:
        self.groups.append(jobs)


def _app_with(db_url: str, queue: Any, **overrides: Any) -> tuple[Any, Database, Any]:
    from fastapi.testclient import TestClient

    from service.api.app import create_app

    settings = make_settings(db_url, **overrides)
    return TestClient(create_app(settings, queue=queue, require_workers=False)), Database(db_url), settings


def test_a_new_sweep_is_one_message_per_group_and_a_group_runs_exactly_its_members(db_url: str) -> None:
    sent = _Messages()
    client, db, settings = _app_with(db_url, sent, sweep_batch_members=2)
    with client:
        sweep_id = client.post("/v1/sweeps", json=SWEEP).json()["id"]
        ids = [m["id"] for m in _members(db, sweep_id)]
        assert sent.groups == [[Job(ids[0], 1), Job(ids[1], 1)], [Job(ids[2], 1), Job(ids[3], 1)]]
        assert sent.single == [Job(ids[4], 1)]  # a group of one is a plain message
        ctx = WorkerContext(db=db, settings=settings, worker_id="w-group", queue=LocalQueue(db))
        lead, *rest = sent.groups[1]
        assert process_run(ctx, lead, rest) == "succeeded"
        # Its own members, and no queued sibling: those have messages of their own.
        assert [m["state"] for m in _members(db, sweep_id)] == ["queued", "queued", "succeeded", "succeeded", "queued"]
        assert process_run(ctx, lead, rest) is None  # the message delivered again: nothing left to claim
        # A group whose lead is no longer queued still runs the others.
        assert client.post(f"/v1/runs/{ids[0]}/cancel").status_code == 200
        lead, *rest = sent.groups[0]
        assert process_run(ctx, lead, rest) == "succeeded"
        states = [m["state"] for m in _members(db, sweep_id)]
        assert states == ["cancelled", "succeeded", "succeeded", "succeeded", "queued"]
        with db.read() as conn:
            attempts = conn.execute(sa.select(run_attempts.c.run_id, run_attempts.c.outcome)).all()
        assert sorted(attempts) == sorted((i, "succeeded") for i in ids[1:4])  # one attempt each
    db.dispose()


def test_message_groups_follow_the_budget_a_worker_claims_by(db_url: str) -> None:
    from engine.setup import buffer_bytes_for

    small = buffer_bytes_for(400.0, 0.05, 1.0)
    sent = _Messages()
    client, db, _ = _app_with(db_url, sent, sweep_batch_bytes=2 * small * 3 + small)  # as in the sibling test
    with client:
        ids = [m["id"] for m in _members(db, client.post("/v1/sweeps", json=GRID).json()["id"])]
        assert sent.groups == [[Job(ids[0], 1), Job(ids[1], 1)]]
        assert sent.single == [Job(ids[2], 1), Job(ids[3], 1)]  # the large member alone, then the last
    db.dispose()
