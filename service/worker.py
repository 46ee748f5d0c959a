"""The worker function: ``process_run(ctx, job)`` claims a run, simulates it and stores the outcome.

Any queue can drive it (the local worker processes, or a broker actor later). While the engine runs,
a :class:`LeaseKeeper` thread renews the lease, writes progress and picks up cancel requests every
``heartbeat_s``. The results and the final state are written in one transaction, fenced on the
attempt, so a run is never seen as succeeded with half its data, and a worker that lost its lease
writes nothing.

Retries: an attempt lost to the infrastructure (dead worker, OSError, MemoryError, database errors)
is re-queued, at most ``max_attempts`` times; a scenario error or a numerical failure is final.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import sqlalchemy.exc
from pydantic import ValidationError

from schemas.scenario import Scenario
from schemas.telemetry import CHANNEL_NAMES
from service.db import Database, utcnow
from service.problems import run_error
from service.queue import Job, JobQueue
from service.runs import repository
from service.settings import Settings
from service.storage.results import write_results

log = logging.getLogger(__name__)

INFRA_ERRORS: tuple[type[BaseException], ...] = (OSError, MemoryError, sqlalchemy.exc.OperationalError)


@dataclass
class WorkerContext:
    """What the worker function needs; ``stopping()`` is True when the process is shutting down."""

    db: Database
    settings: Settings
    worker_id: str
    queue: JobQueue
    stopping: Callable[[], bool] = field(default=lambda: False)


class LeaseKeeper:
    """Renews the lease of one attempt in a thread; answers the engine's ``should_cancel``."""

    def __init__(self, ctx: WorkerContext, run_id: str, attempt: int) -> None:
        self.ctx = ctx
        self.run_id = run_id
        self.attempt = attempt
        self.progress = 0.0
        self.cancel_requested = False
        self.lost = False
        self._last_renewal = time.monotonic()
        self._done = threading.Event()
        self._thread = threading.Thread(target=self._loop, name=f"lease-{run_id}", daemon=True)

    def __enter__(self) -> LeaseKeeper:
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._done.set()
        self._thread.join(timeout=10.0)

    def set_progress(self, fraction: float) -> None:
        """The engine's ``progress`` callback (simulated-time fraction)."""
        if np.isfinite(fraction):
            self.progress = min(max(float(fraction), 0.0), 1.0)

    def should_cancel(self) -> bool:
        """The engine's ``should_cancel`` callback: user cancel, lost lease, or shutdown."""
        return self.cancel_requested or self.lost or self.ctx.stopping()

    def renew(self) -> None:
        now = utcnow()
        try:
            with self.ctx.db.write() as conn:
                renewal = repository.renew(
                    conn, self.run_id, self.attempt, self.progress, now, self.ctx.settings.lease_s
                )
        except sqlalchemy.exc.OperationalError as exc:
            log.warning("lease renewal of %s failed: %s", self.run_id, exc)
            if time.monotonic() - self._last_renewal > self.ctx.settings.lease_s:
                self.lost = True
            return
        self._last_renewal = time.monotonic()
        if not renewal.held:
            log.warning("run %s attempt %d: lease lost, abandoning", self.run_id, self.attempt)
            self.lost = True
        self.cancel_requested = renewal.cancel_requested

    def _loop(self) -> None:
        while not self._done.wait(self.ctx.settings.heartbeat_s):
            self.renew()
            if self.lost:
                return


class EngineContractError(RuntimeError):
    """The engine returned something the service cannot store."""


def checked_telemetry(telemetry: Mapping[str, Any]) -> dict[str, np.ndarray]:
    """The engine's telemetry in catalog order, as float64 arrays of one length (t first)."""
    unknown = [name for name in telemetry if name not in CHANNEL_NAMES]
    if unknown:
        raise EngineContractError(f"telemetry has unknown channel(s): {', '.join(unknown)}")
    if "t" not in telemetry:
        raise EngineContractError("telemetry has no 't' channel")
    out = {name: np.asarray(telemetry[name], dtype=np.float64) for name in CHANNEL_NAMES if name in telemetry}
    n = out["t"].shape
    bad = [name for name, arr in out.items() if arr.ndim != 1 or arr.shape != n]
    if bad:
        raise EngineContractError(f"telemetry channel(s) {', '.join(bad)} differ in shape from t {n}")
    t = out["t"]
    if t.size and (not np.isfinite(t).all() or np.any(np.diff(t) < 0)):
        raise EngineContractError("telemetry time t is not finite and non-decreasing")
    return out


def _engine_error_problem(error: Mapping[str, Any] | None) -> dict[str, Any]:
    error = dict(error or {})
    kind = str(error.pop("type", "simulation-failed"))
    slug = kind if kind in ("numerical-divergence", "non-finite-state") else "simulation-failed"
    detail = str(error.pop("detail", error.get("title", "the simulation failed")))
    error.pop("title", None)
    extra = {k: v for k, v in error.items() if isinstance(v, str | int | float | bool) or v is None}
    if slug == "simulation-failed":
        extra["engine_type"] = kind
    return run_error(slug, detail, **extra)


