"""Dramatiq over Redis: a :class:`~service.queue.JobQueue` that delivers ``(run_id, attempt)`` to actors.

The database stays the record: a message carries only the run id and the attempt number, is sent
after the run row is committed, and is acknowledged after the worker stored the outcome (Dramatiq
acks after processing). Delivering a job twice is harmless (only one claim of an attempt wins).

Worker side (``spinaxis worker``): one thread per process, prefetch 1, a time limit per message from
the run's simulated duration (capped), broker retries only for infrastructure errors (a scenario or
numerical failure is stored as the run's outcome by ``process_run`` and never raises). Each worker
process also registers itself in ``workers`` and runs the lease reconciler.
"""

from __future__ import annotations

import logging
import os
import secrets
import socket
import threading
from typing import Any

import sqlalchemy as sa
import sqlalchemy.exc

from service.db import Database
from service.models import runs
from service.queue import Job
from service.settings import Settings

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
    from service.worker import INFRA_ERRORS

    def retry_when(retries: int, exc: BaseException) -> bool:
        return retries < max_retries and isinstance(exc, INFRA_ERRORS)

    return retry_when


class DramatiqQueue:
    """Sends one message per job, or per group of sweep members, to the workers' Redis queue.

    A message carries ids and attempts only: ``(run_id, attempt)``, and for a group the others as
    ``group=[[run_id, attempt], ...]`` (service.worker.process_run claims each, fenced by attempt).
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

        # The worker fails a run cleanly at its own limit (service.worker.time_limit_s, which also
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
        from service.worker import WorkerContext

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
        from service.workers import WorkerRegistration

        if self.settings.worker_warmup:
            from service.pool import warm_up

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
        from service.queue import reconcile

        while not self.stopping.wait(self.settings.reconcile_s):
            try:
                reconcile(self.db, self.queue, max_attempts=self.settings.max_attempts)
            except sqlalchemy.exc.SQLAlchemyError as exc:
                log.warning("reconcile failed: %s", exc)
            except Exception:  # the broker may be down for a while; keep reconciling
                log.exception("reconcile failed")

    def process(self, run_id: str, attempt: int, group: list[list[Any]] | None = None) -> str | None:
        from service.worker import process_run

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
