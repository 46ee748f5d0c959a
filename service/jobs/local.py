"""The database backend's queue: queued rows are the jobs; a doorbell wakes idle workers at once."""

from __future__ import annotations

import time
from typing import Protocol

from service.jobs.queue import Job
from service.runs import repository
from service.storage.db import Database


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
