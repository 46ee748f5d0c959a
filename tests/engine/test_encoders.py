"""The telemetry encoders: every float written comes back bit-identical (CSV via float(), JSON via json)."""

from __future__ import annotations

import csv
import io
import json
import struct

import numpy as np
import pytest

from engine.encoders import csv_header, csv_pieces, csv_rows, json_array_items, json_list, write_csv


def _awkward_floats(n: int, seed: int) -> np.ndarray:
    """Random bit patterns (every exponent, subnormals included) plus the values that trip formatters."""
    rng = np.random.default_rng(seed)
    bits = rng.integers(0, 2**64, size=n, dtype=np.uint64)
    values = bits.view(np.float64)
    values = values[np.isfinite(values)]
    special = [0.0, -0.0, 0.1, 1 / 3, 2 / 3, 1e16, 1e-5, 1e15 + 0.3, 5e-324, -5e-324, 2.2250738585072014e-308,
               1.7976931348623157e308, 123456789.123456789, 0.30000000000000004, 9007199254740993.0]  # fmt: skip
    return np.concatenate([np.array(special), values])


def _bits(values: np.ndarray) -> list[bytes]:
    return [struct.pack("<d", v) for v in values.tolist()]


def test_csv_round_trips_every_float_bit_for_bit():
    a, b = _awkward_floats(20_000, 1), _awkward_floats(20_000, 2)
    n = min(len(a), len(b))
    a, b = a[:n], b[:n]
    text = csv_header(["a_deg", "b"]) + csv_rows([a, b])
    rows = list(csv.reader(io.StringIO(text)))
    assert rows[0] == ["a_deg", "b"] and len(rows) == n + 1
    back_a = np.array([float(r[0]) for r in rows[1:]])
    back_b = np.array([float(r[1]) for r in rows[1:]])
    assert _bits(back_a) == _bits(a) and _bits(back_b) == _bits(b)


def test_csv_writes_non_finite_values_that_float_parses():
    values = np.array([np.nan, np.inf, -np.inf, 1.5])
    line_values = csv_rows([values]).split()
    assert line_values == ["nan", "inf", "-inf", "1.5"]
    back = np.array([float(v) for v in line_values])
    assert np.isnan(back[0]) and back[1] == np.inf and back[2] == -np.inf and back[3] == 1.5


def test_json_round_trips_every_finite_float_and_nulls_the_rest():
    values = _awkward_floats(20_000, 3)
    assert _bits(np.array(json.loads("[" + json_array_items(values) + "]"))) == _bits(values)
    assert json_list(np.array([1.0, np.nan, np.inf])) == [1.0, None, None]
    assert json.loads("[" + json_array_items(np.array([np.nan, 2.5])) + "]") == [None, 2.5]
    assert json_array_items(np.array([])) == ""


def test_pieces_are_the_whole_text_in_blocks(tmp_path):
    t = np.arange(10) * 0.1
    x = np.sin(t)
    pieces = list(csv_pieces(["t_s", "x"], [t, x], block_rows=3))
    assert len(pieces) == 1 + 4  # header, then 3 + 3 + 3 + 1 rows
    assert "".join(pieces) == csv_header(["t_s", "x"]) + csv_rows([t, x])
    path = tmp_path / "telemetry.csv"
    write_csv(path, ["t_s", "x"], [t, x])
    assert path.read_text() == "".join(pieces)


@pytest.mark.parametrize("columns", [[], [np.array([])]])
def test_no_rows_is_no_text(columns):
    assert csv_rows(columns) == ""
