"""Sensor noise drawn in the loop (engine/core/noise.py) against NumPy's Philox and Box-Muller.

The truth here is NumPy's own generator: ``Philox(key=seed)`` advanced by 3k, ``Generator.random``,
then Box-Muller from the same uniforms.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from engine.batch import BATCH_CHUNK_TICKS
from engine.core.layout import NZ_WIDTH
from engine.core.noise import BLOCKS_PER_TICK, philox_block, round_keys, tick_normals
from engine.presets import resolve
from engine.run import CHUNK_TICKS, simulate

REPO_ROOT = Path(__file__).resolve().parents[3]
SEEDS = (0, 1, 2026, 123456789, 2**63 - 1)
TICKS = (0, 1, 7, 239_999, 10**9)


def numpy_uniforms(seed: int, k: int) -> np.ndarray:
    """The twelve uniforms of tick k, from NumPy."""
    bits = np.random.Philox(key=seed)
    bits.advance(BLOCKS_PER_TICK * k)
    return np.random.Generator(bits).random(4 * BLOCKS_PER_TICK)


def box_muller_reference(u: np.ndarray) -> np.ndarray:
    """NZ_WIDTH normals from twelve uniforms, one value at a time with the C library's functions."""
    pairs = [(1.0 - u[2 * p], u[2 * p + 1]) for p in range(len(u) // 2)]
    cos = [math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2) for u1, u2 in pairs]
    sin = [math.sqrt(-2.0 * math.log(u1)) * math.sin(2.0 * math.pi * u2) for u1, u2 in pairs]
    return np.array(cos + sin)[:NZ_WIDTH]


@pytest.mark.parametrize("seed", SEEDS)
def test_philox_blocks_are_numpys_stream(seed: int) -> None:
    keys = round_keys(seed)
    for k in TICKS:
        words = [w for b in range(BLOCKS_PER_TICK) for w in philox_block(np.uint64(BLOCKS_PER_TICK * k + b + 1), keys)]
        uniforms = np.array([float(w >> np.uint64(11)) * 2.0**-53 for w in words])
        np.testing.assert_array_equal(uniforms, numpy_uniforms(seed, k))


@pytest.mark.parametrize("seed", SEEDS)
def test_tick_normals_are_box_muller_of_those_uniforms(seed: int) -> None:
    keys = round_keys(seed)
    Z = np.full(NZ_WIDTH, np.nan)
    for k in TICKS:
        tick_normals(k, keys, Z)
        u = numpy_uniforms(seed, k)
        np.testing.assert_array_equal(Z, box_muller_reference(u))
        # NumPy's vectorised log may round differently in the last bit (its own SIMD code).
        u1, u2 = 1.0 - u[0::2], u[1::2]
        r = np.sqrt(-2.0 * np.log(u1))
        vectorised = np.concatenate([r * np.cos(2.0 * np.pi * u2), r * np.sin(2.0 * np.pi * u2)])[:NZ_WIDTH]
        np.testing.assert_allclose(Z, vectorised, rtol=4e-16, atol=1e-300)


def test_normals_are_standard_and_independent() -> None:
    keys = round_keys(42)
    n = 20_000
    Z = np.empty((n, NZ_WIDTH))
    row = np.empty(NZ_WIDTH)
    for k in range(n):
        tick_normals(k, keys, row)
        Z[k] = row
    for j in range(NZ_WIDTH):
        assert stats.kstest(Z[:, j], "norm").pvalue > 1e-3, j
    corr = np.corrcoef(Z.T) - np.eye(NZ_WIDTH)
    assert np.abs(corr).max() < 5.0 / math.sqrt(n)  # about 5 sigma of a sample correlation
    lag = np.corrcoef(Z[:-1, 5], Z[1:, 5])[0, 1]  # a gyro axis, tick to tick
    assert abs(lag) < 5.0 / math.sqrt(n)


def test_plain_python_kernels_draw_the_same_bits() -> None:
    """SPINAXIS_JIT=0 runs the same source as Python on numpy.uint64 scalars: the same normals, exactly."""
    script = (
        "import numpy as np, engine.core.jit\n"
        "assert not engine.core.jit.JIT_ENABLED\n"
        "from engine.core.noise import round_keys, tick_normals\n"
        "Z = np.empty(11)\n"
        "for k in (0, 5, 239999):\n"
        "    tick_normals(k, round_keys(2026), Z)\n"
        "    print(' '.join(v.hex() for v in Z))\n"
    )
    env = dict(os.environ, SPINAXIS_JIT="0")
    env.pop("SPINAXIS_ENGINE", None)
    proc = subprocess.run(
        [sys.executable, "-c", script], env=env, cwd=REPO_ROOT, capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 0, proc.stderr
    Z = np.empty(NZ_WIDTH)
    expected = []
    for k in (0, 5, 239_999):
        tick_normals(k, round_keys(2026), Z)
        expected.append(" ".join(float(v).hex() for v in Z))
    assert proc.stdout.split("\n")[:3] == expected


@pytest.mark.parametrize(("step_s", "sample_s"), [(0.5, 1.0), (0.3, 0.6)])
def test_noisy_run_does_not_depend_on_chunks(step_s: float, sample_s: float) -> None:
    """A run alone in a worker (progress reported, chunks of CHUNK_TICKS), in a batch (one chunk
    under BATCH_CHUNK_TICKS) and in chunks of an odd size is the same run, bit for bit.

    With ``step_s`` 0.3 s a coasting step is 6 ticks, which divides no chunk size here.
    """
    scenario = resolve(
        "celestial-scan",
        {
            "duration_s": 10_800.0,  # 216,000 ticks: past one worker chunk
            "step_s": step_s,
            "telemetry.sample_interval_s": sample_s,
            "seed": 11,
            "sensors.gyros.noise_deg_s": 1e-4,
            "sensors.gyros.drift_deg_s_per_sqrt_s": 1e-6,
            "sensors.fine_sun.noise_deg": 0.01,
            "sensors.coarse_sun.noise_deg": 0.5,
        },
    )
    assert CHUNK_TICKS < round(scenario.duration_s / scenario.control.control_period_s) < BATCH_CHUNK_TICKS
    in_batch = simulate(scenario, chunk_ticks=BATCH_CHUNK_TICKS)
    assert in_batch.status == "succeeded"
    for label, run in (
        ("alone in a worker", simulate(scenario, progress=lambda fraction: None)),
        ("chunks of 7,777 ticks", simulate(scenario, chunk_ticks=7_777)),
    ):
        for name, values in in_batch.telemetry.items():
            np.testing.assert_array_equal(values, run.telemetry[name], err_msg=f"{name}, {label}")
        assert in_batch.events == run.events, label
    # The noise reaches the measurements: the gyro rates differ from the noise-free run's.
    quiet = simulate(scenario.model_copy(update={"sensors": resolve("celestial-scan", {}).sensors}))
    assert np.abs(in_batch.telemetry["gyro_x"] - quiet.telemetry["gyro_x"]).max() > 1e-4
