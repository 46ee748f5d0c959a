"""Run a scenario: build the arrays, drive the compiled loop in chunks, collect the results."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from engine.arrays import RunArrays
from engine.core import jit
from engine.core import layout as L
from engine.core.layout import C_EV_DROPPED, C_K, C_N_EV, C_N_IV, C_N_REC, STATUS_DIVERGED, STATUS_NONFINITE, STATUS_OK
from engine.core.loop import run_chunk
from engine.metrics import computed_channels, summary_metrics
from engine.setup import build
from engine.telemetry import channels_from_record, events_from_record
from schemas.scenario import Scenario

RunStatus = Literal["succeeded", "failed", "cancelled"]

# Ticks between progress reports and cancellation checks: at most about 40 ms of loop (200 ns a
# control tick), and few enough returns to Python: each waits for the GIL, which a worker's other
# thread may hold for its 5 ms switch interval (at 20,000 ticks a 200-minute member's loop ran
# 7.3 against 6.0 ms next to a thread storing results).
CHUNK_TICKS = 200_000


@dataclass
class SimResult:
    """Outcome of one run: telemetry in the catalog units, events, summary metrics."""

    status: RunStatus
    scenario: Scenario
    telemetry: dict[str, np.ndarray] = field(default_factory=dict)
    events: list[dict[str, Any]] = field(default_factory=list)
    metrics: dict[str, Any] = field(default_factory=dict)
    error: dict[str, Any] | None = None
    wall_s: float = 0.0
    loop_s: float = 0.0


def advance(run: RunArrays, k_stop: int) -> int:
    """Run the compiled loop from the current tick to ``k_stop``; returns the loop status."""
    return int(
        jit.compiled(run_chunk)(
            run.S, run.F, run.A, run.C, run.P, run.PI, run.LAW, run.CMD, run.orb, run.eph,
            run.I9, run.Iinv9, run.NK, run.Z, k_stop, run.REC, run.EV, run.IV,
        )
    )  # fmt: skip


def simulate(
    scenario: Scenario,
    *,
    progress: Callable[[float], None] | None = None,
    should_cancel: Callable[[], bool] | None = None,
    chunk_ticks: int | None = None,
    buffers: dict[str, np.ndarray] | None = None,
) -> SimResult:
    """Run ``scenario`` to the end (or to a failure or cancellation) and collect the results.

    ``progress(fraction)`` is called between chunks with the simulated-time fraction; when
    ``should_cancel()`` returns True the run stops with status "cancelled" and no results.
    ``buffers``: the loop's output buffers of an earlier run, reused when their shapes match (the
    loop writes every entry it reads, and first-touching fresh megabytes costs about as much as the
    physics); receives this run's, which no result refers to.
    """
    wall0 = time.perf_counter()
    run = build(scenario, spare=buffers)
    step = chunk_ticks or (CHUNK_TICKS if (progress or should_cancel) else run.k_total)
    # A chunk never ends inside a coasting step (the loop would shorten that step): a run's results
    # do not depend on how it is chunked, alone, in a batch or in a worker.
    coarse = int(run.PI[L.PI_COARSE_TICKS])
    step = max(coarse, step - step % coarse)
    status = STATUS_OK
    loop_s = 0.0
    while int(run.C[C_K]) < run.k_total:
        if should_cancel is not None and should_cancel():
            return SimResult(status="cancelled", scenario=scenario, wall_s=time.perf_counter() - wall0)
        k_stop = min(run.k_total, int(run.C[C_K]) + step)
        t0 = time.perf_counter()
        status = advance(run, k_stop)
        loop_s += time.perf_counter() - t0
        if status != STATUS_OK:
            break
        if progress is not None:
            progress(int(run.C[C_K]) / run.k_total)
    result = collect(run, status, wall0, loop_s)
    if buffers is not None:
        buffers.update(REC=run.REC, EV=run.EV)
    return result


def collect(run: RunArrays, status: int, wall0: float, loop_s: float) -> SimResult:
    """Telemetry, events and metrics from the loop's buffers."""
    n_rec = int(run.C[C_N_REC])
    rec = run.REC[:, :n_rec]
    channels = run.scenario.telemetry.channels
    # The metrics' own channels that the run does not keep are read here only: no copies of them.
    computed = computed_channels(channels)
    metric_only = () if channels is None or computed is None else computed.difference(channels)
    telemetry = channels_from_record(rec, run, computed, views=metric_only)
    events = events_from_record(run.EV[: int(run.C[C_N_EV])])
    n_iv = min(int(run.C[C_N_IV]), run.IV.shape[0])
    metrics = summary_metrics(run, telemetry, run.IV[:n_iv], rec)
    metrics["events_dropped"] = int(run.C[C_EV_DROPPED])
    metrics["loop_wall_s"] = round(loop_s, 6)
    if channels is not None:
        telemetry = {name: telemetry[name] for name in channels}
    error = None
    out_status: RunStatus = "succeeded"
    if status != STATUS_OK:
        out_status = "failed"
        t_fail = int(run.C[C_K]) * run.tick_s
        if status == STATUS_NONFINITE:
            error = {
                "type": L.STATUS_NAMES[status],
                "title": "The state became NaN or infinite",
                "detail": f"the attitude state became non-finite at t = {t_fail:.3f} s",
                "t_s": t_fail,
            }
        else:
            assert status == STATUS_DIVERGED
            error = {
                "type": L.STATUS_NAMES[status],
                "title": "The simulation diverged",
                "detail": (
                    f"a body rate exceeded max_rate_deg_s = {run.scenario.max_rate_deg_s:g} deg/s at t = {t_fail:.3f} s"
                ),
                "t_s": t_fail,
            }
    return SimResult(
        status=out_status,
        scenario=run.scenario,
        telemetry=telemetry,
        events=events,
        metrics=metrics,
        error=error,
        wall_s=time.perf_counter() - wall0,
        loop_s=loop_s,
    )
