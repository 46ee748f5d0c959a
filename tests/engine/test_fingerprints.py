"""Every preset's telemetry, events and metrics, bit for bit: digests of the compiled engine's output.

A refactoring of the engine changes no behaviour, so these digests never change with one. Each preset
runs as it is (the longest, ``mission``, 14,400 s, takes well under a second compiled). A telemetry
channel's digest covers its dtype, shape and bytes; the metrics' and the events' a canonical JSON
(sorted keys, floats as their shortest exact repr), without the wall-clock figures.

After a deliberate change of behaviour, regenerate with
``python -m tests.engine.test_fingerprints > tests/engine/fingerprints.json`` and say why in the commit.
"""

from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import engine.core.jit
from engine.presets import preset_names, resolve
from engine.run import simulate

DIGESTS = Path(__file__).with_name("fingerprints.json")
WALL_CLOCK_METRICS = frozenset({"loop_wall_s"})  # measured time, not behaviour

# The digests are of the compiled kernels (their FMA contractions); plain Python differs in the last bits
# (tests/engine/core/test_jit_parity.py compares the two).
pytestmark = pytest.mark.skipif(
    not (engine.core.jit.JIT_ENABLED or engine.core.jit.AOT is not None),
    reason="the engine is not compiled in this process",
)


def array_digest(values: np.ndarray) -> str:
    """sha256 of an array's dtype, shape and C-order bytes."""
    a = np.ascontiguousarray(values)
    h = hashlib.sha256()
    h.update(a.dtype.str.encode())
    h.update(repr(a.shape).encode())
    h.update(a.tobytes())
    return h.hexdigest()


def json_digest(value: Any) -> str:
    """sha256 of a canonical JSON of ``value`` (sorted keys; floats by repr, so exact)."""
    text = json.dumps(value, sort_keys=True, separators=(",", ":"), allow_nan=True)
    return hashlib.sha256(text.encode()).hexdigest()


def fingerprint(preset: str) -> dict[str, Any]:
    """Digests of one preset's run: status, every telemetry channel, the events and the metrics."""
    result = simulate(resolve(preset))
    metrics = {k: v for k, v in result.metrics.items() if k not in WALL_CLOCK_METRICS}
    return {
        "status": result.status,
        "telemetry": {name: array_digest(values) for name, values in result.telemetry.items()},
        "events": json_digest(result.events),
        "metrics": json_digest(metrics),
    }


def _committed() -> dict[str, Any]:
    committed: dict[str, Any] = json.loads(DIGESTS.read_text())
    return committed


def test_every_preset_is_fingerprinted() -> None:
    assert sorted(_committed()) == sorted(preset_names())


@pytest.mark.parametrize("preset", preset_names())
def test_preset_output_is_bit_identical(preset: str) -> None:
    want = _committed()[preset]
    got = fingerprint(preset)
    assert got["status"] == want["status"], f"{preset}: status {got['status']!r}, committed {want['status']!r}"
    assert sorted(got["telemetry"]) == sorted(want["telemetry"]), f"{preset}: the set of telemetry channels differs"
    changed = [name for name, digest in want["telemetry"].items() if got["telemetry"][name] != digest]
    assert not changed, f"{preset}: telemetry differs from the committed digests in {', '.join(changed)}"
    assert got["events"] == want["events"], f"{preset}: the events differ from the committed digest"
    assert got["metrics"] == want["metrics"], f"{preset}: the metrics differ from the committed digest"


if __name__ == "__main__":
    json.dump({name: fingerprint(name) for name in preset_names()}, sys.stdout, indent=1, sort_keys=True)
    sys.stdout.write("\n")
