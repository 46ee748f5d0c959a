"""Write the app's OpenAPI document to ``openapi.json`` at the repository root (or check it).

    python -m tests.contract.openapi_dump            # regenerate openapi.json
    python -m tests.contract.openapi_dump --check    # exit 1 when openapi.json is out of date

``info.version`` is the installed package's version; it is written but not compared, since a
release number is not a change of the API.
"""

from __future__ import annotations

import argparse
import copy
import difflib
import json
import sys
import tempfile
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
OPENAPI_PATH = ROOT / "openapi.json"
REGENERATE = "python -m tests.contract.openapi_dump"


def current_openapi() -> dict[str, Any]:
    """The OpenAPI document of ``service.api.app.create_app`` (no database is opened)."""
    if str(ROOT) not in sys.path:
        sys.path.insert(0, str(ROOT))
    from service.api.app import create_app
    from service.kit.settings import Settings

    with tempfile.TemporaryDirectory() as tmp:
        settings = Settings(database_url=f"sqlite:///{Path(tmp) / 'unused.db'}", workers=0)
        return create_app(settings, require_workers=False).openapi()


def render(doc: dict[str, Any]) -> str:
    """The canonical text of the committed file."""
    return json.dumps(doc, indent=2, ensure_ascii=False) + "\n"


def comparable(doc: dict[str, Any]) -> dict[str, Any]:
    """``doc`` without the parts that are not the API (``info.version``)."""
    out = copy.deepcopy(doc)
    out.get("info", {}).pop("version", None)
    return out


def diff(committed: dict[str, Any], current: dict[str, Any], limit: int = 200) -> str:
    """A unified diff of the two documents (canonical text, ``info.version`` left out)."""
    lines = list(
        difflib.unified_diff(
            render(comparable(committed)).splitlines(),
            render(comparable(current)).splitlines(),
            fromfile="openapi.json (committed)",
            tofile="create_app(...).openapi() (current)",
            lineterm="",
        )
    )
    if len(lines) > limit:
        lines = [*lines[:limit], f"... {len(lines) - limit} more diff lines"]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="only compare; exit 1 when the file is out of date")
    parser.add_argument("--output", type=Path, default=OPENAPI_PATH, help="where to write (default: openapi.json)")
    args = parser.parse_args(argv)
    current = current_openapi()
    if args.check:
        committed = json.loads(args.output.read_text()) if args.output.exists() else {}
        if comparable(committed) == comparable(current):
            return 0
        sys.stderr.write(diff(committed, current) + f"\n{args.output} is out of date; run: {REGENERATE}\n")
        return 1
    args.output.write_text(render(current))
    sys.stderr.write(f"wrote {args.output}\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
