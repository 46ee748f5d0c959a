"""Telemetry storage and download: exact values, windows across chunks, CSV/JSON, decimation."""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
import sqlalchemy as sa

from engine.encoders import csv_rows, json_array_items
from engine.presets import get_preset
from engine.run import simulate
from schemas.api import TelemetrySeries
from schemas.scenario import Scenario
from schemas.telemetry import CHANNELS_BY_NAME
from service.storage.db import Database
from service.storage.decimate import minmax_indices
from service.storage.models import telemetry_chunks
from tests.service.conftest import assert_problem

SCAN = {"preset": "celestial-scan", "overrides": {"duration_s": 3000.0}}


@pytest.fixture
def scan_run(client: Any, run_inline: Callable[[], str | None]) -> tuple[str, dict[str, np.ndarray]]:
    """A finished 3000 s celestial-scan run (256-sample chunks) and the engine's own telemetry of it."""
    run_id = client.post("/v1/runs", json=SCAN).json()["id"]
    assert run_inline() == "succeeded"
    direct = simulate(Scenario.model_validate({**get_preset("celestial-scan"), "duration_s": 3000.0}))
    return run_id, direct.telemetry


def _csv(text: str) -> tuple[list[str], np.ndarray]:
    rows = list(csv.reader(io.StringIO(text)))
    return rows[0], np.array([[float(v) for v in row] for row in rows[1:]])


