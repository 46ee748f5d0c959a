"""The ``spinaxis`` command line."""
