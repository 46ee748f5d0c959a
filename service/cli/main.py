"""Entry point of the ``spinaxis`` command: one sub-command module per job.

Each sub-command module exposes ``register(subparsers)``; it adds its parser and sets
``func(args) -> int`` as the handler. The engine's commands (run, analyze, validate, engine) live
in engine/cli/, the service's (serve, db, worker, sweep, keys) here. Errors a user can fix are
raised as :class:`CLIError` and printed one line per problem on stderr, with exit status 2.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Sequence

from engine.cli.errors import CLIError
from service.kit.version import service_version

# Imported lazily so that `spinaxis run` does not pay for the web stack, and vice versa.
_COMMAND_MODULES = (
    "engine.cli.analyze",
    "engine.cli.run",
    "service.cli.serve",
    "engine.cli.validate",
    "engine.cli.compile",
    "service.cli.worker",
    "service.cli.sweep",
    "service.cli.keys",
)

# Commands that run scenarios in this process use the ahead-of-time loop when it has been built
# (`spinaxis engine compile`): numba's start-up is most of a short run's wall time.
_AOT_COMMANDS = {"run", "validate"}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="spinaxis", description="Periodic attitude control simulation.")
    parser.add_argument("--version", action="version", version=f"spinaxis {service_version()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for name in _COMMAND_MODULES:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name == name:
                continue  # sub-command not built yet
            raise
        module.register(sub)
    return parser


def _import_engine_aot() -> None:
    """Decide the engine's compiled form (it is fixed at import) without leaving the choice in os.environ."""
    before = os.environ.get("SPINAXIS_ENGINE")
    os.environ.setdefault("SPINAXIS_ENGINE", "aot")
    try:
        importlib.import_module("engine.core.jit")
    finally:
        if before is None:
            os.environ.pop("SPINAXIS_ENGINE", None)


def main(argv: Sequence[str] | None = None) -> int:
    words = list(sys.argv[1:] if argv is None else argv)
    if words and words[0] in _AOT_COMMANDS and "engine.core.jit" not in sys.modules:
        _import_engine_aot()
    parser = build_parser()
    args = parser.parse_args(words)
    try:
        return int(args.func(args) or 0)
    except CLIError as exc:
        for line in exc.lines:
            print(f"spinaxis: error: {line}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("spinaxis: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
