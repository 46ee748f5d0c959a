"""json_safe: what the results tables store must encode as strict JSON, whatever the engine hands over."""

from __future__ import annotations

import json
import math
from collections import OrderedDict

import numpy as np

from service.storage.results import json_safe


def test_plain_and_numpy_values_become_strict_json() -> None:
    value = {
        "f": 1.5, "nan": math.nan, "inf": -math.inf, "i": 3, "b": True, "none": None, "s": "x",
        "np_f": np.float64(2.25), "np_nan": np.float64("nan"), "np_i": np.int64(7), "np_b": np.bool_(False),
        "arr": np.array([1.0, np.nan, 3.0]), "tuple": (1, math.inf), 4: [np.float32(0.5), {"deep": math.nan}],
        "mapping": OrderedDict(a=np.int32(1)),
    }  # fmt: skip
    got = json_safe(value)
    assert json.loads(json.dumps(got, allow_nan=False)) == {
        "f": 1.5, "nan": None, "inf": None, "i": 3, "b": True, "none": None, "s": "x",
        "np_f": 2.25, "np_nan": None, "np_i": 7, "np_b": False,
        "arr": [1.0, None, 3.0], "tuple": [1, None], "4": [0.5, {"deep": None}], "mapping": {"a": 1},
    }  # fmt: skip
    assert type(got["np_i"]) is int and type(got["np_f"]) is float and type(got["np_b"]) is bool


def test_the_input_is_not_modified() -> None:
    value = {"x": [math.nan, 1.0]}
    json_safe(value)
    assert math.isnan(value["x"][0])
