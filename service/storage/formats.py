"""Text encodings of telemetry blocks: CSV rows and JSON arrays (shortest round-trip float text)."""

from __future__ import annotations

import json
from collections.abc import Sequence

import numpy as np

_repr = float.__repr__


def csv_header(columns: Sequence[str]) -> str:
    return ",".join(columns) + "\n"


def csv_rows(block: Sequence[np.ndarray]) -> str:
    """CSV lines for equal-length columns (``nan`` / ``inf`` for non-finite values)."""
    if not block or block[0].shape[0] == 0:
        return ""
    text_columns = [map(_repr, col.tolist()) for col in block]
    return "\n".join(map(",".join, zip(*text_columns, strict=True))) + "\n"


def json_array_items(values: np.ndarray) -> str:
    """The items of a JSON array (no brackets); non-finite values become ``null``."""
    if values.shape[0] == 0:
        return ""
    if np.isfinite(values).all():
        return json.dumps(values.tolist())[1:-1]
    items = [v if np.isfinite(v) else None for v in values.tolist()]
    return json.dumps(items)[1:-1]


def json_list(values: np.ndarray) -> list[float | None]:
    """``values`` as a JSON-ready list (non-finite -> None)."""
    if np.isfinite(values).all():
        return values.tolist()
    return [v if np.isfinite(v) else None for v in values.tolist()]
