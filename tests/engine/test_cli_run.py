"""``spinaxis run``: the files it writes, repeatability from its own scenario.json, and its input errors.

Truth: the telemetry catalog (schemas/telemetry.py) for the CSV header, the scenario's time grid for
the row count, a second run from the written scenario.json for repeatability, and the CLI contract
(exit status 2 and one ``spinaxis: error:`` line on stderr for input a user can fix).
"""

from __future__ import annotations

import csv
import json
import os
from pathlib import Path

import numpy as np
import pytest

from engine.presets import preset_names
from schemas.scenario import Scenario
from schemas.telemetry import CHANNELS
from service.cli.main import main

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(autouse=True, scope="module")
def _keep_engine_env():
    """main() sets SPINAXIS_ENGINE=aot in os.environ for 'run' (setdefault); keep that out of later tests."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("SPINAXIS_ENGINE", os.environ.get("SPINAXIS_ENGINE", "jit"))
        yield


@pytest.fixture(scope="module")
def free_spin_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("run") / "free"
    code = main(["run", "--preset", "gg-free-spin", "--set", "duration_s=600", "--out", str(out), "--no-plots"])
    assert code == 0
    return out


def _read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    with path.open() as fh:
        rows = list(csv.reader(fh))
    return rows[0], np.array(rows[1:], dtype=float)


def test_run_writes_the_four_result_files(free_spin_run: Path) -> None:
    """telemetry.csv, metrics.json, events.json and scenario.json are written, and no PNG with --no-plots."""
    names = {p.name for p in free_spin_run.iterdir()}
    assert {"telemetry.csv", "metrics.json", "events.json", "scenario.json"} <= names
    assert not any(n.endswith(".png") for n in names)


def test_telemetry_csv_header_and_rows(free_spin_run: Path) -> None:
    """Header = the catalog's name_unit columns in catalog order; 601 rows at 1 s from t = 0 to 600 s."""
    header, data = _read_csv(free_spin_run / "telemetry.csv")
    assert header == [c.column for c in CHANNELS]
    assert data.shape == (601, len(CHANNELS))
    assert np.array_equal(data[:, 0], np.arange(601.0))
    assert np.all(np.isfinite(data))
    # free spin at 0.109 rpm = 0.654 deg/s about z_b
    omega_z = data[:, header.index("omega_z_deg_s")]
    assert omega_z[0] == pytest.approx(0.109 * 6.0, rel=1e-9)


def test_metrics_and_events_documents(free_spin_run: Path) -> None:
    """metrics.json reports success over 600 s and 601 samples; events.json starts with the free mode."""
    metrics = json.loads((free_spin_run / "metrics.json").read_text())
    assert metrics["status"] == "succeeded"
    assert metrics["error"] is None
    assert metrics["duration_s"] == 600.0
    assert metrics["samples"] == 601
    events = json.loads((free_spin_run / "events.json").read_text())
    assert events[0] == {"t_s": 0.0, "type": "mode_change", "mode": "free"}


def test_scenario_json_revalidates_and_reruns_identically(free_spin_run: Path, tmp_path: Path) -> None:
    """scenario.json is a valid Scenario (600 s); re-running it gives byte-identical telemetry and events."""
    written = json.loads((free_spin_run / "scenario.json").read_text())
    scenario = Scenario.model_validate(written)
    assert scenario.duration_s == 600.0
    assert scenario.name == "gg-free-spin"
    again = tmp_path / "again"
    assert main(["run", str(free_spin_run / "scenario.json"), "--out", str(again), "--no-plots", "--quiet"]) == 0
    assert (again / "telemetry.csv").read_bytes() == (free_spin_run / "telemetry.csv").read_bytes()
    assert (again / "events.json").read_bytes() == (free_spin_run / "events.json").read_bytes()
    assert json.loads((again / "scenario.json").read_text()) == written
    m1 = json.loads((free_spin_run / "metrics.json").read_text())
    m2 = json.loads((again / "metrics.json").read_text())
    m1.pop("loop_wall_s")
    m2.pop("loop_wall_s")
    assert m1 == m2


def test_plots_written_unless_disabled(tmp_path: Path) -> None:
    """Without --no-plots the run writes non-empty PNG figures."""
    out = tmp_path / "plots"
    assert main(["run", "--preset", "gg-free-spin", "--set", "duration_s=600", "--out", str(out), "--quiet"]) == 0
    pngs = sorted(out.glob("*.png"))
    assert pngs
    for png in pngs:
        content = png.read_bytes()
        assert content[:8] == PNG_MAGIC
        assert len(content) > 1000


