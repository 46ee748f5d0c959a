"""Alembic migrations of the service database (``spinaxis db upgrade``; see service.storage.db.upgrade)."""
