"""/v1/sweeps: members are runs with their own resolved scenario; aggregates, CSV, cancel, refusals."""

from __future__ import annotations

import csv
import io
from collections.abc import Callable
from typing import Any

from tests.service.conftest import assert_problem

GRID: dict[str, Any] = {
    "name": "altitudes",
    "preset": "gg-free-spin",
    "overrides": {"duration_s": 300.0},
    "grid": [
        {"path": "orbit.altitude_m", "values": [3.5e5, 4.0e5]},
        {"path": "initial.spin_rate_rpm", "values": [0.1, 0.12]},
    ],
}

MC: dict[str, Any] = {
    "preset": "gg-free-spin",
    "overrides": {"duration_s": 300.0, "sensors.gyros.noise_deg_s": 0.001},
    "monte_carlo": {
        "count": 3,
        "seed": 42,
        "dispersions": [
            {"path": "spacecraft.inertia_kg_m2", "kind": "normal", "sigma": 0.002, "relative": True, "per_axis": True}
        ],  # fmt: skip
    },
}


def _drain(client: Any, run_inline: Callable[..., str | None], sweep_id: str) -> list[str]:
    """Run the sweep's queued members (a worker runs queued siblings with the one it claims); their states."""
    while client.get(f"/v1/sweeps/{sweep_id}").json()["queued"]:
        run_inline()
    rows = csv.DictReader(io.StringIO(client.get(f"/v1/sweeps/{sweep_id}/runs.csv").text))
    return [r["state"] for r in rows]


def test_a_grid_sweep_runs_every_member_and_aggregates(client: Any, run_inline: Any) -> None:
    response = client.post("/v1/sweeps", json=GRID)
    assert response.status_code == 202, response.text
    sweep = response.json()
    assert response.headers["Location"] == f"/v1/sweeps/{sweep['id']}"
    assert sweep["state"] == "queued" and sweep["count"] == 4 and sweep["completed"] == 0
    assert _drain(client, run_inline, sweep["id"]) == ["succeeded"] * 4
    doc = client.get(f"/v1/sweeps/{sweep['id']}").json()
    assert doc["state"] == "succeeded" and doc["completed"] == 4 and doc["failed"] == 0 and doc["progress"] == 1.0
    assert doc["aggregates"], doc
    for stats in doc["aggregates"].values():
        assert {"count", "min", "p5", "p50", "p90", "p95", "max", "mean"} <= set(stats)
        assert stats["min"] <= stats["p50"] <= stats["p90"] <= stats["max"]
    text = client.get(f"/v1/sweeps/{sweep['id']}/runs.csv").text
    rows = list(csv.DictReader(io.StringIO(text)))
    assert [r["index"] for r in rows] == ["0", "1", "2", "3"]
    assert {(r["orbit.altitude_m"], r["initial.spin_rate_rpm"]) for r in rows} == {
        ("350000.0", "0.1"),
        ("350000.0", "0.12"),
        ("400000.0", "0.1"),
        ("400000.0", "0.12"),
    }
    assert all(r["state"] == "succeeded" for r in rows)
    metric = next(iter(doc["aggregates"]))
    assert all(r[metric] != "" for r in rows)
    member = client.get(f"/v1/runs/{rows[3]['run_id']}").json()
    assert member["scenario"]["orbit"]["altitude_m"] == float(rows[3]["orbit.altitude_m"])
    listed = client.get("/v1/sweeps").json()["sweeps"]
    assert [s["id"] for s in listed] == [sweep["id"]]
    assert client.get("/dashboard/api/capabilities").json()["sweeps"] is True


def test_a_monte_carlo_member_reruns_bit_for_bit_as_a_plain_run(client: Any, run_inline: Any) -> None:
    sweep = client.post("/v1/sweeps", json=MC).json()
    assert sweep["queued"] == 3
    assert _drain(client, run_inline, sweep["id"]) == ["succeeded"] * 3
    rows = list(csv.DictReader(io.StringIO(client.get(f"/v1/sweeps/{sweep['id']}/runs.csv").text)))
    seeds = {r["seed"] for r in rows}
    assert len(seeds) == 3  # each member its own noise seed, from (sweep seed, index)
    member = client.get(f"/v1/runs/{rows[1]['run_id']}").json()
    again = client.post("/v1/runs", json={"scenario": member["scenario"]}).json()
    assert run_inline() == "succeeded"
    a = client.get(f"/v1/runs/{member['id']}/telemetry").json()
    b = client.get(f"/v1/runs/{again['id']}/telemetry").json()
    assert {k: v for k, v in a.items() if k != "run_id"} == {k: v for k, v in b.items() if k != "run_id"}

    def simulated(run_id: str) -> dict[str, Any]:  # every metric but the wall-clock timings
        metrics = client.get(f"/v1/runs/{run_id}/metrics").json()["metrics"]
        return {k: v for k, v in metrics.items() if not k.endswith("_wall_s")}

    assert simulated(member["id"]) == simulated(again["id"])


