"""``--json``: every command that prints results can print one JSON document on stdout instead."""

from __future__ import annotations

import argparse
import json
from typing import Any


def add_json_flag(parser: argparse.ArgumentParser, what: str) -> None:
    parser.add_argument("--json", action="store_true", help=f"print {what} as one JSON document on stdout")


def print_json(document: Any) -> None:
    """``document`` on stdout, indented, strict JSON (no NaN: a non-finite number is an error here)."""
    print(json.dumps(document, indent=2, allow_nan=False))
