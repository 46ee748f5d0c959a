"""Local worker processes for ``spinaxis serve``: start, supervise, restart, stop.

Processes use the ``spawn`` context (numba and fork do not mix) and run with one BLAS thread. The
first worker starts alone and compiles the engine (the numba cache is written once, not raced); the
others follow. A worker that dies is restarted, and the leases of its run are ended at once so the
run is re-queued without waiting for the lease to expire. On stop, workers interrupt their runs
and put them back in the queue; the next ``spinaxis serve`` starts them again. A worker whose
parent process died (killed without a chance to stop it) does the same and exits.
"""

from __future__ import annotations

import gc
import logging
import multiprocessing as mp
import os
import secrets
import signal
import socket
import threading
import time
from dataclasses import dataclass
from multiprocessing.process import BaseProcess
from typing import Any

import sqlalchemy as sa

from service.jobs.lease import reconcile
from service.jobs.local import LocalQueue
from service.kit.settings import Settings
from service.runs import repository
from service.storage.db import Database, utcnow
from service.storage.models import workers

log = logging.getLogger(__name__)

SINGLE_THREAD_ENV = {
    "OPENBLAS_NUM_THREADS": "1",
    "OMP_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
    "NUMBA_NUM_THREADS": "1",
}


class StopFlag:
    """A stop request shared with worker processes: one byte of shared memory, read without a lock.

    A ``multiprocessing.Event`` takes a lock in ``is_set()``, which a worker checks between engine
    chunks; a worker SIGKILLed while holding that lock blocks the parent's ``set()`` for ever.
    """

    def __init__(self, ctx: Any) -> None:
        self._value = ctx.RawValue("b", 0)

    def set(self) -> None:
        self._value.value = 1

    def is_set(self) -> bool:
        return bool(self._value.value)


def worker_process_main(
    settings: Settings, worker_id: str, doorbell: Any, stop_event: Any, log_level: int = logging.INFO
) -> None:
    """Entry point of a worker process (spawned: imports start here); logs at ``log_level``."""
    os.environ.update(SINGLE_THREAD_ENV)
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent coordinates shutdown
    logging.basicConfig(level=log_level, format=f"%(asctime)s {worker_id} %(levelname)s %(name)s: %(message)s")
    if settings.worker_warmup:
        warm_up()  # holds no run yet: SIGTERM still simply ends the process

    stopping = threading.Event()

    def _on_term(_signum: int, _frame: Any) -> None:
        stopping.set()

    signal.signal(signal.SIGTERM, _on_term)

    from service.jobs.process import WorkerContext
    from service.jobs.workers import worker_loop

    db = Database(settings.database_url, busy_timeout_ms=settings.sqlite_busy_timeout_ms)
    queue = LocalQueue(db, doorbell)

    parent = mp.parent_process()
    if parent is not None:
        # Also when the parent died without stopping us (SIGKILL, OOM): never outlive the service.
        # A thread waits for it: polling parent.is_alive() from stop(), which the engine calls
        # between chunks, starved the lease-renewal thread of the GIL.
        def _watch_parent() -> None:
            parent.join()
            stopping.set()

        threading.Thread(target=_watch_parent, name="parent-watch", daemon=True).start()

    def stop() -> bool:
        return stopping.is_set() or stop_event.is_set()

    ctx = WorkerContext(db=db, settings=settings, worker_id=worker_id, queue=queue, stopping=stop)
    try:
        worker_loop(ctx, queue, stop)
    finally:
        db.dispose()


def warm_up() -> None:
    """Compile (or load from the numba cache) the engine with a short run."""
    from engine.batch import simulate_many
    from engine.presets import get_preset
    from engine.run import simulate
    from schemas.scenario import Scenario

    t0 = time.perf_counter()
    scenario = Scenario.model_validate({**get_preset("celestial-scan"), "duration_s": 20.0})
    simulate(scenario)
    simulate_many([scenario, scenario])  # sweep members run together
    # What is alive now (modules, schemas, the compiled engine) lives as long as the process: out of
    # the collector's full passes, which otherwise walk it again and again while results pile up.
    gc.freeze()
    log.info("engine ready in %.1f s", time.perf_counter() - t0)


@dataclass
class _Slot:
    index: int
    worker_id: str
    process: BaseProcess
    started: float
    restarts: int = 0
    restart_at: float | None = None  # set once the process is found dead


