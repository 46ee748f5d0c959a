"""The telemetry encoders, one per format, shared by the API and the CLI (numpy only).

Every float is written as its shortest round-trip text (``float.__repr__``, the digits numpy's
``repr`` gives too), so a value read back with ``float()`` or a JSON parser is bit-identical to the
stored float64. CSV writes non-finite values as ``nan`` / ``inf`` / ``-inf`` (``float()`` parses
them); JSON, which has no such numbers, writes ``null``.

Columns are converted one whole column at a time (``tolist`` then ``float.__repr__`` over it), not
row by row: for 8 columns of 200,000 values that took 1.9 s where ``ndarray.astype(str)`` plus a
join took 3.1 s, for the same text.
"""

from __future__ import annotations

import json
from collections.abc import Iterator, Sequence
from pathlib import Path

import numpy as np

_repr = float.__repr__

CSV_BLOCK_ROWS = 65536  # rows per piece when a CSV is streamed or written in pieces


def csv_header(columns: Sequence[str]) -> str:
    """The header line (with its newline) of the given column names."""
    return ",".join(columns) + "\n"


def csv_rows(values: Sequence[np.ndarray]) -> str:
    """CSV lines (each ending in a newline) of equal-length float columns; empty text for no rows."""
    if not values or values[0].shape[0] == 0:
        return ""
    text_columns = [map(_repr, np.asarray(col, dtype=np.float64).tolist()) for col in values]
    return "\n".join(map(",".join, zip(*text_columns, strict=True))) + "\n"


def csv_pieces(columns: Sequence[str], values: Sequence[np.ndarray], block_rows: int = CSV_BLOCK_ROWS) -> Iterator[str]:
    """The header, then the rows ``block_rows`` at a time (memory bounded by one block's text)."""
    yield csv_header(columns)
    n = values[0].shape[0] if values else 0
    for start in range(0, n, block_rows):
        yield csv_rows([np.asarray(v)[start : start + block_rows] for v in values])


def write_csv(path: Path, columns: Sequence[str], values: Sequence[np.ndarray]) -> None:
    """Write a whole CSV file: ``columns`` as the header, ``values`` (equal-length arrays) as rows."""
    with path.open("w", encoding="utf-8", newline="") as out:
        for piece in csv_pieces(columns, values):
            out.write(piece)


def json_list(values: np.ndarray) -> list[float | None]:
    """``values`` as a JSON-ready list of floats; non-finite values become None."""
    values = np.asarray(values, dtype=np.float64)
    if np.isfinite(values).all():
        return values.tolist()
    return [v if np.isfinite(v) else None for v in values.tolist()]


def json_array_items(values: np.ndarray) -> str:
    """The items of a JSON array of ``values`` without the brackets (for streaming); non-finite -> ``null``."""
    values = np.asarray(values, dtype=np.float64)
    if values.shape[0] == 0:
        return ""
    return json.dumps(json_list(values), allow_nan=False)[1:-1]


__all__ = ["CSV_BLOCK_ROWS", "csv_header", "csv_pieces", "csv_rows", "json_array_items", "json_list", "write_csv"]
