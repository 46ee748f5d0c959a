"""The numba-compiled engine and the same source run as plain Python (SPINAXIS_JIT=0) give the same runs.

The compiled kernels may contract a*b+c into FMA, so the two differ in the last bits; the telemetry is
compared at 1e-9 of each channel's scale, events by type, count and time, metrics to their rounding.
The plain-Python run happens in a subprocess (the switch is read once, at import of engine.core.jit).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import engine.core.jit
from engine.core.dynamics import inertia9, principal_coefficients, state_derivative
from engine.core.environment import half_step_rotation, orbit_trig
from engine.core.integrators import momentum_I, rk4_step, rk4_step_principal
from engine.presets import resolve
from engine.run import simulate
from engine.setup import build, initial_state

# The in-process run is compiled: by the numba JIT, or by the ahead-of-time loop (SPINAXIS_ENGINE=aot).
COMPILED = engine.core.jit.JIT_ENABLED or engine.core.jit.AOT is not None
pytestmark = pytest.mark.skipif(not COMPILED, reason="the engine is not compiled in this process")

REPO_ROOT = Path(__file__).resolve().parents[3]
CASES = {"gg-free-spin": 600.0, "celestial-scan": 3000.0}  # [s] short: the plain-Python run takes ~3 s
NO_JIT_WALL_LIMIT_S = 60.0

REL = 1e-9  # of each channel's scale; measured at most 3e-12 N·m·s on h (scale 760) and 2e-13 deg on angles

_SCRIPT = r"""
import json, sys, time
import numpy as np
import engine.core.jit
assert not engine.core.jit.JIT_ENABLED, "SPINAXIS_JIT=0 did not turn numba off"
assert engine.core.jit.AOT is None, "the ahead-of-time loop was loaded"
from engine.presets import resolve
from engine.run import simulate
out = sys.argv[1]
cases = json.loads(sys.argv[2])
for name, duration in cases.items():
    t0 = time.perf_counter()
    r = simulate(resolve(name, {"duration_s": duration}))
    np.savez(f"{out}/{name}.npz", **r.telemetry)
    with open(f"{out}/{name}.json", "w") as fh:
        json.dump({"status": r.status, "events": r.events, "metrics": r.metrics,
                   "wall_s": time.perf_counter() - t0}, fh)
