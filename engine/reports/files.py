"""Result files: telemetry CSV with name_unit headers, JSON documents."""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from schemas.telemetry import CHANNELS_BY_NAME


def write_json(path: Path, document: Any) -> None:
    path.write_text(json.dumps(document, indent=2, allow_nan=False) + "\n")


def csv_header(names: list[str]) -> str:
    return ",".join(CHANNELS_BY_NAME[n].column for n in names)


def write_csv(path: Path, telemetry: Mapping[str, np.ndarray]) -> None:
    """Columns in catalog order; 10 significant digits, which is below every channel's accuracy."""
    names = list(telemetry)
    data = np.column_stack([np.asarray(telemetry[n], dtype=np.float64) for n in names])
    with path.open("w") as fh:
        fh.write(csv_header(names) + "\n")
        np.savetxt(fh, data, delimiter=",", fmt="%.10g")
