"""Pagination (AIP-158): page sizes, and opaque, tamper-proof page tokens for keyset pagination.

A token holds the keyset position and a digest of the query it belongs to, encrypted and
authenticated with a key private to the installation (deterministic SIV-style construction on
HMAC-SHA256: the tag doubles as the nonce of the key stream). Clients cannot read or forge it, and a
token used with other filters is refused.
"""

from __future__ import annotations

import base64
import hashlib
import hmac
import json
from typing import Any

from schemas.api import PAGE_SIZE_DEFAULT, PAGE_SIZE_MAX
from service.kit.problems import ProblemError

_TAG = 16


def page_size(requested: int, default: int = PAGE_SIZE_DEFAULT, maximum: int = PAGE_SIZE_MAX) -> int:
    """AIP-158: 0 means the default; larger than the maximum is coerced down."""
    return default if requested == 0 else min(requested, maximum)


def _keystream(key: bytes, nonce: bytes, n: int) -> bytes:
    out = bytearray()
    counter = 0
    while len(out) < n:
        out += hmac.new(key, b"ks" + nonce + counter.to_bytes(4, "big"), hashlib.sha256).digest()
        counter += 1
    return bytes(out[:n])


def query_digest(query: dict[str, Any]) -> str:
    """A short digest of the query parameters a token is bound to."""
    canonical = json.dumps(query, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(canonical.encode()).hexdigest()[:16]


class PageTokens:
    """Encode and decode page tokens for one kind of list (``runs``, ``events``)."""

    def __init__(self, key: bytes) -> None:
        if len(key) < 16:
            raise ValueError("page token key must be at least 16 bytes")
        self._enc = hmac.new(key, b"page-token-enc", hashlib.sha256).digest()
        self._mac = hmac.new(key, b"page-token-mac", hashlib.sha256).digest()

    def encode(self, kind: str, query: dict[str, Any], position: dict[str, Any]) -> str:
        payload = json.dumps({"k": kind, "q": query_digest(query), "p": position}, separators=(",", ":")).encode()
        tag = hmac.new(self._mac, payload, hashlib.sha256).digest()[:_TAG]
        body = bytes(a ^ b for a, b in zip(payload, _keystream(self._enc, tag, len(payload)), strict=True))
        return base64.urlsafe_b64encode(tag + body).decode().rstrip("=")

    def decode(self, token: str, kind: str, query: dict[str, Any]) -> dict[str, Any]:
        """The position stored in ``token``; ProblemError(invalid-page-token) unless it is ours."""
        try:
            raw = base64.urlsafe_b64decode(token + "=" * (-len(token) % 4))
        except (ValueError, TypeError):
            raise ProblemError("invalid-page-token", "the page_token is not one this service issued") from None
        if len(raw) <= _TAG or len(token) > 2000:
            raise ProblemError("invalid-page-token", "the page_token is not one this service issued")
        tag, body = raw[:_TAG], raw[_TAG:]
        payload = bytes(a ^ b for a, b in zip(body, _keystream(self._enc, tag, len(body)), strict=True))
        if not hmac.compare_digest(hmac.new(self._mac, payload, hashlib.sha256).digest()[:_TAG], tag):
            raise ProblemError("invalid-page-token", "the page_token is not one this service issued")
        data = json.loads(payload)
        if data.get("k") != kind:
            raise ProblemError("invalid-page-token", f"this page_token does not belong to a list of {kind}")
        if data.get("q") != query_digest(query):
            raise ProblemError(
                "invalid-page-token", "the page_token was issued for other query parameters; keep them equal"
            )
        position = data.get("p")
        if not isinstance(position, dict):
            raise ProblemError("invalid-page-token", "the page_token is not one this service issued")
        return position
