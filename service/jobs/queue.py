"""The job queue: delivery of ``(run_id, attempt)`` jobs to the worker function.

The database is the record of every run; a queue only delivers. :class:`JobQueue` is the small
interface the API and the reconciler use (``enqueue`` after the run row is committed). A broker
implementation (Dramatiq over Redis, a later issue) sends the job to an actor that calls
``service.jobs.process.process_run(ctx, job)``; the local implementation below is pulled by the worker
processes of ``spinaxis serve``, which read the queued rows themselves and are woken by a doorbell.
"""

from __future__ import annotations

import datetime as dt
import logging
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Protocol

from service.runs import repository
from service.storage.db import Database, utcnow

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Job:
    """Deliver attempt ``attempt`` of run ``run_id`` (the attempt a claim would create)."""

    run_id: str
    attempt: int


class JobQueue(Protocol):
    """What the API and the reconciler need from a queue."""

    def enqueue(self, job: Job) -> None:
        """Deliver ``job``; called only after the run row it names is committed."""
        ...


def enqueue_groups(queue: JobQueue, groups: Sequence[Sequence[Job]]) -> None:
    """Deliver jobs meant to run together: one message a group where the queue sends messages."""
    send_group = getattr(queue, "enqueue_group", None)
    for group in groups:
        if send_group is not None and len(group) > 1:
            send_group(list(group))
        else:
            for job in group:
                queue.enqueue(job)


class JobSource(Protocol):
    """What a pulling worker loop needs (brokers that push to actors do not implement it)."""

    def reserve(self, timeout_s: float) -> Job | None:
        """The next job, waiting up to ``timeout_s``; None when there is none."""
        ...


class Doorbell(Protocol):
    """A counting semaphore shared across processes (``multiprocessing.Semaphore``)."""

    def release(self) -> None: ...

    def acquire(self, block: bool = ..., timeout: float | None = ...) -> bool: ...


class LocalQueue:
    """The database as the queue: queued rows are the jobs; a doorbell wakes idle workers at once."""

    def __init__(self, db: Database, doorbell: Doorbell | None = None) -> None:
        self.db = db
        self.doorbell = doorbell

    def enqueue(self, job: Job) -> None:
        if self.doorbell is not None:
            self.doorbell.release()

    def reserve(self, timeout_s: float) -> Job | None:
        job = self._next()
        if job is not None:
            return job
        if self.doorbell is not None:
            self.doorbell.acquire(True, timeout_s)
        else:
            time.sleep(timeout_s)
        return self._next()

    def _next(self) -> Job | None:
        with self.db.read() as conn:
            found = repository.next_queued(conn)
        return None if found is None else Job(*found)


class NullQueue:
    """A queue that delivers nothing (API-only processes whose workers poll the database)."""

    def enqueue(self, job: Job) -> None:
        return None


def redeliver_queued(db: Database, queue: JobQueue) -> int:
    """Enqueue every queued run again (at start: a broker may have lost or never got its message).

    Delivering a job twice is harmless: only one claim of an attempt can succeed.
    """
    with db.read() as conn:
        jobs = repository.queued_jobs(conn)
    for run_id, attempt in jobs:
        queue.enqueue(Job(run_id, attempt))
    return len(jobs)


def reconcile(db: Database, queue: JobQueue, *, max_attempts: int, now: dt.datetime | None = None) -> list[Any]:
    """Recover runs whose lease expired: re-queue them (bounded), fail or cancel them."""
    now = now or utcnow()
    with db.read() as conn:
        expired = repository.expired_leases(conn, now)
    outcomes = []
    for run_id, attempt in expired:
        with db.write() as conn:
            result = repository.release_lost(conn, run_id, attempt, now, max_attempts, "lease expired")
        if result is None:
            continue
        log.warning("run %s attempt %d lost its lease: now %s", run_id, attempt, result.outcome)
        outcomes.append(result)
        if result.outcome == "queued":
            queue.enqueue(Job(run_id, result.attempt))
    return outcomes
