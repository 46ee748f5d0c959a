"""Cursor pages (AIP-158: an opaque ``next_page_token``, empty on the last page).

Iterating a page yields every item of every following page, fetching them as needed::

    for run in client.runs.list(state="succeeded"):
        ...

``iter_pages()`` and ``get_next_page()`` give page-by-page control. In the async client,
``client.runs.list()`` is both awaitable (the first page) and async-iterable (every item).
"""

from __future__ import annotations

from collections.abc import AsyncIterator, Awaitable, Callable, Generator, Iterator
from typing import Any, Generic, TypeVar

T = TypeVar("T")

__all__ = ["AsyncPage", "AsyncPaginator", "SyncPage"]


class SyncPage(Generic[T]):
    """One page of a list; ``items`` are this page's, iteration goes on through the next pages."""

    def __init__(self, items: list[T], next_page_token: str, fetch: Callable[[str], SyncPage[T]]) -> None:
        self.items = items
        self.next_page_token = next_page_token
        self._fetch = fetch

    @property
    def data(self) -> list[T]:
        """This page's items (alias of ``items``)."""
        return self.items

    def has_next_page(self) -> bool:
        return bool(self.next_page_token)

    def get_next_page(self) -> SyncPage[T]:
        if not self.has_next_page():
            raise RuntimeError("this is the last page; check has_next_page() first")
        return self._fetch(self.next_page_token)

    def iter_pages(self) -> Iterator[SyncPage[T]]:
        """This page, then each following page."""
        page = self
        yield page
        while page.has_next_page():
            page = page.get_next_page()
            yield page

    def __iter__(self) -> Iterator[T]:
        for page in self.iter_pages():
            yield from page.items

    def __repr__(self) -> str:
        return f"SyncPage(items={len(self.items)}, has_next_page={self.has_next_page()})"


class AsyncPage(Generic[T]):
    """One page of a list of the async client; ``async for`` goes on through the next pages."""

    def __init__(self, items: list[T], next_page_token: str, fetch: Callable[[str], Awaitable[AsyncPage[T]]]) -> None:
        self.items = items
        self.next_page_token = next_page_token
        self._fetch = fetch

    @property
    def data(self) -> list[T]:
        return self.items

    def has_next_page(self) -> bool:
        return bool(self.next_page_token)

    async def get_next_page(self) -> AsyncPage[T]:
        if not self.has_next_page():
            raise RuntimeError("this is the last page; check has_next_page() first")
        return await self._fetch(self.next_page_token)

    async def iter_pages(self) -> AsyncIterator[AsyncPage[T]]:
        page = self
        yield page
        while page.has_next_page():
            page = await page.get_next_page()
            yield page

    async def _items(self) -> AsyncIterator[T]:
        async for page in self.iter_pages():
            for item in page.items:
                yield item

    def __aiter__(self) -> AsyncIterator[T]:
        return self._items()

    def __repr__(self) -> str:
        return f"AsyncPage(items={len(self.items)}, has_next_page={self.has_next_page()})"


class AsyncPaginator(Generic[T]):
    """``await`` it for the first page, or ``async for`` over every item of every page."""

    def __init__(self, fetch: Callable[[str | None], Awaitable[AsyncPage[T]]]) -> None:
        self._fetch = fetch

    def __await__(self) -> Generator[Any, None, AsyncPage[T]]:
        return self._fetch(None).__await__()

    async def _items(self) -> AsyncIterator[T]:
        page = await self._fetch(None)
        async for item in page:
            yield item

    def __aiter__(self) -> AsyncIterator[T]:
        return self._items()
