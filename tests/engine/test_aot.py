"""The ahead-of-time loop: built from the same source, same results, and no numba in the process."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

import engine.aot
from engine.aot import AOTCompilerMissingError, AOTUnavailableError, compile_aot
from engine.presets import resolve
from engine.run import simulate

_RUN = """
import json, sys
import numpy as np
from engine.core import jit
from engine.presets import resolve
from engine.run import simulate
r = simulate(resolve("celestial-scan", {"duration_s": 3200.0}))
np.savez(sys.argv[1], **r.telemetry)
print(json.dumps({"aot": jit.AOT is not None, "numba": "numba" in sys.modules,
                  "intervals": r.metrics["control_interval_count"], "events": len(r.events)}))
"""


@pytest.fixture(scope="module")
def aot_build() -> str:
    try:
        return compile_aot()
    except AOTCompilerMissingError as exc:  # pragma: no cover - only where numba.pycc is gone
        pytest.skip(f"numba's ahead-of-time compiler is unavailable here: {exc}")


@pytest.mark.usefixtures("aot_build")
def test_aot_matches_jit_without_importing_numba(tmp_path):
    """One control interval: telemetry within 1e-9 of the JIT loop (FMA rounding), same events."""
    out = tmp_path / "aot.npz"
    env = dict(os.environ, SPINAXIS_ENGINE="aot")
    proc = subprocess.run([sys.executable, "-c", _RUN, str(out)], env=env, capture_output=True, text=True, check=True)
    info = json.loads(proc.stdout.strip().splitlines()[-1])
    assert info["aot"] is True
    assert info["numba"] is False
    ref = simulate(resolve("celestial-scan", {"duration_s": 3200.0}))
    assert info["intervals"] == ref.metrics["control_interval_count"] == 1
    assert info["events"] == len(ref.events)
    got = np.load(out)
    for name, values in ref.telemetry.items():
        np.testing.assert_allclose(got[name], values, rtol=1e-9, atol=1e-9, err_msg=name)


@pytest.mark.parametrize(
    ("script", "error"),
    [
        ("import sys\nprint('numba.pycc is not importable: gone', file=sys.stderr)\nsys.exit({no_pycc})",
         AOTCompilerMissingError),
        ("raise TypeError('Failed in nopython mode pipeline (step: nopython frontend)')", AOTUnavailableError),
    ],
)  # fmt: skip
def test_only_a_missing_compiler_is_told_apart_from_a_failed_build(monkeypatch, tmp_path, script, error) -> None:
    """A build that fails on the engine's own code is an error, never the skip of a missing compiler."""
    monkeypatch.setattr(engine.aot, "AOT_DIR", str(tmp_path))
    monkeypatch.setattr(engine.aot, "_BUILD", script + "\n# {module} {out}")
    with pytest.raises(AOTUnavailableError) as info:
        compile_aot()
    assert type(info.value) is error
    assert ("gone" if error is AOTCompilerMissingError else "nopython frontend") in str(info.value)
