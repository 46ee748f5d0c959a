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
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import sqlalchemy.exc
from pydantic import TypeAdapter, ValidationError

from engine.core.layout import STATUS_NAMES
from schemas.api import RunEvent
from schemas.metrics import Metrics
from schemas.scenario import Scenario
from schemas.telemetry import CHANNEL_NAMES
from service.jobs import lease
from service.jobs.lease import LeaseKeeper
from service.jobs.queue import Job, JobQueue
from service.kit.problems import run_error
from service.kit.settings import Settings
from service.runs import repository
from service.storage.db import Database, utcnow
from service.storage.results import json_safe, prepare_results, write_results

log = logging.getLogger(__name__)
# A run's events and metrics are stored as their schemas/ documents (what GET .../events and .../metrics serve).
_EVENTS: TypeAdapter[list[Any]] = TypeAdapter(list[RunEvent])

INFRA_ERRORS: tuple[type[BaseException], ...] = (OSError, MemoryError, sqlalchemy.exc.OperationalError)


@dataclass
class WorkerContext:
    """What the worker function needs; ``stopping()`` is True when the process is shutting down."""

    db: Database
    settings: Settings
    worker_id: str
    queue: JobQueue
    stopping: Callable[[], bool] = field(default=lambda: False)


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
    slug = kind if kind in STATUS_NAMES[1:] else "simulation-failed"  # [0] is "ok"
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
    prepared = prepare_results(
        claim.run_id,
        telemetry=telemetry,
        events=_EVENTS.dump_python(_EVENTS.validate_python(list(result.events or [])), mode="json"),
        metrics=Metrics.model_validate(json_safe(dict(result.metrics or {}))).model_dump(mode="json"),
        chunk_samples=ctx.settings.telemetry_chunk_samples,
    )

    def go() -> bool:
        with ctx.db.write() as conn:
            held = repository.finish(
                conn,
                claim.run_id,
                claim.attempt,
                state,
                utcnow(),
                error=error,
                telemetry_samples=prepared.samples,
                telemetry_channels=list(telemetry),
            )
            if not held:
                return False  # nothing was written: the attempt no longer holds the run
            write_results(conn, claim.run_id, claim.attempt, prepared)
            return True

    return _with_retries(go, f"storing run {claim.run_id}")


def _lost(ctx: WorkerContext, claim: repository.Claim, reason: str) -> None:
    with ctx.db.write() as conn:
        requeued = repository.release_lost(
            conn, claim.run_id, claim.attempt, utcnow(), ctx.settings.max_attempts, reason
        )
    if requeued is not None and requeued.outcome == "queued":
        ctx.queue.enqueue(Job(claim.run_id, requeued.attempt))


def time_limit_s(settings: Settings, duration_s: float) -> float:
    """The wall-time limit of a run of ``duration_s`` simulated seconds [s]."""
    limit = settings.run_time_limit_base_s + settings.run_time_limit_per_sim_s * max(duration_s, 0.0)
    return min(limit, settings.run_time_limit_cap_s)


def _claim_siblings(ctx: WorkerContext, claim: repository.Claim, scenario: Scenario) -> list[repository.Claim]:
    from engine.setup import buffer_bytes

    # Each member counts twice: the loop's buffers and the telemetry copied out of them.
    budget = ctx.settings.sweep_batch_bytes - 2 * buffer_bytes(scenario)
    limit = ctx.settings.sweep_batch_members - 1
    if limit <= 0 or budget <= 0:
        return []
    with ctx.db.write() as conn:
        return lease.claim_siblings(
            conn, claim.run_id, ctx.worker_id, utcnow(), ctx.settings.lease_s, limit=limit, budget_bytes=budget
        )


def _validated(ctx: WorkerContext, claims: list[repository.Claim]) -> list[tuple[repository.Claim, Scenario]]:
    """The claims whose stored scenario validates; the others are failed at once."""
    out = []
    for claim in claims:
        try:
            out.append((claim, Scenario.model_validate(claim.scenario)))
        except ValidationError as exc:
            error = run_error("scenario-invalid", str(exc).splitlines()[0] + f" ({exc.error_count()} error(s))")
            _finish(ctx, claim, "failed", error=error)
    return out


def process_run(ctx: WorkerContext, job: Job, group: Sequence[Job] = ()) -> str | None:
    """Run attempt ``job.attempt`` of ``job.run_id``; returns how it ended, or None if not claimed.

    A sweep member is run together with up to ``sweep_batch_members - 1`` queued siblings it claims
    (engine.batch.simulate_many, identical results); each is stored on its own. A broker message
    for a group of members names them in ``group``: those are claimed instead of any siblings, and
    the first one claimed leads when ``job`` itself is no longer queued. Outcomes (of the lead):
    succeeded, failed, cancelled, interrupted (re-queued on shutdown), lost (re-queued after an
    infrastructure error), abandoned (the lease was lost to another attempt).
    """
    if group:
        with ctx.db.write() as conn:
            now = utcnow()
            claims = [
                c
                for j in (job, *group)
                if (c := repository.claim(conn, j.run_id, j.attempt, ctx.worker_id, now, ctx.settings.lease_s))
            ]
        if not claims:
            return None
        log.info("run %s attempt %d claimed by %s with %d of its group", claims[0].run_id, claims[0].attempt,
                 ctx.worker_id, len(claims) - 1)  # fmt: skip
        valid = _validated(ctx, claims)
        return _run_claims(ctx, valid)[0] if valid else "failed"
    claim = claim_job(ctx, job)
    if claim is None:
        return None
    log.info("run %s attempt %d claimed by %s", claim.run_id, claim.attempt, ctx.worker_id)
    valid = _validated(ctx, [claim])
    if not valid:
        return "failed"
    siblings = _claim_siblings(ctx, claim, valid[0][1])
    if siblings:
        log.info("run %s: %d sweep members claimed with it", claim.run_id, len(siblings))
        valid += _validated(ctx, siblings)
    outcomes = _run_claims(ctx, valid)
    return outcomes[0]


