"""Progress display for ``wait(progress=...)``: a tqdm bar when tqdm is installed, else a text line."""

from __future__ import annotations

import sys
from collections.abc import Callable
from typing import Any, Protocol, TextIO

__all__ = ["Polled", "Progress", "make_progress"]


class Polled(Protocol):
    """What a progress display reads of a polled run or sweep."""

    @property
    def progress(self) -> float: ...

    @property
    def state(self) -> str: ...

    def _progress_note(self) -> str: ...


class Progress(Protocol):
    def update(self, run: Polled) -> None: ...

    def close(self, run: Polled | None) -> None: ...


class _Tqdm:
    def __init__(self, tqdm: Any, run_id: str, file: TextIO | None) -> None:
        self._bar = tqdm(
            total=100.0,
            desc=run_id,
            unit="%",
            file=file,
            bar_format="{desc}: {percentage:3.0f}%|{bar}| {postfix} [{elapsed}<{remaining}]",
            dynamic_ncols=True,
        )

    def update(self, run: Polled) -> None:
        self._bar.n = round(min(max(run.progress, 0.0), 1.0) * 100.0, 2)
        self._bar.set_postfix_str(run._progress_note(), refresh=False)
        self._bar.refresh()

    def close(self, run: Polled | None) -> None:
        if run is not None:
            self.update(run)
        self._bar.close()


class _Text:
    """``run_... [##########----------]  50% running`` rewritten in place on stderr."""

    WIDTH = 30

    def __init__(self, run_id: str, file: TextIO | None) -> None:
        self._run_id = run_id
        self._file = file if file is not None else sys.stderr
        self._last = ""

    def update(self, run: Polled) -> None:
        fraction = min(max(run.progress, 0.0), 1.0)
        filled = round(fraction * self.WIDTH)
        line = f"{self._run_id} [{'#' * filled}{'-' * (self.WIDTH - filled)}] {fraction:4.0%} {run.state}"
        if line != self._last:
            self._file.write("\r" + line.ljust(len(self._last)))
            self._file.flush()
            self._last = line

    def close(self, run: Polled | None) -> None:
        if run is not None:
            self.update(run)
        self._file.write("\n")
        self._file.flush()


class _Callback:
    def __init__(self, callback: Callable[[Any], Any]) -> None:
        self._callback = callback

    def update(self, run: Polled) -> None:
        self._callback(run)

    def close(self, run: Polled | None) -> None:
        return None


def make_progress(progress: bool | Callable[[Any], Any], run_id: str, file: TextIO | None = None) -> Progress | None:
    """``True``: a tqdm bar (or a text line without tqdm); a callable: called with each polled run or sweep."""
    if progress is False or progress is None:
        return None
    if callable(progress):
        return _Callback(progress)
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return _Text(run_id, file)
    return _Tqdm(tqdm, run_id, file)
