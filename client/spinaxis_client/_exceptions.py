"""The exceptions of the client, one class per kind of failure.

::

    SpinaxisError
    ├── APIError                      (an HTTP exchange went wrong; .request, .body)
    │   ├── APIStatusError            (the service answered 4xx/5xx; .response, .status_code, .problem)
    │   │   ├── BadRequestError               400
    │   │   ├── AuthenticationError           401 (no key, or not a valid one: api_key=, $SPINAXIS_API_KEY)
    │   │   ├── PermissionDeniedError         403
    │   │   ├── NotFoundError                 404
    │   │   ├── ConflictError                 409
    │   │   │   ├── RunNotFinishedError           /problems/run-not-finished
    │   │   │   └── IdempotencyConflictError      /problems/idempotency-conflict
    │   │   ├── RequestTooLargeError          413
    │   │   ├── UnsupportedMediaTypeError     415
    │   │   ├── ValidationError               422 (.errors, .fields: the bad fields' paths)
    │   │   ├── RateLimitError                429 (.retry_after)
    │   │   │   └── TooManyQueuedRunsError        /problems/too-many-queued-runs
    │   │   └── InternalServerError           5xx
    │   │       └── ServiceUnavailableError       503
    │   ├── APIConnectionError        (no answer: refused, reset, DNS, ...)
    │   │   └── APITimeoutError
    │   └── APIResponseValidationError (the answer is not what the API promises)
    ├── RunError                      (the run, not the request, ended badly; .run)
    │   ├── RunFailedError                (.problem: the run's error)
    │   └── RunCancelledError
    └── WaitTimeoutError              (also a TimeoutError; .run: its last known state)
"""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

import httpx
from pydantic import ValidationError as _PydanticValidationError

from ._models import Problem, ValidationIssue

if TYPE_CHECKING:
    from ._models import RunFields
    from ._sweep_models import SweepFields

__all__ = [
    "APIConnectionError",
    "APIError",
    "APIResponseValidationError",
    "APIStatusError",
    "APITimeoutError",
    "AuthenticationError",
    "BadRequestError",
    "ConflictError",
    "IdempotencyConflictError",
    "InternalServerError",
    "NotFoundError",
    "PermissionDeniedError",
    "RateLimitError",
    "RequestTooLargeError",
    "RunCancelledError",
    "RunError",
    "RunFailedError",
    "RunNotFinishedError",
    "ServiceUnavailableError",
    "SpinaxisError",
    "TooManyQueuedRunsError",
    "UnsupportedMediaTypeError",
    "ValidationError",
    "WaitTimeoutError",
]


class SpinaxisError(Exception):
    """Base of every exception this client raises."""


