"""The summary metrics of a run (GET /v1/runs/{id}/metrics): named fields, each with its unit in its name.

Definitions: engine/metrics.py and docs/paper-notes.md ("Metrics"). ``nm`` in a metric name is
N·m and ``nms`` is N·m·s (names predate the UCUM codes of the telemetry catalog; the units are in
each description). A value the run could not define (no acquisition, no open-loop stretch) is null.
"""

from __future__ import annotations

from pydantic import Field

from schemas._base import OutputModel


class AxisCounts(OutputModel):
    """One count per body axis (null for an interval that did not end)."""

    x: int | None = Field(ge=0)
    y: int | None = Field(ge=0)
    z: int | None = Field(ge=0)


class AxisImpulses(OutputModel):
    """Thruster angular impulse per body axis [N·m·s] (null for an interval that did not end)."""

    x: float | None
    y: float | None
    z: float | None


class ControlInterval(OutputModel):
    """One control interval: times, errors, pulses, impulses and efficiencies (only the last can be open)."""

    start_s: float | None = Field(description="when the loops closed [s]")
    end_s: float | None = Field(description="when they opened again [s]; null while the run ended inside it")
    error_before_deg: float | None = Field(description="largest pointing error since the previous interval [deg]")
    error_start_deg: float | None = Field(description="pointing error at the start [deg]")
    error_end_deg: float | None = Field(description="pointing error at the end [deg]")
    pulses: AxisCounts = Field(description="thruster pulses per axis")
    impulse_nms: AxisImpulses = Field(description="thruster angular impulse per axis [N·m·s]")
    gg_impulse_nms: float | None = Field(
        description="gravity-gradient angular impulse since the previous interval, normal to the Sun line [N·m·s]"
    )
    secular_impulse_nms: float | None = Field(description="the Appendix's secular torque x elapsed time [N·m·s]")
    efficiency: float | None = Field(description="gg_impulse_nms / thruster impulse of all axes [1]")
    efficiency_transverse: float | None = Field(description="gg_impulse_nms / thruster impulse of x and y [1]")
    efficiency_secular: float | None = Field(description="secular_impulse_nms / thruster impulse of all axes [1]")


class Metrics(OutputModel):
    """Summary metrics of one run. Newer engines may add fields; clients keep what they do not know."""

    duration_s: float | None = Field(description="simulated duration [s]")
    samples: int = Field(ge=0, description="telemetry samples the metrics were computed from")
    acquisition_time_s: float | None = Field(
        description="first time from which the Sun error stays below 1 deg until acquisition ends [s]"
    )
    final_pointing_error_deg: float | None = Field(description="reference-axis error at the end [deg]")
    max_pointing_error_deg: float | None = Field(description="largest reference-axis error [deg]")
    final_sun_error_deg: float | None = Field(description="angle between spin axis and Sun line at the end [deg]")
    spin_rate_mean_rpm: float | None = Field(description="mean spin rate with the loops open [rpm]")
    spin_rate_reference_rpm: float | None = Field(description="the scan's reference spin rate [rpm]")
    spin_rate_variation_pct: float | None = Field(description="max |omega_z - mean| / mean with the loops open [%]")
    precession_rate_deg_per_hr: float | None = Field(
        description="rate of the inertial angular-momentum direction with the loops open [deg/h]"
    )
    predicted_precession_rate_deg_per_hr: float | None = Field(
        description="the Appendix's secular torque / angular momentum at the start [deg/h]"
    )
    secular_torque_nm: float | None = Field(description="the Appendix's secular torque at the start [N·m]")
    propellant_kg: float | None = Field(description="propellant used [kg]")
    total_impulse_nms: float | None = Field(description="thruster angular impulse, all axes [N·m·s]")
    pulses: AxisCounts = Field(description="thruster pulses per axis")
    impulse_nms: AxisImpulses = Field(description="thruster angular impulse per axis [N·m·s]")
    eclipse_fraction: float | None = Field(description="fraction of the samples in eclipse [1]")
    control_intervals: list[ControlInterval] = Field(description="every control interval, in time order")
    control_interval_count: int = Field(ge=0)
    max_error_after_interval_deg: float | None = Field(description="largest error at an interval's end [deg]")
    min_efficiency: float | None = Field(description="smallest efficiency of an interval [1]")
    events_dropped: int | None = Field(default=None, ge=0, description="events beyond the event buffer, not kept")
    loop_wall_s: float | None = Field(default=None, ge=0, description="wall time of the simulation loop [s]")
