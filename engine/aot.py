"""Ahead-of-time build of the simulation loop (numba.pycc), for processes that run one scenario.

``compile_aot()`` exports :func:`engine.core.loop.run_chunk`, :func:`engine.core.truth.truth_rows` and
:func:`engine.core.open_loop.open_loop_statistics`, each with its one signature, into a plain extension
module under the engine cache (named after the hash of the engine sources, so a changed engine is
never served by an old build). engine/core/jit.py loads it when ``SPINAXIS_ENGINE=aot``.
"""

from __future__ import annotations

import os
import subprocess
import sys

from engine.core.jit import AOT_DIR, AOT_MODULE

_NO_PYCC = 3  # the build's exit status when numba.pycc cannot be imported

_BUILD = """
import os
import sys
from numba import types
try:
    from numba.pycc import CC
except ImportError as exc:
    print(f"numba.pycc is not importable: {{exc}}", file=sys.stderr)
    sys.exit({no_pycc})
from engine.core.loop import run_chunk
from engine.core.truth import truth_rows
from engine.core.open_loop import open_loop_statistics
f1, f2, f3, i1 = types.float64[:], types.float64[:, :], types.float64[:, :, :], types.int64[:]
t9 = types.UniTuple(types.float64, 9)
cc = CC({module!r})
cc.output_dir = {out!r}
cc.verbose = False
cc.export("run_chunk", types.int64(f1, f1, f1, i1, f1, i1, f3, f2, f1, f1, t9, t9, types.uint64[:], f1, types.int64,
                                   f2, f2, f2))(run_chunk.py_func)
cc.export("truth_rows", f2(f1, f2, f1, f2, types.float64, types.uint8[:], f1))(truth_rows.py_func)
cc.export("open_loop_statistics", types.Tuple((f1, types.int64[:, :]))(f1, f1, f1, f1, f1, f1, f1, types.float64,
                                                                         types.float64))(open_loop_statistics.py_func)
cc.compile()
"""


class AOTUnavailableError(RuntimeError):
    """numba's ahead-of-time compiler is missing or failed."""


class AOTCompilerMissingError(AOTUnavailableError):
    """numba.pycc itself is missing (numba deprecated it): the build cannot even start."""


def compile_aot() -> str:
    """Build the module (about 20 s) and return its folder; a no-op when it is already built."""
    os.makedirs(AOT_DIR, exist_ok=True)
    if any(name.startswith(AOT_MODULE + ".") for name in os.listdir(AOT_DIR)):
        return AOT_DIR
    env = dict(os.environ, SPINAXIS_ENGINE="jit", SPINAXIS_JIT="1")
    proc = subprocess.run(
        [sys.executable, "-c", _BUILD.format(module=AOT_MODULE, out=AOT_DIR, no_pycc=_NO_PYCC)],
        env=env,
        capture_output=True,
        text=True,
        check=False,
    )
    if proc.returncode == _NO_PYCC:
        raise AOTCompilerMissingError(proc.stderr.strip().splitlines()[-1])
    if proc.returncode != 0:
        last = (proc.stderr.strip().splitlines() or ["unknown error"])[-1]
        raise AOTUnavailableError(f"ahead-of-time build failed: {last}")
    return AOT_DIR
