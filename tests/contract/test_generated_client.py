"""A client generated from openapi.json by openapi-python-client builds and talks to a live server.

The proof that the spec is usable by tools we did not write: generate (failing on any generator
warning), build a wheel, install it, and call ``GET /v1/presets`` and ``POST /v1/runs`` with it.

The generator pins ``httpx<0.29``, so it lives in its own virtual environment (cached under
``~/.cache/spinaxis/test-tools``, or ``$SPINAXIS_TEST_TOOLS_DIR``) rather than next to the
project's httpx; it is used directly when already importable here. The generated client itself
runs on this interpreter's httpx and attrs. The test is skipped, saying why, only when the
generator cannot be installed.
"""

from __future__ import annotations

import hashlib
import importlib.util
import json
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
from spinaxis_client import Client

from tests.contract.openapi_dump import OPENAPI_PATH
from tests.live import LiveServer

pytestmark = pytest.mark.slow

GENERATOR = os.environ.get("SPINAXIS_OPENAPI_GENERATOR", "openapi-python-client>=0.29,<0.30")
TOOLS_DIR = Path(os.environ.get("SPINAXIS_TEST_TOOLS_DIR") or Path.home() / ".cache" / "spinaxis" / "test-tools")
PACKAGE = "spinaxis_generated"  # not spinaxis_client: the generator would name it after the title

CONFIG = f"""\
project_name_override: spinaxis-generated-client
package_name_override: {PACKAGE}
"""

SCRIPT = textwrap.dedent(
    """
    import json, sys, uuid
    from spinaxis_generated import Client
    from spinaxis_generated.api.runs import runs_create_run, runs_get_run
    from spinaxis_generated.api.scenarios import scenarios_list_presets
    from spinaxis_generated.models import PresetList, Problem, Run, RunCreate, RunCreateOverrides

    client = Client(base_url=sys.argv[1], raise_on_unexpected_status=True)
    presets = scenarios_list_presets.sync(client=client)
    assert isinstance(presets, PresetList), presets
    body = RunCreate(preset="gg-free-spin", overrides=RunCreateOverrides.from_dict({"duration_s": 600}))
    key = str(uuid.uuid4())
    created = runs_create_run.sync_detailed(client=client, body=body, idempotency_key=key)
    assert isinstance(created.parsed, Run), created.content
    replay = runs_create_run.sync_detailed(client=client, body=body, idempotency_key=key)
    fetched = runs_get_run.sync(client=client, run_id=created.parsed.id)
    bad = runs_create_run.sync_detailed(client=client, body=RunCreate(preset="no-such-preset"))
    assert isinstance(bad.parsed, Problem), bad.content
    print(json.dumps({
        "presets": [p.name for p in presets.presets],
        "status": int(created.status_code),
        "location": created.headers.get("location"),
        "id": created.parsed.id,
        "state": created.parsed.state.value,
        "replay_id": replay.parsed.id,
        "replayed": replay.headers.get("idempotent-replayed"),
        "fetched_id": fetched.id,
        "bad_status": int(bad.status_code),
        "bad_type": bad.parsed.type_,
    }))
    """
)


def _run(
    command: list[str], *, cwd: Path | None = None, env: dict[str, str] | None = None, timeout: float = 300
) -> subprocess.CompletedProcess[str]:
    return subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout, check=False)


def _tail(proc: subprocess.CompletedProcess[str], lines: int = 25) -> str:
    return "\n".join((proc.stdout + proc.stderr).strip().splitlines()[-lines:])


def generator_command() -> list[str]:
    """How to run openapi-python-client: here if importable, else from its cached venv (made once)."""
    if importlib.util.find_spec("openapi_python_client") is not None:
        return [sys.executable, "-m", "openapi_python_client"]
    venv = TOOLS_DIR / f"openapi-python-client-{hashlib.sha256(GENERATOR.encode()).hexdigest()[:12]}"
    # `python -m` rather than the console script: the script's shebang names the staging folder.
    command = [str(venv / "bin" / "python"), "-m", "openapi_python_client"]
    if (venv / ".complete").exists():
        return command
    staging = venv.with_name(f"{venv.name}.tmp{os.getpid()}")
    shutil.rmtree(staging, ignore_errors=True)
    made = _run([sys.executable, "-m", "venv", str(staging)])
    if made.returncode != 0:
        pytest.skip(f"cannot create a venv for the generator: {_tail(made, 5)}")
    pip = [str(staging / "bin" / "python"), "-m", "pip", "install", "--disable-pip-version-check", "-q", GENERATOR]
    installed = _run(pip, timeout=900)
    if installed.returncode != 0:
        shutil.rmtree(staging, ignore_errors=True)
        pytest.skip(f"cannot install {GENERATOR!r} from PyPI: {_tail(installed, 8)}")
    (staging / ".complete").touch()
    shutil.rmtree(venv, ignore_errors=True)  # an unfinished one
    try:
        staging.rename(venv)
    except OSError:  # another session made it meanwhile
        shutil.rmtree(staging, ignore_errors=True)
    return command


@pytest.fixture(scope="module")
def generated_site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Generate the client, build its wheel and install it into a directory for PYTHONPATH."""
    work = tmp_path_factory.mktemp("generated-client")
    command = generator_command()
    (work / "config.yaml").write_text(CONFIG)
    out = work / "client"
    generate = [
        *command,
        "generate",
        "--path",
        str(OPENAPI_PATH),
        "--output-path",
        str(out),
        "--meta",
        "poetry",  # the generator's default: a pyproject.toml built by poetry-core
        "--config",
        str(work / "config.yaml"),
        "--fail-on-warning",
    ]
    generated = _run(generate, cwd=work)
    assert generated.returncode == 0, f"openapi-python-client could not generate from openapi.json:\n{_tail(generated)}"
    assert (out / PACKAGE / "api" / "runs" / "runs_create_run.py").exists()
    wheel = _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(work / "dist"), str(out)])
    assert wheel.returncode == 0, f"the generated client does not build:\n{_tail(wheel)}"
    (built,) = (work / "dist").glob("spinaxis_generated_client-*.whl")
    site = work / "site"
    install = [sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target", str(site), str(built)]
    installed = _run(install)
    assert installed.returncode == 0, f"the generated wheel does not install:\n{_tail(installed)}"
    return site


def test_generated_client_lists_presets_and_submits_a_run(
    generated_site: Path, sdk_server: LiveServer, sdk_client: Client, tmp_path: Path
) -> None:
    script = tmp_path / "use_generated_client.py"
    script.write_text(SCRIPT)
    env = {**os.environ, "PYTHONPATH": str(generated_site)}
    proc = _run([sys.executable, str(script), sdk_server.url], env=env, timeout=120)
    assert proc.returncode == 0, f"the generated client failed against the live server:\n{_tail(proc, 40)}"
    result = json.loads(proc.stdout.strip().splitlines()[-1])
    assert {"gg-free-spin", "celestial-scan"} <= set(result["presets"])
    assert result["status"] == 202 and result["location"] == f"/v1/runs/{result['id']}"
    assert result["state"] in ("queued", "running", "succeeded")
    assert result["replay_id"] == result["fetched_id"] == result["id"] and result["replayed"] == "true"
    assert (result["bad_status"], result["bad_type"]) == (422, "/problems/validation-error")
    # The run it made is a real one, and there is only one for its key.
    assert sdk_client.runs.get(result["id"]).wait(timeout=60, poll_interval=0.1).succeeded
