"""``spinaxis validate``: the paper-reproduction report (Markdown)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from engine.cli.errors import CLIError
from engine.cli.output import add_json_flag, print_json


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("validate", help="write the paper-reproduction report (Markdown)")
    p.add_argument("--out", type=Path, default=Path("validation-report.md"), help="report file (default: %(default)s)")
    add_json_flag(p, "where the report went and the steps it took")
    p.set_defaults(func=validate_command)


def validate_command(args: argparse.Namespace) -> int:
    from engine.reports.validation import build_report

    steps: list[str] = []

    def progress(step: str) -> None:
        steps.append(step)
        print(f"spinaxis validate: {step}", file=sys.stderr)

    text = build_report(progress)
    try:
        args.out.write_text(text)
    except OSError as exc:
        raise CLIError(f"--out {args.out}: {exc.strerror}") from None
    if args.json:
        print_json({"report": str(args.out), "characters": len(text), "steps": steps})
    print(f"spinaxis validate: report written to {args.out}", file=sys.stderr)
    return 0
