"""benchmarks/scale_montecarlo.py works: a small sweep through ``spinaxis serve`` reports every figure."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def test_the_benchmark_runs_a_small_sweep_and_reports_its_figures() -> None:
    done = subprocess.run(
        [sys.executable, str(ROOT / "benchmarks" / "scale_montecarlo.py"), "--members", "6", "--workers", "1",
         "--sample-interval-s", "10"],
        capture_output=True, text=True, timeout=240, cwd=ROOT,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr[-3000:]
    report = json.loads(done.stdout.strip().splitlines()[-1])
    assert report["state"] == "succeeded" and report["completed"] == 6
    assert report["steps_per_member"] == 24000.0
    assert report["telemetry_samples_per_member"] == 1201
    for key in ("wall_s", "ns_per_member_step", "member_runs_per_s_per_core", "peak_rss_mib_per_worker",
                "database_mib"):  # fmt: skip
        assert report[key] > 0, key
    # The figures are the ones their definitions give from the measured wall time.
    members, workers, wall = report["members"], report["workers"], report["wall_s"]
    assert report["ns_per_member_step"] == pytest.approx(wall * workers / (members * 24000.0) * 1e9, rel=0.02)
    assert report["member_runs_per_s"] == pytest.approx(members / wall, rel=0.02)
    assert report["member_runs_per_s_per_core"] == pytest.approx(members / wall / workers, rel=0.02)
    cores = os.cpu_count() or 1
    # Reported to 2 decimals: on a machine of many cores the rounding alone exceeds 2 %.
    per_core = report["member_runs_per_s_per_machine_core"]
    assert per_core == pytest.approx(members / wall / cores, rel=0.02, abs=0.006)
    # The database holds at least the telemetry kept (7 channels of 1,201 doubles a member), and
    # not orders of magnitude more; a worker's memory is that of a Python process with the engine.
    raw_mib = members * report["channels"] * 1201 * 8 / 2**20
    assert report["channels"] == 7 and raw_mib < report["database_mib"] < raw_mib + 50.0
    assert 50.0 < report["peak_rss_mib_per_worker"] < 4000.0 and 50.0 < report["peak_rss_mib_api"] < 4000.0
