"""The module ``spinaxis worker`` hands to Dramatiq's CLI: builds the broker and actor from SPINAXIS_*."""

from __future__ import annotations

import os

from service.jobs.pool import SINGLE_THREAD_ENV

os.environ.update(SINGLE_THREAD_ENV)

from service.jobs.dramatiq_backend import install_worker  # noqa: E402
from service.kit.settings import Settings  # noqa: E402

broker = install_worker(Settings())
