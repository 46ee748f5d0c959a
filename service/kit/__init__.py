"""Shared plumbing of the service: settings, problems, pagination, ids, auth, idempotency, request bodies."""
