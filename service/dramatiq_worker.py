"""The module ``spinaxis worker`` hands to Dramatiq's CLI: builds the broker and actor from SPINAXIS_*."""

from __future__ import annotations

import os

from service.pool import SINGLE_THREAD_ENV

os.environ.update(SINGLE_THREAD_ENV)

from service.queue_dramatiq import install_worker  # noqa: E402
from service.settings import Settings  # noqa: E402

broker = install_worker(Settings())
