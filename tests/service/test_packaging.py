"""What the installed package imports is what ``pip install .`` installs.

Every third-party module that the package's own code imports (engine, schemas, service,
migrations; at any depth, so a command's lazy import too) must come with the dependencies that
pyproject.toml declares, directly or through them: the test extras, which the suite itself runs
with, do not count.
"""

from __future__ import annotations

import ast
import re
import sys
import tomllib
from importlib import metadata
from pathlib import Path

from packaging.requirements import Requirement

REPO = Path(__file__).resolve().parents[2]
PACKAGES = ("engine", "schemas", "service", "migrations")


def _norm(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def imported_modules(root: Path) -> dict[str, set[str]]:
    """Top-level names of the absolute imports in the package's files -> the files importing them."""
    found: dict[str, set[str]] = {}
    for package in PACKAGES:
        for path in sorted((root / package).rglob("*.py")):
            tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
            for node in ast.walk(tree):
                names: list[str] = []
                if isinstance(node, ast.Import):
                    names = [alias.name for alias in node.names]
                elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                    names = [node.module]
                for name in names:
                    found.setdefault(name.split(".")[0], set()).add(str(path.relative_to(root)))
    return found


def installed_closure(requirements: list[str]) -> set[str]:
    """The distributions that installing ``requirements`` brings, with the extras they name."""
    closure: set[str] = set()
    seen: set[tuple[str, frozenset[str]]] = set()
    todo = [Requirement(text) for text in requirements]
    while todo:
        req = todo.pop()
        key = (_norm(req.name), frozenset(req.extras))
        if key in seen:
            continue
        seen.add(key)
        closure.add(key[0])
        try:
            children = metadata.requires(req.name) or []
        except metadata.PackageNotFoundError:
            continue  # declared but not installed here: the first test reports what it imports
        for text in children:
            child = Requirement(text)
            if child.marker is None or any(child.marker.evaluate({"extra": e}) for e in {"", *req.extras}):
                todo.append(child)
    return closure


def test_every_third_party_import_of_the_package_is_a_declared_dependency() -> None:
    project = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    closure = installed_closure(project["dependencies"])
    by_module = metadata.packages_distributions()
    own = set(PACKAGES)
    missing: dict[str, set[str]] = {}
    for module, files in imported_modules(REPO).items():
        if module in own or module in sys.stdlib_module_names:
            continue
        dists = {_norm(d) for d in by_module.get(module, [])}
        if not dists & closure:
            missing[f"{module} ({', '.join(sorted(dists)) or 'not installed'})"] = files
    assert missing == {}, f"imported but not installed by pyproject.toml's dependencies: {missing}"


def test_the_check_sees_a_command_s_lazy_import_and_a_missing_dependency(tmp_path: Path) -> None:
    """The scan finds an import inside a function, and the closure leaves out what only the test
    extras bring (httpx, before it was declared for `spinaxis sweep`)."""
    for package in PACKAGES:
        (tmp_path / package).mkdir()
    (tmp_path / "service" / "cli.py").write_text("def run():\n    import httpx\n    from yaml import safe_load\n")
    assert imported_modules(tmp_path) == {"httpx": {"service/cli.py"}, "yaml": {"service/cli.py"}}
    closure = installed_closure(["numpy>=1.26", "fastapi>=0.110"])
    assert "numpy" in closure and "starlette" in closure and "pydantic" in closure  # transitive
    assert "httpx" not in closure and "pyyaml" not in closure
