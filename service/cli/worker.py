"""``spinaxis worker``: Dramatiq worker processes (Redis queue) on any machine that reaches Redis and the database."""

from __future__ import annotations

import argparse
import os
import sys

from engine.cli.errors import CLIError

BROKER_MODULE = "service.jobs.dramatiq_worker"


def register(subparsers: argparse._SubParsersAction) -> None:
    worker = subparsers.add_parser(
        "worker",
        help="run Dramatiq worker processes for the Redis queue",
        description="Start N Dramatiq worker processes, one thread each, prefetch 1. They take runs from "
        "Redis (SPINAXIS_REDIS_URL, SPINAXIS_REDIS_NAMESPACE) and store them in SPINAXIS_DATABASE_URL "
        "(migrated first). The API must run with SPINAXIS_QUEUE=dramatiq.",
    )
    worker.add_argument("--processes", "-p", default=None, help="worker processes (default: CPU count)")
    worker.add_argument("--threads", "-t", default="1", help="threads per process (default and advised: 1)")
    worker.add_argument("--database-url", default=None, help="SQLAlchemy URL (default SPINAXIS_DATABASE_URL)")
    worker.add_argument("--redis-url", default=None, help="Redis URL (default SPINAXIS_REDIS_URL)")
    worker.add_argument("--no-migrate", action="store_true", help="do not apply the migrations first")
    worker.set_defaults(func=run_worker)


def _count(text: str | None, option: str, default: int) -> int:
    if text is None:
        return default
    try:
        value = int(text)
    except ValueError:
        raise CLIError(f"{option}: not an integer: {text!r}") from None
    if not 1 <= value <= 256:
        raise CLIError(f"{option}: must be in [1, 256], got {value}")
    return value


def run_worker(args: argparse.Namespace) -> int:
    """Replace this process with ``python -m dramatiq service.jobs.dramatiq_worker --processes N --threads 1``."""
    from service.cli.serve import _settings, _upgrade
    from service.jobs.pool import SINGLE_THREAD_ENV

    processes = _count(args.processes, "--processes", max(1, os.cpu_count() or 1))
    threads = _count(args.threads, "--threads", 1)
    env = dict(os.environ)
    if args.database_url is not None:
        env["SPINAXIS_DATABASE_URL"] = args.database_url
    if args.redis_url is not None:
        env["SPINAXIS_REDIS_URL"] = args.redis_url
    os.environ.update({k: v for k, v in env.items() if k.startswith("SPINAXIS_")})
    settings = _settings(argparse.Namespace(database_url=args.database_url))
    try:
        import dramatiq  # noqa: F401
    except ModuleNotFoundError:
        raise CLIError("dramatiq is not installed (pip install 'dramatiq[redis]')") from None
    if not args.no_migrate:
        _upgrade(settings.database_url)
    env.update(SINGLE_THREAD_ENV)
    env["dramatiq_queue_prefetch"] = "1"  # one job at a time per thread: no hoarding behind a busy worker
    env["dramatiq_delay_queue_prefetch"] = "1"
    argv = [sys.executable, "-m", "dramatiq", BROKER_MODULE, "--processes", str(processes),
            "--threads", str(threads), "--queues", settings.dramatiq_queue_name]  # fmt: skip
    sys.stdout.flush()
    sys.stderr.flush()
    os.execvpe(sys.executable, argv, env)
    return 0  # pragma: no cover
