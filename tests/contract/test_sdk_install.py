"""``pip install ./client`` in a fresh virtual environment pulls httpx and pydantic, and nothing of the service.

About 15 s (a venv, a flit build of the client, httpx and pydantic wheels from PyPI), so it stays
in the default suite.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from tests.contract.conftest import CLIENT_DIR
from tests.live import LiveServer

pytestmark = pytest.mark.slow

# Never installed with the client (its extras pull pandas and tqdm, and pandas pulls numpy).
FORBIDDEN = {
    "numpy",
    "scipy",
    "numba",
    "llvmlite",
    "fastapi",
    "starlette",
    "uvicorn",
    "sqlalchemy",
    "alembic",
    "pydantic-settings",
    "matplotlib",
    "pandas",
    "tqdm",
    "spinaxis",
}
VENV_BASE = {"pip", "setuptools", "wheel"}

INSPECT = textwrap.dedent(
    """
    import json, re, sys
    from importlib import metadata

    from pip._vendor.packaging.requirements import Requirement  # pip is in every venv

    def norm(name):
        return re.sub(r"[-_.]+", "-", name).lower()

    installed = {norm(d.metadata["Name"]) for d in metadata.distributions()}
    # The closure of what spinaxis-client requires.
    needed, todo = set(), ["spinaxis-client"]
    while todo:
        name = todo.pop()
        if name in needed:
            continue
        needed.add(name)
        for text in metadata.requires(name) or []:
            req = Requirement(text)  # environment markers apply; extras are not asked for
            if req.marker is None or req.marker.evaluate({"extra": ""}):
                todo.append(norm(req.name))
    meta = metadata.metadata("spinaxis-client")
    import spinaxis_client
    from spinaxis_client import Client
    client = Client(base_url=sys.argv[1])
    presets = [p.name for p in client.presets.list()]
    loaded = sorted(m for m in ("pandas", "tqdm", "numpy", "service", "engine", "schemas") if m in sys.modules)
    print(json.dumps({
        "installed": sorted(installed),
        "needed": sorted(needed),
        "requires": metadata.requires("spinaxis-client"),
        "extras": meta.get_all("Provides-Extra"),
        "version": spinaxis_client.__version__,
        "dist_version": metadata.version("spinaxis-client"),
        "file": spinaxis_client.__file__,
        "typed": (__import__("pathlib").Path(spinaxis_client.__file__).parent / "py.typed").exists(),
        "presets": presets,
        "loaded": loaded,
    }))
    """
)


def test_client_installs_alone_in_a_fresh_venv(tmp_path: Path, sdk_server: LiveServer) -> None:
    source = tmp_path / "client-src"  # a copy: the build leaves build/ and *.egg-info behind
    shutil.copytree(CLIENT_DIR, source, ignore=shutil.ignore_patterns("tests", "build", "*.egg-info", "__pycache__"))
    venv = tmp_path / "venv"
    made = subprocess.run([sys.executable, "-m", "venv", str(venv)], capture_output=True, text=True, check=False)
    assert made.returncode == 0, made.stderr
    python = str(venv / "bin" / "python")
    pip = [python, "-m", "pip", "install", "--disable-pip-version-check", "-q", str(source)]
    installed = subprocess.run(pip, capture_output=True, text=True, timeout=600, check=False)
    if installed.returncode != 0 and "Could not find a version" in installed.stderr + installed.stdout:
        pytest.skip(f"PyPI is not reachable for httpx/pydantic: {installed.stderr[-500:]}")
    assert installed.returncode == 0, installed.stdout[-2000:] + installed.stderr[-2000:]

    script = tmp_path / "inspect_install.py"
    script.write_text(INSPECT)
    proc = subprocess.run(
        [python, str(script), sdk_server.url], capture_output=True, text=True, timeout=120, check=False, cwd=tmp_path
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    found = json.loads(proc.stdout.strip().splitlines()[-1])

    installed_names = set(found["installed"])
    assert not installed_names & FORBIDDEN, sorted(installed_names & FORBIDDEN)
    extra = installed_names - set(found["needed"]) - VENV_BASE
    assert not extra, f"installed but not required by spinaxis-client: {sorted(extra)}"
    assert {"spinaxis-client", "httpx", "pydantic"} <= set(found["needed"])
    direct = sorted(r.split(">")[0].split(";")[0].strip() for r in found["requires"] if "extra ==" not in r)
    assert direct == ["httpx", "pydantic"], found["requires"]
    assert {"pandas", "tqdm", "all"} <= set(found["extras"])

    assert found["file"].startswith(str(venv)), found["file"]  # the installed copy, not the checkout
    assert found["typed"], "py.typed is not installed"
    assert found["version"] == found["dist_version"], "client/pyproject.toml and _version.py disagree"
    assert "celestial-scan" in found["presets"]
    assert found["loaded"] == [], f"importing and using the client loaded {found['loaded']}"
