"""``spinaxis sweep FILE --server URL``: submit a JSON sweep (schemas.sweeps.SweepCreate) to a server.

It prints the sweep document; with ``--wait`` it polls until every member finished and prints the
final document (aggregates included); ``--csv PATH`` then saves the members' CSV. With ``--wait``
the exit status is 1 unless the sweep succeeded, as ``spinaxis run``'s for a failed run.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path
from typing import Any

from service.cli.errors import CLIError, validation_line


def register(subparsers: argparse._SubParsersAction) -> None:
    sweep = subparsers.add_parser(
        "sweep",
        help="submit a sweep (grid or Monte Carlo) to a spinaxis server",
        description="POST the JSON sweep file to SERVER/v1/sweeps and print the sweep. "
        "The file is a SweepCreate document: a preset or scenario, overrides, and a grid or monte_carlo.",
    )
    sweep.add_argument("file", help="JSON sweep file ('-' reads stdin)")
    sweep.add_argument("--server", default="http://127.0.0.1:8000", help="server base URL (default %(default)s)")
    sweep.add_argument(
        "--api-key", default=None, help="API key sent as a bearer token (default: the SPINAXIS_API_KEY variable)"
    )
    sweep.add_argument(
        "--wait", action="store_true", help="poll until every member finished; exit status 1 unless the sweep succeeded"
    )
    sweep.add_argument("--poll-s", type=float, default=2.0, help="poll interval with --wait [s]")
    sweep.add_argument("--csv", default=None, help="with --wait: save the members' CSV here")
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


def _json(response: Any, status: int, what: str, *, parse: bool = True) -> Any:
    """The body of an expected answer, or a one-line CLIError naming the problem."""
    if response.status_code != status:
        try:
            problem = response.json()
            reason = str(problem.get("detail") or problem.get("title") or problem)
        except ValueError:
            reason = response.text[:500]
        raise CLIError(f"{what} ({response.status_code}): {' '.join(reason.split())}")
    return response.json() if parse else None


def run_sweep(args: argparse.Namespace) -> int:
    import httpx
    from pydantic import ValidationError

    from schemas.sweeps import SweepCreate

    body = _load(args.file)
    try:
        SweepCreate.model_validate(body)
    except ValidationError as exc:
        raise CLIError(f"{args.file}: not a valid sweep: {validation_line(exc, 'sweep')}") from None
    key = args.api_key or os.environ.get("SPINAXIS_API_KEY")
    headers = {"Authorization": f"Bearer {key}"} if key else {}
    try:
        with httpx.Client(base_url=args.server.rstrip("/"), timeout=120, headers=headers) as client:
            doc = _json(client.post("/v1/sweeps", json=body), 202, "the server refused the sweep")
            location = f"/v1/sweeps/{doc['id']}"
            while args.wait and doc["state"] in ("queued", "running"):
                print(f"{doc['id']}: {doc['state']} {doc['completed']}+{doc['failed']}/{doc['count']}",
                      file=sys.stderr, flush=True)  # fmt: skip
                time.sleep(args.poll_s)
                doc = _json(client.get(location), 200, "cannot read the sweep")
            if args.wait and args.csv:
                response = client.get(f"{location}/runs.csv")
                _json(response, 200, "cannot read the members' CSV", parse=False)
                Path(args.csv).write_text(response.text, encoding="utf-8")
    except httpx.HTTPError as exc:
        raise CLIError(f"cannot reach {args.server}: {exc}") from None
    print(json.dumps(doc, indent=2))
    if args.wait and doc["state"] != "succeeded":
        print(
            f"spinaxis: sweep {doc['id']} {doc['state']}: {doc['failed']} failed and {doc['cancelled']} cancelled "
            f"of {doc['count']} members",
            file=sys.stderr,
        )
        return 1
    return 0
