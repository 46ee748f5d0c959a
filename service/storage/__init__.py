"""Result storage: telemetry chunks, metrics, events."""