class WorkerPool:
    """N supervised worker processes sharing a doorbell; :attr:`queue` is what the API enqueues on."""

    def __init__(self, settings: Settings, n: int | None = None, *, first_ready_timeout_s: float = 180.0) -> None:
        self.settings = settings
        self.n = settings.workers if n is None else n
        self.first_ready_timeout_s = first_ready_timeout_s
        self._ctx = mp.get_context("spawn")
        self.doorbell = self._ctx.Semaphore(0)
        self.stop_event = StopFlag(self._ctx)
        self.db = Database(settings.database_url, busy_timeout_ms=settings.sqlite_busy_timeout_ms)
        self.queue = LocalQueue(self.db, self.doorbell)
        self._slots: list[_Slot] = []
        self._lock = threading.Lock()
        self._stopping = threading.Event()
        self._supervisor = threading.Thread(target=self._supervise, name="worker-supervisor", daemon=True)

    # -- lifecycle ----------------------------------------------------------------------------------

    def start(self, *, wait: bool = False) -> None:
        """Start the workers in the background (``wait``: return once all are registered)."""
        self._supervisor.start()
        if wait:
            self.wait_ready(self.n, timeout_s=self.first_ready_timeout_s + 60.0)

    def _spawn(self, index: int) -> _Slot:
        worker_id = f"{socket.gethostname()}:w{index}:{secrets.token_hex(3)}"
        # The parent's level (``spinaxis serve --log-level``): a spawned child starts unconfigured.
        level = logging.getLogger().getEffectiveLevel()
        saved = {k: os.environ.get(k) for k in SINGLE_THREAD_ENV}
        os.environ.update(SINGLE_THREAD_ENV)  # inherited by the child before it imports numpy
        try:
            process = self._ctx.Process(
                target=worker_process_main,
                args=(self.settings, worker_id, self.doorbell, self.stop_event, level),
                name=f"spinaxis-worker-{index}",
                daemon=False,
            )
            process.start()
        finally:
            for k, v in saved.items():
                if v is None:
                    os.environ.pop(k, None)
                else:
                    os.environ[k] = v
        log.info("worker %s started (pid %s)", worker_id, process.pid)
        return _Slot(index=index, worker_id=worker_id, process=process, started=time.monotonic())

    def _supervise(self) -> None:
        """Start worker 0, the others once it is ready (or after a timeout); restart dead ones."""
        if self.n == 0:
            return
        first = self._spawn(0)
        with self._lock:
            self._slots.append(first)
        rest_started = False
        while not self._stopping.wait(0.2):
            if not rest_started:
                ready = bool(self._registered([s.worker_id for s in self._slots]))
                if ready or time.monotonic() - first.started > self.first_ready_timeout_s:
                    with self._lock:
                        if not self._stopping.is_set():
                            self._slots.extend(self._spawn(i) for i in range(1, self.n))
                    rest_started = True
            with self._lock:
                slots = list(self._slots)
            for slot in slots:
                if self._stopping.is_set():
                    return
                if slot.process.is_alive():
                    continue
                if slot.restart_at is None:
                    self._recover(slot)
                elif time.monotonic() >= slot.restart_at:
                    new = self._spawn(slot.index)
                    new.restarts = slot.restarts
                    with self._lock:
                        self._slots[self._slots.index(slot)] = new

    def _recover(self, slot: _Slot) -> None:
        """A worker died: end its leases (its run is re-queued now) and schedule its replacement."""
        log.error("worker %s (pid %s) died with exit code %s", slot.worker_id, slot.process.pid, slot.process.exitcode)
        now = utcnow()
        try:
            with self.db.write() as conn:
                repository.expire_worker_leases(conn, slot.worker_id, now)
                conn.execute(workers.update().where(workers.c.id == slot.worker_id).values(state="stopped"))
            reconcile(self.db, self.queue, max_attempts=self.settings.max_attempts)
        except sa.exc.OperationalError as exc:
            log.warning("recovering the runs of %s failed: %s", slot.worker_id, exc)
        # Back off when a worker keeps dying right after it started.
        quick = time.monotonic() - slot.started < 10.0
        slot.restarts = slot.restarts + 1 if quick else 0
        slot.restart_at = time.monotonic() + (min(30.0, 0.25 * 2**slot.restarts) if quick else 0.0)

    def _registered(self, worker_ids: list[str]) -> list[str]:
        """Those of ``worker_ids`` that are registered and taking jobs."""
        with self.db.read() as conn:
            rows = conn.execute(
                sa.select(workers.c.id).where(workers.c.id.in_(worker_ids), workers.c.state.in_(("idle", "busy")))
            ).all()
        return [str(r.id) for r in rows]

    def _wait_registered(self, worker_ids: list[str], timeout_s: float) -> bool:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline and not self._stopping.is_set():
            if len(self._registered(worker_ids)) == len(worker_ids):
                return True
            time.sleep(0.1)
        return False

    def wait_ready(self, count: int | None = None, timeout_s: float = 240.0) -> bool:
        """Wait until ``count`` workers (default: all) are registered and taking jobs."""
        count = self.n if count is None else count
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            with self._lock:
                ids = [s.worker_id for s in self._slots if s.process.is_alive()]
            if len(ids) >= count and self._wait_registered(ids, 0.05):
                return True
            time.sleep(0.1)
        return False

    def processes(self) -> list[BaseProcess]:
        with self._lock:
            return [s.process for s in self._slots]

    def worker_ids(self) -> list[str]:
        with self._lock:
            return [s.worker_id for s in self._slots]

    def stop(self, grace_s: float | None = None) -> None:
        """Ask the workers to stop (runs in progress are re-queued), then wait; kill stragglers."""
        grace = self.settings.shutdown_grace_s if grace_s is None else grace_s
        self._stopping.set()
        self.stop_event.set()
        if self._supervisor.is_alive():
            self._supervisor.join(timeout=5.0)
        slots = list(self._slots)
        registered = set(self._registered([s.worker_id for s in slots]))
        for slot in slots:
            if slot.worker_id not in registered and slot.process.is_alive():
                slot.process.terminate()  # still warming up: holds no run
        for _ in slots:
            self.doorbell.release()
        deadline = time.monotonic() + grace
        for slot in slots:
            slot.process.join(timeout=max(0.0, deadline - time.monotonic()))
        for slot in slots:
            if slot.process.is_alive():
                log.warning("worker %s did not stop in %.0f s; terminating", slot.worker_id, grace)
                slot.process.terminate()
                slot.process.join(timeout=5.0)
            if slot.process.is_alive():  # pragma: no cover - SIGTERM ignored
                slot.process.kill()
                slot.process.join(timeout=5.0)
        self.db.dispose()
