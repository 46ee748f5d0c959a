"""The version recorded with every run."""

from __future__ import annotations

from functools import lru_cache
from importlib.metadata import PackageNotFoundError, version


@lru_cache(maxsize=1)
def service_version() -> str:
    try:
        return version("spinaxis")
    except PackageNotFoundError:  # pragma: no cover - running from a source tree without install
        return "0+unknown"
