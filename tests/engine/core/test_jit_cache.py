"""Where the compiled engine is cached: a folder named after the engine's sources, however imported."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

_PROBE = """
import json, sys
if sys.argv[1] == "numba-first":
    import numba  # noqa: F401  (a notebook that imported numba before the engine)
from engine.core import jit
from engine.core.fsw.modulator import schmitt
print(json.dumps({"hash": jit.SOURCE_HASH, "path": schmitt._cache._cache_path}))
"""


@pytest.mark.parametrize("order", ["engine-first", "numba-first"])
def test_the_cache_is_the_source_hash_folder_even_when_numba_came_first(tmp_path: Path, order: str) -> None:
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", "SPINAXIS_JIT", "SPINAXIS_ENGINE")}
    env["SPINAXIS_CACHE_DIR"] = str(tmp_path)
    proc = subprocess.run(
        [sys.executable, "-c", _PROBE, order], env=env, capture_output=True, text=True, check=True, timeout=120
    )
    found = json.loads(proc.stdout.strip().splitlines()[-1])
    # Not next to the sources (numba's default), where a changed callee would be served stale.
    assert Path(found["path"]).is_relative_to(tmp_path / "numba" / found["hash"])


_CHAIN = """
import json, os, subprocess, sys
from engine.core import jit
from engine.core.fsw.modulator import schmitt
paths = [schmitt._cache._cache_path]
if int(sys.argv[1]) > 0:  # a child of this process, as a worker pool spawns them
    env = dict(os.environ)
    if sys.argv[3] == "strip":  # as tests/service/test_serve.py starts `spinaxis serve`
        env = {k: v for k, v in env.items() if not k.startswith("SPINAXIS_")}
    out = subprocess.run([sys.executable, "-c", sys.argv[2], str(int(sys.argv[1]) - 1), sys.argv[2], sys.argv[3]],
                         env=env, capture_output=True, text=True, check=True).stdout
    paths += json.loads(out.strip().splitlines()[-1])
print(json.dumps(paths))
"""


@pytest.mark.parametrize(("user_dir", "children"), [(False, "keep"), (True, "keep"), (False, "strip")])
def test_child_processes_share_their_parents_cache_folder(tmp_path: Path, user_dir: bool, children: str) -> None:
    """A process's children and grandchildren (workers) load the engine its first process compiled,
    whether the folder came from SPINAXIS_CACHE_DIR or from the user's NUMBA_CACHE_DIR, and also
    when each child is started without the SPINAXIS_* variables."""
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", "SPINAXIS_JIT", "SPINAXIS_ENGINE")}
    env["SPINAXIS_CACHE_DIR"] = str(tmp_path / "spinaxis")
    if user_dir:
        env["NUMBA_CACHE_DIR"] = str(tmp_path / "mine")
    cmd = [sys.executable, "-c", _CHAIN, "2", _CHAIN, children]
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]
    paths = json.loads(proc.stdout.strip().splitlines()[-1])
    base = tmp_path / ("mine" if user_dir else "spinaxis/numba")
    assert len(paths) == 3 and len(set(paths)) == 1, paths
    assert Path(paths[0]).parent.parent == base
