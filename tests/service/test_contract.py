"""The API answers what its schemas say: every response validates against its model, invalid input is refused.

Regression tests of the bugs fuzzing found (each failed on the code before its fix): an empty
``channels=`` and ``type=false`` / ``type=0.42`` accepted, ``"grid": []`` answered 500, and a sweep
that accepted a member the worker then failed.
"""

from __future__ import annotations

import csv
import io
from typing import Any

import pytest
from pydantic import TypeAdapter

from schemas.api import Run, RunEvents, RunList, RunMetrics, ServiceRoot, TelemetrySeries
from schemas.sweeps import Sweep, SweepList
from tests.service.conftest import assert_problem

SHORT = {"preset": "gg-free-spin", "overrides": {"duration_s": 300.0}}

# benchmarks/scale_montecarlo.py's dispersion: its member 262 breaks the triangle inequality.
INERTIA_1PCT: dict[str, Any] = {
    "preset": "celestial-scan",
    "overrides": {"duration_s": 60.0},
    "monte_carlo": {
        "count": 270,
        "seed": 2026,
        "dispersions": [
            {"path": "spacecraft.inertia_kg_m2", "kind": "normal", "sigma": 0.01, "relative": True, "per_axis": True}
        ],
    },
}


def _finished_run(client: Any, run_inline: Any) -> str:
    run_id = client.post("/v1/runs", json=SHORT).json()["id"]
    assert run_inline() == "succeeded"
    return str(run_id)


def _issue_locs(body: dict[str, Any]) -> list[str]:
    return [".".join(str(p) for p in issue["loc"]) for issue in body["errors"]]


# --- every document through its model ------------------------------------------------------------


def test_run_documents_validate_and_the_fast_read_is_the_general_one(client: Any, run_inline: Any) -> None:
    run_id = _finished_run(client, run_inline)
    got = client.get(f"/v1/runs/{run_id}").json()
    run = Run.model_validate(got)
    assert run.scenario is not None and run.scenario.duration_s == 300.0
    listed = RunList.model_validate(client.get("/v1/runs").json()).runs
    assert [r.id for r in listed] == [run_id]
    # The list's document is the same run, without its scenario.
    assert listed[0].model_dump(exclude={"scenario"}) == run.model_dump(exclude={"scenario"})
    assert listed[0].scenario is None
    metrics = RunMetrics.model_validate(client.get(f"/v1/runs/{run_id}/metrics").json()).metrics
    assert metrics.duration_s == 300.0 and metrics.model_extra == {}
    events = RunEvents.model_validate(client.get(f"/v1/runs/{run_id}/events").json())
    assert events.run_id == run_id
    series = TelemetrySeries.model_validate(client.get(f"/v1/runs/{run_id}/telemetry?channels=omega_z").json())
    assert [c.unit for c in series.channels] == ["deg/s"] and series.channels[0].column == "omega_z_deg_s"


def test_the_channel_catalog_serves_ucum_units(client: Any) -> None:
    from schemas.telemetry import CHANNELS

    channels = client.get("/v1/telemetry/channels").json()["channels"]
    assert [(c["name"], c["unit"], c["column"]) for c in channels] == [(c.name, c.ucum, c.column) for c in CHANNELS]
    assert {c["name"]: c["unit"] for c in channels}["torque_gg_x"] == "N.m"


def test_root_answers_api_clients_with_links_and_browsers_with_the_dashboard(client: Any) -> None:
    root = ServiceRoot.model_validate(client.get("/").json())
    assert root.docs == "/v1/docs" and root.openapi == "/v1/openapi.json" and root.api == "/v1"
    page = client.get(root.dashboard)
    assert page.status_code == 200 and page.headers["content-type"].startswith("text/html")
    assert client.get("/", headers={"accept": "text/html"}).headers["content-type"].startswith("text/html")
    assert client.get(root.docs).status_code == 200


# --- refused inputs ------------------------------------------------------------------------------


@pytest.mark.parametrize("query", ["channels=", "channels=,", "channels=delta_x,,delta_y", "channels=nope"])
def test_telemetry_refuses_empty_and_unknown_channel_names(client: Any, run_inline: Any, query: str) -> None:
    run_id = _finished_run(client, run_inline)
    body = assert_problem(client.get(f"/v1/runs/{run_id}/telemetry?{query}"), 422, "validation-error")
    assert any(loc.startswith("query.channels") for loc in _issue_locs(body)), body


@pytest.mark.parametrize("value", ["false", "0.42", "", "pulse"])
def test_events_refuse_a_type_that_is_no_event_type(client: Any, run_inline: Any, value: str) -> None:
    run_id = _finished_run(client, run_inline)
    body = assert_problem(client.get(f"/v1/runs/{run_id}/events?type={value}"), 422, "validation-error")
    assert any(loc.startswith("query.type") for loc in _issue_locs(body)), body
    ok = client.get(f"/v1/runs/{run_id}/events?type=mode_change&type=thruster_pulse")
    assert ok.status_code == 200 and {e["type"] for e in ok.json()["events"]} <= {"mode_change", "thruster_pulse"}


def test_runs_refuse_an_unknown_state(client: Any) -> None:
    body = assert_problem(client.get("/v1/runs?state=done"), 422, "validation-error")
    assert any(loc.startswith("query.state") for loc in _issue_locs(body)), body
    assert client.get("/v1/runs?state=queued&state=failed").status_code == 200


def test_an_empty_grid_is_a_422_not_a_500(client: Any) -> None:
    response = client.post("/v1/sweeps", json={"preset": "gg-free-spin", "grid": []})
    body = assert_problem(response, 422, "validation-error")
    assert any(loc.startswith("body.grid") for loc in _issue_locs(body)), body


