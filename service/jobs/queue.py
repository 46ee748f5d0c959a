"""The queue port: delivery of ``(run_id, attempt)`` jobs to the worker function.

The database is the record of every run; a queue only delivers. :class:`JobQueue` is the small
interface the API and the reconciler use (``enqueue`` after the run row is committed). The Dramatiq
backend (service.jobs.dramatiq_backend) sends the job to an actor that calls
``service.jobs.process.process_run(ctx, job)``; the database backend (service.jobs.local) is pulled
by the worker processes of ``spinaxis serve``, which read the queued rows themselves.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol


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


class NullQueue:
    """A queue that delivers nothing (API-only processes whose workers poll the database)."""

    def enqueue(self, job: Job) -> None:
        return None
