"""One source of truth for the hot loop: plain Python that numba may compile.

Every function decorated with :func:`kernel` runs unchanged as Python. When numba is importable and
``SPINAXIS_JIT`` is not ``0`` the same source is compiled (nopython, FMA contraction allowed, cached on
disk so start-up stays short). Tests run both ways and compare.

numba checks a cached function against its own file only, not against the kernels it calls in other
files, so a changed callee would be served stale. The cache therefore lives in a folder named after a
hash of every engine source file (under ``NUMBA_CACHE_DIR`` if set, else the user's cache folder).
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

F = TypeVar("F", bound=Callable[..., Any])


def _numba_wanted() -> bool:
    return os.environ.get("SPINAXIS_JIT", "1").strip().lower() not in {"0", "false", "no", "off"}


def _engine_source_hash() -> str:
    digest = hashlib.sha256()
    root = Path(__file__).resolve().parent
    for path in sorted(root.rglob("*.py")):
        digest.update(path.relative_to(root).as_posix().encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def _set_cache_dir() -> None:
    base = os.environ.get("NUMBA_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"), "spinaxis", "numba"
    )
    os.environ["NUMBA_CACHE_DIR"] = os.path.join(base, _engine_source_hash())


_numba: Any
try:
    if not _numba_wanted():
        raise ImportError("disabled by SPINAXIS_JIT")
    _set_cache_dir()
    import numba as _numba
except ImportError:  # pragma: no cover - exercised by the SPINAXIS_JIT=0 tests in a subprocess
    _numba = None

JIT_ENABLED: bool = _numba is not None


def kernel(fn: F) -> F:
    """Compile ``fn`` with numba (``error_model='numpy'``: 1/0 gives inf, checked by the caller)."""
    if _numba is None:
        return fn
    return _numba.njit(cache=True, error_model="numpy", fastmath={"contract"})(fn)  # type: ignore[no-any-return,unused-ignore]


def parallel_kernel(fn: F) -> F:
    """Like :func:`kernel`, with ``numba.prange`` loops run on threads (plain ``range`` without numba)."""
    if _numba is None:
        return fn
    return _numba.njit(cache=True, error_model="numpy", fastmath={"contract"}, parallel=True)(fn)  # type: ignore[no-any-return,unused-ignore]


def prange(*args: int) -> range:
    """``numba.prange`` inside a parallel kernel; ``range`` in plain Python."""
    return range(*args)


if _numba is not None:
    prange = _numba.prange  # noqa: F811
