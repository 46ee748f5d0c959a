"""``spinaxis engine compile``: build the ahead-of-time loop so single runs start fast."""

from __future__ import annotations

import argparse
import sys

from engine.cli.errors import CLIError


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("engine", help="engine build tasks")
    esub = p.add_subparsers(dest="engine_command", metavar="TASK")
    esub.required = True
    c = esub.add_parser("compile", help="build the ahead-of-time simulation loop (about 20 s, once per version)")
    c.set_defaults(func=compile_command)


def compile_command(_args: argparse.Namespace) -> int:
    from engine.aot import AOTUnavailableError, compile_aot

    try:
        where = compile_aot()
    except AOTUnavailableError as exc:
        raise CLIError(str(exc)) from None
    print(f"spinaxis engine: ahead-of-time loop ready in {where}", file=sys.stderr)
    return 0
