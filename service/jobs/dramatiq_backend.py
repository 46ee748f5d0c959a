"""Dramatiq over Redis: a :class:`~service.jobs.queue.JobQueue` that delivers ``(run_id, attempt)`` to actors.

The database stays the record: a message carries only the run id and the attempt number, is sent
after the run row is committed, and is acknowledged after the worker stored the outcome (Dramatiq
acks after processing). Delivering a job twice is harmless (only one claim of an attempt wins).

Worker side (``spinaxis worker``): one thread per process, prefetch 1, a time limit per message from
the run's simulated duration (capped), broker retries only for infrastructure errors (a scenario or
numerical failure is stored as the run's outcome by ``process_run`` and never raises). Each worker
process also registers itself in ``workers`` and runs the lease reconciler.
"""

from __future__ import annotations

import datetime as dt
import json
import logging
import os
import secrets
import socket
import threading
import time
from typing import Any

import sqlalchemy as sa
import sqlalchemy.exc

from service.jobs.queue import Job
from service.kit.settings import Settings
from service.storage.db import Database, utcnow
from service.storage.models import runs

log = logging.getLogger(__name__)

ACTOR_NAME = "process_run"
BACKSTOP_S = 60.0


def make_broker(settings: Settings) -> Any:
    """A RedisBroker in ``settings.redis_namespace``; on workers with the Retries/TimeLimit we want."""
    from dramatiq.brokers.redis import RedisBroker
    from dramatiq.middleware import AgeLimit, Callbacks, Pipelines, Retries, ShutdownNotifications, TimeLimit

    middleware: list[Any] = [
        AgeLimit(),
        TimeLimit(time_limit=int((settings.run_time_limit_cap_s + BACKSTOP_S) * 1000)),
        ShutdownNotifications(),
        Callbacks(),
        Pipelines(),
        Retries(max_retries=settings.dramatiq_max_retries, retry_when=infra_only(settings.dramatiq_max_retries)),
    ]
    broker = RedisBroker(
        url=settings.redis_url,
        namespace=settings.redis_namespace,
        heartbeat_timeout=int(settings.dramatiq_heartbeat_timeout_s * 1000),
        middleware=middleware,
    )
    broker.declare_queue(settings.dramatiq_queue_name)
    return broker


def infra_only(max_retries: int) -> Any:
    """``retry_when``: retry only what the infrastructure caused (never a time limit or a bug)."""
    from service.jobs.process import INFRA_ERRORS

    def retry_when(retries: int, exc: BaseException) -> bool:
        return retries < max_retries and isinstance(exc, INFRA_ERRORS)

    return retry_when


class DramatiqQueue:
    """Sends one message per job, or per group of sweep members, to the workers' Redis queue.

    A message carries ids and attempts only: ``(run_id, attempt)``, and for a group the others as
    ``group=[[run_id, attempt], ...]`` (service.jobs.process.process_run claims each, fenced by attempt).
    """

    def __init__(self, settings: Settings, db: Database, broker: Any | None = None) -> None:
        self.settings = settings
        self.db = db
        self.broker = broker if broker is not None else make_broker(settings)

    def enqueue(self, job: Job) -> None:
        with self.db.read() as conn:
            duration = conn.execute(sa.select(runs.c.duration_s).where(runs.c.id == job.run_id)).scalar_one_or_none()
        if duration is None:
            return  # deleted meanwhile
        self._send(job, {})

    def enqueue_group(self, jobs: list[Job]) -> None:
        """One message for sweep members meant to run together (rows just committed)."""
        self._send(jobs[0], {"group": [[j.run_id, j.attempt] for j in jobs[1:]]})

    def _send(self, lead: Job, kwargs: dict[str, Any]) -> None:
        from dramatiq import Message

        # The worker fails a run cleanly at its own limit (service.jobs.process.time_limit_s, which also
        # covers sweep members run together); the broker's limit is only a backstop past the cap.
        limit_ms = int((self.settings.run_time_limit_cap_s + BACKSTOP_S) * 1000)
        message: Any = Message(
            queue_name=self.settings.dramatiq_queue_name,
            actor_name=ACTOR_NAME,
            args=(lead.run_id, lead.attempt),
            kwargs=kwargs,
            options={"time_limit": limit_ms},
        )
        self.broker.enqueue(message)

    def held_run_ids(self) -> set[str]:
        """The runs named by a message Redis still holds: waiting, delayed for a retry, or being
        processed (Dramatiq keeps a message in its queue's ``.msgs`` hash until it is acknowledged)."""
        base = f"{self.settings.redis_namespace}:{self.settings.dramatiq_queue_name}"
        held: set[str] = set()
        for key in (f"{base}.msgs", f"{base}.DQ.msgs"):
            for _, data in self.broker.client.hscan_iter(key, count=1000):
                try:
                    message = json.loads(data)
                except ValueError:
                    continue
                args = message.get("args") or []
                if args:
                    held.add(str(args[0]))
                held.update(str(member[0]) for member in (message.get("kwargs") or {}).get("group") or [])
        return held

    def redeliver_stranded(self, older_than_s: float, *, page_size: int = 10_000) -> list[Job]:
        """Send again every run queued for more than ``older_than_s`` [s] that no message names.

        The database holds every queued run, Redis only the messages: a Redis restart (it may keep
        nothing on disk), a send that failed after the commit or a message Dramatiq gave up on leaves
        a run queued that no worker will take. A second message for a run is harmless (only one
        claim of an attempt wins). The queued runs are read ``page_size`` at a time, all of them:
        after a Redis restart the backlog can be several owners' queues. Returns the jobs sent.
        """
        cutoff = utcnow() - dt.timedelta(seconds=older_than_s)
        rows: list[Any] = []
        with self.db.read() as conn:
            after = -1
            while True:
                page = conn.execute(
                    sa.select(runs.c.seq, runs.c.id, runs.c.attempt)
                    .where(runs.c.state == "queued", runs.c.updated_at < cutoff, runs.c.seq > after)
                    .order_by(runs.c.seq)
                    .limit(page_size)
                ).all()
                rows += page
                if len(page) < page_size:
                    break
                after = int(page[-1].seq)
        if not rows:
            return []
        held = self.held_run_ids()  # read after the runs: a message sent meanwhile is seen
        lost = [Job(str(r.id), int(r.attempt) + 1) for r in rows if str(r.id) not in held]
        for job in lost:
            self._send(job, {})
        if lost:
            log.warning("%d queued run(s) had no message in Redis: sent again (first %s)", len(lost), lost[0].run_id)
        return lost

    def close(self) -> None:
        self.broker.close()