def test_list_presets(capsys: pytest.CaptureFixture[str]) -> None:
    """--list-presets exits 0 and prints one line per preset, starting with its name."""
    assert main(["run", "--list-presets"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines] == preset_names()


# --- input errors: exit status 2 and one line on stderr --------------------------------------------------


def _bad_files(tmp_path: Path) -> dict[str, Path]:
    invalid = tmp_path / "invalid.json"
    invalid.write_text('{"duration_s": 600,, }')
    array = tmp_path / "array.json"
    array.write_text("[1, 2, 3]")
    return {"missing": tmp_path / "does-not-exist.json", "invalid": invalid, "array": array, "directory": tmp_path}


BAD_INPUTS = {
    "unknown preset": (["--preset", "no-such-preset"], "no-such-preset"),
    "unknown override path": (["--preset", "gg-free-spin", "--set", "unknown.path=1"], "unknown.path"),
    "override without =": (["--preset", "gg-free-spin", "--set", "duration_s"], "duration_s"),
    "negative duration": (["--preset", "gg-free-spin", "--set", "duration_s=-5"], "duration_s"),
    "duration off the step grid": (["--preset", "gg-free-spin", "--set", "duration_s=12000.3"], "step_s"),
    "text for a number": (["--preset", "gg-free-spin", "--set", "orbit.altitude_m=high"], "orbit.altitude_m"),
    "missing file": (["@missing"], "does-not-exist.json"),
    "invalid JSON": (["@invalid"], "not valid JSON"),
    "JSON array": (["@array"], "JSON object"),
    "directory as file": (["@directory"], "cannot read"),
}


@pytest.mark.parametrize("case", list(BAD_INPUTS))
def test_bad_input_exits_2_with_one_error_line(case: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Each bad input: exit 2, no stdout, one stderr line 'spinaxis: error: ...' naming the problem, no output dir."""
    files = _bad_files(tmp_path)
    args, expected = BAD_INPUTS[case]
    args = [str(files[a[1:]]) if a.startswith("@") else a for a in args]
    out = tmp_path / "out"
    code = main(["run", *args, "--out", str(out)])
    captured = capsys.readouterr()
    assert code == 2
    assert captured.out == ""
    lines = captured.err.splitlines()
    assert len(lines) == 1, captured.err
    assert lines[0].startswith("spinaxis: error:")
    assert expected in lines[0]
    assert not out.exists()


def test_missing_out_is_an_input_error(capsys: pytest.CaptureFixture[str]) -> None:
    """Without --out: exit 2 and one error line naming --out."""
    assert main(["run", "--preset", "gg-free-spin"]) == 2
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("spinaxis: error:") and "--out" in lines[0]


# --- the CSV encoding, --json, --version and every invalid field of a file ------------------------------


def test_telemetry_csv_reads_back_bit_identical_to_the_simulated_arrays(free_spin_run: Path) -> None:
    """The CLI's telemetry.csv holds the exact float64 values of a fresh simulation of the same scenario
    (the shared encoder writes shortest round-trip text; 10 significant digits would not)."""
    from engine.run import simulate

    scenario = Scenario.model_validate(json.loads((free_spin_run / "scenario.json").read_text()))
    telemetry = simulate(scenario).telemetry
    with (free_spin_run / "telemetry.csv").open() as fh:
        rows = list(csv.reader(fh))
    by_column = {c.column: c.name for c in CHANNELS}
    for j, column in enumerate(rows[0]):
        read = np.array([float(r[j]) for r in rows[1:]])
        expected = np.asarray(telemetry[by_column[column]], dtype=np.float64)
        assert np.array_equal(read.view(np.int64), expected.view(np.int64)), column


def test_run_json_prints_the_outcome_that_the_files_hold(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "json-run"
    argv = ["run", "--preset", "gg-free-spin", "--set", "duration_s=60", "--out", str(out), "--no-plots", "--json"]
    assert main(argv) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["status"] == "succeeded" and doc["error"] is None and doc["scenario"] == "gg-free-spin"
    assert doc["out"] == str(out) and sorted(doc["files"]) == sorted(p.name for p in out.iterdir())
    written = json.loads((out / "metrics.json").read_text())
    assert {"status": doc["status"], "error": doc["error"], **doc["metrics"]} == written


def test_list_presets_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "--list-presets", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert [p["name"] for p in doc] == preset_names() and all(p["description"] for p in doc)


def test_version_prints_the_installed_version_and_exits_0() -> None:
    import subprocess
    import sys
    from importlib.metadata import version

    done = subprocess.run([sys.executable, "-m", "service.cli.main", "--version"], capture_output=True, text=True,
                          timeout=120)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert done.stdout == f"spinaxis {version('spinaxis')}\n"


def test_a_misspelled_key_is_named_beside_the_missing_one(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A file with 'durration_s' for 'duration_s': one line for the unknown key, one for the missing one,
    and a third for a bad value elsewhere; exit 2, nothing run."""
    from engine.presets import resolve

    scenario = resolve("gg-free-spin").model_dump(mode="json")
    scenario["durration_s"] = scenario.pop("duration_s")
    scenario["orbit"]["altitude_m"] = -1.0
    path = tmp_path / "typo.json"
    path.write_text(json.dumps(scenario))
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 2
    captured = capsys.readouterr()
    lines = captured.err.splitlines()
    assert captured.out == "" and not out.exists()
    assert len(lines) == 3, captured.err
    assert all(line.startswith(f"spinaxis: error: {path}: ") for line in lines)
    fields = sorted(line.removeprefix(f"spinaxis: error: {path}: ").split(":")[0] for line in lines)
    assert fields == ["duration_s", "durration_s", "orbit.altitude_m"]


def test_analyze_json_is_the_json_format(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["analyze", "secular", "--format", "json"]) == 0
    as_format = json.loads(capsys.readouterr().out)
    assert main(["analyze", "secular", "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == as_format and as_format


def test_validate_json_says_where_the_report_went(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "report.md"
    assert main(["validate", "--out", str(out), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["report"] == str(out) and doc["characters"] == len(out.read_text()) > 0
    assert doc["steps"] and all(isinstance(step, str) for step in doc["steps"])
