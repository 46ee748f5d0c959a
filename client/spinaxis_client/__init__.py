"""Python client of the spinaxis simulation service.

::

    from spinaxis_client import Client

    client = Client()  # $SPINAXIS_URL, else http://127.0.0.1:8000; api_key= or $SPINAXIS_API_KEY
    run = client.runs.create(preset="celestial-scan")
    run.wait(progress=True)
    df = run.telemetry(["delta_x", "delta_y"], as_="dataframe")
"""

from ._base import NOT_GIVEN, NotGiven
from ._client import AsyncClient, Client
from ._constants import DEFAULT_MAX_RETRIES, DEFAULT_TIMEOUT
from ._exceptions import (
    APIConnectionError,
    APIError,
    APIResponseValidationError,
    APIStatusError,
    APITimeoutError,
    AuthenticationError,
    BadRequestError,
    ConflictError,
    IdempotencyConflictError,
    InternalServerError,
    NotFoundError,
    PermissionDeniedError,
    RateLimitError,
    RequestTooLargeError,
    RunCancelledError,
    RunError,
    RunFailedError,
    RunNotFinishedError,
    ServiceUnavailableError,
    SpinaxisError,
    TooManyQueuedRunsError,
    UnsupportedMediaTypeError,
    ValidationError,
    WaitTimeoutError,
)
from ._models import (
    AsyncRun,
    Health,
    Preset,
    PresetSummary,
    Problem,
    Run,
    RunEvent,
    RunFields,
    RunMetrics,
    ScenarioValidation,
    TelemetryChannel,
    TelemetrySeries,
    ValidationIssue,
)
from ._response import APIResponse
from ._sweep_models import AsyncSweep, Sweep, SweepFields
from ._version import __version__
from .pagination import AsyncPage, AsyncPaginator, SyncPage
from .scenario import Scenario

__all__ = [
    "DEFAULT_MAX_RETRIES",
    "DEFAULT_TIMEOUT",
    "NOT_GIVEN",
    "APIConnectionError",
    "APIError",
    "APIResponse",
    "APIResponseValidationError",
    "APIStatusError",
    "APITimeoutError",
    "AsyncClient",
    "AsyncPage",
    "AsyncPaginator",
    "AsyncRun",
    "AsyncSweep",
    "AuthenticationError",
    "BadRequestError",
    "Client",
    "ConflictError",
    "Health",
    "IdempotencyConflictError",
    "InternalServerError",
    "NotFoundError",
    "NotGiven",
    "PermissionDeniedError",
    "Preset",
    "PresetSummary",
    "Problem",
    "RateLimitError",
    "RequestTooLargeError",
    "Run",
    "RunCancelledError",
    "RunError",
    "RunEvent",
    "RunFailedError",
    "RunFields",
    "RunMetrics",
    "RunNotFinishedError",
    "Scenario",
    "ScenarioValidation",
    "ServiceUnavailableError",
    "SpinaxisError",
    "Sweep",
    "SweepFields",
    "SyncPage",
    "TelemetryChannel",
    "TelemetrySeries",
    "TooManyQueuedRunsError",
    "UnsupportedMediaTypeError",
    "ValidationError",
    "ValidationIssue",
    "WaitTimeoutError",
    "__version__",
]
