"""``spinaxis run``: one scenario on this machine, results written to a folder.

A scenario file with invalid fields is refused with one line per field (as the API lists them).
With ``--json`` the outcome (status, files, metrics) is printed on stdout as one JSON document.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from engine.cli.errors import CLIError, validation_error
from engine.cli.output import add_json_flag, print_json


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
    add_json_flag(p, "the outcome (status, result files, metrics) or, with --list-presets, the presets")
    p.set_defaults(func=run_command)


def load_scenario(args: argparse.Namespace) -> Any:
    """The resolved Scenario, or CLIError with one line per problem."""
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
        raise validation_error(exc, "scenario", f"{args.file}: " if args.file else "") from None


def _list_presets(as_json: bool) -> int:
    from engine.presets import PRESETS

    described = {name: build()["description"] for name, build in PRESETS.items()}
    if as_json:
        print_json([{"name": name, "description": text} for name, text in described.items()])
    else:
        for name, text in described.items():
            print(f"{name:16s} {text}")
    return 0


def _progress(scenario: Any, quiet: bool) -> Callable[[float], None] | None:
    """A stderr percentage for runs long enough to need one (over 200,000 control periods)."""
    if quiet or scenario.duration_s / scenario.control.control_period_s <= 200_000:
        return None
    last = [-1]

    def progress(fraction: float) -> None:
        pct = int(fraction * 10) * 10
        if pct != last[0]:
            last[0] = pct
            print(f"\r{scenario.name}: {pct:3d}%", end="", file=sys.stderr, flush=True)

    return progress


def _write_results(out: Path, scenario: Any, result: Any, plots: bool) -> list[str]:
    """The result files in ``out``; their names, in the order written."""
    from engine.encoders import write_csv
    from engine.reports.files import write_json
    from schemas.telemetry import CHANNELS_BY_NAME

    names = list(result.telemetry)
    write_json(out / "scenario.json", scenario.model_dump(mode="json"))
    write_csv(out / "telemetry.csv", [CHANNELS_BY_NAME[n].column for n in names], [result.telemetry[n] for n in names])
    write_json(out / "events.json", result.events)
    write_json(out / "metrics.json", {"status": result.status, "error": result.error, **result.metrics})
    files = ["scenario.json", "telemetry.csv", "events.json", "metrics.json"]
    if plots and result.telemetry.get("t") is not None and len(result.telemetry["t"]) > 1:
        from engine.reports.plots import write_plots

        before = set(out.iterdir())
        write_plots(out, result.telemetry, result.metrics)
        files += sorted(p.name for p in set(out.iterdir()) - before)
    return files


def run_command(args: argparse.Namespace) -> int:
    if args.list_presets:
        return _list_presets(args.json)
    if args.out is None:
        raise CLIError("--out DIR is required")
    scenario = load_scenario(args)
    try:
        args.out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise CLIError(f"--out {args.out}: {exc.strerror}") from None

    from engine.run import simulate

    wall0 = time.perf_counter()
    progress = _progress(scenario, args.quiet)
    result = simulate(scenario, progress=progress)
    if progress is not None:
        print(file=sys.stderr)
    files = _write_results(args.out, scenario, result, plots=not args.no_plots)
    wall_s = time.perf_counter() - wall0
    if args.json:
        outcome = {"scenario": scenario.name, "status": result.status, "error": result.error, "out": str(args.out)}
        print_json({**outcome, "files": files, "wall_time_s": wall_s, "metrics": result.metrics})
    elif not args.quiet:
        print(f"{scenario.name}: {result.status} in {wall_s:.2f} s; results in {args.out}", file=sys.stderr)
    if result.status != "succeeded":
        print(f"spinaxis: run failed: {result.error['detail'] if result.error else result.status}", file=sys.stderr)
        return 1
    return 0
