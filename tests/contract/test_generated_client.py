"""A client generated from openapi.json by openapi-python-client builds and talks to a live server.

The proof that the spec is usable by tools we did not write: generate (failing on any generator
warning), build a wheel, install it, and with it call ``GET /v1/presets`` and ``POST /v1/runs``, then
create a sweep, wait for it and read its members, every answer a typed model of the generated client.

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

# Operations and models are looked up in the committed spec by method and path, as a user of the
# generated client would find them: the test follows a renamed operationId or schema.
PRELUDE = textwrap.dedent(
    """
    import importlib, json, re, sys, time, uuid
    import spinaxis_generated.models as models
    from spinaxis_generated import Client

    SPEC = json.loads(open(sys.argv[2], encoding="utf-8").read())

    def snake(text):
        return re.sub(r"[^0-9a-zA-Z]+", "_", re.sub(r"(?<=[a-z0-9])(?=[A-Z])", "_", text)).strip("_").lower()

    def operation(method, path):
        spec = SPEC["paths"][path][method]
        return importlib.import_module(f"spinaxis_generated.api.{snake(spec['tags'][0])}.{snake(spec['operationId'])}")

    def model(method, path, status, where="responses"):
        spec = SPEC["paths"][path][method]
        body = spec["requestBody"] if where == "requestBody" else spec["responses"][status]
        schema = body["content"]["application/json"]["schema"]
        assert "$ref" in schema, f"{method.upper()} {path} {status}: no schema to generate a model from: {schema}"
        return getattr(models, schema["$ref"].rsplit("/", 1)[-1])

    def value(x):
        return getattr(x, "value", x)

    def variant(name, field):
        # the generated class of the oneOf `name` that requires `field` (RunCreateType0, RunCreateType1, ...)
        import attrs
        found = [cls for i in range(8) if (cls := getattr(models, f"{name}Type{i}", None)) is not None
                 and field in {a.name for a in cls.__attrs_attrs__ if a.default is attrs.NOTHING}]
        assert len(found) == 1, f"{name}: {len(found)} generated variants require {field!r}"
        return found[0]

    client = Client(base_url=sys.argv[1], raise_on_unexpected_status=True)
    """
)

SCRIPT = PRELUDE + textwrap.dedent(
    """
    presets = operation("get", "/v1/presets").sync(client=client)
    assert isinstance(presets, model("get", "/v1/presets", "200")), presets
    create_run = operation("post", "/v1/runs")
    body = variant("RunCreate", "preset").from_dict({"preset": "gg-free-spin", "overrides": {"duration_s": 600}})
    key = str(uuid.uuid4())
    created = create_run.sync_detailed(client=client, body=body, idempotency_key=key)
    assert isinstance(created.parsed, model("post", "/v1/runs", "202")), created.content
    replay = create_run.sync_detailed(client=client, body=body, idempotency_key=key)
    fetched = operation("get", "/v1/runs/{run_id}").sync(client=client, run_id=created.parsed.id)
    bad_body = variant("RunCreate", "preset").from_dict({"preset": "no-such-preset"})
    bad = create_run.sync_detailed(client=client, body=bad_body)
    assert isinstance(bad.parsed, models.Problem), bad.content
    print(json.dumps({
        "presets": [p.name for p in presets.presets],
        "status": int(created.status_code),
        "location": created.headers.get("location"),
        "id": created.parsed.id,
        "state": value(created.parsed.state),
        "replay_id": replay.parsed.id,
        "replayed": replay.headers.get("idempotent-replayed"),
        "fetched_id": fetched.id,
        "bad_status": int(bad.status_code),
        "bad_type": bad.parsed.type_,
    }))
    """
)

# A grid sweep of two members: created, waited for and its members read, all with typed models.
SWEEP_SCRIPT = PRELUDE + textwrap.dedent(
    """
    body = model("post", "/v1/sweeps", None, "requestBody").from_dict({
        "preset": "gg-free-spin",
        "overrides": {"duration_s": 100.0},
        "grid": [{"path": "orbit.altitude_m", "values": [360000.0, 380000.0]}],
    })
    created = operation("post", "/v1/sweeps").sync_detailed(client=client, body=body, idempotency_key=str(uuid.uuid4()))
    sweep_type = model("post", "/v1/sweeps", "202")
    assert isinstance(created.parsed, sweep_type), created.content
    get_sweep = operation("get", "/v1/sweeps/{sweep_id}")
    read_type = model("get", "/v1/sweeps/{sweep_id}", "200")
    sweep, deadline = created.parsed, time.monotonic() + 120
    while value(sweep.state) in ("queued", "running"):
        assert time.monotonic() < deadline, "the sweep did not finish in 120 s"
        time.sleep(0.2)
        sweep = get_sweep.sync(client=client, sweep_id=created.parsed.id)
        assert isinstance(sweep, read_type), sweep
    page = operation("get", "/v1/runs").sync(client=client, sweep_id=sweep.id)
    assert isinstance(page, model("get", "/v1/runs", "200")), page
    run_type = model("get", "/v1/runs/{run_id}", "200")
    assert all(isinstance(r, run_type) for r in page.runs), page.runs
    print(json.dumps({
        "id": sweep.id,
        "state": value(sweep.state),
        "count": sweep.count,
        "completed": sweep.completed,
        "location": created.headers.get("location"),
        "members": sorted([r.member_index, r.id, value(r.state), r.sweep_id] for r in page.runs),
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
    assert (out / PACKAGE / "api").is_dir() and (out / PACKAGE / "models").is_dir()
    wheel = _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(work / "dist"), str(out)])
    assert wheel.returncode == 0, f"the generated client does not build:\n{_tail(wheel)}"
    (built,) = (work / "dist").glob("spinaxis_generated_client-*.whl")
    site = work / "site"
    install = [sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target", str(site), str(built)]
    installed = _run(install)
    assert installed.returncode == 0, f"the generated wheel does not install:\n{_tail(installed)}"
    return site


def _request_bodies_are_one_of(names: tuple[str, ...] = ("RunCreate", "SweepCreate")) -> bool:
    """RunCreate and SweepCreate as oneOf of shapes: openapi-python-client then names no model after
    them (RunCreate is not in its models), so the scripts cannot build a body by the schema's name."""
    schemas = json.loads(OPENAPI_PATH.read_text(encoding="utf-8"))["components"]["schemas"]
    return any("oneOf" in schemas.get(name, {}) for name in names)


def test_generated_client_lists_presets_and_submits_a_run(
    generated_site: Path, sdk_server: LiveServer, sdk_client: Client, tmp_path: Path
) -> None:
    script = tmp_path / "use_generated_client.py"
    script.write_text(SCRIPT)
    env = {**os.environ, "PYTHONPATH": str(generated_site)}
    proc = _run([sys.executable, str(script), sdk_server.url, str(OPENAPI_PATH)], env=env, timeout=120)
    assert proc.returncode == 0, f"the generated client failed against the live server:\n{_tail(proc, 40)}"
    result = json.loads(proc.stdout.strip().splitlines()[-1])
    assert {"gg-free-spin", "celestial-scan"} <= set(result["presets"])
    assert result["status"] == 202 and result["location"] == f"/v1/runs/{result['id']}"
    assert result["state"] in ("queued", "running", "succeeded")
    assert result["replay_id"] == result["fetched_id"] == result["id"] and result["replayed"] == "true"
    assert (result["bad_status"], result["bad_type"]) == (422, "/problems/validation-error")
    # The run it made is a real one, and there is only one for its key.
    assert sdk_client.runs.get(result["id"]).wait(timeout=60, poll_interval=0.1).succeeded


def _sweep_responses_have_schemas() -> bool:
    spec = json.loads(OPENAPI_PATH.read_text(encoding="utf-8"))["paths"]
    answers = [spec["/v1/sweeps"]["post"]["responses"]["202"], spec["/v1/sweeps/{sweep_id}"]["get"]["responses"]["200"]]
    return all(a.get("content", {}).get("application/json", {}).get("schema") for a in answers)


@pytest.mark.xfail(
    _request_bodies_are_one_of(("SweepCreate",)) or not _sweep_responses_have_schemas(),
    reason="SweepCreate is oneOf (no model of that name in the generated client) or the sweep responses have no schema",
    strict=True,
)
def test_generated_client_creates_a_sweep_waits_and_reads_its_members(
    generated_site: Path, sdk_server: LiveServer, sdk_client: Client, tmp_path: Path
) -> None:
    """Needs response schemas for the sweep operations in openapi.json (the script says which is missing)."""
    script = tmp_path / "sweep_with_generated_client.py"
    script.write_text(SWEEP_SCRIPT)
    env = {**os.environ, "PYTHONPATH": str(generated_site)}
    proc = _run([sys.executable, str(script), sdk_server.url, str(OPENAPI_PATH)], env=env, timeout=180)
    assert proc.returncode == 0, f"the generated client failed on a sweep:\n{_tail(proc, 40)}"
    result = json.loads(proc.stdout.strip().splitlines()[-1])
    assert (result["state"], result["count"], result["completed"]) == ("succeeded", 2, 2)
    assert result["location"] == f"/v1/sweeps/{result['id']}"
    # The members it read are the sweep's runs as the SDK sees them.
    expected = sorted([r.member_index, r.id, r.state, result["id"]] for r in sdk_client.runs.list(sweep=result["id"]))
    assert result["members"] == expected and [m[0] for m in expected] == [0, 1]