def test_storage_layout_is_chunked_float64_le(scan_run: Any, db: Database) -> None:
    run_id, direct = scan_run
    with db.read() as conn:
        rows = (
            conn.execute(
                sa.select(telemetry_chunks).where(telemetry_chunks.c.run_id == run_id).order_by("channel", "chunk")
            )
            .mappings()
            .all()
        )
    by_channel: dict[str, list[Any]] = {}
    for r in rows:
        by_channel.setdefault(r["channel"], []).append(r)
    assert set(by_channel) == set(direct)
    n = len(direct["t"])
    for name, chunks in by_channel.items():
        assert [c["chunk"] for c in chunks] == list(range(-(-n // 256)))
        assert all(len(c["data"]) == 8 * c["n"] for c in chunks)
        values = np.concatenate([np.frombuffer(c["data"], dtype="<f8") for c in chunks])
        assert np.array_equal(values, direct[name], equal_nan=True)
        for c in chunks:
            assert (
                c["t_start_s"] == direct["t"][c["i_start"]] and c["t_end_s"] == direct["t"][c["i_start"] + c["n"] - 1]
            )


def test_full_csv_is_exactly_the_engine_output(client: Any, scan_run: Any) -> None:
    run_id, direct = scan_run
    r = client.get(f"/v1/runs/{run_id}/telemetry", params={"format": "csv"})
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/csv")
    assert r.headers["content-disposition"] == f'attachment; filename="{run_id}.csv"'
    header, values = _csv(r.text)
    assert header == [CHANNELS_BY_NAME[name].column for name in direct]
    assert header[0] == "t_s" and "delta_x_deg" in header and "omega_z_deg_s" in header and "mode" in header
    for k, name in enumerate(direct):
        assert np.array_equal(values[:, k], direct[name]), name  # shortest round-trip text: exact


def test_json_is_columnar_and_exact(client: Any, scan_run: Any) -> None:
    run_id, direct = scan_run
    r = client.get(f"/v1/runs/{run_id}/telemetry", params={"channels": "error,thr_x,omega_z"})
    assert r.status_code == 200 and r.headers["content-type"] == "application/json"
    doc = TelemetrySeries.model_validate(r.json())
    assert [c.name for c in doc.channels] == ["error", "thr_x", "omega_z"]
    assert doc.channels[0].unit == "deg" and doc.channels[0].column == "error_deg"
    assert doc.points == doc.source_points == len(direct["t"]) and not doc.decimated
    assert doc.start_s == 0.0 and doc.end_s == 3000.0
    assert np.array_equal(np.asarray(doc.t), direct["t"])
    for name in ("error", "thr_x", "omega_z"):
        assert np.array_equal(np.asarray(doc.data[name]), direct[name])


@pytest.mark.parametrize(
    ("start", "end"),
    [(0.0, 0.0), (255.0, 256.0), (100.5, 900.2), (511.0, 1024.0), (2999.0, 5000.0), (1000.0, 1000.4), (0, 3000)],
)
def test_windows_across_chunk_boundaries(client: Any, scan_run: Any, start: float, end: float) -> None:
    run_id, direct = scan_run
    params = {"format": "csv", "channels": "delta_x,thr_y", "start_s": start, "end_s": end}
    header, values = _csv(client.get(f"/v1/runs/{run_id}/telemetry", params=params).text)
    assert header == ["t_s", "delta_x_deg", "thr_y"]
    mask = (direct["t"] >= start) & (direct["t"] <= end)
    got = values.reshape(-1, 3)
    assert np.array_equal(got[:, 0], direct["t"][mask])
    assert np.array_equal(got[:, 1], direct["delta_x"][mask])
    assert np.array_equal(got[:, 2], direct["thr_y"][mask])
    doc = client.get(f"/v1/runs/{run_id}/telemetry", params={**params, "format": "json"}).json()
    assert doc["t"] == direct["t"][mask].tolist() and doc["points"] == int(mask.sum())


def test_decimation_keeps_each_buckets_extremes(client: Any, scan_run: Any) -> None:
    run_id, direct = scan_run
    names = ["error", "thr_x", "thr_z", "delta_y"]
    r = client.get(f"/v1/runs/{run_id}/telemetry", params={"channels": ",".join(names), "max_points": 300})
    doc = TelemetrySeries.model_validate(r.json())
    assert doc.decimated and doc.points <= 300 and doc.source_points == len(direct["t"])
    assert r.headers["x-telemetry-decimated"] == "true"
    t = np.asarray(doc.t)
    assert np.all(np.diff(t) > 0)  # time order
    index = np.searchsorted(direct["t"], t)
    assert np.array_equal(direct["t"][index], t)  # true sample times
    for name in names:
        got = np.asarray(doc.data[name])
        assert np.array_equal(got, direct[name][index])  # true values at those times
        assert got.max() == direct[name].max() and got.min() == direct[name].min()
    # The guarantee, bucket by bucket: each channel's min and max over the bucket are in the output.
    assert doc.buckets is not None and doc.buckets > 1
    size = -(-len(direct["t"]) // doc.buckets)
    for b in range(doc.buckets):
        lo, hi = b * size, min((b + 1) * size, len(direct["t"]))
        inside = (index >= lo) & (index < hi)
        for name in names:
            kept = np.asarray(doc.data[name])[inside]
            assert kept.max() == direct[name][lo:hi].max() and kept.min() == direct[name][lo:hi].min(), (b, name)
    csv_text = client.get(
        f"/v1/runs/{run_id}/telemetry", params={"channels": ",".join(names), "max_points": 300, "format": "csv"}
    ).text
    header, values = _csv(csv_text)
    assert header == ["t_s", "error_deg", "thr_x", "thr_z", "delta_y_deg"]
    assert np.array_equal(values[:, 0], t)


def test_max_points_larger_than_the_window_returns_everything(client: Any, scan_run: Any) -> None:
    run_id, direct = scan_run
    doc = client.get(f"/v1/runs/{run_id}/telemetry", params={"channels": "error", "max_points": 100000}).json()
    assert not doc["decimated"] and doc["points"] == len(direct["t"])


def test_max_points_too_small_for_the_channels(client: Any, scan_run: Any) -> None:
    run_id, _ = scan_run
    body = assert_problem(
        client.get(f"/v1/runs/{run_id}/telemetry", params={"channels": "error,thr_x,thr_y", "max_points": 4}),
        422,
        "validation-error",
    )
    assert body["errors"][0]["loc"] == ["query", "max_points"]


def test_windows_and_channels_are_checked(client: Any, scan_run: Any, run_inline: Callable[[], str | None]) -> None:
    run_id, _ = scan_run
    url = f"/v1/runs/{run_id}/telemetry"
    body = assert_problem(client.get(url, params={"start_s": 5000}), 422, "window-out-of-range")
    assert body["run_start_s"] == 0.0 and body["run_end_s"] == 3000.0
    assert_problem(client.get(url, params={"start_s": 100, "end_s": 50}), 422, "validation-error")
    body = assert_problem(client.get(url, params={"channels": "error,bogus"}), 422, "validation-error")
    assert body["errors"][0]["loc"] == ["query", "channels", 0] and "'bogus'" in body["errors"][0]["msg"]
    # A run that recorded only some channels refuses the others, by name.
    only = client.post("/v1/runs", json={"preset": "gg-free-spin", "overrides": {
        "duration_s": 100.0, "telemetry.channels": ["error", "omega_z"]}}).json()["id"]  # fmt: skip
    run_inline()
    assert assert_problem(client.get(f"/v1/runs/{only}/telemetry", params={"channels": "thr_x"}), 422,
                          "channel-not-recorded")["errors"][0]["loc"] == ["query", "channels"]  # fmt: skip
    doc = client.get(f"/v1/runs/{only}/telemetry").json()
    assert list(doc["data"]) == ["error", "omega_z"]
    header = client.get(f"/v1/runs/{only}/telemetry", params={"format": "csv"}).text.splitlines()[0]
    assert header == "t_s,error_deg,omega_z_deg_s"


def test_a_failed_run_serves_its_partial_telemetry(client: Any, run_inline: Callable[[], str | None]) -> None:
    body = {"preset": "sun-acquisition", "overrides": {"max_rate_deg_s": 0.5}}
    run_id = client.post("/v1/runs", json=body).json()["id"]
    assert run_inline() == "failed"
    run = client.get(f"/v1/runs/{run_id}").json()
    assert run["state"] == "failed" and run["attempt"] == 1
    assert run["error"]["type"] == "/problems/numerical-divergence"
    assert run["error"]["t_s"] >= 0 and "max_rate_deg_s" in run["error"]["detail"]
    doc = client.get(f"/v1/runs/{run_id}/telemetry", params={"channels": "omega_x"}).json()
    assert 0 < doc["points"] < 1201
    assert client.get(f"/v1/runs/{run_id}/metrics").status_code == 200


def test_formats_handle_non_finite_values() -> None:
    values = np.array([1.5, np.nan, np.inf, -0.0, 1e-300])
    assert json.loads("[" + json_array_items(values) + "]") == [1.5, None, None, -0.0, 1e-300]
    assert csv_rows([np.array([0.0, 1.0]), np.array([np.nan, 2.5])]) == "0.0,nan\n1.0,2.5\n"
    assert json_array_items(np.array([])) == "" and csv_rows([np.array([])]) == ""


def test_minmax_decimation_keeps_every_pulse_of_a_pulse_train() -> None:
    n = 100_000
    signal = np.zeros(n)
    pulses = np.arange(500, n, 997)  # ~100 one-sample pulses, alternating sign
    signal[pulses] = np.where(np.arange(pulses.size) % 2 == 0, 1.0, -1.0)
    ramp = np.linspace(0.0, 1.0, n)
    idx = minmax_indices([signal, ramp], 1000)
    assert idx.size <= 1000 and np.all(np.diff(idx) > 0)
    assert np.all(np.isin(pulses, idx))  # no pulse lost
    assert idx[0] == 0 and idx[-1] == n - 1


def test_minmax_decimation_ignores_nan_and_refuses_impossible_budgets() -> None:
    values = np.array([np.nan, 3.0, np.nan, -2.0, np.nan, np.nan, 7.0, np.nan, 1.0, 0.0])
    idx = minmax_indices([values], 6)
    assert 6 in idx and 3 in idx
    with pytest.raises(ValueError, match="at least"):
        minmax_indices([values, values[::-1].copy(), np.arange(10.0)], 3)