def test_a_member_whose_draw_is_no_valid_scenario_is_refused_or_skipped(client: Any, run_inline: Any) -> None:
    """Member 2 of this dispersion breaks the triangle inequality: refused by default, or left out."""
    wild = {
        **MC,
        "monte_carlo": {
            **MC["monte_carlo"],
            "dispersions": [
                {
                    "path": "spacecraft.inertia_kg_m2",
                    "kind": "normal",
                    "sigma": 0.02,
                    "relative": True,
                    "per_axis": True,
                }
            ],
        },
    }
    refused = assert_problem(client.post("/v1/sweeps", json=wild), 422, "validation-error")
    assert [e["loc"] for e in refused["errors"]] == [["body", "monte_carlo", "members", 2]]
    assert "triangle" in refused["errors"][0]["msg"]
    sweep = client.post("/v1/sweeps", json={**wild, "invalid_members": "skip"}).json()
    assert sweep["count"] == 2 and sweep["skipped"] == 1 and sweep["queued"] == 2 and sweep["failed"] == 0
    assert _drain(client, run_inline, sweep["id"]) == ["succeeded", "succeeded"]
    doc = client.get(f"/v1/sweeps/{sweep['id']}").json()
    assert doc["state"] == "succeeded" and doc["completed"] == 2 and doc["skipped_members"][0]["index"] == 2


def test_members_name_their_sweep_and_sweeps_have_their_own_prefix(client: Any, db: Any) -> None:

    from service.storage.models import runs, sweeps

    sweep = client.post("/v1/sweeps", json=GRID).json()
    assert sweep["id"].startswith("swp_") and len(sweep["id"]) == 30
    rows = list(csv.DictReader(io.StringIO(client.get(f"/v1/sweeps/{sweep['id']}/runs.csv").text)))
    for row in rows:
        doc = client.get(f"/v1/runs/{row['run_id']}").json()
        assert doc["sweep_id"] == sweep["id"] and doc["member_index"] == int(row["index"])
    listed = client.get("/v1/runs").json()["runs"]
    assert {(r["sweep_id"], r["member_index"]) for r in listed} == {(sweep["id"], i) for i in range(4)}
    plain = client.post("/v1/runs", json={"preset": "gg-free-spin", "overrides": {"duration_s": 60.0}}).json()
    assert plain["sweep_id"] is None and plain["member_index"] is None
    assert client.get(f"/v1/runs/{plain['id']}").json()["sweep_id"] is None
    # A sweep made when sweep ids were run ids stays readable.
    old = "run_" + sweep["id"][4:]
    with db.write() as conn:
        conn.execute(sweeps.update().where(sweeps.c.id == sweep["id"]).values(id=old))
        conn.execute(runs.update().where(runs.c.sweep_id == sweep["id"]).values(sweep_id=old))
    doc = client.get(f"/v1/sweeps/{old}").json()
    assert doc["id"] == old and doc["count"] == 4
    assert client.post(f"/v1/sweeps/{old}/cancel").json()["cancelled"] == 4
    assert_problem(client.get(f"/v1/sweeps/key_{sweep['id'][4:]}"), 404, "not-found")


def test_cancel_cancels_the_queued_members(client: Any) -> None:
    sweep = client.post("/v1/sweeps", json=GRID).json()
    doc = client.post(f"/v1/sweeps/{sweep['id']}/cancel").json()
    assert doc["state"] == "cancelled" and doc["cancelled"] == 4 and doc["queued"] == 0