class APIError(SpinaxisError):
    """An HTTP exchange with the service failed."""

    message: str
    request: httpx.Request
    body: object | None

    def __init__(self, message: str, request: httpx.Request, *, body: object | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.request = request
        self.body = body


class APIResponseValidationError(APIError):
    """The service answered, but the body is not what the API promises."""

    def __init__(self, response: httpx.Response, body: object | None, *, message: str | None = None) -> None:
        super().__init__(message or "the response does not match the expected schema", response.request, body=body)
        self.response = response
        self.status_code = response.status_code


class APIStatusError(APIError):
    """The service answered 4xx or 5xx; ``problem`` is the parsed RFC 9457 body (None if it was not one)."""

    response: httpx.Response
    status_code: int
    problem: Problem | None

    def __init__(self, message: str, *, response: httpx.Response, body: object | None, problem: Problem | None) -> None:
        super().__init__(message, response.request, body=body)
        self.response = response
        self.status_code = response.status_code
        self.problem = problem

    @property
    def type(self) -> str | None:
        """The problem ``type``, e.g. ``/problems/not-found`` (stable; match on this, not on text)."""
        return self.problem.type if self.problem is not None else None

    @property
    def title(self) -> str | None:
        return self.problem.title if self.problem is not None else None

    @property
    def detail(self) -> str | None:
        return self.problem.detail if self.problem is not None else None

    @property
    def retry_after(self) -> float | None:
        """Seconds the service asked to wait before trying again (``Retry-After``), if it said."""
        from ._base import parse_retry_after

        return parse_retry_after(self.response.headers)


class BadRequestError(APIStatusError):
    pass


class AuthenticationError(APIStatusError):
    """401: the service wants an API key (``Client(api_key=...)`` or ``$SPINAXIS_API_KEY``) and got none
    that is valid (missing, unknown or revoked). Never retried."""


class PermissionDeniedError(APIStatusError):
    pass


class NotFoundError(APIStatusError):
    pass


class ConflictError(APIStatusError):
    pass


class RunNotFinishedError(ConflictError):
    """Results were asked for before the run finished; ``run.wait()`` first."""


class IdempotencyConflictError(ConflictError):
    """A request with the same Idempotency-Key is still being processed."""


class RequestTooLargeError(APIStatusError):
    pass


class UnsupportedMediaTypeError(APIStatusError):
    pass


class ValidationError(APIStatusError):
    """422: the request is well-formed but not acceptable. ``errors`` lists each bad field."""

    @property
    def errors(self) -> list[ValidationIssue]:
        return list(self.problem.errors or []) if self.problem is not None else []

    @property
    def fields(self) -> list[str]:
        """The bad fields' dotted paths, e.g. ``["scenario.duration_s", "overrides"]``."""
        return [issue.path for issue in self.errors]


class RateLimitError(APIStatusError):
    """429: too much at once; retried after ``Retry-After`` (``retry_after``), then raised."""


class TooManyQueuedRunsError(RateLimitError):
    """This key already has as many queued runs as the service allows; wait for some to start."""


class InternalServerError(APIStatusError):
    pass


class ServiceUnavailableError(InternalServerError):
    pass


class APIConnectionError(APIError):
    """No answer from the service (connection refused or reset, name not resolved, ...)."""

    def __init__(self, request: httpx.Request, *, message: str = "connection error") -> None:
        super().__init__(message, request, body=None)


class APITimeoutError(APIConnectionError):
    """The service did not answer in time."""

    def __init__(self, request: httpx.Request) -> None:
        super().__init__(request, message="request timed out")


class RunError(SpinaxisError):
    """The run itself ended badly; ``run`` is its final state."""

    def __init__(self, message: str, run: RunFields) -> None:
        super().__init__(message)
        self.run = run


class RunFailedError(RunError):
    """The run failed; ``problem`` is the run's error (e.g. ``/problems/numerical-divergence``)."""

    def __init__(self, run: RunFields) -> None:
        self.problem = run.error
        what = (run.error.detail or run.error.title) if run.error is not None else "no error recorded"
        kind = f" [{run.error.type}]" if run.error is not None else ""
        super().__init__(f"run {run.id} failed: {what}{kind}", run)


class RunCancelledError(RunError):
    """The run was cancelled before it finished."""

    def __init__(self, run: RunFields) -> None:
        super().__init__(f"run {run.id} was cancelled", run)


class WaitTimeoutError(SpinaxisError, TimeoutError):
    """``wait()`` gave up; the run (or sweep) goes on in the service (``run`` is its last known state)."""

    def __init__(self, run: RunFields | SweepFields, timeout: float, *, kind: str = "run") -> None:
        super().__init__(f"{kind} {run.id} still {run.state} ({run.progress:.0%}) after {timeout:g} s")
        self.run = run
        self.timeout = timeout


_BY_STATUS: dict[int, type[APIStatusError]] = {
    400: BadRequestError,
    401: AuthenticationError,
    403: PermissionDeniedError,
    404: NotFoundError,
    409: ConflictError,
    413: RequestTooLargeError,
    415: UnsupportedMediaTypeError,
    422: ValidationError,
    429: RateLimitError,
    503: ServiceUnavailableError,
}

_BY_PROBLEM_TYPE: dict[str, type[APIStatusError]] = {
    "/problems/run-not-finished": RunNotFinishedError,
    "/problems/idempotency-conflict": IdempotencyConflictError,
    "/problems/too-many-queued-runs": TooManyQueuedRunsError,
}


def parse_body(response: httpx.Response) -> object | None:
    """The JSON body of an (already read) response, else its text, else None."""
    if not response.content:
        return None
    try:
        body: object = json.loads(response.content)
    except ValueError:
        return response.text
    return body


def parse_problem(body: object | None) -> Problem | None:
    """The body as a :class:`Problem`, when it looks like one (it has a ``type`` or a ``title``)."""
    if not isinstance(body, dict) or not ({"type", "title"} & body.keys()):
        return None
    try:
        return Problem.model_validate(body)
    except _PydanticValidationError:
        return None


def make_status_error(response: httpx.Response, *, api_key_sent: bool = True) -> APIStatusError:
    """The exception for an error response (read it first): by problem type, then by status.

    ``api_key_sent`` False adds a hint to a 401: the client had no key to send.
    """
    body = parse_body(response)
    problem = parse_problem(body)
    cls: type[APIStatusError] = APIStatusError
    if problem is not None and problem.type in _BY_PROBLEM_TYPE:
        cls = _BY_PROBLEM_TYPE[problem.type]
    elif response.status_code in _BY_STATUS:
        cls = _BY_STATUS[response.status_code]
    elif response.status_code >= 500:
        cls = InternalServerError
    request = response.request
    where = f"{request.method} {request.url.path}"
    if problem is not None:
        message = f"{response.status_code} {problem.title or response.reason_phrase} ({where})"
        if problem.detail:
            message += f": {problem.detail}"
        if problem.type:
            message += f" [{problem.type}]"
    else:
        text = body if isinstance(body, str) else json.dumps(body) if body is not None else ""
        message = f"{response.status_code} {response.reason_phrase} ({where})" + (f": {text[:500]}" if text else "")
    if response.status_code == 401 and not api_key_sent:
        message += " (no API key was sent: pass api_key= or set SPINAXIS_API_KEY)"
    return cls(message, response=response, body=body, problem=problem)
