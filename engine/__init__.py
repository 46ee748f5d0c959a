"""spinaxis numerical engine: SI units inside, numpy/scipy/numba only (no web or database imports).

The notebook entry point::

    import engine
    result = engine.simulate("gg-free-spin", overrides={"duration_s": 6000})
    result.telemetry["delta_x"]          # deg, see schemas.telemetry for every channel and unit
    result.metrics["precession_rate_deg_per_hr"]
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from engine.run import SimResult
    from schemas.scenario import Scenario


def simulate(
    scenario: Scenario | dict[str, Any] | str, overrides: dict[str, Any] | None = None, **kwargs: Any
) -> SimResult:
    """Run a preset name, a scenario dict or a Scenario (with dotted-path overrides) to the end.

    Keyword arguments go to :func:`engine.run.simulate` (``progress``, ``should_cancel``).
    """
    from engine.presets import resolve
    from engine.run import simulate as _simulate
    from schemas.scenario import Scenario as _Scenario

    if isinstance(scenario, str):
        resolved = resolve(scenario, overrides)
    elif isinstance(scenario, _Scenario):
        resolved = resolve(None, overrides, scenario.model_dump(mode="json")) if overrides else scenario
    else:
        resolved = resolve(None, overrides, scenario)
    return _simulate(resolved, **kwargs)