"""


@pytest.fixture(scope="module")
def no_jit_runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, tuple[dict, dict]]:
    out = tmp_path_factory.mktemp("nojit")
    env = dict(os.environ, SPINAXIS_JIT="0")
    env.pop("SPINAXIS_ENGINE", None)
    t0 = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, "-c", _SCRIPT, str(out), json.dumps(CASES)],
        env=env,
        cwd=REPO_ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    wall = time.perf_counter() - t0
    assert proc.returncode == 0, proc.stderr
    assert wall < NO_JIT_WALL_LIMIT_S  # keep the suite fast
    runs = {}
    for name in CASES:
        with np.load(out / f"{name}.npz") as npz:
            tel = {k: npz[k] for k in npz.files}
        runs[name] = (tel, json.loads((out / f"{name}.json").read_text()))
    return runs


@pytest.fixture(scope="module")
def jit_runs() -> dict:
    return {name: simulate(resolve(name, {"duration_s": duration})) for name, duration in CASES.items()}


@pytest.mark.parametrize("name", list(CASES))
def test_telemetry_agrees_jit_vs_python(name: str, no_jit_runs, jit_runs) -> None:
    """Every channel: |compiled - python| <= 1e-9 x max(1, the channel's largest magnitude)."""
    tel_py, _ = no_jit_runs[name]
    result = jit_runs[name]
    assert result.status == "succeeded"
    assert set(result.telemetry) == set(tel_py)
    for channel, ref in tel_py.items():
        got = result.telemetry[channel]
        assert got.shape == ref.shape, channel
        scale = max(1.0, float(np.abs(ref).max()))
        atol = REL * scale
        worst = float(np.abs(got - ref).max())
        assert worst <= atol, f"{channel}: {worst:.3g} > {atol:.3g}"


@pytest.mark.parametrize("name", list(CASES))
def test_events_and_metrics_agree_jit_vs_python(name: str, no_jit_runs, jit_runs) -> None:
    """Events: same types in the same order, times and pulse widths within 1e-9 s; metrics equal to 1e-6 rel."""
    _, doc = no_jit_runs[name]
    result = jit_runs[name]
    assert doc["status"] == result.status
    ev_py, ev_jit = doc["events"], result.events
    assert [e["type"] for e in ev_jit] == [e["type"] for e in ev_py]
    for a, b in zip(ev_jit, ev_py, strict=True):
        assert set(a) == set(b)
        for key, value in b.items():
            if isinstance(value, float):
                assert a[key] == pytest.approx(value, abs=1e-9), (key, a, b)
            else:
                assert a[key] == value, (key, a, b)
    m_py = {k: v for k, v in doc["metrics"].items() if k != "loop_wall_s"}
    m_jit = {k: v for k, v in result.metrics.items() if k != "loop_wall_s"}
    assert m_jit.keys() == m_py.keys()
    _assert_nested_close(m_jit, m_py)


def test_celestial_scan_window_holds_one_control_interval(jit_runs, no_jit_runs) -> None:
    """The 3000 s celestial-scan window exercises the control path: one interval, thruster pulses, in both runs."""
    result = jit_runs["celestial-scan"]
    _, doc = no_jit_runs["celestial-scan"]
    assert result.metrics["control_interval_count"] == 1
    assert doc["metrics"]["control_interval_count"] == 1
    assert sum(1 for e in result.events if e["type"] == "thruster_pulse") > 0
    assert doc["wall_s"] < NO_JIT_WALL_LIMIT_S


def _assert_nested_close(a, b, path: str = "metrics") -> None:
    if isinstance(b, dict):
        assert isinstance(a, dict) and a.keys() == b.keys(), path
        for k in b:
            _assert_nested_close(a[k], b[k], f"{path}.{k}")
    elif isinstance(b, list):
        assert isinstance(a, list) and len(a) == len(b), path
        for k, (x, y) in enumerate(zip(a, b, strict=True)):
            _assert_nested_close(x, y, f"{path}[{k}]")
    elif isinstance(b, float):
        assert a == pytest.approx(b, rel=1e-6, abs=1e-9), path
    else:
        assert a == b, path


# --- kernel level: the compiled function and its Python source on the same inputs ----------------------


@pytest.mark.skipif(not engine.core.jit.JIT_ENABLED, reason="the kernels are plain Python in this process")
def test_kernels_agree_with_their_python_source() -> None:
    """state_derivative, rk4_step and rk4_step_principal compiled vs .py_func: 1e-13 relative."""
    rng = np.random.default_rng(20240611)
    run = build(resolve("gg-free-spin", {"duration_s": 10.0}))
    I_B = run.I_B + np.array([[0.0, 300.0, -200.0], [300.0, 0.0, 150.0], [-200.0, 150.0, 0.0]])
    I9, Iinv9 = inertia9(I_B), inertia9(np.linalg.inv(I_B))
    for _ in range(50):
        q = rng.standard_normal(4)
        q /= np.linalg.norm(q)
        w = rng.uniform(-0.05, 0.05, 3)
        n = rng.standard_normal(3)
        n /= np.linalg.norm(n)
        tq = rng.uniform(-10.0, 10.0, 3)
        args = (*q, *w, *n, 3.9e-6, I9, Iinv9, *tq)
        compiled = np.array(state_derivative(*args))
        python = np.array(state_derivative.py_func(*args))
        assert np.abs(compiled - python).max() <= 1e-13 * np.abs(python).max()
    x = tuple(float(v) for v in initial_state(run.scenario, run.orbit))
    h = 0.5
    rot = half_step_rotation(h, run.orb)
    trig = orbit_trig(123.0, run.orb)
    c = rk4_step(x, h, trig, rot, run.orb, I9, Iinv9, 1.0, -2.0, 0.5, True)
    p = rk4_step.py_func(x, h, trig, rot, run.orb, I9, Iinv9, 1.0, -2.0, 0.5, True)
    for part_c, part_p in zip(c, p, strict=True):  # state, step-end trig, GG impulse, thruster impulse
        a, b = np.array(part_c), np.array(part_p)
        assert np.abs(b).max() > 0.0
        assert np.abs(a - b).max() <= 1e-13 * float(np.abs(b).max())
    I_diag = tuple(float(v) for v in np.diag(run.I_B))
    coef = principal_coefficients(*I_diag)
    H0 = momentum_I(x, I_diag)
    c = rk4_step_principal(x, h, trig, rot, run.orb, I_diag, coef, H0, 1.0, -2.0, 0.5)
    p = rk4_step_principal.py_func(x, h, trig, rot, run.orb, I_diag, coef, H0, 1.0, -2.0, 0.5)
    for part_c, part_p in zip(c, p, strict=True):  # state, trig, GG impulse, thruster impulse, momentum
        a, b = np.array(part_c), np.array(part_p)
        assert np.abs(b).max() > 0.0
        assert np.abs(a - b).max() <= 1e-13 * float(np.abs(b).max())
