"""Defaults of the client: where the service is, how long to wait, how to retry."""

from __future__ import annotations

import httpx

DEFAULT_BASE_URL = "http://127.0.0.1:8000"
BASE_URL_ENV = "SPINAXIS_URL"
API_KEY_ENV = "SPINAXIS_API_KEY"

# Connect quickly, but give a large telemetry download a minute between bytes.
DEFAULT_TIMEOUT = httpx.Timeout(timeout=60.0, connect=5.0)

# Retries (the Stainless policy of the Anthropic and OpenAI SDKs): 2 retries, 0.5 s doubling to at
# most 8 s, minus up to 25 % jitter; a server's Retry-After wins when it is between 0 and 60 s.
DEFAULT_MAX_RETRIES = 2
INITIAL_RETRY_DELAY = 0.5
MAX_RETRY_DELAY = 8.0
MAX_RETRY_AFTER = 60.0

DEFAULT_POLL_INTERVAL = 1.0

IDEMPOTENCY_HEADER = "Idempotency-Key"
RETRY_COUNT_HEADER = "X-Client-Retry-Count"
SHOULD_RETRY_HEADER = "X-Should-Retry"

PROBLEM_MEDIA_TYPE = "application/problem+json"

# 409s that no retry can fix: the run's state has to change first (or never will).
NON_RETRYABLE_PROBLEM_TYPES = frozenset(
    {
        "/problems/run-not-finished",
        "/problems/results-unavailable",
        "/problems/run-finished",
        "/problems/run-active",
        "/problems/idempotency-key-mismatch",
    }
)

RUN_STATES = ("queued", "running", "succeeded", "failed", "cancelled")
TERMINAL_RUN_STATES = frozenset({"succeeded", "failed", "cancelled"})


def install_hint(extra: str) -> str:
    """How to add an extra to the client installed as client/README.md says (from the checkout)."""
    return f"pip install './client[{extra}]' (in the spinaxis checkout), or pip install {extra}"
