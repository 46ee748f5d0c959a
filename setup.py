"""The package list of the spinaxis distribution (everything else is in pyproject.toml).

``spinaxis sweep`` talks to the service through the SDK, so the distribution carries the SDK's one
copy, client/spinaxis_client, as the sub-package ``service.cli.sdk`` (pyproject.toml cannot map a
directory to a nested package next to ``packages.find``). Under that name it never collides with
the ``spinaxis_client`` that ``pip install ./client`` installs: both can live in one environment.
"""

from setuptools import find_packages, setup

SDK_PACKAGE = "service.cli.sdk"
SDK_SOURCE = "client/spinaxis_client"

setup(
    packages=[
        *find_packages(include=["engine*", "schemas*", "service*", "migrations*"]),
        SDK_PACKAGE,
        *(f"{SDK_PACKAGE}.{name}" for name in find_packages(SDK_SOURCE)),
    ],
    package_dir={SDK_PACKAGE: SDK_SOURCE},
)
