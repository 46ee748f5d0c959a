"""The hot read of GET /v1/runs/{id}: one primary-key SELECT on a pooled DBAPI connection.

The general path goes through SQLAlchemy's ORM-free Core (repository.get_run); this one compiles the
SELECT once per dialect and runs it on a pooled DBAPI connection (no transaction round trips: a single
SELECT is its own snapshot). Both build the document with service.runs.document.run_document, the
one definition of the Run document.
"""

from __future__ import annotations

from typing import Any

import sqlalchemy as sa
from sqlalchemy.engine import Engine

from service.kit.auth import OPEN, Principal
from service.runs.document import run_json
from service.storage.models import runs

_COLUMNS = (
    "id", "state", "created_at", "updated_at", "started_at", "finished_at", "progress", "duration_s",
    "scenario_name", "preset", "overrides", "attempt", "cancel_requested", "error", "results_stored",
    "telemetry_samples", "telemetry_channels", "scenario", "sweep_id", "member_index", "owner",
)  # fmt: skip


class RunReader:
    """Reads one run as a JSON document, as fast as the driver allows."""

    def __init__(self, engine: Engine) -> None:
        self.engine = engine
        columns: list[sa.ColumnClause[Any]] = [sa.literal_column(f"runs.{c}") for c in _COLUMNS]
        stmt = sa.select(*columns).select_from(runs).where(runs.c.id == sa.bindparam("run_id"))
        compiled = stmt.compile(dialect=engine.dialect)
        self._sql = str(compiled)
        self._positional = compiled.positiontup is not None

    def document(self, run_id: str, principal: Principal = OPEN, *, with_scenario: bool = True) -> str | None:
        """The ``Run`` document as JSON text, or None when there is no such run that ``principal`` may see.

        The default principal sees every run: endpoints always pass the caller.
        """
        params: Any = (run_id,) if self._positional else {"run_id": run_id}
        raw = self.engine.raw_connection()
        try:
            cursor = raw.cursor()
            try:
                cursor.execute(self._sql, params)
                row = cursor.fetchone()
            finally:
                cursor.close()
        finally:
            raw.close()  # back to the pool
        if row is None:
            return None
        r = dict(zip(_COLUMNS, row, strict=True))
        if not principal.sees(r["owner"]):
            return None
        return run_json(r, with_scenario=with_scenario)
