"""One module per group of endpoints, each with a sync and an async class."""

from spinaxis_client.resources.channels import AsyncChannels, Channels
from spinaxis_client.resources.presets import AsyncPresets, Presets
from spinaxis_client.resources.runs import AsyncRuns, Runs
from spinaxis_client.resources.scenarios import AsyncScenarios, Scenarios
from spinaxis_client.resources.sweeps import AsyncSweeps, Sweeps

__all__ = [
    "AsyncChannels",
    "AsyncPresets",
    "AsyncRuns",
    "AsyncScenarios",
    "AsyncSweeps",
    "Channels",
    "Presets",
    "Runs",
    "Scenarios",
    "Sweeps",
]
