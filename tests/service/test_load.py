"""Load, CI-sized: 60 runs from 8 concurrent clients with Idempotency-Keys (some re-sent) while others poll.

``benchmarks/load_runs.py`` with fewer runs, on ``spinaxis serve`` with 2 workers and a fresh
database of the backend under test. Asserted: the invariants, not the timings (those are the
benchmark's): every run accepted and succeeded exactly once, one run per key, as many run rows as
accepted runs, no 5xx, no response saying "database is locked".
"""

from __future__ import annotations

from typing import Any

from benchmarks.load_runs import LOCKED, run_load


def test_concurrent_idempotent_submissions_while_polling(databases: Any) -> None:
    figures = run_load(runs=60, clients=8, workers=2, pollers=3, resend=0.3, url=databases.new(migrated=False),
                       kind=databases.kind, timeout_s=120.0)  # fmt: skip
    assert figures.problems() == [], figures
    assert figures.accepted == figures.completed == figures.run_rows == 60
    assert figures.resent > 0 and figures.duplicates == 0  # re-sent requests were replayed, not run again
    assert figures.runs_not_once == 0 and figures.failed_runs == 0
    assert figures.server_errors == 0 and figures.locked_bodies == 0, LOCKED
    assert figures.post_count >= 60 + figures.resent and figures.get_count > 0