def _with_retries(fn: Callable[[], bool], what: str, attempts: int = 3) -> bool:
    for i in range(attempts):
        try:
            return fn()
        except sqlalchemy.exc.OperationalError as exc:
            if i == attempts - 1:
                raise
            log.warning("%s failed (%s); retrying", what, exc)
            time.sleep(0.5 * (i + 1))
    return False  # pragma: no cover


def claim_job(ctx: WorkerContext, job: Job) -> repository.Claim | None:
    with ctx.db.write() as conn:
        return repository.claim(conn, job.run_id, job.attempt, ctx.worker_id, utcnow(), ctx.settings.lease_s)


def _finish(ctx: WorkerContext, claim: repository.Claim, state: str, **kwargs: Any) -> bool:
    def go() -> bool:
        with ctx.db.write() as conn:
            return repository.finish(conn, claim.run_id, claim.attempt, state, utcnow(), **kwargs)

    return _with_retries(go, f"finishing run {claim.run_id}")


def _store(ctx: WorkerContext, claim: repository.Claim, state: str, result: Any, error: dict[str, Any] | None) -> bool:
    """Results and final state in one transaction, or nothing (the attempt no longer holds the run)."""
    telemetry = checked_telemetry(result.telemetry) if result.telemetry else {}
    events = list(result.events or [])
    metrics = dict(result.metrics or {})

    def go() -> bool:
        with ctx.db.write() as conn:
            held = repository.finish(
                conn,
                claim.run_id,
                claim.attempt,
                state,
                utcnow(),
                error=error,
                telemetry_samples=int(telemetry["t"].shape[0]) if telemetry else 0,
                telemetry_channels=list(telemetry),
            )
            if not held:
                return False  # nothing was written: the attempt no longer holds the run
            write_results(
                conn,
                claim.run_id,
                claim.attempt,
                telemetry=telemetry,
                events=events,
                metrics=metrics,
                chunk_samples=ctx.settings.telemetry_chunk_samples,
            )
            return True

    return _with_retries(go, f"storing run {claim.run_id}")


def _lost(ctx: WorkerContext, claim: repository.Claim, reason: str) -> None:
    with ctx.db.write() as conn:
        requeued = repository.release_lost(
            conn, claim.run_id, claim.attempt, utcnow(), ctx.settings.max_attempts, reason
        )
    if requeued is not None and requeued.outcome == "queued":
        ctx.queue.enqueue(Job(claim.run_id, requeued.attempt))


def process_run(ctx: WorkerContext, job: Job) -> str | None:
    """Run attempt ``job.attempt`` of ``job.run_id``; returns how it ended, or None if not claimed.

    Outcomes: succeeded, failed, cancelled, interrupted (re-queued on shutdown), lost (re-queued
    after an infrastructure error), abandoned (the lease was lost to another attempt).
    """
    claim = claim_job(ctx, job)
    if claim is None:
        return None
    log.info("run %s attempt %d claimed by %s", claim.run_id, claim.attempt, ctx.worker_id)
    try:
        scenario = Scenario.model_validate(claim.scenario)
    except ValidationError as exc:
        error = run_error("scenario-invalid", str(exc).splitlines()[0] + f" ({exc.error_count()} error(s))")
        _finish(ctx, claim, "failed", error=error)
        return "failed"

    from engine.sim.run import simulate

    with LeaseKeeper(ctx, claim.run_id, claim.attempt) as keeper:
        try:
            result = simulate(scenario, progress=keeper.set_progress, should_cancel=keeper.should_cancel)
        except INFRA_ERRORS as exc:
            log.exception("run %s attempt %d: infrastructure error", claim.run_id, claim.attempt)
            _lost(ctx, claim, f"{type(exc).__name__}: {exc}")
            return "lost"
        except Exception as exc:
            log.exception("run %s attempt %d: engine error", claim.run_id, claim.attempt)
            detail = f"{type(exc).__name__}: {exc}"[:2000]
            return "failed" if _finish(ctx, claim, "failed", error=run_error("engine-error", detail)) else "abandoned"

    if keeper.lost:
        return "abandoned"
    if result.status == "cancelled":
        if keeper.cancel_requested or not ctx.stopping():
            return "cancelled" if _finish(ctx, claim, "cancelled") else "abandoned"
        with ctx.db.write() as conn:
            requeued = repository.requeue_interrupted(conn, claim.run_id, claim.attempt, utcnow())
        if requeued:
            ctx.queue.enqueue(Job(claim.run_id, claim.attempt + 1))
        return "interrupted" if requeued else "abandoned"
    try:
        if result.status == "succeeded":
            return "succeeded" if _store(ctx, claim, "succeeded", result, None) else "abandoned"
        error = _engine_error_problem(result.error)
        return "failed" if _store(ctx, claim, "failed", result, error) else "abandoned"
    except EngineContractError as exc:
        log.error("run %s: %s", claim.run_id, exc)
        return "failed" if _finish(ctx, claim, "failed", error=run_error("engine-error", str(exc))) else "abandoned"
