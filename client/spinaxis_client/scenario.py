"""Typed scenarios: build one with autocompletion, have it checked before it is sent.

::

    from spinaxis_client import Client
    from spinaxis_client.scenario import ModeCommand, Schedule, Scenario, Spacecraft

    scenario = Scenario(
        duration_s=3600,
        spacecraft=Spacecraft(inertia_kg_m2=(6209.6, 72807.4, 75519.1)),  # the paper's, in kg·m²
        schedule=Schedule(initial_mode="acquisition", commands=[ModeCommand(t_s=1800, mode="celestial_scan")]),
    )
    scan = Client().presets.scenario("celestial-scan")  # a preset, typed, to change field by field
    scan.duration_s = 7200.0  # checked at once: a bad value raises pydantic.ValidationError

The models are the contract's (generated from openapi.json, with its bounds and enums) and refuse
unknown fields, so a misspelled field fails here, not on the server. Only the fields you give are
sent: the service fills in its defaults. Rules across fields (the duration a whole number of
steps, inertias a possible body) are the service's, answered with a ValidationError naming the field.
"""

from ._generated import (
    AcquisitionParams,
    AxisLaw,
    CoarseSunSensor,
    Control,
    Dispersion1,
    Dispersion2,
    FineSunSensor,
    GainCommand,
    GroundUpdateCommand,
    InitialState,
    ModeCommand,
    MonteCarlo,
    OffsetCommand,
    OffsetParams,
    Orbit,
    RateGyros,
    ScanParams,
    Scenario,
    Schedule,
    Sensors,
    Spacecraft,
    TelemetrySettings,
    Thrusters,
)

# The spec's Dispersion is one of two shapes; the generator numbers them (tests check which is which).
UniformDispersion = Dispersion1  # kind "uniform": low, high
NormalDispersion = Dispersion2  # kind "normal": sigma, mean
Dispersion = UniformDispersion | NormalDispersion

__all__ = [
    "AcquisitionParams",
    "AxisLaw",
    "CoarseSunSensor",
    "Control",
    "Dispersion",
    "FineSunSensor",
    "GainCommand",
    "GroundUpdateCommand",
    "InitialState",
    "ModeCommand",
    "MonteCarlo",
    "NormalDispersion",
    "OffsetCommand",
    "OffsetParams",
    "Orbit",
    "RateGyros",
    "ScanParams",
    "Scenario",
    "Schedule",
    "Sensors",
    "Spacecraft",
    "TelemetrySettings",
    "Thrusters",
    "UniformDispersion",
]
