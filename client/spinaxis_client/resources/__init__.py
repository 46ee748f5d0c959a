"""One module per group of endpoints, each with a sync and an async class."""

from ..resources.channels import AsyncChannels, Channels
from ..resources.presets import AsyncPresets, Presets
from ..resources.runs import AsyncRuns, Runs
from ..resources.scenarios import AsyncScenarios, Scenarios
from ..resources.sweeps import AsyncSweeps, Sweeps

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
