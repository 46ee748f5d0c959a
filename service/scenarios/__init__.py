"""Scenarios and presets: resolving a run request into a scenario, and the limits it must meet."""
