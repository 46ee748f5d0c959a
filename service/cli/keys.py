"""``spinaxis keys create|list|revoke``: the API keys of this service's database.

A key is printed once, by ``create``; the database keeps only its SHA-256. The first key closes
the service: from then on every API request needs ``Authorization: Bearer KEY``.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from engine.cli.errors import CLIError
from engine.cli.output import add_json_flag, print_json


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``keys`` to the top-level sub-command parser."""
    keys = subparsers.add_parser("keys", help="create, list and revoke API keys")
    actions = keys.add_subparsers(dest="keys_command", metavar="ACTION")
    actions.required = True

    create = actions.add_parser(
        "create",
        help="make a key and print it (once)",
        description="Make an API key and print it on stdout. It is not stored and cannot be shown again. "
        "The first key closes the service: from then on every API request needs a key.",
    )
    create.add_argument("--name", required=True, help="who or what the key is for (shown by `keys list`)")
    create.add_argument("--admin", action="store_true", help="the key sees every owner's runs and sweeps")
    create.add_argument(
        "--if-none",
        action="store_true",
        help="only if the service has no key yet (a first deployment's bootstrap); else print nothing",
    )
    create.add_argument("--database-url", default=None, help="SQLAlchemy URL (default SPINAXIS_DATABASE_URL)")
    add_json_flag(create, "the key with its id, name and admin flag (null with --if-none when none was made)")
    create.set_defaults(func=run_create)

    listing = actions.add_parser("list", help="the keys: id, name, created, admin, revoked (never the key)")
    listing.add_argument("--database-url", default=None, help="SQLAlchemy URL (default SPINAXIS_DATABASE_URL)")
    add_json_flag(listing, "the keys (a list, empty when the API is open)")
    listing.set_defaults(func=run_list)

    revoke = actions.add_parser("revoke", help="revoke a key at once (its runs and sweeps stay)")
    revoke.add_argument("id", help="the key's id (key_..., from `keys list`)")
    revoke.add_argument("--database-url", default=None, help="SQLAlchemy URL (default SPINAXIS_DATABASE_URL)")
    revoke.set_defaults(func=run_revoke)


def _database(args: argparse.Namespace) -> Any:
    from service.cli.serve import _settings, _upgrade
    from service.storage.db import Database

    settings = _settings(args)
    _upgrade(settings.database_url)  # a first key may come before the first `serve`
    return Database(settings.database_url)


def run_create(args: argparse.Namespace) -> int:
    from service.kit.auth import count_keys, create_key

    name = args.name.strip()
    if not name or len(name) > 200:
        raise CLIError("--name must be 1-200 characters")
    db = _database(args)
    try:
        if args.if_none and count_keys(db) > 0:
            if args.json:
                print_json(None)
            print("spinaxis: the service has keys already; none created", file=sys.stderr)
            return 0
        info, key = create_key(db, name, admin=args.admin)
    finally:
        db.dispose()
    if args.json:
        print_json({"id": info.id, "name": info.name, "admin": info.admin, "key": key})
    else:
        print(key)
    kind = "admin key" if info.admin else "key"
    print(
        f"spinaxis: {kind} {info.id} ({info.name}) created; store it now, it cannot be shown again",
        file=sys.stderr,
    )
    return 0


def run_list(args: argparse.Namespace) -> int:
    from service.kit.auth import list_keys

    db = _database(args)
    try:
        keys = list_keys(db)
    finally:
        db.dispose()
    if args.json:
        print_json([_key_document(k) for k in keys])
        return 0
    if not keys:
        print("no API keys: the API is open (create one with `spinaxis keys create --name NAME`)", file=sys.stderr)
        return 0
    rows = [("ID", "NAME", "CREATED", "ADMIN", "REVOKED")]
    for k in keys:
        rows.append(
            (k.id, k.name, _stamp(k.created_at) or "-", "yes" if k.admin else "no", _stamp(k.revoked_at) or "-")
        )
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    for r in rows:
        print("  ".join(cell.ljust(w) for cell, w in zip(r, widths, strict=True)).rstrip())
    return 0


def _stamp(when: Any) -> str | None:
    return when.strftime("%Y-%m-%dT%H:%M:%SZ") if when is not None else None


def _key_document(k: Any) -> dict[str, Any]:
    return {"id": k.id, "name": k.name, "created_at": _stamp(k.created_at), "admin": k.admin,
            "revoked_at": _stamp(k.revoked_at)}  # fmt: skip


def run_revoke(args: argparse.Namespace) -> int:
    from service.kit.auth import revoke_key
    from service.kit.ids import is_key_id

    if not is_key_id(args.id):
        raise CLIError(f"not a key id: {args.id!r} (key ids look like key_01..., see `spinaxis keys list`)")
    db = _database(args)
    try:
        info = revoke_key(db, args.id)
    finally:
        db.dispose()
    if info is None:
        raise CLIError(f"no key with id {args.id!r}")
    print(f"spinaxis: key {info.id} ({info.name}) revoked", file=sys.stderr)
    return 0
