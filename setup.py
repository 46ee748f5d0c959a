"""The package list of the spinaxis distribution (everything else is in pyproject.toml).

``spinaxis sweep`` talks to the service through the SDK, so the distribution carries the SDK's one
copy, client/spinaxis_client, as the sub-package ``service.cli.sdk`` (pyproject.toml cannot map a
directory to a nested package next to ``packages.find``). Under that name it never collides with
the ``spinaxis_client`` that ``pip install ./client`` installs: both can live in one environment.
"""

from pathlib import Path

from setuptools import find_packages, setup

SDK_PACKAGE = "service.cli.sdk"
SDK_SOURCE = "client/spinaxis_client"

if not (Path(__file__).resolve().parent / SDK_SOURCE / "__init__.py").exists():
    raise SystemExit(f"{SDK_SOURCE} is missing: the spinaxis distribution ships the SDK (copy it with the sources)")

setup(
    packages=[
        *find_packages(include=["engine*", "schemas*", "service*", "migrations*"]),
        SDK_PACKAGE,
        *(f"{SDK_PACKAGE}.{name}" for name in find_packages(SDK_SOURCE)),
    ],
    package_dir={SDK_PACKAGE: SDK_SOURCE},
)
