"""Identifiers: a prefix + a 26-character, time-ordered, lowercase Crockford base32 ULID.

Runs are ``run_...``, sweeps ``swp_...`` and API keys ``key_...``. Sweeps made before sweeps had a
prefix of their own carry ``run_``; :func:`is_sweep_id` still accepts them.
"""

from __future__ import annotations

import os
import re
import time

_ALPHABET = "0123456789abcdefghjkmnpqrstvwxyz"
_BODY = "[0-9a-hjkmnp-tv-z]{26}"
RUN_ID_PATTERN = rf"^run_{_BODY}$"
SWEEP_ID_PATTERN = rf"^(?:swp|run)_{_BODY}$"
KEY_ID_PATTERN = rf"^key_{_BODY}$"
_RUN_ID_RE = re.compile(RUN_ID_PATTERN)
_SWEEP_ID_RE = re.compile(SWEEP_ID_PATTERN)
_KEY_ID_RE = re.compile(KEY_ID_PATTERN)


def _ulid(now_s: float | None) -> str:
    """48 bits of milliseconds then 80 random bits, as 26 base32 characters."""
    ms = int((time.time() if now_s is None else now_s) * 1000) & ((1 << 48) - 1)
    value = (ms << 80) | int.from_bytes(os.urandom(10), "big")
    chars = []
    for _ in range(26):
        chars.append(_ALPHABET[value & 31])
        value >>= 5
    return "".join(reversed(chars))


def new_run_id(now_s: float | None = None) -> str:
    """A fresh run id."""
    return "run_" + _ulid(now_s)


def new_sweep_id(now_s: float | None = None) -> str:
    """A fresh sweep id."""
    return "swp_" + _ulid(now_s)


def new_key_id(now_s: float | None = None) -> str:
    """A fresh API key id (public: it names the key's owner, it is not the secret)."""
    return "key_" + _ulid(now_s)


def is_run_id(text: str) -> bool:
    """True when ``text`` has the shape of a run id (it may still not exist)."""
    return bool(_RUN_ID_RE.match(text))


def is_sweep_id(text: str) -> bool:
    """True for ``swp_`` ids and the ``run_``-prefixed ids of older sweeps."""
    return bool(_SWEEP_ID_RE.match(text))


def is_key_id(text: str) -> bool:
    return bool(_KEY_ID_RE.match(text))
