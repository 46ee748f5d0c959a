"""GET /v1/runs/{id}/telemetry: channel and window checks, then CSV or columnar JSON.

Without ``max_points`` both formats stream chunk by chunk from one read transaction (memory stays
bounded however long the run). With ``max_points`` the window is decimated in memory (see
service.storage.decimate) and sent in one piece.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import sqlalchemy as sa
from fastapi.responses import Response, StreamingResponse
from sqlalchemy.engine import Connection
from starlette.background import BackgroundTask

from engine.encoders import csv_header, csv_rows, json_array_items, json_list
from schemas.api import TelemetryChannel, TelemetrySeries
from schemas.telemetry import CHANNELS_BY_NAME
from service.kit.auth import Principal
from service.kit.deps import AppState
from service.kit.problems import ProblemError, validation_problem
from service.kit.responses import CSVResponse, model_response
from service.runs.service import results_row
from service.storage.decimate import minmax_decimate
from service.storage.models import telemetry_chunks
from service.storage.telemetry import TelemetryReader, Window


@dataclass(frozen=True)
class TelemetryQuery:
    format: str
    channels: list[str] | None
    start_s: float | None
    end_s: float | None
    max_points: int | None


def _channels(requested: list[str] | None, stored: list[str]) -> list[str]:
    data_channels = [c for c in stored if c != "t"]
    if requested is None:
        return data_channels
    unknown = [c for c in requested if c not in CHANNELS_BY_NAME]
    if unknown:
        raise validation_problem(
            [
                {
                    "loc": ["query", "channels"],
                    "msg": f"unknown channel(s): {', '.join(unknown)} (see GET /v1/telemetry/channels)",
                    "type": "unknown_channel",
                }
            ]
        )
    missing = [c for c in requested if c not in stored]
    if missing:
        raise ProblemError(
            "channel-not-recorded",
            f"this run did not record {', '.join(missing)} (its scenario's telemetry.channels)",
            errors=[
                {"loc": ["query", "channels"], "msg": f"not recorded: {', '.join(missing)}", "type": "not_recorded"}
            ],
        )
    return [c for c in requested if c != "t"]


def _span(conn: Connection, run_id: str) -> tuple[float, float] | None:
    c = telemetry_chunks.c
    row = conn.execute(
        sa.select(sa.func.min(c.t_start_s), sa.func.max(c.t_end_s)).where(c.run_id == run_id, c.channel == "t")
    ).first()
    if row is None or row[0] is None:
        return None
    return float(row[0]), float(row[1])


def _window_bounds(q: TelemetryQuery, span: tuple[float, float]) -> tuple[float, float]:
    first, last = span
    if q.start_s is not None and q.end_s is not None and q.start_s > q.end_s:
        raise validation_problem(
            [
                {
                    "loc": ["query", "end_s"],
                    "msg": f"end_s ({q.end_s:g}) is before start_s ({q.start_s:g})",
                    "type": "window",
                }
            ]  # fmt: skip
        )
    start = first if q.start_s is None else q.start_s
    end = last if q.end_s is None else q.end_s
    if start > last or end < first:  # also covers start > end with one bound defaulted
        raise ProblemError(
            "window-out-of-range",
            f"the window [{start:g}, {end:g}] s does not overlap the run's telemetry [{first:g}, {last:g}] s",
            run_start_s=first,
            run_end_s=last,
        )
    return max(start, first), min(end, last)


def _catalog(names: Sequence[str]) -> list[TelemetryChannel]:
    return [TelemetryChannel.of(CHANNELS_BY_NAME[name]) for name in names]


def telemetry_response(state: AppState, principal: Principal, run_id: str, q: TelemetryQuery) -> Response:
    row = results_row(state, principal, run_id)
    stored = list(row["telemetry_channels"] or [])
    channels = _channels(q.channels, stored)
    conn = state.db.engine.connect()
    transaction = conn.begin()
    handed_over = False
    try:
        span = _span(conn, run_id)
        if span is None:
            raise ProblemError("results-unavailable", f"run {run_id} recorded no telemetry", state=row["state"])
        start, end = _window_bounds(q, span)
        reader = TelemetryReader(conn, run_id)
        window = reader.window(start, end)
        meta: dict[str, Any] = {"run_id": run_id, "start_s": start, "end_s": end, "source_points": window.points}
        if q.max_points is not None and window.points > q.max_points:
            return _decimated(reader, window, channels, q, meta)
        handed_over = True
        body = (
            _stream_csv(reader, window, channels) if q.format == "csv" else _stream_json(reader, window, channels, meta)
        )
        return _streaming(body, conn, q.format, run_id, window.points, False)
    finally:
        if not handed_over:
            transaction.rollback()
            conn.close()


def _headers(fmt: str, run_id: str, points: int, decimated: bool) -> dict[str, str]:
    headers = {"X-Telemetry-Points": str(points), "X-Telemetry-Decimated": "true" if decimated else "false"}
    if fmt == "csv":
        headers["Content-Disposition"] = f'attachment; filename="{run_id}.csv"'
    return headers


def _media_type(fmt: str) -> str:
    return "text/csv; charset=utf-8" if fmt == "csv" else "application/json"


def _streaming(body: Iterator[str], conn: Connection, fmt: str, run_id: str, points: int, decimated: bool) -> Response:
    def closing() -> Iterator[bytes]:
        try:
            for text in body:
                yield text.encode()
        finally:
            conn.close()

    return StreamingResponse(
        closing(),
        media_type=_media_type(fmt),
        headers=_headers(fmt, run_id, points, decimated),
        background=BackgroundTask(conn.close),  # also when the body was never iterated
    )


def _stream_csv(reader: TelemetryReader, window: Window, channels: list[str]) -> Iterator[str]:
    names = ["t", *channels]
    yield csv_header([CHANNELS_BY_NAME[n].column for n in names])
    for block in reader.iter_blocks(names, window):
        yield csv_rows([block[n] for n in names])


def _stream_json(reader: TelemetryReader, window: Window, channels: list[str], meta: dict[str, Any]) -> Iterator[str]:
    """The TelemetrySeries document, its head from the model, then ``t`` and ``data`` array by array."""
    head = TelemetrySeries.model_construct(
        **meta, points=window.points, decimated=False, buckets=None, channels=_catalog(channels)
    ).model_dump_json(exclude={"t", "data"})
    yield head[:-1] + ',"t":[' + json_array_items(window.t) + '],"data":{'
    for k, name in enumerate(channels):
        yield ("" if k == 0 else ",") + f'"{name}":['  # catalog names need no escaping
        first = True
        for block in reader.iter_blocks([name], window):
            items = json_array_items(block[name])
            if items:
                yield items if first else ", " + items
                first = False
        yield "]"
    yield "}}"


def _decimated(
    reader: TelemetryReader, window: Window, channels: list[str], q: TelemetryQuery, meta: dict[str, Any]
) -> Response:
    assert q.max_points is not None
    columns = reader.read(channels, window)
    try:
        idx, buckets = minmax_decimate([columns[c] for c in channels] or [window.t], q.max_points)
    except ValueError as exc:
        raise validation_problem([{"loc": ["query", "max_points"], "msg": str(exc), "type": "too_small"}]) from None
    t = window.t[idx]
    picked = {name: columns[name][idx] for name in channels}
    headers = _headers(q.format, str(meta["run_id"]), int(idx.shape[0]), True)
    headers["X-Telemetry-Buckets"] = str(buckets)
    if q.format == "csv":
        names = ["t", *channels]
        text = csv_header([CHANNELS_BY_NAME[n].column for n in names]) + csv_rows([t, *picked.values()])
        return CSVResponse(text, media_type=_media_type("csv"), headers=headers)
    doc = TelemetrySeries.model_construct(
        **meta,
        points=int(idx.shape[0]),
        decimated=True,
        buckets=buckets,
        channels=_catalog(channels),
        t=json_list(t),
        data={name: json_list(np.asarray(v)) for name, v in picked.items()},
    )
    return model_response(doc, headers=headers)