def test_bad_sweeps_are_refused_naming_the_field(client: Any) -> None:
    bad_path = {**GRID, "grid": [{"path": "orbit.no_such_thing", "values": [1]}]}
    body = assert_problem(client.post("/v1/sweeps", json=bad_path), 422, "validation-error")
    assert body["errors"][0]["loc"] == ["body", "grid", 0, "path"]
    bad_preset = {**GRID, "preset": "nope"}
    body = assert_problem(client.post("/v1/sweeps", json=bad_preset), 422, "validation-error")
    assert body["errors"][0]["loc"] == ["body", "preset"]
    bad_base = {**GRID, "overrides": {"duration_s": -5.0}}
    body = assert_problem(client.post("/v1/sweeps", json=bad_base), 422, "validation-error")
    assert "duration_s" in body["errors"][0]["loc"]
    neither = {"preset": "gg-free-spin"}
    assert_problem(client.post("/v1/sweeps", json=neither), 422, "validation-error")
    too_many = {**MC, "monte_carlo": {**MC["monte_carlo"], "count": 20_000}}
    body = assert_problem(client.post("/v1/sweeps", json=too_many), 422, "limit-exceeded")
    assert body["errors"][0]["loc"] == ["body", "monte_carlo", "count"]
    too_long = {**GRID, "overrides": {"duration_s": 9e6}}  # the schema allows it, this service not
    assert_problem(client.post("/v1/sweeps", json=too_long), 422, "limit-exceeded")
    assert_problem(client.get("/v1/sweeps/nope"), 404, "not-found")
    assert client.get("/v1/sweeps").json() == {"sweeps": [], "next_page_token": ""}


def test_aggregates_follow_members_as_they_finish_and_when_one_is_deleted(client: Any, run_inline: Any) -> None:
    """The kept metrics (service/sweeps/metrics_cache.py) never serve a stale summary."""
    sweep = client.post("/v1/sweeps", json=GRID).json()
    url = f"/v1/sweeps/{sweep['id']}"
    assert client.get(url).json()["aggregates"] == {}  # kept while nothing has finished
    _drain(client, run_inline, sweep["id"])

    def succeeded() -> list[dict[str, str]]:
        rows = csv.DictReader(io.StringIO(client.get(f"{url}/runs.csv").text))
        return [r for r in rows if r["state"] == "succeeded"]

    whole = client.get(url).json()["aggregates"]["spin_rate_mean_rpm"]
    values = [float(r["spin_rate_mean_rpm"]) for r in succeeded()]
    assert whole["count"] == 4.0 and whole["min"] == min(values) and whole["max"] == max(values)
    assert client.get(url).json()["aggregates"]["spin_rate_mean_rpm"] == whole  # kept, and the same
    assert client.delete(f"/v1/runs/{succeeded()[0]['run_id']}").status_code == 204
    after = client.get(url).json()["aggregates"]["spin_rate_mean_rpm"]
    left = [float(r["spin_rate_mean_rpm"]) for r in succeeded()]
    assert after["count"] == 3.0 == len(left) and after["min"] == min(left) and after["max"] == max(left)


def test_the_kept_metrics_are_bounded_in_members_and_a_dropped_sweep_reads_again(client: Any, run_inline: Any) -> None:
    cache = client.app.state.spinaxis.sweep_metrics
    first, second = (client.post("/v1/sweeps", json=GRID).json()["id"] for _ in range(2))
    for sweep_id in (first, second):
        _drain(client, run_inline, sweep_id)
    before = client.get(f"/v1/sweeps/{first}").json()["aggregates"]
    cache.max_members = 4  # one 4-member sweep
    assert client.get(f"/v1/sweeps/{second}").json()["aggregates"]["spin_rate_mean_rpm"]["count"] == 4.0
    assert list(cache._sweeps) == [second]  # the first was dropped
    assert client.get(f"/v1/sweeps/{first}").json()["aggregates"] == before
    assert list(cache._sweeps) == [first]


def _count(db: Any, table: Any) -> int:
    import sqlalchemy as sa

    with db.read() as conn:
        return int(conn.execute(sa.select(sa.func.count()).select_from(table)).scalar_one())


def test_an_idempotency_key_makes_a_retried_sweep_one_sweep(client: Any, db: Any) -> None:
    from service.storage.models import runs, sweeps

    first = client.post("/v1/sweeps", json=GRID, headers={"Idempotency-Key": "sweep-1"})
    assert first.status_code == 202 and "idempotent-replayed" not in first.headers
    assert first.json()["state"] == "queued" and first.json()["queued"] == 4 and first.json()["aggregates"] == {}
    again = client.post("/v1/sweeps", json=GRID, headers={"Idempotency-Key": "sweep-1"})
    assert again.status_code == 202 and again.headers["idempotent-replayed"] == "true"
    assert again.json() == first.json() and again.headers["location"] == first.headers["location"]
    assert (_count(db, sweeps), _count(db, runs)) == (1, 4)
    # The key is the runs' too, but scoped by path: the same key on /v1/runs is another request.
    run = client.post("/v1/runs", json={"preset": "gg-free-spin"}, headers={"Idempotency-Key": "sweep-1"})
    assert run.status_code == 202 and (_count(db, sweeps), _count(db, runs)) == (1, 5)
    other = {**GRID, "name": "other"}
    assert_problem(
        client.post("/v1/sweeps", json=other, headers={"Idempotency-Key": "sweep-1"}), 422, "idempotency-key-mismatch"
    )
    # A refused sweep does not consume its key, and stores nothing.
    bad = {**GRID, "grid": [{"path": "no.such.field", "values": [1]}]}
    assert_problem(client.post("/v1/sweeps", json=bad, headers={"Idempotency-Key": "sweep-2"}), 422, "validation-error")
    assert client.post("/v1/sweeps", json=GRID, headers={"Idempotency-Key": "sweep-2"}).status_code == 202
    assert (_count(db, sweeps), _count(db, runs)) == (2, 9)
    assert_problem(client.post("/v1/sweeps", json=GRID, headers={"Idempotency-Key": " x"}), 400,
                   "invalid-idempotency-key")  # fmt: skip
    assert _count(db, sweeps) == 2


