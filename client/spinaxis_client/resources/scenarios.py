"""``client.scenarios``: check a run request without running it."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from .._base import AsyncAPIResource, SyncAPIResource
from .._models import ScenarioValidation
from ..resources.runs import run_body

__all__ = ["AsyncScenarios", "Scenarios"]


class Scenarios(SyncAPIResource):
    def validate(
        self,
        scenario: object | None = None,
        *,
        preset: str | None = None,
        overrides: Mapping[str, Any] | None = None,
    ) -> ScenarioValidation:
        """Check what :meth:`Runs.create` would queue: the resolved scenario and its telemetry size.

        An invalid request raises :class:`ValidationError`, whose ``fields`` name the bad fields.
        """
        body = run_body(scenario, preset, overrides)
        return self._client.post("/v1/scenarios/validate", ScenarioValidation, body=body)


class AsyncScenarios(AsyncAPIResource):
    async def validate(
        self,
        scenario: object | None = None,
        *,
        preset: str | None = None,
        overrides: Mapping[str, Any] | None = None,
    ) -> ScenarioValidation:
        body = run_body(scenario, preset, overrides)
        return await self._client.post("/v1/scenarios/validate", ScenarioValidation, body=body)
