"""Many runs in one task: the members of a sweep side by side, on threads.

Each member keeps its own arrays and runs the very same compiled loop as a single run, so a
member's results are identical to running it alone (tests/engine/test_batch.py); the batch only
removes the per-run start-up and spreads members over cores (numba ``prange``).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from engine import jit
from engine.integrators import STATUS_OK
from engine.jit import parallel_kernel, prange
from engine.sim import layout as L
from engine.sim.loop import run_chunk
from engine.sim.run import SimResult, collect
from engine.sim.setup import RunArrays, build, noise_block, ticks
from engine.sim.state import C_K, C_N_EV, C_N_REC
from schemas.scenario import Scenario

# Upper bound on the noise buffer of one batch chunk [bytes].
NOISE_BYTES = 64 * 2**20


@parallel_kernel
def _run_members(
    S: np.ndarray, F: np.ndarray, A: np.ndarray, C: np.ndarray, P: np.ndarray, PI: np.ndarray,
    LAW: np.ndarray, CMD: np.ndarray, n_cmd: np.ndarray, orb: np.ndarray, eph: np.ndarray,
    I9: np.ndarray, Ii9: np.ndarray, noise: np.ndarray, noise_k0: np.ndarray, k_stop: np.ndarray,
    REC: np.ndarray, EV: np.ndarray, IV: np.ndarray, status: np.ndarray,
) -> None:  # fmt: skip
    for i in prange(S.shape[0]):
        if status[i] != 0 or C[i, C_K] >= k_stop[i]:
            continue
        a = I9[i]
        b = Ii9[i]
        status[i] = run_chunk(
            S[i], F[i], A[i], C[i], P[i], PI[i], LAW[i], CMD[i, : n_cmd[i]], orb[i], eph[i],
            (a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8]),
            (b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7], b[8]),
            noise[i], noise_k0[i], k_stop[i], REC[i], EV[i], IV[i],
        )  # fmt: skip


def _stack(
    runs: Sequence[RunArrays], name: str, *, used: int | None = None, spare: np.ndarray | None = None
) -> np.ndarray:
    """The members' arrays ``name`` as one zero-padded ``[member, ...]`` array.

    ``used``: the counter (C index) of the rows written so far in an output buffer; only those
    are copied and the rest is left as it is (the loop writes a row before anything reads it), in
    ``spare`` when that has the shape: a previous group's buffer, already touched (first-touching
    a fresh one costs as much as the physics).
    """
    arrays = [getattr(r, name) for r in runs]
    shape = (len(arrays), *(max(a.shape[d] for a in arrays) for d in range(arrays[0].ndim)))
    if used is None:
        out = np.zeros(shape, dtype=arrays[0].dtype)
        for i, a in enumerate(arrays):
            out[i][tuple(slice(0, n) for n in a.shape)] = a
        return out
    out = spare if spare is not None and spare.shape == shape else np.empty(shape, dtype=arrays[0].dtype)
    for i, (r, a) in enumerate(zip(runs, arrays, strict=True)):
        rows = int(r.C[used])
        out[i, :rows] = a[:rows]
    return out


def simulate_many(
    scenarios: Sequence[Scenario],
    *,
    progress: Callable[[float], None] | None = None,
    should_cancel: Callable[[], bool] | None = None,
    chunk_ticks: int = 50_000,
    group: int = 64,
) -> list[SimResult]:
    """Run every scenario; results in the same order, each identical to ``simulate`` alone.

    Members run ``group`` at a time, which bounds the memory of the loop's buffers; ``progress``
    is the fraction of all members' ticks done.
    """
    results: list[SimResult] = []
    spare: dict[str, np.ndarray] = {}  # output buffers handed from group to group
    ticks_all = float(sum(max(1, build_ticks(s)) for s in scenarios))
    ticks_done = 0.0
    for start in range(0, len(scenarios), max(1, group)):
        part = scenarios[start : start + max(1, group)]
        part_ticks = float(sum(max(1, build_ticks(s)) for s in part))

        def part_progress(fraction: float, done: float = ticks_done, size: float = part_ticks) -> None:
            if progress is not None:
                progress((done + fraction * size) / ticks_all)

        out = _simulate_group(part, part_progress, should_cancel, chunk_ticks, spare)
        results += out
        ticks_done += part_ticks
        if any(r.status == "cancelled" for r in out):
            results += [SimResult(status="cancelled", scenario=s) for s in scenarios[len(results) :]]
            break
    return results


def build_ticks(scenario: Scenario) -> int:
    """Ticks of the run of ``scenario`` (its share of the batch's progress)."""
    return ticks(scenario.duration_s, scenario.control.control_period_s)


def _simulate_group(
    scenarios: Sequence[Scenario],
    progress: Callable[[float], None] | None,
    should_cancel: Callable[[], bool] | None,
    chunk_ticks: int,
    spare: dict[str, np.ndarray],
) -> list[SimResult]:
    """Run one group of members.

    ``spare`` offers output buffers to reuse and receives this group's, which no result refers to
    (telemetry and events are copied out of them).
    """
    wall0 = time.perf_counter()
    runs = [build(s) for s in scenarios]
    n = len(runs)
    S, F, A, C = (_stack(runs, k) for k in ("S", "F", "A", "C"))
    P, PI, LAW, CMD = (_stack(runs, k) for k in ("P", "PI", "LAW", "CMD"))
    orb, eph = _stack(runs, "orb"), _stack(runs, "eph")
    REC = _stack(runs, "REC", used=C_N_REC, spare=spare.pop("REC", None))
    EV = _stack(runs, "EV", used=C_N_EV, spare=spare.pop("EV", None))
    IV = _stack(runs, "IV")
    IV[:] = np.where(IV == 0.0, np.nan, IV) if IV.size else IV
    for i, r in enumerate(runs):
        IV[i, : r.IV.shape[0]] = r.IV
    n_cmd = np.array([r.CMD.shape[0] for r in runs], dtype=np.int64)
    I9 = np.array([r.I9 for r in runs])
    Ii9 = np.array([r.Iinv9 for r in runs])
    k_total = np.array([r.k_total for r in runs], dtype=np.int64)
    status = np.zeros(n, dtype=np.int64)
    noisy = any(r.noisy for r in runs)
    if noisy:
        chunk_ticks = max(1, min(chunk_ticks, NOISE_BYTES // (8 * L.NZ_WIDTH * n)))
    cancelled = False
    while True:
        k_now = C[:, C_K].copy()
        active = (k_now < k_total) & (status == STATUS_OK)
        if not active.any():
            break
        if should_cancel is not None and should_cancel():
            cancelled = True
            break
        k_stop = np.minimum(k_total, k_now + chunk_ticks)
        if noisy:
            width = int((k_stop - k_now).max()) + 1
            noise = np.zeros((n, width, L.NZ_WIDTH))
            for i, r in enumerate(runs):
                if r.noisy and active[i]:
                    block = noise_block(r.scenario, int(k_now[i]), int(k_stop[i]))
                    noise[i, : block.shape[0]] = block
        else:
            noise = np.zeros((n, 1, L.NZ_WIDTH))
        _run_members(S, F, A, C, P, PI, LAW, CMD, n_cmd, orb, eph, I9, Ii9, noise, k_now, k_stop, REC, EV, IV, status)
        if progress is not None:
            progress(float(np.sum(np.minimum(C[:, C_K], k_total))) / float(np.sum(k_total)))
    loop_s = time.perf_counter() - wall0
    if cancelled:
        return [SimResult(status="cancelled", scenario=r.scenario) for r in runs]

    def member(i: int) -> SimResult:
        r = runs[i]
        for name, big in (("S", S), ("F", F), ("A", A), ("C", C), ("LAW", LAW)):
            arr = getattr(r, name)
            arr[...] = big[i][tuple(slice(0, m) for m in arr.shape)]
        r.REC = REC[i, : r.REC.shape[0]]
        r.EV = EV[i, : r.EV.shape[0]]
        r.IV = IV[i, : r.IV.shape[0]]
        return collect(r, int(status[i]), wall0, loop_s / n)

    # Each member's post-processing reads only its own arrays; the compiled parts release the GIL.
    with ThreadPoolExecutor(max_workers=max(1, min(n, _threads()))) as pool:
        results = list(pool.map(member, range(n)))
    spare.update(REC=REC, EV=EV)
    return results


def _threads() -> int:
    """The engine's thread count (numba's; 1 without numba)."""
    if not jit.JIT_ENABLED:
        return 1
    import numba

    return int(numba.get_num_threads())
