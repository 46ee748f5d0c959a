"""Run identifiers: ``run_`` + a 26-character, time-ordered, lowercase Crockford base32 ULID."""

from __future__ import annotations

import os
import re
import time

_ALPHABET = "0123456789abcdefghjkmnpqrstvwxyz"
RUN_ID_PATTERN = r"^run_[0-9a-hjkmnp-tv-z]{26}$"
_RUN_ID_RE = re.compile(RUN_ID_PATTERN)


def new_run_id(now_s: float | None = None) -> str:
    """A fresh run id: 48 bits of milliseconds then 80 random bits."""
    ms = int((time.time() if now_s is None else now_s) * 1000) & ((1 << 48) - 1)
    value = (ms << 80) | int.from_bytes(os.urandom(10), "big")
    chars = []
    for _ in range(26):
        chars.append(_ALPHABET[value & 31])
        value >>= 5
    return "run_" + "".join(reversed(chars))


def is_run_id(text: str) -> bool:
    """True when ``text`` has the shape of a run id (it may still not exist)."""
    return bool(_RUN_ID_RE.match(text))
