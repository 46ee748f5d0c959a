"""``spinaxis sweep FILE``: submit a JSON sweep (schemas.sweeps.SweepCreate) to a server, through the SDK.

The server is ``--server``, else ``$SPINAXIS_URL``, else http://127.0.0.1:8000; the key is
``--api-key``, else ``$SPINAXIS_API_KEY`` (the SDK's own defaults). It prints the sweep document as
JSON (``--json`` says so explicitly); with ``--wait`` it polls until every member finished and
prints the final document (aggregates included); ``--csv PATH`` then saves the members' CSV. With
``--wait`` the exit status is 1 unless the sweep succeeded, as ``spinaxis run``'s for a failed run.
A file with invalid fields is refused before anything is sent, one line per field.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from engine.cli.errors import CLIError, validation_error
from engine.cli.output import add_json_flag, print_json

# The members of SweepCreate that the SDK's sweeps.create() names; the rest go as extra_body.
_NAMED = ("scenario", "preset", "overrides", "grid", "monte_carlo", "name")


def register(subparsers: argparse._SubParsersAction) -> None:
    sweep = subparsers.add_parser(
        "sweep",
        help="submit a sweep (grid or Monte Carlo) to a spinaxis server",
        description="POST the JSON sweep file to the server's /v1/sweeps and print the sweep. "
        "The file is a SweepCreate document: a preset or scenario, overrides, and a grid or monte_carlo.",
    )
    sweep.add_argument("file", help="JSON sweep file ('-' reads stdin)")
    sweep.add_argument(
        "--server", default=None, help="server base URL (default: $SPINAXIS_URL, else http://127.0.0.1:8000)"
    )
    sweep.add_argument("--api-key", default=None, help="API key sent as a bearer token (default: $SPINAXIS_API_KEY)")
    sweep.add_argument(
        "--wait", action="store_true", help="poll until every member finished; exit status 1 unless the sweep succeeded"
    )
    sweep.add_argument("--poll-s", type=float, default=2.0, help="poll interval with --wait [s]")
    sweep.add_argument("--csv", default=None, help="with --wait: save the members' CSV here")
    add_json_flag(sweep, "the sweep document (the default output of this command)")
    sweep.set_defaults(func=run_sweep)


def _load(path: str) -> Any:
    try:
        text = sys.stdin.read() if path == "-" else Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise CLIError(f"cannot read {path}: {exc.strerror}") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise CLIError(f"{path}: not JSON: {exc}") from None


def _checked(path: str) -> dict[str, Any]:
    """The file's sweep, checked by the model the server uses; every invalid field is one line."""
    from pydantic import ValidationError

    from schemas.sweeps import SweepCreate

    body = _load(path)
    try:
        SweepCreate.model_validate(body)
    except ValidationError as exc:
        raise validation_error(exc, "sweep", f"{path}: not a valid sweep: ") from None
    return dict(body)


def _note(sweep: Any) -> None:
    print(f"{sweep.id}: {sweep.state} {sweep.completed}+{sweep.failed}/{sweep.count}", file=sys.stderr, flush=True)


def _submit(client: Any, body: dict[str, Any], args: argparse.Namespace) -> Any:
    named = {key: body[key] for key in _NAMED if body.get(key) is not None}
    extra = {key: value for key, value in body.items() if key not in _NAMED}
    sweep = client.sweeps.create(**named, extra_body=extra)
    if not args.wait:
        return sweep
    sweep = client.sweeps.wait(sweep, poll_interval=args.poll_s, progress=_note)
    if args.csv:
        client.sweeps.download_members(sweep, args.csv)
    return sweep


def run_sweep(args: argparse.Namespace) -> int:
    from service.cli.sdk import APIConnectionError, APIStatusError, Client

    body = _checked(args.file)
    try:
        client = Client(base_url=args.server, api_key=args.api_key, timeout=120.0)
    except ValueError as exc:
        raise CLIError(f"--server: {exc}") from None
    with client:
        try:
            sweep = _submit(client, body, args)
        except APIStatusError as exc:
            reason = (exc.problem.detail or exc.problem.title) if exc.problem is not None else str(exc)
            raise CLIError(
                f"the server refused the sweep ({exc.status_code}): {' '.join(str(reason).split())}"
            ) from None
        except APIConnectionError as exc:
            raise CLIError(f"cannot reach {client.base_url}: {exc}") from None
    print_json(sweep.model_dump(mode="json", by_alias=True, exclude_unset=True))
    if args.wait and sweep.state != "succeeded":
        print(
            f"spinaxis: sweep {sweep.id} {sweep.state}: {sweep.failed} failed and {sweep.cancelled} cancelled "
            f"of {sweep.count} members",
            file=sys.stderr,
        )
        return 1
    return 0
