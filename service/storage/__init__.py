"""Storage: the database, its tables, and the stored results (telemetry chunks, metrics, events)."""
