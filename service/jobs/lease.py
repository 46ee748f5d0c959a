"""The lease of a running attempt: taken by a claim, renewed while the engine runs, recovered when it expires.

The statements are the run state machine's (service.runs.repository: ``claim``, ``renew``,
``release_lost``, fenced on the attempt); this module is the one place both backends use them from:
every worker renews through :class:`LeaseKeeper`, claims a sweep's siblings with
:func:`claim_siblings`, and re-queues the runs of dead workers with :func:`reconcile`.
"""

from __future__ import annotations

import datetime as dt
import logging
import threading
import time
from typing import TYPE_CHECKING, Any

import numpy as np
import sqlalchemy as sa
import sqlalchemy.exc
from sqlalchemy.engine import Connection

from service.jobs.batch import member_bytes
from service.jobs.queue import Job, JobQueue
from service.runs import repository
from service.storage.db import Database, utcnow
from service.storage.models import runs

if TYPE_CHECKING:
    from service.jobs.process import WorkerContext

log = logging.getLogger(__name__)


class LeaseKeeper:
    """Renews the leases of the attempts a worker holds, in a thread; answers the engine's ``should_cancel``.

    One run, or the members of a sweep run together: all are renewed in one transaction. The
    engine stops when every run has a cancel request, the leases are lost, the process is shutting
    down, or the wall-time ``deadline`` (``time.monotonic()`` seconds) has passed.
    """

    def __init__(
        self, ctx: WorkerContext, held: list[tuple[str, int]] | str, attempt: int = 0, *, deadline: float | None = None
    ) -> None:
        self.ctx = ctx
        self.held = [(held, attempt)] if isinstance(held, str) else list(held)
        self.run_id = self.held[0][0]
        self.attempt = self.held[0][1]
        self.deadline = deadline
        self.progress = 0.0
        self.cancelled: set[str] = set()
        self.lost = False
        self.timed_out = False
        self._last_renewal = time.monotonic()
        self._lock = threading.Lock()  # a renewal and a release never interleave
        self._done = threading.Event()
        self._thread = threading.Thread(target=self._loop, name=f"lease-{self.run_id}", daemon=True)

    @property
    def cancel_requested(self) -> bool:
        """Every held run has a cancel request."""
        return len(self.cancelled) == len(self.held)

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
        """The engine's ``should_cancel`` callback: user cancel, lost lease, shutdown or time limit."""
        if self.deadline is not None and time.monotonic() > self.deadline:
            self.timed_out = True
        return self.cancel_requested or self.lost or self.timed_out or self.ctx.stopping()

    def release(self, run_id: str) -> None:
        """Stop renewing ``run_id`` (its outcome is being stored)."""
        with self._lock:
            self.held = [h for h in self.held if h[0] != run_id]

    def renew(self) -> None:
        with self._lock:
            self._renew()

    def _renew(self) -> None:
        if not self.held:
            return
        now = utcnow()
        try:
            with self.ctx.db.write() as conn:
                renewals = [
                    (run_id, repository.renew(conn, run_id, attempt, self.progress, now, self.ctx.settings.lease_s))
                    for run_id, attempt in self.held
                ]
        except sqlalchemy.exc.OperationalError as exc:
            log.warning("lease renewal of %s failed: %s", self.run_id, exc)
            if time.monotonic() - self._last_renewal > self.ctx.settings.lease_s:
                self.lost = True
            return
        self._last_renewal = time.monotonic()
        if not all(r.held for _, r in renewals):
            # One worker holds all of them: one lost lease means this worker was given up on.
            log.warning("run %s attempt %d: lease lost, abandoning", self.run_id, self.attempt)
            self.lost = True
        # Released runs keep what was last seen of them; the renewed ones are read afresh.
        renewed = {run_id for run_id, _ in renewals}
        self.cancelled = {r for r in self.cancelled if r not in renewed} | {
            run_id for run_id, r in renewals if r.cancel_requested
        }

    def _loop(self) -> None:
        while not self._done.wait(self.ctx.settings.heartbeat_s):
            self.renew()
            if self.lost:
                return


def claim_siblings(
    conn: Connection,
    run_id: str,
    worker_id: str,
    now: dt.datetime,
    lease_s: float,
    *,
    limit: int,
    budget_bytes: int,
) -> list[repository.Claim]:
    """Claim up to ``limit`` queued members of the sweep of ``run_id`` (none if it is not a member).

    Members are taken in order while their engine buffers, twice over (the loop's buffers and the
    telemetry copied out of them), fit in ``budget_bytes``: the members of one sweep may differ in duration
    and sampling.
    """
    if limit <= 0:
        return []
    sweep_id = conn.execute(sa.select(runs.c.sweep_id).where(runs.c.id == run_id)).scalar_one_or_none()
    if sweep_id is None:
        return []
    rows = conn.execute(
        sa.select(runs.c.id, runs.c.attempt, runs.c.scenario)
        .where(runs.c.sweep_id == sweep_id, runs.c.state == "queued")
        .order_by(runs.c.member_index)
        .limit(limit)
    ).all()
    claims = []
    for row in rows:
        need = 2 * member_bytes(dict(row.scenario or {}))
        if need > budget_bytes:
            break
        claim = repository.claim(conn, str(row.id), int(row.attempt) + 1, worker_id, now, lease_s)
        if claim is not None:
            claims.append(claim)
            budget_bytes -= need
    return claims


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
