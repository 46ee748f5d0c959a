"""Scenarios and presets: resolving run requests, validation without running."""
