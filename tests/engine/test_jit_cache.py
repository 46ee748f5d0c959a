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
from engine import jit
from engine.sim.fsw import schmitt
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
