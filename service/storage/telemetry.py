"""Telemetry in the database: per (run, channel, chunk) rows of float64 little-endian samples.

Every channel of a run is cut at the same sample indices, so chunk ``k`` of every channel covers
samples ``[i_start, i_start + n)`` and the time span ``[t_start_s, t_end_s]`` of chunk ``k`` of
``t``. A time window of a few channels reads only the chunks it overlaps; a download streams one
chunk at a time.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import sqlalchemy as sa
from sqlalchemy.engine import Connection

from service.storage.models import telemetry_chunks

DTYPE = np.dtype("<f8")


def chunk_rows(run_id: str, telemetry: Mapping[str, np.ndarray], chunk_samples: int) -> list[dict[str, object]]:
    """Rows for ``telemetry`` (``t`` plus channels, equal lengths), ``chunk_samples`` samples each."""
    t = np.ascontiguousarray(telemetry["t"], dtype=DTYPE)
    n_total = t.shape[0]
    rows: list[dict[str, object]] = []
    for name, values in telemetry.items():
        arr = np.ascontiguousarray(values, dtype=DTYPE)
        if arr.shape != (n_total,):
            raise ValueError(f"telemetry channel {name!r} has shape {arr.shape}, expected ({n_total},)")
        for chunk, i0 in enumerate(range(0, n_total, chunk_samples)):
            i1 = min(i0 + chunk_samples, n_total)
            rows.append(
                {
                    "run_id": run_id,
                    "channel": name,
                    "chunk": chunk,
                    "i_start": i0,
                    "n": i1 - i0,
                    "t_start_s": float(t[i0]),
                    "t_end_s": float(t[i1 - 1]),
                    "data": arr[i0:i1].tobytes(),
                }
            )
    return rows


def write_telemetry(conn: Connection, rows: Sequence[Mapping[str, object]]) -> None:
    """Insert chunk rows (:func:`chunk_rows`) inside the caller's transaction."""
    for start in range(0, len(rows), 500):
        conn.execute(telemetry_chunks.insert(), list(rows[start : start + 500]))


def delete_telemetry(conn: Connection, run_id: str) -> None:
    conn.execute(telemetry_chunks.delete().where(telemetry_chunks.c.run_id == run_id))


def decode(blob: bytes) -> np.ndarray:
    return np.frombuffer(blob, dtype=DTYPE)


@dataclass(frozen=True)
class Window:
    """Samples ``[i0, i1)`` of a run, the chunks holding them and their times."""

    i0: int
    i1: int
    t: np.ndarray
    chunks: tuple[tuple[int, int, int], ...]  # (chunk, i_start, n) overlapping [i0, i1)

    @property
    def points(self) -> int:
        return self.i1 - self.i0


class TelemetryReader:
    """Reads a run's telemetry through one connection (use one read transaction for a consistent view)."""

    def __init__(self, conn: Connection, run_id: str) -> None:
        self.conn = conn
        self.run_id = run_id

    def window(self, start_s: float, end_s: float) -> Window:
        """The samples with ``start_s <= t <= end_s``."""
        c = telemetry_chunks.c
        rows = self.conn.execute(
            sa.select(c.chunk, c.i_start, c.n, c.data)
            .where(c.run_id == self.run_id, c.channel == "t", c.t_end_s >= start_s, c.t_start_s <= end_s)
            .order_by(c.chunk)
        ).all()
        if not rows:
            return Window(0, 0, np.empty(0, dtype=DTYPE), ())
        t_all = np.concatenate([decode(r.data) for r in rows])
        base = rows[0].i_start
        lo = int(np.searchsorted(t_all, start_s, side="left"))
        hi = int(np.searchsorted(t_all, end_s, side="right"))
        i0, i1 = base + lo, base + hi
        chunks = tuple((r.chunk, r.i_start, r.n) for r in rows if r.i_start < i1 and r.i_start + r.n > i0)
        return Window(i0, i1, t_all[lo:hi], chunks)

    def _blobs(self, channels: Sequence[str], chunk_lo: int, chunk_hi: int) -> dict[tuple[str, int], bytes]:
        c = telemetry_chunks.c
        rows = self.conn.execute(
            sa.select(c.channel, c.chunk, c.data).where(
                c.run_id == self.run_id, c.channel.in_(list(channels)), c.chunk >= chunk_lo, c.chunk <= chunk_hi
            )
        ).all()
        return {(r.channel, r.chunk): r.data for r in rows}

    def iter_blocks(
        self, channels: Sequence[str], window: Window, chunks_per_query: int = 4
    ) -> Iterator[dict[str, np.ndarray]]:
        """Per chunk of the window: ``{channel: samples}`` clipped to the window, in time order."""
        for k in range(0, len(window.chunks), chunks_per_query):
            group = window.chunks[k : k + chunks_per_query]
            blobs = self._blobs(channels, group[0][0], group[-1][0])
            for chunk, i_start, n in group:
                lo = max(window.i0 - i_start, 0)
                hi = min(window.i1 - i_start, n)
                block: dict[str, np.ndarray] = {}
                for name in channels:
                    blob = blobs.get((name, chunk))
                    if blob is None:
                        raise LookupError(f"telemetry chunk {chunk} of channel {name!r} is missing")
                    block[name] = decode(blob)[lo:hi]
                yield block

    def read(self, channels: Sequence[str], window: Window) -> dict[str, np.ndarray]:
        """All samples of ``channels`` in the window, one array each."""
        parts: dict[str, list[np.ndarray]] = {name: [] for name in channels}
        for block in self.iter_blocks(channels, window):
            for name, values in block.items():
                parts[name].append(values)
        return {name: np.concatenate(p) if p else np.empty(0, dtype=DTYPE) for name, p in parts.items()}
