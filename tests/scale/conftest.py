"""Scale tests: the Monte Carlo benchmark end to end, at a size that fits a test run."""

from __future__ import annotations

import warnings

import pytest


def pytest_configure(config: pytest.Config) -> None:
    warnings.filterwarnings("ignore", message=".*httpx2.*")
    config.addinivalue_line("filterwarnings", "ignore:.*httpx2.*")
