"""``spinaxis serve`` (API + local workers) and ``spinaxis db upgrade|current``."""

from __future__ import annotations

import argparse
import logging
import signal
import socket
import sys
from typing import Any

from engine.cli.errors import CLIError, validation_lines

log = logging.getLogger("spinaxis.serve")


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``serve`` and ``db`` to the top-level sub-command parser."""
    serve = subparsers.add_parser(
        "serve",
        help="run the REST API and local worker processes",
        description="Start the REST API (/v1) and N worker processes. Migrations are applied first. "
        "Settings come from SPINAXIS_* environment variables; options override them.",
    )
    serve.add_argument("--host", default=None, help="address to listen on (default 127.0.0.1, SPINAXIS_HOST)")
    serve.add_argument("--port", default=None, help="port to listen on; 0 picks a free one (default 8000)")
    serve.add_argument("--workers", default=None, help="worker processes (default: CPU count; 0: API only)")
    serve.add_argument("--database-url", default=None, help="SQLAlchemy URL (default sqlite:///./spinaxis.db)")
    serve.add_argument("--log-level", default="info", choices=("debug", "info", "warning", "error"))
    serve.set_defaults(func=run_serve)

    db = subparsers.add_parser("db", help="database maintenance")
    actions = db.add_subparsers(dest="db_command", metavar="ACTION")
    actions.required = True
    up = actions.add_parser("upgrade", help="apply the migrations (creates the database if needed)")
    up.add_argument("--database-url", default=None, help="SQLAlchemy URL (default SPINAXIS_DATABASE_URL)")
    up.add_argument("--revision", default="head", help="target revision (default head)")
    up.set_defaults(func=run_db_upgrade)
    cur = actions.add_parser("current", help="print the database's revision and the newest one")
    cur.add_argument("--database-url", default=None, help="SQLAlchemy URL (default SPINAXIS_DATABASE_URL)")
    cur.set_defaults(func=run_db_current)


def _int(text: str | None, option: str, low: int, high: int) -> int | None:
    if text is None:
        return None
    try:
        value = int(text)
    except ValueError:
        raise CLIError(f"{option}: not an integer: {text!r}") from None
    if not low <= value <= high:
        raise CLIError(f"{option}: must be in [{low}, {high}], got {value}")
    return value


def _settings(args: argparse.Namespace) -> Any:
    from pydantic import ValidationError

    from service.kit.settings import Settings

    overrides: dict[str, Any] = {}
    if getattr(args, "database_url", None) is not None:
        overrides["database_url"] = args.database_url
    if getattr(args, "host", None) is not None:
        overrides["host"] = args.host
    port = _int(getattr(args, "port", None), "--port", 0, 65535)
    if port is not None:
        overrides["port"] = port
    workers = _int(getattr(args, "workers", None), "--workers", 0, 256)
    if workers is not None:
        overrides["workers"] = workers
    try:
        return Settings(**overrides)
    except ValidationError as exc:
        lines = validation_lines(exc, "settings")
        raise CLIError(*(f"invalid setting {line} (check the SPINAXIS_* environment)" for line in lines)) from None


def _upgrade(url: str, revision: str = "head") -> None:
    import sqlalchemy.exc

    from service.storage.db import upgrade

    try:
        upgrade(url, revision)
    except sqlalchemy.exc.ArgumentError as exc:
        raise CLIError(f"invalid database URL {url!r}: {exc}") from None
    except sqlalchemy.exc.OperationalError as exc:
        raise CLIError(f"cannot open the database {url!r}: {exc.orig}") from None
    except Exception as exc:
        if type(exc).__name__ in ("CommandError", "ResolutionError"):
            raise CLIError(f"migration failed: {exc}") from None
        raise


def run_db_upgrade(args: argparse.Namespace) -> int:
    settings = _settings(args)
    _upgrade(settings.database_url, args.revision)
    from service.storage.db import Database, current_revision

    db = Database(settings.database_url)
    with db.read() as conn:
        print(f"database at revision {current_revision(conn)}")
    db.dispose()
    return 0


def run_db_current(args: argparse.Namespace) -> int:
    import sqlalchemy.exc

    from service.storage.db import Database, current_revision, head_revision

    settings = _settings(args)
    try:
        db = Database(settings.database_url)
        with db.read() as conn:
            current = current_revision(conn)
        db.dispose()
    except (sqlalchemy.exc.ArgumentError, sqlalchemy.exc.OperationalError) as exc:
        raise CLIError(f"cannot open the database {settings.database_url!r}: {exc}") from None
    print(f"current {current or '(none)'}  head {head_revision()}")
    return 0


def _listen(host: str, port: int) -> socket.socket:
    try:
        infos = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM, flags=socket.AI_PASSIVE)
    except socket.gaierror as exc:
        raise CLIError(f"cannot resolve --host {host!r}: {exc.strerror}") from None
    family, kind, proto, _, address = infos[0]
    # proto must be IPPROTO_TCP: asyncio sets TCP_NODELAY on accepted sockets only then (without
    # it every response waits for the client's delayed ACK, ~40 ms).
    sock = socket.socket(family, kind, proto or socket.IPPROTO_TCP)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind(address)
    except OSError as exc:
        sock.close()
        raise CLIError(f"cannot listen on {host}:{port}: {exc.strerror}") from None
    sock.listen(2048)
    sock.set_inheritable(True)
    return sock


def _is_loopback(host: str) -> bool:
    """Whether every address ``host`` resolves to is a loopback address (127.0.0.0/8, ::1)."""
    import ipaddress

    try:
        infos = socket.getaddrinfo(host, None, type=socket.SOCK_STREAM)
    except socket.gaierror:
        return False
    addresses = {str(info[4][0]) for info in infos}
    return bool(addresses) and all(ipaddress.ip_address(a.split("%")[0]).is_loopback for a in addresses)


def _check_access(url: str, host: str) -> bool:
    """Whether API keys exist; refuse to serve an open API beyond this machine."""
    from service.kit.auth import count_keys
    from service.storage.db import Database

    db = Database(url)
    try:
        closed = count_keys(db) > 0
    finally:
        db.dispose()
    if not closed and not _is_loopback(host):
        raise CLIError(
            f"no API keys: refusing to serve an open API on {host}, reachable from other machines; "
            "create a key with `spinaxis keys create --name NAME`, or listen on 127.0.0.1"
        )
    return closed


def run_serve(args: argparse.Namespace) -> int:
    """Migrate, start the workers, serve the API until SIGINT/SIGTERM, then stop the workers."""
    import uvicorn

    from service.api.app import create_app
    from service.jobs.lease import redeliver_queued
    from service.jobs.pool import WorkerPool

    logging.basicConfig(level=args.log_level.upper(), format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    logging.getLogger("alembic").setLevel(logging.WARNING)
    settings = _settings(args)
    _upgrade(settings.database_url)
    closed = _check_access(settings.database_url, settings.host)
    sock = _listen(settings.host, settings.port)
    host, port = sock.getsockname()[:2]
    if not closed:
        print(
            f"spinaxis: no API keys: the API is open to anyone who can reach {host}:{port} "
            "(`spinaxis keys create` closes it)",
            file=sys.stderr,
            flush=True,
        )
    pool: Any
    if settings.queue == "dramatiq":  # the workers are `spinaxis worker` processes, anywhere
        from service.jobs.dramatiq_backend import RemoteWorkers

        pool = RemoteWorkers(settings)
    else:
        pool = WorkerPool(settings)
    app = create_app(settings, queue=pool.queue)
    config = uvicorn.Config(app, log_level=args.log_level, access_log=False, lifespan="off")
    server = uvicorn.Server(config)
    where = "dramatiq queue" if settings.queue == "dramatiq" else f"{pool.n} worker(s)"
    print(f"spinaxis: listening on http://{host}:{port} with {where}", file=sys.stderr, flush=True)
    # uvicorn handles SIGINT/SIGTERM while it runs and re-raises them afterwards; these handlers
    # receive that re-raise, so the workers below are always stopped gracefully.
    received: list[int] = []
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda signum, _frame: received.append(signum))
    pool.start()
    redeliver_queued(pool.db, pool.queue)  # runs left queued by the last stop start at once
    try:
        server.run(sockets=[sock])
    finally:
        print("spinaxis: stopping workers", file=sys.stderr, flush=True)
        pool.stop()
        sock.close()
        print("spinaxis: stopped", file=sys.stderr, flush=True)
    return 0
