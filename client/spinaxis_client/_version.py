"""The version of the spinaxis-client distribution."""

__version__ = "0.1.0"