class RemoteWorkers:
    """What ``spinaxis serve`` holds instead of a local pool when the workers are Dramatiq processes."""

    n = 0

    def __init__(self, settings: Settings) -> None:
        self.db = Database(settings.database_url, busy_timeout_ms=settings.sqlite_busy_timeout_ms)
        self.queue = DramatiqQueue(settings, self.db)

    def start(self) -> None:
        return None

    def stop(self) -> None:
        self.queue.close()
        self.db.dispose()


# --- worker side -----------------------------------------------------------------------------------


class WorkerRuntime:
    """Per-process state of a Dramatiq worker process: database, context, registration, reconciler."""

    def __init__(self, settings: Settings, broker: Any) -> None:
        from service.jobs.process import WorkerContext

        self.settings = settings
        self.db = Database(settings.database_url, busy_timeout_ms=settings.sqlite_busy_timeout_ms)
        self.stopping = threading.Event()
        self.worker_id = f"{socket.gethostname()}-{os.getpid()}-{secrets.token_hex(3)}"
        self.queue = DramatiqQueue(settings, self.db, broker)
        self.ctx = WorkerContext(
            db=self.db, settings=settings, worker_id=self.worker_id, queue=self.queue, stopping=self.stopping.is_set
        )
        self.registration: Any = None
        self._reconciler = threading.Thread(target=self._reconcile_loop, name="reconciler", daemon=True)

    def start(self) -> None:
        from service.jobs.workers import WorkerRegistration

        if self.settings.worker_warmup:
            from service.jobs.pool import warm_up

            warm_up()
        self.registration = WorkerRegistration(self.db, self.worker_id)
        self.registration.register()
        self.registration.set("idle")
        self._reconciler.start()

    def stop(self) -> None:
        self.stopping.set()
        if self.registration is not None:
            self.registration.stop()
        self._reconciler.join(timeout=5.0)

    def _reconcile_loop(self) -> None:
        from service.jobs.lease import reconcile

        after = self.settings.dramatiq_redeliver_after_s
        next_redeliver = time.monotonic() + after / 2
        while not self.stopping.wait(self.settings.reconcile_s):
            try:
                reconcile(self.db, self.queue, max_attempts=self.settings.max_attempts)
                if after > 0 and time.monotonic() >= next_redeliver:
                    next_redeliver = time.monotonic() + after / 2
                    self._redeliver(after)
            except sqlalchemy.exc.SQLAlchemyError as exc:
                log.warning("reconcile failed: %s", exc)
            except Exception:  # the broker may be down for a while; keep reconciling
                log.exception("reconcile failed")

    def _redeliver(self, after_s: float) -> None:
        """:meth:`DramatiqQueue.redeliver_stranded`, by one worker at a time (a Redis key held for
        half the period), so that many workers do not each send the same runs again."""
        key = f"{self.settings.redis_namespace}:{self.settings.dramatiq_queue_name}.redeliver"
        if self.queue.broker.client.set(key, self.worker_id, nx=True, px=max(1, int(after_s * 500))):
            self.queue.redeliver_stranded(after_s)

    def process(self, run_id: str, attempt: int, group: list[list[Any]] | None = None) -> str | None:
        from service.jobs.process import process_run

        reg = self.registration
        if reg is not None:
            reg.set("busy", run_id)
        try:
            outcome = process_run(self.ctx, Job(run_id, attempt), [Job(str(r), int(a)) for r, a in group or ()])
        finally:
            if reg is not None:
                reg.runs_done += 1
                reg.set("idle")
        log.info("run %s attempt %d: %s", run_id, attempt, outcome)
        return outcome


def install_worker(settings: Settings) -> Any:
    """The broker of a worker process, with the actor and the runtime middleware (import-time use)."""
    import dramatiq
    from dramatiq.middleware import Middleware

    broker = make_broker(settings)
    runtime = WorkerRuntime(settings, broker)

    class Runtime(Middleware):
        def after_worker_boot(self, broker: Any, worker: Any) -> None:
            runtime.start()

        def before_worker_shutdown(self, broker: Any, worker: Any) -> None:
            runtime.stopping.set()  # a running engine stops; process_run re-queues the run

        def after_worker_shutdown(self, broker: Any, worker: Any) -> None:
            runtime.stop()
            runtime.db.dispose()

    broker.add_middleware(Runtime())
    dramatiq.set_broker(broker)

    @dramatiq.actor(actor_name=ACTOR_NAME, queue_name=settings.dramatiq_queue_name, broker=broker)
    def process_run_actor(run_id: str, attempt: int, group: list[list[Any]] | None = None) -> None:
        runtime.process(run_id, attempt, group)

    broker.spinaxis_runtime = runtime
    return broker
