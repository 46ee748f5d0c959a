"""One source of truth for the hot loop: plain Python that numba may compile.

Every function decorated with :func:`kernel` runs unchanged as Python. When numba is importable and
``SPINAXIS_JIT`` is not ``0`` the same source is compiled (nopython, FMA contraction allowed, cached on
disk so start-up stays short). Tests run both ways and compare.

A process that runs a single scenario may ask for ``SPINAXIS_ENGINE=aot``: if ``spinaxis engine
compile`` has built the ahead-of-time module for this exact source (engine/aot.py), the loop runs from
it and numba is not even imported (its start-up is most of a short run's wall time); the kernels then
stay plain Python for the few calls made outside the loop.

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
    root = Path(__file__).resolve().parents[1]  # engine/: the core and the edge's kernels
    for path in sorted(root.rglob("*.py")):
        digest.update(path.relative_to(root).as_posix().encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def _is_source_hash(name: str) -> bool:
    """Whether ``name`` has the form of :func:`_engine_source_hash` (16 lowercase hex digits)."""
    return len(name) == 16 and all(c in "0123456789abcdef" for c in name)


def _set_cache_dir() -> None:
    # A child process inherits NUMBA_CACHE_DIR = base/hash from its parent (also where SPINAXIS_*
    # was stripped from its environment): taken as a base of its own, it would nest (base/hash/hash)
    # and compile the whole engine again into a cold folder. Such a folder's parent is the base.
    current = os.environ.get("NUMBA_CACHE_DIR")
    if current and _is_source_hash(os.path.basename(os.path.normpath(current))):
        base = os.path.dirname(os.path.normpath(current))
    else:
        base = current or os.path.join(cache_base(), "numba")
    os.environ["NUMBA_CACHE_DIR"] = os.path.join(base, SOURCE_HASH)


def cache_base() -> str:
    """Folder of the compiled engine: NUMBA_CACHE_DIR's parent choice, else ~/.cache/spinaxis."""
    return os.environ.get("SPINAXIS_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"), "spinaxis"
    )


SOURCE_HASH = _engine_source_hash()
AOT_DIR = os.path.join(cache_base(), "aot", SOURCE_HASH)
AOT_MODULE = "spinaxis_aot"


def _load_aot() -> Any:
    import glob
    import importlib.util

    found = glob.glob(os.path.join(AOT_DIR, AOT_MODULE + ".*.so")) + glob.glob(
        os.path.join(AOT_DIR, AOT_MODULE + ".*.pyd")
    )
    if not found:
        return None
    spec = importlib.util.spec_from_file_location(AOT_MODULE, found[0])
    if spec is None or spec.loader is None:
        return None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


_numba: Any = None
AOT: Any = None
if _numba_wanted() and os.environ.get("SPINAXIS_ENGINE", "").strip().lower() == "aot":
    AOT = _load_aot()
if _numba_wanted() and AOT is None:
    try:
        _set_cache_dir()
        import numba as _numba

        # numba reads NUMBA_CACHE_DIR when it is first imported: in a process that imported it before
        # the engine it would cache next to the sources, where a changed callee is served stale.
        _numba.config.CACHE_DIR = os.environ["NUMBA_CACHE_DIR"]
    except ImportError:  # pragma: no cover - exercised by the SPINAXIS_JIT=0 tests in a subprocess
        _numba = None

JIT_ENABLED: bool = _numba is not None


def compiled(fn: F) -> F:
    """``fn`` from the ahead-of-time module when it is loaded (it exports each kernel under its own
    name, engine/aot.py), else ``fn`` itself (JIT-compiled, or plain Python)."""
    return getattr(AOT, fn.__name__) if AOT is not None else fn


def kernel(fn: F) -> F:
    """Compile ``fn`` with numba (``error_model='numpy'``: 1/0 gives inf, checked by the caller).

    Every compiled function releases the GIL (``nogil``): a worker's lease thread keeps renewing
    while the loop runs, and the members of a batch are post-processed on threads.
    """
    if _numba is None:
        return fn
    return _numba.njit(cache=True, error_model="numpy", fastmath={"contract"}, nogil=True)(fn)  # type: ignore[no-any-return,unused-ignore]


def loop_kernel(fn: F) -> F:
    """Like :func:`kernel`, for the hot loop: compiled without numba's reference counting.

    Arrays passed in are only borrowed, so a call costs no atomic increments and decrements of
    their counts (they were half of the loop's time, and two threads contend for the count of a
    shared array). Such a function must not allocate arrays.
    """
    if _numba is None:
        return fn
    return _numba.njit(cache=True, error_model="numpy", fastmath={"contract"}, nogil=True, _nrt=False)(fn)  # type: ignore[no-any-return,unused-ignore]


def inline_kernel(fn: F) -> F:
    """Like :func:`loop_kernel`, inlined into every compiled caller (helpers and the stages of a pass).

    LLVM leaves many of these as calls that pass tuples through memory; inlining them keeps the values
    in registers (a 200-minute ``celestial-scan`` loop: 7.6 to 6.3 ms). Rarely called functions stay
    calls, so that compiling stays short.
    """
    if _numba is None:
        return fn
    return _numba.njit(  # type: ignore[no-any-return,unused-ignore]
        cache=True, error_model="numpy", fastmath={"contract"}, nogil=True, _nrt=False, inline="always"
    )(fn)
