"""``spinaxis run``: one scenario on this machine, results written to a folder."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

from service.cli.errors import CLIError, validation_line


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("run", help="run one scenario and write telemetry, events, metrics and plots")
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--preset", help="a preset name (spinaxis run --list-presets)")
    src.add_argument("file", nargs="?", help="a scenario JSON file")
    src.add_argument("--list-presets", action="store_true", help="list the presets and exit")
    p.add_argument("--set", dest="sets", action="append", default=[], metavar="PATH=VALUE",
                   help="override a scenario field, e.g. --set duration_s=120000 (repeatable)")  # fmt: skip
    p.add_argument("--out", type=Path, help="output folder (created)")
    p.add_argument("--no-plots", action="store_true", help="skip the PNG figures")
    p.add_argument("--quiet", action="store_true", help="no progress output")
    p.set_defaults(func=run_command)


def load_scenario(args: argparse.Namespace) -> Any:
    """The resolved Scenario, or CLIError with a one-line reason."""
    from pydantic import ValidationError

    from engine.presets import preset_names, resolve
    from schemas.overrides import OverrideError, parse_assignment

    try:
        overrides = dict(parse_assignment(s) for s in args.sets)
    except OverrideError as exc:
        raise CLIError(f"--set {exc}") from None
    base: dict[str, Any] | None = None
    if args.file:
        try:
            base = json.loads(Path(args.file).read_text())
        except FileNotFoundError:
            raise CLIError(f"{args.file}: no such file") from None
        except (OSError, UnicodeDecodeError) as exc:
            raise CLIError(f"{args.file}: cannot read: {exc}") from None
        except json.JSONDecodeError as exc:
            raise CLIError(f"{args.file}: not valid JSON: {exc.msg} at line {exc.lineno} column {exc.colno}") from None
        if not isinstance(base, dict):
            raise CLIError(f"{args.file}: a scenario must be a JSON object")
    try:
        return resolve(args.preset, overrides, base)
    except KeyError:
        raise CLIError(f"unknown preset {args.preset!r} (known: {', '.join(preset_names())})") from None
    except OverrideError as exc:
        raise CLIError(f"--set {exc}") from None
    except ValidationError as exc:
        raise CLIError(validation_line(exc, "scenario")) from None


def run_command(args: argparse.Namespace) -> int:
    if args.list_presets:
        from engine.presets import PRESETS

        for name, build in PRESETS.items():
            print(f"{name:16s} {build()['description']}")
        return 0
    if args.out is None:
        raise CLIError("--out DIR is required")
    scenario = load_scenario(args)
    try:
        args.out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise CLIError(f"--out {args.out}: {exc.strerror}") from None

    from engine.reports.files import write_csv, write_json
    from engine.run import simulate

    progress = None
    if not args.quiet:
        last = [-1]

        def progress(fraction: float) -> None:
            pct = int(fraction * 10) * 10
            if pct != last[0]:
                last[0] = pct
                print(f"\r{scenario.name}: {pct:3d}%", end="", file=sys.stderr, flush=True)

    wall0 = time.perf_counter()
    long_run = scenario.duration_s / scenario.control.control_period_s > 200_000
    result = simulate(scenario, progress=progress if long_run else None)
    if progress is not None and long_run:
        print(file=sys.stderr)
    write_json(args.out / "scenario.json", scenario.model_dump(mode="json"))
    write_csv(args.out / "telemetry.csv", result.telemetry)
    write_json(args.out / "events.json", result.events)
    write_json(args.out / "metrics.json", {"status": result.status, "error": result.error, **result.metrics})
    if not args.no_plots and result.telemetry.get("t") is not None and len(result.telemetry["t"]) > 1:
        from engine.reports.plots import write_plots

        write_plots(args.out, result.telemetry, result.metrics)
    if not args.quiet:
        print(
            f"{scenario.name}: {result.status} in {time.perf_counter() - wall0:.2f} s; results in {args.out}",
            file=sys.stderr,
        )
    if result.status != "succeeded":
        print(f"spinaxis: run failed: {result.error['detail'] if result.error else result.status}", file=sys.stderr)
        return 1
    return 0