def test_sweeps_page_newest_first_and_runs_filter_by_sweep(client: Any) -> None:
    made = [client.post("/v1/sweeps", json=GRID).json()["id"] for _ in range(5)]
    plain = client.post("/v1/runs", json={"preset": "gg-free-spin", "overrides": {"duration_s": 60.0}}).json()["id"]
    seen: list[str] = []
    token = ""
    while True:
        page = client.get("/v1/sweeps", params={"page_size": 2, **({"page_token": token} if token else {})}).json()
        assert len(page["sweeps"]) <= 2 and all("aggregates" not in s for s in page["sweeps"])
        seen += [s["id"] for s in page["sweeps"]]
        token = page["next_page_token"]
        if not token:
            break
    assert seen == list(reversed(made))
    runs_token = client.get("/v1/runs", params={"page_size": 1}).json()["next_page_token"]
    assert_problem(client.get("/v1/sweeps", params={"page_token": runs_token}), 400, "invalid-page-token")
    assert len(client.get("/v1/sweeps", params={"page_size": 501}).json()["sweeps"]) == 5  # coerced to 500
    assert len(client.get("/v1/sweeps", params={"page_size": 0}).json()["sweeps"]) == 5  # the default, 50
    assert_problem(client.get("/v1/sweeps", params={"page_size": -1}), 422, "validation-error")

    # One sweep's members, newest first, paged; a token of one sweep's list does not continue another's.
    members: list[dict[str, Any]] = []
    token = ""
    while True:
        params = {"sweep_id": made[1], "page_size": 3, **({"page_token": token} if token else {})}
        page = client.get("/v1/runs", params=params).json()
        members += page["runs"]
        token = page["next_page_token"]
        if token:
            other = client.get("/v1/runs", params={**params, "page_token": token, "sweep_id": made[2]})
            assert_problem(other, 400, "invalid-page-token")
        else:
            break
    assert [m["member_index"] for m in members] == [3, 2, 1, 0]
    assert {m["sweep_id"] for m in members} == {made[1]}
    everything = {r["id"] for r in client.get("/v1/runs", params={"page_size": 500}).json()["runs"]}
    assert plain in everything and plain not in {m["id"] for m in members} and len(everything) == 5 * 4 + 1
    assert client.get("/v1/runs", params={"sweep_id": made[1], "state": "succeeded"}).json()["runs"] == []
    assert_problem(client.get("/v1/runs", params={"sweep_id": "swp_nothing"}), 404, "not-found")


def test_the_list_shows_each_sweep_as_its_own_document_does(client: Any, run_inline: Any) -> None:
    """The page's counts come from one grouped query: each listed sweep equals its GET, aggregates aside."""
    done = client.post("/v1/sweeps", json=GRID).json()["id"]
    run_inline()  # the oldest queued member, with its siblings: this sweep succeeds
    cancelled = client.post("/v1/sweeps", json=GRID).json()["id"]
    client.post(f"/v1/sweeps/{cancelled}/cancel")
    queued = client.post("/v1/sweeps", json=MC).json()["id"]
    listed = {s["id"]: s for s in client.get("/v1/sweeps").json()["sweeps"]}
    assert list(listed) == [queued, cancelled, done]
    states = {}
    for sweep_id, doc in listed.items():
        full = client.get(f"/v1/sweeps/{sweep_id}").json()
        full.pop("aggregates")
        assert doc == full, sweep_id
        states[sweep_id] = (doc["state"], doc["completed"], doc["cancelled"], doc["queued"])
    assert states == {done: ("succeeded", 4, 0, 0), cancelled: ("cancelled", 0, 4, 0), queued: ("queued", 0, 0, 3)}