@pytest.mark.parametrize(
    ("body", "field"),
    [
        ({"grid": [{"path": "duration_s", "values": [10]}]}, "body"),
        ({"preset": "gg-free-spin"}, "body"),
        ({"preset": "gg-free-spin", "grid": [{"path": "duration_s", "values": [10]}], "invalid_members": "redraw"},
         "body"),
    ],
)  # fmt: skip
def test_sweep_cross_field_rules_are_422s_naming_the_body(client: Any, body: dict[str, Any], field: str) -> None:
    problem = assert_problem(client.post("/v1/sweeps", json=body), 422, "validation-error")
    assert any(loc.startswith(field) for loc in _issue_locs(problem)), problem


# --- invalid sweep members -----------------------------------------------------------------------


def test_an_invalid_member_is_refused_by_default_naming_it_and_the_rule(client: Any) -> None:
    body = assert_problem(client.post("/v1/sweeps", json=INERTIA_1PCT), 422, "validation-error")
    issues = body["errors"]
    assert [i["loc"] for i in issues] == [["body", "monte_carlo", "members", 262]]
    assert "triangle inequality" in issues[0]["msg"] and "spacecraft.inertia_kg_m2" in issues[0]["msg"]
    assert client.get("/v1/sweeps").json()["sweeps"] == []  # nothing stored


def test_skip_leaves_the_invalid_member_out_and_says_so(client: Any) -> None:
    response = client.post("/v1/sweeps", json={**INERTIA_1PCT, "invalid_members": "skip"})
    assert response.status_code == 202, response.text
    sweep = Sweep.model_validate(response.json())
    assert sweep.count == 269 and sweep.skipped == 1 and sweep.queued == 269
    assert [m.index for m in sweep.skipped_members] == [262]
    assert "triangle inequality" in sweep.skipped_members[0].reason
    rows = list(csv.DictReader(io.StringIO(client.get(f"/v1/sweeps/{sweep.id}/runs.csv").text)))
    indices = [int(r["index"]) for r in rows]
    assert len(indices) == 269 and 262 not in indices and indices == sorted(indices)
    again = Sweep.model_validate(client.get(f"/v1/sweeps/{sweep.id}").json())
    assert again.skipped == 1 and again.skipped_members == sweep.skipped_members


def test_redraw_replaces_the_invalid_member_from_its_seed(client: Any) -> None:
    response = client.post("/v1/sweeps", json={**INERTIA_1PCT, "invalid_members": "redraw"})
    assert response.status_code == 202, response.text
    sweep = Sweep.model_validate(response.json())
    assert sweep.count == 270 and sweep.skipped == 0 and sweep.queued == 270
    rows = {int(r["index"]): r for r in csv.DictReader(io.StringIO(client.get(f"/v1/sweeps/{sweep.id}/runs.csv").text))}
    assert int(rows[262]["redraws"]) >= 1 and rows[261]["redraws"] == "0"
    member = Run.model_validate(client.get(f"/v1/runs/{rows[262]['run_id']}").json())
    assert member.scenario is not None
    a, b, c = sorted(member.scenario.spacecraft.inertia_kg_m2)
    assert c <= a + b


# --- a sweep's outcome ---------------------------------------------------------------------------

# Member 0 diverges at once (a body rate above 1e-6 deg/s is divergence), member 1 runs.
HALF_FAILING: dict[str, Any] = {
    "preset": "gg-free-spin",
    "overrides": {"duration_s": 120.0},
    "grid": [{"path": "max_rate_deg_s", "values": [1e-6, 10.0]}],
}


def _drain(client: Any, run_inline: Any, sweep_id: str) -> Sweep:
    while client.get(f"/v1/sweeps/{sweep_id}").json()["queued"]:
        run_inline()
    return Sweep.model_validate(client.get(f"/v1/sweeps/{sweep_id}").json())


def test_a_sweep_with_a_failed_member_succeeds_and_says_why_the_member_failed(client: Any, run_inline: Any) -> None:
    sweep_id = client.post("/v1/sweeps", json=HALF_FAILING).json()["id"]
    sweep = _drain(client, run_inline, sweep_id)
    assert sweep.state == "succeeded" and sweep.completed == 1 and sweep.failed == 1
    assert [(f.type, f.count, f.members) for f in sweep.failures] == [("/problems/numerical-divergence", 1, [0])]
    listed = SweepList.model_validate(client.get("/v1/sweeps").json()).sweeps
    assert listed[0].failures == sweep.failures and listed[0].aggregates is None


def test_a_sweep_whose_every_member_failed_is_failed(client: Any, run_inline: Any) -> None:
    body = {**HALF_FAILING, "grid": [{"path": "max_rate_deg_s", "values": [1e-6, 2e-6]}]}
    sweep = _drain(client, run_inline, client.post("/v1/sweeps", json=body).json()["id"])
    assert sweep.state == "failed" and sweep.completed == 0 and sweep.failed == 2
    assert sweep.failures[0].count == 2 and sweep.failures[0].members == [0, 1]


def test_the_sweep_documents_validate(client: Any) -> None:
    body = {"preset": "gg-free-spin", "grid": [{"path": "duration_s", "values": [60]}]}
    created = client.post("/v1/sweeps", json=body)
    sweep = Sweep.model_validate(created.json())
    assert sweep.links.runs == f"/v1/runs?sweep_id={sweep.id}"
    cancelled = Sweep.model_validate(client.post(f"/v1/sweeps/{sweep.id}/cancel").json())
    assert cancelled.state == "cancelled" and cancelled.cancelled == 1
    TypeAdapter(SweepList).validate_python(client.get("/v1/sweeps").json())
