"""docker/: the image's entry commands run from a plain virtual environment with the package installed.

No Docker engine is needed: the Dockerfile's CMD and the compose commands are parsed and run with
``--help`` through the installed console script from an empty environment and directory, and from a
fresh venv, so a renamed command or option breaks this test, not the deployment.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import site
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCKER = ROOT / "docker"


def _commands() -> list[list[str]]:
    dockerfile = (DOCKER / "Dockerfile").read_text()
    found = re.search(r"^CMD (\[.*\])$", dockerfile, re.M)
    assert found, "the Dockerfile has no exec-form CMD"
    commands = [json.loads(found.group(1))]
    yaml = pytest.importorskip("yaml", reason="PyYAML parses the compose file")
    compose = yaml.safe_load((DOCKER / "compose.yaml").read_text())
    assert {"api", "worker", "keys", "redis", "postgres"} <= set(compose["services"])
    assert compose["services"]["api"]["depends_on"]["keys"] == {"condition": "service_completed_successfully"}
    # A worker container exits when one of its processes dies (Dramatiq stops the rest): restarted.
    assert compose["services"]["worker"]["restart"] == compose["services"]["api"]["restart"] == "unless-stopped"
    for name in ("keys", "api", "worker"):
        env = compose["services"][name]["environment"]
        assert env["SPINAXIS_QUEUE"] == "dramatiq" and env["SPINAXIS_DATABASE_URL"].startswith("postgresql+psycopg://")
        commands.append(list(compose["services"][name]["command"]))
    return commands


@pytest.fixture(scope="module")
def spinaxis_exe() -> str:
    """The installed ``spinaxis`` console script (what the image's CMD calls)."""
    exe = shutil.which("spinaxis") or str(Path(sys.executable).parent / "spinaxis")
    if not Path(exe).exists():
        pytest.skip("the spinaxis console script is not installed (pip install -e .)")
    return exe


def test_the_image_commands_answer_help_from_a_plain_environment(spinaxis_exe: str, tmp_path: Path) -> None:
    commands = _commands()
    assert [c[:2] for c in commands] == [
        ["spinaxis", "serve"], ["spinaxis", "keys"], ["spinaxis", "serve"], ["spinaxis", "worker"]
    ]  # fmt: skip
    env = {"PATH": os.environ.get("PATH", ""), "HOME": str(tmp_path)}  # no SPINAXIS_* and no source tree
    for command in commands:
        done = subprocess.run([spinaxis_exe, *command[1:], "--help"], capture_output=True, text=True, timeout=60,
                              cwd=tmp_path, env=env)  # fmt: skip
        assert done.returncode == 0, (command, done.stderr)
        assert "usage: spinaxis" in done.stdout


def _fresh_venv(where: Path) -> Path:
    """A new venv that sees this interpreter's packages; returns its python.

    ``--system-site-packages`` gives the base interpreter's site-packages only: run from inside a
    venv, the venv's own packages (this checkout, installed editable) would be missing, or another
    checkout installed in the base would be imported instead. So the new venv also adds every
    site-packages directory of this interpreter, with their ``.pth`` files (``site.addsitedir``: an
    editable install is a ``.pth`` file and a finder), ahead of the base's.
    """
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", "--without-pip", str(where)],
                   check=True, timeout=120)  # fmt: skip
    python = where / "bin" / "python"
    inner_site = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"],
                                check=True, capture_output=True, text=True, timeout=60).stdout.strip()  # fmt: skip
    outer = [*site.getsitepackages(), *([site.getusersitepackages()] if site.ENABLE_USER_SITE else [])]
    lines = "".join(f"import site; site.addsitedir({d!r})\n" for d in outer if Path(d).is_dir())
    (Path(inner_site) / "_outer_environment.pth").write_text(lines)
    return python


def test_a_fresh_venv_runs_the_entry_commands(tmp_path: Path) -> None:
    """A venv (system site-packages for the dependencies) starts the service's commands, from this checkout."""
    python = _fresh_venv(tmp_path / "env")
    where = [subprocess.run([exe, "-c", "import service; print(service.__file__)"],
                            capture_output=True, text=True, timeout=60, cwd=tmp_path)  # fmt: skip
             for exe in (sys.executable, str(python))]  # fmt: skip
    assert [w.returncode for w in where] == [0, 0], [w.stderr for w in where]
    assert where[1].stdout == where[0].stdout  # the package this interpreter has installed, not another
    for command in (["serve", "--help"], ["worker", "--help"]):
        done = subprocess.run([str(python), "-m", "service.cli.main", *command],
                              capture_output=True, text=True, timeout=60, cwd=tmp_path)  # fmt: skip
        assert done.returncode == 0, done.stderr


def test_the_build_warms_the_installed_engine_not_the_source_copy() -> None:
    """numba keys its cache by the source file's path: the warm-up must import the installed package
    (what `spinaxis` runs), so it must not run in the directory the sources were copied into."""
    workdir, copied, warmed_in = "/", set(), None
    for line in (DOCKER / "Dockerfile").read_text().splitlines():
        if line.startswith("WORKDIR "):
            workdir = line.split(None, 1)[1].strip()
        elif line.startswith("COPY ") and line.split()[-1].startswith("./engine"):
            copied.add(workdir)
        elif line.startswith("RUN ") and "warm_up()" in line:
            warmed_in = workdir
    assert copied == {"/app"} and warmed_in is not None
    assert warmed_in not in copied and not warmed_in.startswith("/app")
