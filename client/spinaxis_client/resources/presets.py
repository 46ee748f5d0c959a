"""``client.presets``: the built-in scenarios."""

from __future__ import annotations

import urllib.parse

from .._base import AsyncAPIResource, SyncAPIResource
from .._base_model import RESPONSE_CONTEXT
from .._generated import Scenario
from .._models import Preset, PresetList, PresetSummary

__all__ = ["AsyncPresets", "Presets"]


def _path(name: str) -> str:
    if not isinstance(name, str) or not name:
        raise ValueError(f"expected a preset name, got {name!r}")
    return f"/v1/presets/{urllib.parse.quote(name, safe='')}"


class Presets(SyncAPIResource):
    def list(self) -> list[PresetSummary]:
        """Every preset: name, scenario name, description, simulated duration."""
        return self._client.get("/v1/presets", PresetList).presets

    def get(self, name: str) -> Preset:
        """The preset's fully resolved scenario (every default filled in)."""
        return self._client.get(_path(name), Preset)

    def scenario(self, name: str) -> Scenario:
        """The preset's scenario as a typed :class:`~spinaxis_client.scenario.Scenario`, to change and run."""
        return Scenario.model_validate(self.get(name).scenario, context=RESPONSE_CONTEXT)


class AsyncPresets(AsyncAPIResource):
    async def list(self) -> list[PresetSummary]:
        return (await self._client.get("/v1/presets", PresetList)).presets

    async def get(self, name: str) -> Preset:
        return await self._client.get(_path(name), Preset)

    async def scenario(self, name: str) -> Scenario:
        return Scenario.model_validate((await self.get(name)).scenario, context=RESPONSE_CONTEXT)
