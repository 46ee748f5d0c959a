"""405 answers name every method of the resource in ``Allow`` (RFC 9110 section 15.5.6).

Starlette answers 405 from the first route whose path matched, so ``Allow`` named that route's
methods only (``POST`` for /v1/runs, which also has ``GET``). This middleware rewrites the header
of a 405 with every method the API documents for the path (its OpenAPI ``paths``), which is also
what clients and contract tests read.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from typing import Any

from starlette.types import ASGIApp, Message, Receive, Scope, Send

_METHODS = ("get", "put", "post", "delete", "options", "head", "patch", "trace")


def path_methods(paths: Mapping[str, Any]) -> list[tuple[re.Pattern[str], list[str]]]:
    """(path regex, documented methods) for each OpenAPI path template such as ``/v1/runs/{run_id}``."""
    out = []
    for template, item in paths.items():
        pattern = "".join(
            "[^/]+" if part.startswith("{") else re.escape(part) for part in re.split(r"(\{[^}]*\})", template)
        )
        out.append((re.compile(f"^{pattern}$"), sorted(m.upper() for m in item if m in _METHODS)))
    return out


class AllowHeaderMiddleware:
    """Rewrites the ``Allow`` header of 405 responses from the documented methods of the path."""

    def __init__(self, app: ASGIApp, openapi: Callable[[], Mapping[str, Any]]) -> None:
        self.app = app
        self.openapi = openapi
        self._table: list[tuple[re.Pattern[str], list[str]]] | None = None

    def allowed(self, path: str) -> list[str]:
        if self._table is None:
            self._table = path_methods(self.openapi().get("paths", {}))
        methods: set[str] = set()
        for regex, documented in self._table:
            if regex.match(path):
                methods.update(documented)
        return sorted(methods)

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return

        async def send_with_allow(message: Message) -> None:
            if message["type"] == "http.response.start" and message["status"] == 405:
                methods = self.allowed(scope["path"])
                if methods:
                    headers: list[Any] = [(k, v) for k, v in message.get("headers", []) if k.lower() != b"allow"]
                    headers.append((b"allow", ", ".join(methods).encode("latin-1")))
                    message = {**message, "headers": headers}
            await send(message)

        await self.app(scope, receive, send_with_allow)