def _run_claims(ctx: WorkerContext, work: list[tuple[repository.Claim, Scenario]]) -> list[str]:
    """Simulate the claimed runs (one, or many side by side) and store each outcome, in order.

    Each run is stored by its own fenced transaction as soon as it finishes, while the others are
    still simulated on the engine's threads and their leases renewed; a run that cannot be stored is
    released as lost (re-queued), the others still are.
    """
    claims = [c for c, _ in work]
    scenarios = [s for _, s in work]
    # Members run together share one limit: the base once, plus their simulated time together.
    limit = time_limit_s(ctx.settings, sum(s.duration_s for s in scenarios))
    deadline = time.monotonic() + limit
    outcomes: list[str] = []
    with LeaseKeeper(ctx, [(c.run_id, c.attempt) for c in claims], deadline=deadline) as keeper:
        try:
            for claim, result in zip(claims, _simulate(scenarios, keeper), strict=True):
                if keeper.lost:
                    break
                keeper.release(claim.run_id)  # its own transaction decides from here
                try:
                    outcomes.append(_conclude(ctx, keeper, claim, result, limit))
                except Exception as exc:
                    log.exception("run %s attempt %d: outcome not stored", claim.run_id, claim.attempt)
                    outcomes.append(_release_lost(ctx, claim, f"{type(exc).__name__}: {exc}"))
        except INFRA_ERRORS as exc:
            log.exception("run %s attempt %d: infrastructure error", keeper.run_id, keeper.attempt)
            for claim in claims[len(outcomes) :]:
                _lost(ctx, claim, f"{type(exc).__name__}: {exc}")
            return outcomes + ["lost"] * (len(claims) - len(outcomes))
        # A lease lost to another attempt: the rest are that attempt's now.
        return outcomes + ["abandoned"] * (len(claims) - len(outcomes))


def _simulate(scenarios: list[Scenario], keeper: LeaseKeeper) -> Iterator[Any]:
    """The engine's result per scenario, in order as each finishes, or the exception it raised alone.

    A batch that raises is run on member by member from the member that raised, so that only a
    member that raises fails (as it would have alone). Infrastructure errors propagate.
    """
    from engine.batch import simulate_each
    from engine.run import simulate

    if len(scenarios) > 1:
        done = 0
        try:
            for result in simulate_each(scenarios, progress=keeper.set_progress, should_cancel=keeper.should_cancel):
                done += 1
                yield result
            return
        except INFRA_ERRORS:
            raise
        except Exception:
            log.exception("run %s: a batch of %d members raised; running the rest alone", keeper.run_id, len(scenarios))
        for scenario in scenarios[done:]:
            yield from _simulate([scenario], keeper)
        return
    try:
        yield simulate(scenarios[0], progress=keeper.set_progress, should_cancel=keeper.should_cancel)
    except INFRA_ERRORS:
        raise
    except Exception as exc:
        log.exception("run %s: engine error", keeper.run_id)
        yield exc


def _release_lost(ctx: WorkerContext, claim: repository.Claim, reason: str) -> str:
    try:
        _lost(ctx, claim, reason)
    except Exception:  # the database is gone too: the lease expires and the reconciler re-queues it
        log.exception("run %s attempt %d: could not release", claim.run_id, claim.attempt)
    return "lost"


def _conclude(ctx: WorkerContext, keeper: LeaseKeeper, claim: repository.Claim, result: Any, limit_s: float) -> str:
    """Store one run's outcome; see :func:`process_run` for the outcomes."""
    if isinstance(result, Exception):
        detail = f"{type(result).__name__}: {result}"[:2000]
        return "failed" if _finish(ctx, claim, "failed", error=run_error("engine-error", detail)) else "abandoned"
    if claim.run_id in keeper.cancelled:
        return "cancelled" if _finish(ctx, claim, "cancelled") else "abandoned"
    if result.status == "cancelled":
        if keeper.timed_out:
            detail = f"the run took longer than its wall-time limit of {limit_s:g} s (SPINAXIS_RUN_TIME_LIMIT_*)"
            error = run_error("time-limit-exceeded", detail, limit_s=limit_s)
            return "failed" if _finish(ctx, claim, "failed", error=error) else "abandoned"
        if not ctx.stopping():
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
