"""Many runs in one task: the members of a sweep side by side, one per engine thread.

Each member runs exactly the path of a single run (engine.run.simulate), so its results are
identical to running it alone (tests/engine/test_batch.py). The compiled loop and the telemetry
kernel release the GIL, so while one thread is in Python (set-up, metrics, events) another is
simulating; each thread also keeps its member's touched output buffers for the next member.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from engine.core import jit
from engine.run import SimResult, simulate
from engine.setup import ticks
from schemas.scenario import Scenario

# Ticks between a member's progress and cancellation checks: a 200-minute member at 20 Hz in one
# piece, at most about 0.2 s of loop (see engine.run.CHUNK_TICKS).
BATCH_CHUNK_TICKS = 1_000_000

_local = threading.local()  # per engine thread: the output buffers of its last member
_pools_lock = threading.Lock()
_pools: dict[int, ThreadPoolExecutor] = {}


def _engine_pool(size: int) -> ThreadPoolExecutor:
    """The process's ``size`` engine threads, kept from batch to batch (and their buffers with them)."""
    with _pools_lock:
        if size not in _pools:
            _pools[size] = ThreadPoolExecutor(max_workers=size, thread_name_prefix=f"engine{size}")
        return _pools[size]


def _buffers() -> dict[str, np.ndarray]:
    if not hasattr(_local, "buffers"):
        _local.buffers = {}
    buffers: dict[str, np.ndarray] = _local.buffers
    return buffers


def simulate_many(
    scenarios: Sequence[Scenario],
    *,
    progress: Callable[[float], None] | None = None,
    should_cancel: Callable[[], bool] | None = None,
    chunk_ticks: int = BATCH_CHUNK_TICKS,
    threads: int | None = None,
) -> list[SimResult]:
    """Run every scenario; results in the same order, each identical to ``simulate`` alone.

    See :func:`simulate_each` for the arguments.
    """
    results = simulate_each(
        scenarios, progress=progress, should_cancel=should_cancel, chunk_ticks=chunk_ticks, threads=threads
    )
    return list(results)


def simulate_each(
    scenarios: Sequence[Scenario],
    *,
    progress: Callable[[float], None] | None = None,
    should_cancel: Callable[[], bool] | None = None,
    chunk_ticks: int = BATCH_CHUNK_TICKS,
    threads: int | None = None,
) -> Iterator[SimResult]:
    """Start every scenario on the engine threads; yields the results in order as they finish.

    The caller can store a member while the others still run. A member that raises raises here, at
    its place in the order: the members not started by then are cancelled, those running finish and
    are discarded.

    ``threads``: members run at once (default: the engine's thread count). ``progress`` is the
    fraction of all members' ticks done, never decreasing. Once ``should_cancel()`` is True, the
    members running stop at their next chunk: every member not finished by then is "cancelled",
    those finished keep their results.
    """
    n = len(scenarios)
    weights = [float(max(1, build_ticks(s))) for s in scenarios]
    total = sum(weights)
    done = [0.0] * n
    done_total = [0.0]  # sum(done), kept as it changes: a batch reports progress per member chunk
    lock = threading.Lock()
    cancelled = threading.Event()

    def member(i: int) -> SimResult:
        scenario = scenarios[i]
        if cancelled.is_set():
            return SimResult(status="cancelled", scenario=scenario)

        def member_progress(fraction: float) -> None:
            if progress is None:
                return
            with lock:
                step = max(0.0, fraction * weights[i] - done[i])
                done[i] += step
                done_total[0] += step
                progress(min(1.0, done_total[0] / total))

        def cancel() -> bool:
            if not cancelled.is_set() and should_cancel is not None and should_cancel():
                cancelled.set()
            return cancelled.is_set()

        result = simulate(
            scenario, progress=member_progress, should_cancel=cancel, chunk_ticks=chunk_ticks, buffers=_buffers()
        )
        if result.status != "cancelled":
            member_progress(1.0)
        return result

    if n == 0:
        return iter(())
    return _engine_pool(max(1, threads or _threads())).map(member, range(n))


def build_ticks(scenario: Scenario) -> int:
    """Ticks of the run of ``scenario`` (its share of the batch's progress)."""
    return ticks(scenario.duration_s, scenario.control.control_period_s)


def _threads() -> int:
    """The engine's thread count (numba's; 1 without numba)."""
    if not jit.JIT_ENABLED:
        return 1
    import numba

    return int(numba.get_num_threads())
