"""``client.channels``: the telemetry catalog."""

from __future__ import annotations

from .._base import AsyncAPIResource, SyncAPIResource
from .._models import ChannelCatalog, TelemetryChannel

__all__ = ["AsyncChannels", "Channels"]


class Channels(SyncAPIResource):
    def list(self) -> list[TelemetryChannel]:
        """Every telemetry channel: name, unit, CSV column (``name_unit``) and meaning."""
        return self._client.get("/v1/telemetry/channels", ChannelCatalog).channels


class AsyncChannels(AsyncAPIResource):
    async def list(self) -> list[TelemetryChannel]:
        return (await self._client.get("/v1/telemetry/channels", ChannelCatalog)).channels
