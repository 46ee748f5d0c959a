"""The loop of one local worker process, and its registration in the ``workers`` table."""

from __future__ import annotations

import datetime as dt
import logging
import os
import socket
import threading
import time
from collections.abc import Callable

import sqlalchemy as sa
import sqlalchemy.exc

from service.jobs.lease import reconcile
from service.jobs.process import WorkerContext, process_run
from service.jobs.queue import JobSource
from service.storage.db import Database, utcnow
from service.storage.models import workers

log = logging.getLogger(__name__)


class WorkerRegistration:
    """The worker's row: state and a heartbeat every second (a thread, so it beats while busy)."""

    def __init__(self, db: Database, worker_id: str, interval_s: float = 1.0) -> None:
        self.db = db
        self.worker_id = worker_id
        self.interval_s = interval_s
        self.state = "starting"
        self.current_run_id: str | None = None
        self.runs_done = 0
        self._done = threading.Event()
        self._thread = threading.Thread(target=self._loop, name="worker-heartbeat", daemon=True)

    def register(self) -> None:
        now = utcnow()
        with self.db.write() as conn:
            stale = now - dt.timedelta(days=1)
            conn.execute(workers.delete().where(sa.or_(workers.c.id == self.worker_id, workers.c.heartbeat_at < stale)))
            conn.execute(
                workers.insert().values(
                    id=self.worker_id,
                    hostname=socket.gethostname(),
                    pid=os.getpid(),
                    state=self.state,
                    started_at=now,
                    heartbeat_at=now,
                    runs_done=0,
                )
            )
        self._thread.start()

    def set(self, state: str, run_id: str | None = None) -> None:
        self.state, self.current_run_id = state, run_id
        self.beat()

    def beat(self) -> None:
        try:
            with self.db.write() as conn:
                conn.execute(
                    workers.update()
                    .where(workers.c.id == self.worker_id)
                    .values(
                        state=self.state,
                        heartbeat_at=utcnow(),
                        current_run_id=self.current_run_id,
                        runs_done=self.runs_done,
                    )
                )
        except sqlalchemy.exc.OperationalError as exc:
            log.warning("worker heartbeat failed: %s", exc)

    def stop(self) -> None:
        self._done.set()
        self._thread.join(timeout=5.0)
        self.state, self.current_run_id = "stopped", None
        self.beat()

    def _loop(self) -> None:
        while not self._done.wait(self.interval_s):
            self.beat()


def worker_loop(ctx: WorkerContext, source: JobSource, stop: Callable[[], bool]) -> int:
    """Take jobs until ``stop()``; also re-queue runs whose lease expired. Returns runs processed."""
    registration = WorkerRegistration(ctx.db, ctx.worker_id)
    registration.register()
    registration.set("idle")
    last_reconcile = 0.0
    processed = 0
    try:
        while not stop():
            if time.monotonic() - last_reconcile >= ctx.settings.reconcile_s:
                last_reconcile = time.monotonic()
                try:
                    reconcile(ctx.db, ctx.queue, max_attempts=ctx.settings.max_attempts)
                except sqlalchemy.exc.OperationalError as exc:
                    log.warning("reconcile failed: %s", exc)
            try:
                job = source.reserve(ctx.settings.worker_poll_s)
            except sqlalchemy.exc.OperationalError as exc:
                log.warning("polling the queue failed: %s", exc)
                time.sleep(ctx.settings.worker_poll_s)
                continue
            if job is None or stop():
                continue
            registration.set("busy", job.run_id)
            try:
                outcome = process_run(ctx, job)
            except Exception:
                # The run keeps its expiring lease: reconciliation re-queues it (a bounded number of times).
                log.exception("run %s attempt %d: could not be completed", job.run_id, job.attempt)
                outcome = "lost"
            if outcome is not None:
                processed += 1
                registration.runs_done += 1
                log.info("run %s: %s", job.run_id, outcome)
            registration.set("idle")
    finally:
        registration.stop()
    return processed


def live_workers(db: Database, alive_s: float) -> list[dict[str, object]]:
    """Workers that heartbeat within ``alive_s`` and are not stopped."""
    cutoff = utcnow() - dt.timedelta(seconds=alive_s)
    with db.read() as conn:
        rows = conn.execute(
            sa.select(workers).where(workers.c.state != "stopped", workers.c.heartbeat_at >= cutoff)
        ).mappings()
        return [dict(r) for r in rows]
