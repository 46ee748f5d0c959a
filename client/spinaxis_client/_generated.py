# Generated from openapi.json by client/scripts/generate_models.py: do not edit; rerun it.
# openapi.json sha256: 2e81bfdd68c491c9e51de8e1502a918e69f951a18d4595eef5f7379e13fb67f9

from __future__ import annotations

from typing import Annotated, Any, Literal, cast

from pydantic import ConfigDict, Field
from ._base_model import SpinaxisModel
from typing_extensions import TypeAliasType

X = TypeAliasType("X", Annotated[int, Field(ge=0, title='X')])


Y = TypeAliasType("Y", Annotated[int, Field(ge=0, title='Y')])


Z = TypeAliasType("Z", Annotated[int, Field(ge=0, title='Z')])


class AxisCounts(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    x: Annotated[X | None, Field(title='X')]
    y: Annotated[Y | None, Field(title='Y')]
    z: Annotated[Z | None, Field(title='Z')]


class AxisImpulses(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    x: Annotated[float | None, Field(title='X')]
    y: Annotated[float | None, Field(title='Y')]
    z: Annotated[float | None, Field(title='Z')]


ErrorLimitDeg = TypeAliasType(
    "ErrorLimitDeg", Annotated[float, Field(gt=0.0, le=180.0, title='Error Limit Deg')]
)
"""
limit on the position error signal [deg]; None = no limit
"""


class AxisLaw(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    deadzone_deg: Annotated[float, Field(gt=0.0, le=45.0, title='Deadzone Deg')]
    """
    modulator deadzone: on threshold [deg]
    """
    position_gain: Annotated[float, Field(ge=0.0, le=100.0, title='Position Gain')]
    """
    position gain Kp [deg/deg]
    """
    rate_gain_s: Annotated[float, Field(ge=0.0, le=100000.0, title='Rate Gain S')]
    """
    rate gain KR [s] (deg of signal per deg/s)
    """
    hysteresis_pct: Annotated[float, Field(ge=0.0, lt=100.0, title='Hysteresis Pct')]
    """
    modulator hysteresis: off threshold = deadzone x (1 - pct/100)
    """
    error_limit_deg: Annotated[ErrorLimitDeg | None, Field(title='Error Limit Deg')] = (
        None
    )
    """
    limit on the position error signal [deg]; None = no limit
    """


class CoarseSunSensor(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    noise_deg: Annotated[float, Field(ge=0.0, le=30.0, title='Noise Deg')] = 0.0
    """
    1-sigma direction noise [deg]
    """
    handover_deg: Annotated[float, Field(gt=0.0, le=90.0, title='Handover Deg')] = 20.0
    """
    errors below this angle switch to the fine sensors [deg]; unstated in the paper
    """


class ControlInterval(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    start_s: Annotated[float | None, Field(title='Start S')]
    """
    when the loops closed [s]
    """
    end_s: Annotated[float | None, Field(title='End S')]
    """
    when they opened again [s]; null while the run ended inside it
    """
    error_before_deg: Annotated[float | None, Field(title='Error Before Deg')]
    """
    largest pointing error since the previous interval [deg]
    """
    error_start_deg: Annotated[float | None, Field(title='Error Start Deg')]
    """
    pointing error at the start [deg]
    """
    error_end_deg: Annotated[float | None, Field(title='Error End Deg')]
    """
    pointing error at the end [deg]
    """
    pulses: AxisCounts
    """
    thruster pulses per axis
    """
    impulse_nms: AxisImpulses
    """
    thruster angular impulse per axis [N·m·s]
    """
    gg_impulse_nms: Annotated[float | None, Field(title='Gg Impulse Nms')]
    """
    gravity-gradient angular impulse since the previous interval, normal to the Sun line [N·m·s]
    """
    secular_impulse_nms: Annotated[float | None, Field(title='Secular Impulse Nms')]
    """
    the Appendix's secular torque x elapsed time [N·m·s]
    """
    efficiency: Annotated[float | None, Field(title='Efficiency')]
    """
    gg_impulse_nms / thruster impulse of all axes [1]
    """
    efficiency_transverse: Annotated[float | None, Field(title='Efficiency Transverse')]
    """
    gg_impulse_nms / thruster impulse of x and y [1]
    """
    efficiency_secular: Annotated[float | None, Field(title='Efficiency Secular')]
    """
    secular_impulse_nms / thruster impulse of all axes [1]
    """


class FailureReason(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    type: Annotated[str, Field(examples=['/problems/simulation-failed'], title='Type')]
    title: Annotated[str, Field(title='Title')]
    count: Annotated[int, Field(ge=1, title='Count')]
    members: Annotated[list[int], Field(title='Members')]
    """
    their indices (the first 20)
    """


class FineSunSensor(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    fov_half_angle_deg: Annotated[
        float, Field(gt=0.0, le=90.0, title='Fov Half Angle Deg')
    ] = 32.0
    """
    half-angle of the fine sensors' view [deg]; unstated in the paper
    """
    noise_deg: Annotated[float, Field(ge=0.0, le=10.0, title='Noise Deg')] = 0.0
    """
    1-sigma white noise per sample [deg]
    """
    bias_deg: Annotated[tuple[float, float], Field(title='Bias Deg')] = [0.0, 0.0]
    """
    bias of the x and y channels [deg]
    """
    quantization_deg: Annotated[
        float, Field(ge=0.0, le=5.0, title='Quantization Deg')
    ] = 0.0
    """
    output quantum [deg]; 0 = none
    """


class GainCommand(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    t_s: Annotated[float, Field(ge=0.0, title='T S')]
    """
    command time [s]
    """
    command: Annotated[Literal['gains'], Field(title='Command')] = 'gains'
    mode: Annotated[Literal['acquisition', 'scan'], Field(title='Mode')]
    axis: Annotated[Literal['roll', 'pitch', 'yaw'], Field(title='Axis')]
    law: AxisLaw


class GroundUpdateCommand(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    t_s: Annotated[float, Field(ge=0.0, title='T S')]
    """
    command time [s]
    """
    command: Annotated[Literal['ground_update'], Field(title='Command')] = (
        'ground_update'
    )
    attitude_noise_deg: Annotated[
        float, Field(ge=0.0, le=10.0, title='Attitude Noise Deg')
    ] = 0.0
    """
    1-sigma error of the star-tracker attitude sent up [deg]
    """
    bias_correction: Annotated[bool, Field(title='Bias Correction')] = True
    """
    also upload the gyro drift-bias estimate
    """


TransverseRatesDeg = TypeAliasType(
    "TransverseRatesDeg", Annotated[float, Field(ge=-360.0, le=360.0)]
)


class InitialState(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    pitch_deg: Annotated[float, Field(ge=-360.0, le=360.0, title='Pitch Deg')] = 0.0
    """
    theta about y_i at t = 0 (Eq. 2) [deg]
    """
    roll_deg: Annotated[float, Field(ge=-90.0, le=90.0, title='Roll Deg')] = 0.0
    """
    phi about x_i' at t = 0 [deg]
    """
    yaw_deg: Annotated[float, Field(ge=-360.0, le=360.0, title='Yaw Deg')] = 0.0
    """
    psi about z_b at t = 0 [deg]
    """
    spin_rate_rpm: Annotated[float, Field(ge=-60.0, le=60.0, title='Spin Rate Rpm')] = (
        0.109
    )
    """
    body rate about z_b at t = 0 [rpm]
    """
    transverse_rates_deg_s: Annotated[
        tuple[TransverseRatesDeg, TransverseRatesDeg],
        Field(title='Transverse Rates Deg S'),
    ] = [0.0, 0.0]
    """
    body rates about x_b and y_b at t = 0, within ±360 [deg/s]
    """


class MetricStats(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    count: Annotated[float, Field(title='Count')]
    """
    members with a value
    """
    min: Annotated[float, Field(title='Min')]
    max: Annotated[float, Field(title='Max')]
    mean: Annotated[float, Field(title='Mean')]
    p5: Annotated[float, Field(title='P5')]
    p50: Annotated[float, Field(title='P50')]
    p90: Annotated[float, Field(title='P90')]
    p95: Annotated[float, Field(title='P95')]


EventsDropped = TypeAliasType(
    "EventsDropped", Annotated[int, Field(ge=0, title='Events Dropped')]
)
"""
events beyond the event buffer, not kept
"""


LoopWallS = TypeAliasType(
    "LoopWallS", Annotated[float, Field(ge=0.0, title='Loop Wall S')]
)
"""
wall time of the simulation loop [s]
"""


class Metrics(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    duration_s: Annotated[float | None, Field(title='Duration S')]
    """
    simulated duration [s]
    """
    samples: Annotated[int, Field(ge=0, title='Samples')]
    """
    telemetry samples the metrics were computed from
    """
    acquisition_time_s: Annotated[float | None, Field(title='Acquisition Time S')]
    """
    first time from which the Sun error stays below 1 deg until acquisition ends [s]
    """
    final_pointing_error_deg: Annotated[
        float | None, Field(title='Final Pointing Error Deg')
    ]
    """
    reference-axis error at the end [deg]
    """
    max_pointing_error_deg: Annotated[
        float | None, Field(title='Max Pointing Error Deg')
    ]
    """
    largest reference-axis error [deg]
    """
    final_sun_error_deg: Annotated[float | None, Field(title='Final Sun Error Deg')]
    """
    angle between spin axis and Sun line at the end [deg]
    """
    spin_rate_mean_rpm: Annotated[float | None, Field(title='Spin Rate Mean Rpm')]
    """
    mean spin rate with the loops open [rpm]
    """
    spin_rate_reference_rpm: Annotated[
        float | None, Field(title='Spin Rate Reference Rpm')
    ]
    """
    the scan's reference spin rate [rpm]
    """
    spin_rate_variation_pct: Annotated[
        float | None, Field(title='Spin Rate Variation Pct')
    ]
    """
    max |omega_z - mean| / mean with the loops open [%]
    """
    precession_rate_deg_per_hr: Annotated[
        float | None, Field(title='Precession Rate Deg Per Hr')
    ]
    """
    rate of the inertial angular-momentum direction with the loops open [deg/h]
    """
    predicted_precession_rate_deg_per_hr: Annotated[
        float | None, Field(title='Predicted Precession Rate Deg Per Hr')
    ]
    """
    the Appendix's secular torque / angular momentum at the start [deg/h]
    """
    secular_torque_nm: Annotated[float | None, Field(title='Secular Torque Nm')]
    """
    the Appendix's secular torque at the start [N·m]
    """
    propellant_kg: Annotated[float | None, Field(title='Propellant Kg')]
    """
    propellant used [kg]
    """
    total_impulse_nms: Annotated[float | None, Field(title='Total Impulse Nms')]
    """
    thruster angular impulse, all axes [N·m·s]
    """
    pulses: AxisCounts
    """
    thruster pulses per axis
    """
    impulse_nms: AxisImpulses
    """
    thruster angular impulse per axis [N·m·s]
    """
    eclipse_fraction: Annotated[float | None, Field(title='Eclipse Fraction')]
    """
    fraction of the samples in eclipse [1]
    """
    control_intervals: Annotated[
        list[ControlInterval], Field(title='Control Intervals')
    ]
    """
    every control interval, in time order
    """
    control_interval_count: Annotated[int, Field(ge=0, title='Control Interval Count')]
    max_error_after_interval_deg: Annotated[
        float | None, Field(title='Max Error After Interval Deg')
    ]
    """
    largest error at an interval's end [deg]
    """
    min_efficiency: Annotated[float | None, Field(title='Min Efficiency')]
    """
    smallest efficiency of an interval [1]
    """
    events_dropped: Annotated[EventsDropped | None, Field(title='Events Dropped')] = (
        None
    )
    """
    events beyond the event buffer, not kept
    """
    loop_wall_s: Annotated[LoopWallS | None, Field(title='Loop Wall S')] = None
    """
    wall time of the simulation loop [s]
    """


class ModeChangeEvent(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    t_s: Annotated[float, Field(title='T S')]
    """
    simulated time [s]
    """
    type: Annotated[Literal['mode_change'], Field(title='Type')]
    mode: Annotated[
        Literal['free', 'acquisition', 'celestial_scan', 'offset_scan'],
        Field(title='Mode'),
    ]
    """
    the new mode
    """


class ModeCommand(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    t_s: Annotated[float, Field(ge=0.0, title='T S')]
    """
    command time [s]
    """
    command: Annotated[Literal['mode'], Field(title='Command')] = 'mode'
    mode: Annotated[
        Literal['free', 'acquisition', 'celestial_scan', 'offset_scan'],
        Field(title='Mode'),
    ]


class OffsetChangeEvent(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    t_s: Annotated[float, Field(title='T S')]
    """
    simulated time [s]
    """
    type: Annotated[Literal['offset_change'], Field(title='Type')]
    offset_deg: Annotated[float, Field(title='Offset Deg')]
    """
    the new offset [deg]
    """


class OffsetCommand(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    t_s: Annotated[float, Field(ge=0.0, title='T S')]
    """
    command time [s]
    """
    command: Annotated[Literal['offset'], Field(title='Command')] = 'offset'
    offset_deg: Annotated[float, Field(ge=0.0, le=30.0, title='Offset Deg')]
    """
    new offset of the reference from the Sun line [deg]
    """
    azimuth_deg: Annotated[float, Field(ge=-360.0, le=360.0, title='Azimuth Deg')] = (
        90.0
    )
    """
    direction of the offset [deg]
    """


class OffsetParams(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    offset_deg: Annotated[float, Field(ge=0.0, le=30.0, title='Offset Deg')] = 30.0
    """
    angle from the Sun line (at most 30) [deg]
    """
    azimuth_deg: Annotated[float, Field(ge=-360.0, le=360.0, title='Azimuth Deg')] = (
        90.0
    )
    """
    direction of the offset, from x_i toward y_i in the x_i-y_i plane [deg]
    """


class Orbit(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    altitude_m: Annotated[float, Field(gt=0.0, le=100000000.0, title='Altitude M')] = (
        370400.0
    )
    """
    circular altitude [m]; 200 nmi
    """
    inclination_deg: Annotated[
        float, Field(ge=0.0, le=180.0, title='Inclination Deg')
    ] = 28.5
    """
    inclination xi [deg]
    """
    node_deg: Annotated[float, Field(ge=-360.0, le=360.0, title='Node Deg')] = 0.0
    """
    nodal regression angle beta at t = 0, from the autumnal equinox [deg]
    """
    arg_latitude_deg: Annotated[
        float, Field(ge=-360.0, le=360.0, title='Arg Latitude Deg')
    ] = 0.0
    """
    orbit position alpha from the ascending node at t = 0 [deg]
    """
    sun_angle_deg: Annotated[
        float, Field(ge=-360.0, le=360.0, title='Sun Angle Deg')
    ] = 0.0
    """
    Sun ecliptic angle theta_s from the autumnal equinox at t = 0 [deg]
    """
    j2_regression: Annotated[bool, Field(title='J2 Regression')] = True
    """
    include J2 nodal regression of the orbit
    """
    sun_motion: Annotated[bool, Field(title='Sun Motion')] = True
    """
    include the Sun's apparent motion (~0.9856 deg/day)
    """
    obliquity_deg: Annotated[float, Field(ge=0.0, le=90.0, title='Obliquity Deg')] = (
        23.45
    )
    """
    ecliptic obliquity gamma [deg]; 23°27'
    """


class PlainEvent(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    t_s: Annotated[float, Field(title='T S')]
    """
    simulated time [s]
    """
    type: Annotated[
        Literal[
            'acquisition_complete',
            'armed',
            'control_end',
            'control_start',
            'eclipse_entry',
            'eclipse_exit',
            'ground_update',
            'sunrise_detected',
        ],
        Field(title='Type'),
    ]


class PresetSummary(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    name: Annotated[str, Field(title='Name')]
    scenario_name: Annotated[str, Field(title='Scenario Name')]
    description: Annotated[str, Field(title='Description')]
    duration_s: Annotated[float, Field(title='Duration S')]


class ProblemTypeInfo(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    type: Annotated[str, Field(examples=['/problems/not-found'], title='Type')]
    title: Annotated[str, Field(title='Title')]
    status: Annotated[int | None, Field(title='Status')]
    """
    its HTTP status (null: only stored as a run's error)
    """
    description: Annotated[str, Field(title='Description')]


class ProblemTypeList(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    problems: Annotated[list[ProblemTypeInfo], Field(title='Problems')]


class RateGyros(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    noise_deg_s: Annotated[float, Field(ge=0.0, le=10.0, title='Noise Deg S')] = 0.0
    """
    1-sigma white noise per sample [deg/s]
    """
    bias_deg_s: Annotated[tuple[float, float, float], Field(title='Bias Deg S')] = [
        0.0,
        0.0,
        0.0,
    ]
    """
    constant bias per axis [deg/s]
    """
    drift_deg_s_per_sqrt_s: Annotated[
        float, Field(ge=0.0, le=1.0, title='Drift Deg S Per Sqrt S')
    ] = 0.0
    """
    bias random walk [deg/s/sqrt(s)]
    """
    scale_factor_error: Annotated[
        tuple[float, float, float], Field(title='Scale Factor Error')
    ] = [0.0, 0.0, 0.0]
    """
    fractional scale error per axis [-]
    """
    quantization_deg_s: Annotated[
        float, Field(ge=0.0, le=1.0, title='Quantization Deg S')
    ] = 0.0
    """
    output quantum [deg/s]; 0 = none
    """


MemberIndex = TypeAliasType(
    "MemberIndex", Annotated[int, Field(ge=0, title='Member Index')]
)
"""
its index in the sweep (null when no member)
"""


class RunLinks(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    self: Annotated[str, Field(title='Self')]
    cancel: Annotated[str, Field(title='Cancel')]
    telemetry: Annotated[str, Field(title='Telemetry')]
    metrics: Annotated[str, Field(title='Metrics')]
    events: Annotated[str, Field(title='Events')]


class RunMetrics(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    run_id: Annotated[str, Field(title='Run Id')]
    metrics: Metrics


class RunTelemetryInfo(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    samples: Annotated[int, Field(title='Samples')]
    """
    time points stored
    """
    channels: Annotated[list[str], Field(title='Channels')]
    """
    channels stored, in catalog order (always starts with t)
    """


class ScanParams(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    roll: AxisLaw | None = None
    pitch: AxisLaw | None = None
    yaw: AxisLaw | None = None
    revs_per_orbit: Annotated[int, Field(ge=1, le=1000, title='Revs Per Orbit')] = 10
    """
    spin reference: whole spacecraft revolutions per orbit
    """
    control_interval_s: Annotated[
        float, Field(gt=0.0, le=3600.0, title='Control Interval S')
    ] = 200.0
    """
    length of each control interval [s]
    """
    arm_delay_deg: Annotated[float, Field(ge=0.0, lt=180.0, title='Arm Delay Deg')] = (
        10.0
    )
    """
    first arming point after sunrise, in orbit angle [deg]; the second is 180 deg later; unstated in the paper
    """
    zero_crossing_tolerance_deg: Annotated[
        float, Field(gt=0.0, le=10.0, title='Zero Crossing Tolerance Deg')
    ] = 0.5
    """
    an interval starts when |delta_y| is below this [deg]
    """


class Schedule(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    initial_mode: Annotated[
        Literal['free', 'acquisition', 'celestial_scan', 'offset_scan'],
        Field(title='Initial Mode'),
    ] = 'free'
    commands: Annotated[
        list[
            Annotated[
                ModeCommand | OffsetCommand | GainCommand | GroundUpdateCommand,
                Field(discriminator='command'),
            ]
        ]
        | None,
        Field(max_length=10000, title='Commands'),
    ] = None
    auto_scan_after_acquisition: Annotated[
        bool, Field(title='Auto Scan After Acquisition')
    ] = True
    """
    switch from acquisition to celestial scan once acquisition is complete
    """


class Sensors(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    fine_sun: FineSunSensor | None = None
    coarse_sun: CoarseSunSensor | None = None
    gyros: RateGyros | None = None


class ServiceRoot(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    service: Annotated[Literal['spinaxis'], Field(title='Service')] = 'spinaxis'
    version: Annotated[str, Field(title='Version')]
    api: Annotated[str, Field(examples=['/v1'], title='Api')]
    openapi: Annotated[str, Field(examples=['/v1/openapi.json'], title='Openapi')]
    docs: Annotated[str, Field(examples=['/v1/docs'], title='Docs')]
    dashboard: Annotated[str, Field(examples=['/dashboard/'], title='Dashboard')]


class SkippedMember(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    index: Annotated[int, Field(ge=0, title='Index')]
    """
    member index
    """
    reason: Annotated[str, Field(title='Reason')]
    """
    the field and the rule its values break
    """


InertiaKgM2Item = TypeAliasType(
    "InertiaKgM2Item", Annotated[float, Field(gt=0.0, le=1000000000000.0)]
)


ProductsKgM2Item = TypeAliasType(
    "ProductsKgM2Item", Annotated[float, Field(ge=-1000000000000.0, le=1000000000000.0)]
)


class SweepLinks(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    self: Annotated[str, Field(title='Self')]
    runs: Annotated[str, Field(title='Runs')]
    """
    the member runs (GET /v1/runs?sweep_id=...)
    """
    runs_csv: Annotated[str, Field(title='Runs Csv')]
    cancel: Annotated[str, Field(title='Cancel')]


class TelemetryChannel(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    name: Annotated[str, Field(examples=['omega_z'], title='Name')]
    unit: Annotated[str, Field(examples=['deg/s'], title='Unit')]
    """
    UCUM code of the unit; 1 when dimensionless
    """
    column: Annotated[str, Field(examples=['omega_z_deg_s'], title='Column')]
    """
    CSV header: name_suffix, the suffix being the unit as an identifier (deg/s -> deg_s, % -> pct, N.m -> N_m); the bare name when dimensionless
    """
    description: Annotated[str, Field(title='Description')]


class TelemetrySeries(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    run_id: Annotated[str, Field(title='Run Id')]
    channels: Annotated[list[TelemetryChannel], Field(title='Channels')]
    start_s: Annotated[float, Field(title='Start S')]
    end_s: Annotated[float, Field(title='End S')]
    points: Annotated[int, Field(title='Points')]
    source_points: Annotated[int, Field(title='Source Points')]
    """
    samples in the window before decimation
    """
    decimated: Annotated[bool, Field(title='Decimated')]
    buckets: Annotated[int | None, Field(title='Buckets')] = None
    """
    when decimated: buckets of ceil(source_points / buckets) samples each
    """
    t: Annotated[list[float | None], Field(title='T')]
    data: Annotated[dict[str, list[float | None]], Field(title='Data')]


class TelemetrySettings(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    sample_interval_s: Annotated[
        float, Field(ge=0.001, le=3600.0, title='Sample Interval S')
    ] = 1.0
    """
    telemetry sample interval [s]
    """
    channels: Annotated[
        list[
            Literal[
                't',
                'mode',
                'q0',
                'q1',
                'q2',
                'q3',
                'theta',
                'phi',
                'psi',
                'delta_x',
                'delta_y',
                'error',
                'ref_error',
                'omega_x',
                'omega_y',
                'omega_z',
                'spin_rate_error',
                'mu_x',
                'mu_y',
                'sun_valid',
                'gyro_x',
                'gyro_y',
                'gyro_z',
                'err_x',
                'err_y',
                'psi1',
                'thr_x',
                'thr_y',
                'thr_z',
                'torque_gg_x',
                'torque_gg_y',
                'torque_gg_z',
                'h_x',
                'h_y',
                'h_z',
                'impulse',
                'propellant',
                'in_eclipse',
                'control_active',
            ]
        ]
        | None,
        Field(title='Channels'),
    ] = None
    """
    channels to keep (t is always kept); null = all
    """


class ThrusterPulseEvent(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    t_s: Annotated[float, Field(title='T S')]
    """
    simulated time [s]
    """
    type: Annotated[Literal['thruster_pulse'], Field(title='Type')]
    axis: Annotated[Literal['x', 'y', 'z'], Field(title='Axis')]
    sign: Annotated[Literal[-1, 1], Field(title='Sign')]
    width_s: Annotated[float, Field(ge=0.0, title='Width S')]
    """
    valve-open time [s]
    """


TorqueNmItem = TypeAliasType("TorqueNmItem", Annotated[float, Field(gt=0.0)])


MomentArmMItem = TypeAliasType("MomentArmMItem", Annotated[float, Field(gt=0.0)])


MisalignmentDegItem = TypeAliasType(
    "MisalignmentDegItem", Annotated[float, Field(ge=-10.0, le=10.0)]
)


TorqueScaleErrorItem = TypeAliasType(
    "TorqueScaleErrorItem", Annotated[float, Field(ge=-0.9, le=1.0)]
)


class Thrusters(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    torque_nm: Annotated[
        tuple[TorqueNmItem, TorqueNmItem, TorqueNmItem], Field(title='Torque Nm')
    ] = [10.168634612485503, 30.505903837456508, 30.505903837456508]
    """
    couple torque about x_b, y_b, z_b [N·m]; paper: 7.5, 22.5, 22.5 ft·lb
    """
    min_pulse_s: Annotated[float, Field(ge=0.0, le=10.0, title='Min Pulse S')] = 0.02
    """
    minimum valve-open time [s]; unstated in the paper
    """
    isp_s: Annotated[float, Field(gt=0.0, le=10000.0, title='Isp S')] = 220.0
    """
    specific impulse [s]; unstated in the paper
    """
    moment_arm_m: Annotated[
        tuple[MomentArmMItem, MomentArmMItem, MomentArmMItem],
        Field(title='Moment Arm M'),
    ] = [2.0, 4.0, 4.0]
    """
    distance between the two thrusters of each couple [m]; unstated in the paper
    """
    misalignment_deg: Annotated[
        tuple[MisalignmentDegItem, MisalignmentDegItem, MisalignmentDegItem],
        Field(title='Misalignment Deg'),
    ] = [0.0, 0.0, 0.0]
    """
    small tilt of each couple's torque axis, within ±10 [deg]: x toward y, y toward z, z toward x
    """
    torque_scale_error: Annotated[
        tuple[TorqueScaleErrorItem, TorqueScaleErrorItem, TorqueScaleErrorItem],
        Field(title='Torque Scale Error'),
    ] = [0.0, 0.0, 0.0]
    """
    fractional torque error per axis, within [-0.9, 1] (0.05 = 5 % high) [-]
    """


class ValidationIssue(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    loc: Annotated[list[str | int], Field(title='Loc')]
    msg: Annotated[str, Field(title='Msg')]
    type: Annotated[str, Field(title='Type')]


Sigma = TypeAliasType("Sigma", Annotated[float, Field(ge=0.0, title='Sigma')])
"""
normal: standard deviation
"""


class Dispersion1(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal[
            'duration_s',
            'step_s',
            'seed',
            'max_rate_deg_s',
            'spacecraft.inertia_kg_m2',
            'spacecraft.products_kg_m2',
            'spacecraft.thrusters.torque_nm',
            'spacecraft.thrusters.min_pulse_s',
            'spacecraft.thrusters.isp_s',
            'spacecraft.thrusters.moment_arm_m',
            'spacecraft.thrusters.misalignment_deg',
            'spacecraft.thrusters.torque_scale_error',
            'spacecraft.propellant_kg',
            'orbit.altitude_m',
            'orbit.inclination_deg',
            'orbit.node_deg',
            'orbit.arg_latitude_deg',
            'orbit.sun_angle_deg',
            'orbit.obliquity_deg',
            'initial.pitch_deg',
            'initial.roll_deg',
            'initial.yaw_deg',
            'initial.spin_rate_rpm',
            'initial.transverse_rates_deg_s',
            'sensors.fine_sun.fov_half_angle_deg',
            'sensors.fine_sun.noise_deg',
            'sensors.fine_sun.bias_deg',
            'sensors.fine_sun.quantization_deg',
            'sensors.coarse_sun.noise_deg',
            'sensors.coarse_sun.handover_deg',
            'sensors.gyros.noise_deg_s',
            'sensors.gyros.bias_deg_s',
            'sensors.gyros.drift_deg_s_per_sqrt_s',
            'sensors.gyros.scale_factor_error',
            'sensors.gyros.quantization_deg_s',
            'control.control_period_s',
            'control.acquisition.roll.deadzone_deg',
            'control.acquisition.roll.position_gain',
            'control.acquisition.roll.rate_gain_s',
            'control.acquisition.roll.hysteresis_pct',
            'control.acquisition.pitch.deadzone_deg',
            'control.acquisition.pitch.position_gain',
            'control.acquisition.pitch.rate_gain_s',
            'control.acquisition.pitch.hysteresis_pct',
            'control.acquisition.yaw.deadzone_deg',
            'control.acquisition.yaw.position_gain',
            'control.acquisition.yaw.rate_gain_s',
            'control.acquisition.yaw.hysteresis_pct',
            'control.acquisition.complete_error_deg',
            'control.acquisition.complete_hold_s',
            'control.scan.roll.deadzone_deg',
            'control.scan.roll.position_gain',
            'control.scan.roll.rate_gain_s',
            'control.scan.roll.hysteresis_pct',
            'control.scan.pitch.deadzone_deg',
            'control.scan.pitch.position_gain',
            'control.scan.pitch.rate_gain_s',
            'control.scan.pitch.hysteresis_pct',
            'control.scan.yaw.deadzone_deg',
            'control.scan.yaw.position_gain',
            'control.scan.yaw.rate_gain_s',
            'control.scan.yaw.hysteresis_pct',
            'control.scan.revs_per_orbit',
            'control.scan.control_interval_s',
            'control.scan.arm_delay_deg',
            'control.scan.zero_crossing_tolerance_deg',
            'control.offset.offset_deg',
            'control.offset.azimuth_deg',
            'telemetry.sample_interval_s',
        ],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path of a number or a vector
    """
    kind: Annotated[Literal['uniform'], Field(title='Kind')]
    low: Annotated[float | None, Field(title='Low')]
    """
    uniform: lower bound
    """
    high: Annotated[float | None, Field(title='High')]
    """
    uniform: upper bound (>= low)
    """
    mean: Annotated[float | None, Field(title='Mean')] = None
    """
    normal: mean (default: the base value)
    """
    sigma: Annotated[Sigma | None, Field(title='Sigma')] = None
    """
    normal: standard deviation
    """
    relative: Annotated[bool, Field(title='Relative')] = False
    """
    the draw multiplies the base value (1 + draw) instead of replacing it
    """
    per_axis: Annotated[bool, Field(title='Per Axis')] = False
    """
    draw each element of a vector field independently
    """


class Dispersion2(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal[
            'duration_s',
            'step_s',
            'seed',
            'max_rate_deg_s',
            'spacecraft.inertia_kg_m2',
            'spacecraft.products_kg_m2',
            'spacecraft.thrusters.torque_nm',
            'spacecraft.thrusters.min_pulse_s',
            'spacecraft.thrusters.isp_s',
            'spacecraft.thrusters.moment_arm_m',
            'spacecraft.thrusters.misalignment_deg',
            'spacecraft.thrusters.torque_scale_error',
            'spacecraft.propellant_kg',
            'orbit.altitude_m',
            'orbit.inclination_deg',
            'orbit.node_deg',
            'orbit.arg_latitude_deg',
            'orbit.sun_angle_deg',
            'orbit.obliquity_deg',
            'initial.pitch_deg',
            'initial.roll_deg',
            'initial.yaw_deg',
            'initial.spin_rate_rpm',
            'initial.transverse_rates_deg_s',
            'sensors.fine_sun.fov_half_angle_deg',
            'sensors.fine_sun.noise_deg',
            'sensors.fine_sun.bias_deg',
            'sensors.fine_sun.quantization_deg',
            'sensors.coarse_sun.noise_deg',
            'sensors.coarse_sun.handover_deg',
            'sensors.gyros.noise_deg_s',
            'sensors.gyros.bias_deg_s',
            'sensors.gyros.drift_deg_s_per_sqrt_s',
            'sensors.gyros.scale_factor_error',
            'sensors.gyros.quantization_deg_s',
            'control.control_period_s',
            'control.acquisition.roll.deadzone_deg',
            'control.acquisition.roll.position_gain',
            'control.acquisition.roll.rate_gain_s',
            'control.acquisition.roll.hysteresis_pct',
            'control.acquisition.pitch.deadzone_deg',
            'control.acquisition.pitch.position_gain',
            'control.acquisition.pitch.rate_gain_s',
            'control.acquisition.pitch.hysteresis_pct',
            'control.acquisition.yaw.deadzone_deg',
            'control.acquisition.yaw.position_gain',
            'control.acquisition.yaw.rate_gain_s',
            'control.acquisition.yaw.hysteresis_pct',
            'control.acquisition.complete_error_deg',
            'control.acquisition.complete_hold_s',
            'control.scan.roll.deadzone_deg',
            'control.scan.roll.position_gain',
            'control.scan.roll.rate_gain_s',
            'control.scan.roll.hysteresis_pct',
            'control.scan.pitch.deadzone_deg',
            'control.scan.pitch.position_gain',
            'control.scan.pitch.rate_gain_s',
            'control.scan.pitch.hysteresis_pct',
            'control.scan.yaw.deadzone_deg',
            'control.scan.yaw.position_gain',
            'control.scan.yaw.rate_gain_s',
            'control.scan.yaw.hysteresis_pct',
            'control.scan.revs_per_orbit',
            'control.scan.control_interval_s',
            'control.scan.arm_delay_deg',
            'control.scan.zero_crossing_tolerance_deg',
            'control.offset.offset_deg',
            'control.offset.azimuth_deg',
            'telemetry.sample_interval_s',
        ],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path of a number or a vector
    """
    kind: Annotated[Literal['normal'], Field(title='Kind')]
    low: Annotated[float | None, Field(title='Low')] = None
    """
    uniform: lower bound
    """
    high: Annotated[float | None, Field(title='High')] = None
    """
    uniform: upper bound (>= low)
    """
    mean: Annotated[float | None, Field(title='Mean')] = None
    """
    normal: mean (default: the base value)
    """
    sigma: Annotated[Sigma | None, Field(title='Sigma')]
    """
    normal: standard deviation
    """
    relative: Annotated[bool, Field(title='Relative')] = False
    """
    the draw multiplies the base value (1 + draw) instead of replacing it
    """
    per_axis: Annotated[bool, Field(title='Per Axis')] = False
    """
    draw each element of a vector field independently
    """


Value = TypeAliasType(
    "Value", Annotated[str, Field(max_length=200, min_length=1, title='Name')]
)


class GridAxis1(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[Literal['name'], Field(max_length=300, min_length=1, title='Path')]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value], Field(max_length=10000, min_length=1, title='Values')
    ]


Value1 = TypeAliasType(
    "Value1", Annotated[str, Field(max_length=4000, title='Description')]
)


class GridAxis2(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['description'], Field(max_length=300, min_length=1, title='Path')
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value1], Field(max_length=10000, min_length=1, title='Values')
    ]


Value2 = TypeAliasType(
    "Value2", Annotated[float, Field(gt=0.0, le=10000000.0, title='Duration S')]
)
"""
simulated duration [s]
"""


class GridAxis3(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['duration_s'], Field(max_length=300, min_length=1, title='Path')
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value2], Field(max_length=10000, min_length=1, title='Values')
    ]


Value3 = TypeAliasType(
    "Value3", Annotated[float, Field(ge=0.001, le=60.0, title='Step S')]
)
"""
RK4 step while the loops are open [s]; a whole multiple of the control period
"""


class GridAxis4(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['step_s'], Field(max_length=300, min_length=1, title='Path')
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value3], Field(max_length=10000, min_length=1, title='Values')
    ]


Value4 = TypeAliasType(
    "Value4", Annotated[int, Field(ge=0, le=9223372036854775807, title='Seed')]
)
"""
random seed of every noise source
"""


class GridAxis5(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[Literal['seed'], Field(max_length=300, min_length=1, title='Path')]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value4], Field(max_length=10000, min_length=1, title='Values')
    ]


Value5 = TypeAliasType(
    "Value5", Annotated[float, Field(gt=0.0, le=10000.0, title='Max Rate Deg S')]
)
"""
a body rate above this fails the run as diverged [deg/s]
"""


class GridAxis6(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['max_rate_deg_s'], Field(max_length=300, min_length=1, title='Path')
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value5], Field(max_length=10000, min_length=1, title='Values')
    ]


Value6Item = TypeAliasType(
    "Value6Item", Annotated[float, Field(gt=0.0, le=1000000000000.0)]
)


Value6 = TypeAliasType(
    "Value6",
    Annotated[
        tuple[Value6Item, Value6Item, Value6Item],
        Field(max_length=3, min_length=3, title='Inertia Kg M2'),
    ],
)
"""
moments of inertia Ixx, Iyy, Izz about the body axes [kg·m²], at most 1e12
"""


class GridAxis8(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['spacecraft.inertia_kg_m2'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value6], Field(max_length=10000, min_length=1, title='Values')
    ]


Value7Item = TypeAliasType(
    "Value7Item", Annotated[float, Field(ge=-1000000000000.0, le=1000000000000.0)]
)


Value7 = TypeAliasType(
    "Value7",
    Annotated[
        tuple[Value7Item, Value7Item, Value7Item],
        Field(max_length=3, min_length=3, title='Products Kg M2'),
    ],
)
"""
tensor elements Ixy, Ixz, Iyz [kg·m²] (the paper's vehicle is principal: zeros)
"""


class GridAxis9(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['spacecraft.products_kg_m2'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value7], Field(max_length=10000, min_length=1, title='Values')
    ]


Value8Item = TypeAliasType("Value8Item", Annotated[float, Field(gt=0.0)])


Value8 = TypeAliasType(
    "Value8",
    Annotated[
        tuple[Value8Item, Value8Item, Value8Item],
        Field(max_length=3, min_length=3, title='Torque Nm'),
    ],
)
"""
couple torque about x_b, y_b, z_b [N·m]; paper: 7.5, 22.5, 22.5 ft·lb
"""


class GridAxis11(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['spacecraft.thrusters.torque_nm'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value8], Field(max_length=10000, min_length=1, title='Values')
    ]


Value9 = TypeAliasType(
    "Value9", Annotated[float, Field(ge=0.0, le=10.0, title='Min Pulse S')]
)
"""
minimum valve-open time [s]; unstated in the paper
"""


class GridAxis12(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['spacecraft.thrusters.min_pulse_s'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value9], Field(max_length=10000, min_length=1, title='Values')
    ]


Value10 = TypeAliasType(
    "Value10", Annotated[float, Field(gt=0.0, le=10000.0, title='Isp S')]
)
"""
specific impulse [s]; unstated in the paper
"""


class GridAxis13(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['spacecraft.thrusters.isp_s'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value10], Field(max_length=10000, min_length=1, title='Values')
    ]


Value11Item = TypeAliasType("Value11Item", Annotated[float, Field(gt=0.0)])


Value11 = TypeAliasType(
    "Value11",
    Annotated[
        tuple[Value11Item, Value11Item, Value11Item],
        Field(max_length=3, min_length=3, title='Moment Arm M'),
    ],
)
"""
distance between the two thrusters of each couple [m]; unstated in the paper
"""


class GridAxis14(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['spacecraft.thrusters.moment_arm_m'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value11], Field(max_length=10000, min_length=1, title='Values')
    ]


Value12Item = TypeAliasType("Value12Item", Annotated[float, Field(ge=-10.0, le=10.0)])


Value12 = TypeAliasType(
    "Value12",
    Annotated[
        tuple[Value12Item, Value12Item, Value12Item],
        Field(max_length=3, min_length=3, title='Misalignment Deg'),
    ],
)
"""
small tilt of each couple's torque axis, within ±10 [deg]: x toward y, y toward z, z toward x
"""


class GridAxis15(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['spacecraft.thrusters.misalignment_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value12], Field(max_length=10000, min_length=1, title='Values')
    ]


Value13Item = TypeAliasType("Value13Item", Annotated[float, Field(ge=-0.9, le=1.0)])


Value13 = TypeAliasType(
    "Value13",
    Annotated[
        tuple[Value13Item, Value13Item, Value13Item],
        Field(max_length=3, min_length=3, title='Torque Scale Error'),
    ],
)
"""
fractional torque error per axis, within [-0.9, 1] (0.05 = 5 % high) [-]
"""


class GridAxis16(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['spacecraft.thrusters.torque_scale_error'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value13], Field(max_length=10000, min_length=1, title='Values')
    ]


Value14 = TypeAliasType(
    "Value14", Annotated[float, Field(gt=0.0, le=1000000.0, title='Propellant Kg')]
)
"""
propellant load [kg]
"""


class GridAxis17(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['spacecraft.propellant_kg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value14], Field(max_length=10000, min_length=1, title='Values')
    ]


Value15 = TypeAliasType(
    "Value15", Annotated[float, Field(gt=0.0, le=100000000.0, title='Altitude M')]
)
"""
circular altitude [m]; 200 nmi
"""


class GridAxis19(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['orbit.altitude_m'], Field(max_length=300, min_length=1, title='Path')
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value15], Field(max_length=10000, min_length=1, title='Values')
    ]


Value16 = TypeAliasType(
    "Value16", Annotated[float, Field(ge=0.0, le=180.0, title='Inclination Deg')]
)
"""
inclination xi [deg]
"""


class GridAxis20(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['orbit.inclination_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value16], Field(max_length=10000, min_length=1, title='Values')
    ]


Value17 = TypeAliasType(
    "Value17", Annotated[float, Field(ge=-360.0, le=360.0, title='Node Deg')]
)
"""
nodal regression angle beta at t = 0, from the autumnal equinox [deg]
"""


class GridAxis21(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['orbit.node_deg'], Field(max_length=300, min_length=1, title='Path')
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value17], Field(max_length=10000, min_length=1, title='Values')
    ]


Value18 = TypeAliasType(
    "Value18", Annotated[float, Field(ge=-360.0, le=360.0, title='Arg Latitude Deg')]
)
"""
orbit position alpha from the ascending node at t = 0 [deg]
"""


class GridAxis22(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['orbit.arg_latitude_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value18], Field(max_length=10000, min_length=1, title='Values')
    ]


Value19 = TypeAliasType(
    "Value19", Annotated[float, Field(ge=-360.0, le=360.0, title='Sun Angle Deg')]
)
"""
Sun ecliptic angle theta_s from the autumnal equinox at t = 0 [deg]
"""


class GridAxis23(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['orbit.sun_angle_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value19], Field(max_length=10000, min_length=1, title='Values')
    ]


class GridAxis24(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['orbit.j2_regression'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[list[bool], Field(max_length=10000, min_length=1, title='Values')]


class GridAxis25(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['orbit.sun_motion'], Field(max_length=300, min_length=1, title='Path')
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[list[bool], Field(max_length=10000, min_length=1, title='Values')]


Value20 = TypeAliasType(
    "Value20", Annotated[float, Field(ge=0.0, le=90.0, title='Obliquity Deg')]
)
"""
ecliptic obliquity gamma [deg]; 23°27'
"""


class GridAxis26(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['orbit.obliquity_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value20], Field(max_length=10000, min_length=1, title='Values')
    ]


Value21 = TypeAliasType(
    "Value21", Annotated[float, Field(ge=-360.0, le=360.0, title='Pitch Deg')]
)
"""
theta about y_i at t = 0 (Eq. 2) [deg]
"""


class GridAxis28(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['initial.pitch_deg'], Field(max_length=300, min_length=1, title='Path')
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value21], Field(max_length=10000, min_length=1, title='Values')
    ]


Value22 = TypeAliasType(
    "Value22", Annotated[float, Field(ge=-90.0, le=90.0, title='Roll Deg')]
)
"""
phi about x_i' at t = 0 [deg]
"""


class GridAxis29(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['initial.roll_deg'], Field(max_length=300, min_length=1, title='Path')
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value22], Field(max_length=10000, min_length=1, title='Values')
    ]


Value23 = TypeAliasType(
    "Value23", Annotated[float, Field(ge=-360.0, le=360.0, title='Yaw Deg')]
)
"""
psi about z_b at t = 0 [deg]
"""


class GridAxis30(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['initial.yaw_deg'], Field(max_length=300, min_length=1, title='Path')
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value23], Field(max_length=10000, min_length=1, title='Values')
    ]


Value24 = TypeAliasType(
    "Value24", Annotated[float, Field(ge=-60.0, le=60.0, title='Spin Rate Rpm')]
)
"""
body rate about z_b at t = 0 [rpm]
"""


class GridAxis31(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['initial.spin_rate_rpm'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value24], Field(max_length=10000, min_length=1, title='Values')
    ]


Value25Item = TypeAliasType("Value25Item", Annotated[float, Field(ge=-360.0, le=360.0)])


Value25 = TypeAliasType(
    "Value25",
    Annotated[
        tuple[Value25Item, Value25Item],
        Field(max_length=2, min_length=2, title='Transverse Rates Deg S'),
    ],
)
"""
body rates about x_b and y_b at t = 0, within ±360 [deg/s]
"""


class GridAxis32(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['initial.transverse_rates_deg_s'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value25], Field(max_length=10000, min_length=1, title='Values')
    ]


Value26 = TypeAliasType(
    "Value26", Annotated[float, Field(gt=0.0, le=90.0, title='Fov Half Angle Deg')]
)
"""
half-angle of the fine sensors' view [deg]; unstated in the paper
"""


class GridAxis35(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['sensors.fine_sun.fov_half_angle_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value26], Field(max_length=10000, min_length=1, title='Values')
    ]


Value27 = TypeAliasType(
    "Value27", Annotated[float, Field(ge=0.0, le=10.0, title='Noise Deg')]
)
"""
1-sigma white noise per sample [deg]
"""


class GridAxis36(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['sensors.fine_sun.noise_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value27], Field(max_length=10000, min_length=1, title='Values')
    ]


Value28 = TypeAliasType(
    "Value28",
    Annotated[tuple[float, float], Field(max_length=2, min_length=2, title='Bias Deg')],
)
"""
bias of the x and y channels [deg]
"""


class GridAxis37(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['sensors.fine_sun.bias_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value28], Field(max_length=10000, min_length=1, title='Values')
    ]


Value29 = TypeAliasType(
    "Value29", Annotated[float, Field(ge=0.0, le=5.0, title='Quantization Deg')]
)
"""
output quantum [deg]; 0 = none
"""


class GridAxis38(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['sensors.fine_sun.quantization_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value29], Field(max_length=10000, min_length=1, title='Values')
    ]


Value30 = TypeAliasType(
    "Value30", Annotated[float, Field(ge=0.0, le=30.0, title='Noise Deg')]
)
"""
1-sigma direction noise [deg]
"""


class GridAxis40(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['sensors.coarse_sun.noise_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value30], Field(max_length=10000, min_length=1, title='Values')
    ]


Value31 = TypeAliasType(
    "Value31", Annotated[float, Field(gt=0.0, le=90.0, title='Handover Deg')]
)
"""
errors below this angle switch to the fine sensors [deg]; unstated in the paper
"""


class GridAxis41(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['sensors.coarse_sun.handover_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value31], Field(max_length=10000, min_length=1, title='Values')
    ]


Value32 = TypeAliasType(
    "Value32", Annotated[float, Field(ge=0.0, le=10.0, title='Noise Deg S')]
)
"""
1-sigma white noise per sample [deg/s]
"""


class GridAxis43(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['sensors.gyros.noise_deg_s'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value32], Field(max_length=10000, min_length=1, title='Values')
    ]


Value33 = TypeAliasType(
    "Value33",
    Annotated[
        tuple[float, float, float],
        Field(max_length=3, min_length=3, title='Bias Deg S'),
    ],
)
"""
constant bias per axis [deg/s]
"""


class GridAxis44(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['sensors.gyros.bias_deg_s'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value33], Field(max_length=10000, min_length=1, title='Values')
    ]


Value34 = TypeAliasType(
    "Value34", Annotated[float, Field(ge=0.0, le=1.0, title='Drift Deg S Per Sqrt S')]
)
"""
bias random walk [deg/s/sqrt(s)]
"""


class GridAxis45(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['sensors.gyros.drift_deg_s_per_sqrt_s'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value34], Field(max_length=10000, min_length=1, title='Values')
    ]


Value35 = TypeAliasType(
    "Value35",
    Annotated[
        tuple[float, float, float],
        Field(max_length=3, min_length=3, title='Scale Factor Error'),
    ],
)
"""
fractional scale error per axis [-]
"""


class GridAxis46(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['sensors.gyros.scale_factor_error'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value35], Field(max_length=10000, min_length=1, title='Values')
    ]


Value36 = TypeAliasType(
    "Value36", Annotated[float, Field(ge=0.0, le=1.0, title='Quantization Deg S')]
)
"""
output quantum [deg/s]; 0 = none
"""


class GridAxis47(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['sensors.gyros.quantization_deg_s'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value36], Field(max_length=10000, min_length=1, title='Values')
    ]


Value37 = TypeAliasType(
    "Value37", Annotated[float, Field(ge=0.0001, le=10.0, title='Control Period S')]
)
"""
flight-software period while loops are closed [s]; unstated in the paper
"""


class GridAxis49(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.control_period_s'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value37], Field(max_length=10000, min_length=1, title='Values')
    ]


Value38 = TypeAliasType(
    "Value38", Annotated[float, Field(gt=0.0, le=45.0, title='Deadzone Deg')]
)
"""
modulator deadzone: on threshold [deg]
"""


class GridAxis52(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.acquisition.roll.deadzone_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value38], Field(max_length=10000, min_length=1, title='Values')
    ]


Value39 = TypeAliasType(
    "Value39", Annotated[float, Field(ge=0.0, le=100.0, title='Position Gain')]
)
"""
position gain Kp [deg/deg]
"""


class GridAxis53(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.acquisition.roll.position_gain'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value39], Field(max_length=10000, min_length=1, title='Values')
    ]


Value40 = TypeAliasType(
    "Value40", Annotated[float, Field(ge=0.0, le=100000.0, title='Rate Gain S')]
)
"""
rate gain KR [s] (deg of signal per deg/s)
"""


class GridAxis54(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.acquisition.roll.rate_gain_s'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value40], Field(max_length=10000, min_length=1, title='Values')
    ]


Value41 = TypeAliasType(
    "Value41", Annotated[float, Field(ge=0.0, lt=100.0, title='Hysteresis Pct')]
)
"""
modulator hysteresis: off threshold = deadzone x (1 - pct/100)
"""


class GridAxis55(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.acquisition.roll.hysteresis_pct'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value41], Field(max_length=10000, min_length=1, title='Values')
    ]


Values = TypeAliasType(
    "Values", Annotated[float, Field(gt=0.0, le=180.0, title='Error Limit Deg')]
)
"""
limit on the position error signal [deg]; None = no limit
"""


class GridAxis56(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.acquisition.roll.error_limit_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Values | None], Field(max_length=10000, min_length=1, title='Values')
    ]


Value42 = TypeAliasType(
    "Value42", Annotated[float, Field(gt=0.0, le=45.0, title='Deadzone Deg')]
)
"""
modulator deadzone: on threshold [deg]
"""


class GridAxis58(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.acquisition.pitch.deadzone_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value42], Field(max_length=10000, min_length=1, title='Values')
    ]


Value43 = TypeAliasType(
    "Value43", Annotated[float, Field(ge=0.0, le=100.0, title='Position Gain')]
)
"""
position gain Kp [deg/deg]
"""


class GridAxis59(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.acquisition.pitch.position_gain'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value43], Field(max_length=10000, min_length=1, title='Values')
    ]


Value44 = TypeAliasType(
    "Value44", Annotated[float, Field(ge=0.0, le=100000.0, title='Rate Gain S')]
)
"""
rate gain KR [s] (deg of signal per deg/s)
"""


class GridAxis60(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.acquisition.pitch.rate_gain_s'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value44], Field(max_length=10000, min_length=1, title='Values')
    ]


Value45 = TypeAliasType(
    "Value45", Annotated[float, Field(ge=0.0, lt=100.0, title='Hysteresis Pct')]
)
"""
modulator hysteresis: off threshold = deadzone x (1 - pct/100)
"""


class GridAxis61(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.acquisition.pitch.hysteresis_pct'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value45], Field(max_length=10000, min_length=1, title='Values')
    ]


class GridAxis62(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.acquisition.pitch.error_limit_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Values | None], Field(max_length=10000, min_length=1, title='Values')
    ]


Value46 = TypeAliasType(
    "Value46", Annotated[float, Field(gt=0.0, le=45.0, title='Deadzone Deg')]
)
"""
modulator deadzone: on threshold [deg]
"""


class GridAxis64(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.acquisition.yaw.deadzone_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value46], Field(max_length=10000, min_length=1, title='Values')
    ]


Value47 = TypeAliasType(
    "Value47", Annotated[float, Field(ge=0.0, le=100.0, title='Position Gain')]
)
"""
position gain Kp [deg/deg]
"""


class GridAxis65(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.acquisition.yaw.position_gain'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value47], Field(max_length=10000, min_length=1, title='Values')
    ]


Value48 = TypeAliasType(
    "Value48", Annotated[float, Field(ge=0.0, le=100000.0, title='Rate Gain S')]
)
"""
rate gain KR [s] (deg of signal per deg/s)
"""


class GridAxis66(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.acquisition.yaw.rate_gain_s'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value48], Field(max_length=10000, min_length=1, title='Values')
    ]


Value49 = TypeAliasType(
    "Value49", Annotated[float, Field(ge=0.0, lt=100.0, title='Hysteresis Pct')]
)
"""
modulator hysteresis: off threshold = deadzone x (1 - pct/100)
"""


class GridAxis67(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.acquisition.yaw.hysteresis_pct'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value49], Field(max_length=10000, min_length=1, title='Values')
    ]


class GridAxis68(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.acquisition.yaw.error_limit_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Values | None], Field(max_length=10000, min_length=1, title='Values')
    ]


Value50 = TypeAliasType(
    "Value50", Annotated[float, Field(gt=0.0, le=45.0, title='Complete Error Deg')]
)
"""
acquisition is complete when the error stays below this [deg]
"""


class GridAxis69(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.acquisition.complete_error_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value50], Field(max_length=10000, min_length=1, title='Values')
    ]


Value51 = TypeAliasType(
    "Value51", Annotated[float, Field(ge=0.0, le=3600.0, title='Complete Hold S')]
)
"""
... for this long [s]
"""


class GridAxis70(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.acquisition.complete_hold_s'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value51], Field(max_length=10000, min_length=1, title='Values')
    ]


Value52 = TypeAliasType(
    "Value52", Annotated[float, Field(gt=0.0, le=45.0, title='Deadzone Deg')]
)
"""
modulator deadzone: on threshold [deg]
"""


class GridAxis73(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.scan.roll.deadzone_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value52], Field(max_length=10000, min_length=1, title='Values')
    ]


Value53 = TypeAliasType(
    "Value53", Annotated[float, Field(ge=0.0, le=100.0, title='Position Gain')]
)
"""
position gain Kp [deg/deg]
"""


class GridAxis74(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.scan.roll.position_gain'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value53], Field(max_length=10000, min_length=1, title='Values')
    ]


Value54 = TypeAliasType(
    "Value54", Annotated[float, Field(ge=0.0, le=100000.0, title='Rate Gain S')]
)
"""
rate gain KR [s] (deg of signal per deg/s)
"""


class GridAxis75(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.scan.roll.rate_gain_s'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value54], Field(max_length=10000, min_length=1, title='Values')
    ]


Value55 = TypeAliasType(
    "Value55", Annotated[float, Field(ge=0.0, lt=100.0, title='Hysteresis Pct')]
)
"""
modulator hysteresis: off threshold = deadzone x (1 - pct/100)
"""


class GridAxis76(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.scan.roll.hysteresis_pct'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value55], Field(max_length=10000, min_length=1, title='Values')
    ]


class GridAxis77(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.scan.roll.error_limit_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Values | None], Field(max_length=10000, min_length=1, title='Values')
    ]


Value56 = TypeAliasType(
    "Value56", Annotated[float, Field(gt=0.0, le=45.0, title='Deadzone Deg')]
)
"""
modulator deadzone: on threshold [deg]
"""


class GridAxis79(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.scan.pitch.deadzone_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value56], Field(max_length=10000, min_length=1, title='Values')
    ]


Value57 = TypeAliasType(
    "Value57", Annotated[float, Field(ge=0.0, le=100.0, title='Position Gain')]
)
"""
position gain Kp [deg/deg]
"""


class GridAxis80(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.scan.pitch.position_gain'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value57], Field(max_length=10000, min_length=1, title='Values')
    ]


Value58 = TypeAliasType(
    "Value58", Annotated[float, Field(ge=0.0, le=100000.0, title='Rate Gain S')]
)
"""
rate gain KR [s] (deg of signal per deg/s)
"""


class GridAxis81(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.scan.pitch.rate_gain_s'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value58], Field(max_length=10000, min_length=1, title='Values')
    ]


Value59 = TypeAliasType(
    "Value59", Annotated[float, Field(ge=0.0, lt=100.0, title='Hysteresis Pct')]
)
"""
modulator hysteresis: off threshold = deadzone x (1 - pct/100)
"""


class GridAxis82(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.scan.pitch.hysteresis_pct'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value59], Field(max_length=10000, min_length=1, title='Values')
    ]


class GridAxis83(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.scan.pitch.error_limit_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Values | None], Field(max_length=10000, min_length=1, title='Values')
    ]


Value60 = TypeAliasType(
    "Value60", Annotated[float, Field(gt=0.0, le=45.0, title='Deadzone Deg')]
)
"""
modulator deadzone: on threshold [deg]
"""


class GridAxis85(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.scan.yaw.deadzone_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value60], Field(max_length=10000, min_length=1, title='Values')
    ]


Value61 = TypeAliasType(
    "Value61", Annotated[float, Field(ge=0.0, le=100.0, title='Position Gain')]
)
"""
position gain Kp [deg/deg]
"""


class GridAxis86(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.scan.yaw.position_gain'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value61], Field(max_length=10000, min_length=1, title='Values')
    ]


Value62 = TypeAliasType(
    "Value62", Annotated[float, Field(ge=0.0, le=100000.0, title='Rate Gain S')]
)
"""
rate gain KR [s] (deg of signal per deg/s)
"""


class GridAxis87(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.scan.yaw.rate_gain_s'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value62], Field(max_length=10000, min_length=1, title='Values')
    ]


Value63 = TypeAliasType(
    "Value63", Annotated[float, Field(ge=0.0, lt=100.0, title='Hysteresis Pct')]
)
"""
modulator hysteresis: off threshold = deadzone x (1 - pct/100)
"""


class GridAxis88(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.scan.yaw.hysteresis_pct'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value63], Field(max_length=10000, min_length=1, title='Values')
    ]


class GridAxis89(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.scan.yaw.error_limit_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Values | None], Field(max_length=10000, min_length=1, title='Values')
    ]


Value64 = TypeAliasType(
    "Value64", Annotated[int, Field(ge=1, le=1000, title='Revs Per Orbit')]
)
"""
spin reference: whole spacecraft revolutions per orbit
"""


class GridAxis90(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.scan.revs_per_orbit'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value64], Field(max_length=10000, min_length=1, title='Values')
    ]


Value65 = TypeAliasType(
    "Value65", Annotated[float, Field(gt=0.0, le=3600.0, title='Control Interval S')]
)
"""
length of each control interval [s]
"""


class GridAxis91(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.scan.control_interval_s'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value65], Field(max_length=10000, min_length=1, title='Values')
    ]


Value66 = TypeAliasType(
    "Value66", Annotated[float, Field(ge=0.0, lt=180.0, title='Arm Delay Deg')]
)
"""
first arming point after sunrise, in orbit angle [deg]; the second is 180 deg later; unstated in the paper
"""


class GridAxis92(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.scan.arm_delay_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value66], Field(max_length=10000, min_length=1, title='Values')
    ]


Value67 = TypeAliasType(
    "Value67",
    Annotated[float, Field(gt=0.0, le=10.0, title='Zero Crossing Tolerance Deg')],
)
"""
an interval starts when |delta_y| is below this [deg]
"""


class GridAxis93(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.scan.zero_crossing_tolerance_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value67], Field(max_length=10000, min_length=1, title='Values')
    ]


Value68 = TypeAliasType(
    "Value68", Annotated[float, Field(ge=0.0, le=30.0, title='Offset Deg')]
)
"""
angle from the Sun line (at most 30) [deg]
"""


class GridAxis95(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.offset.offset_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value68], Field(max_length=10000, min_length=1, title='Values')
    ]


Value69 = TypeAliasType(
    "Value69", Annotated[float, Field(ge=-360.0, le=360.0, title='Azimuth Deg')]
)
"""
direction of the offset, from x_i toward y_i in the x_i-y_i plane [deg]
"""


class GridAxis96(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.offset.azimuth_deg'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value69], Field(max_length=10000, min_length=1, title='Values')
    ]


class GridAxis98(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['schedule.initial_mode'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Literal['free', 'acquisition', 'celestial_scan', 'offset_scan']],
        Field(max_length=10000, min_length=1, title='Values'),
    ]


Value70 = TypeAliasType(
    "Value70",
    Annotated[
        list[
            Annotated[
                ModeCommand | OffsetCommand | GainCommand | GroundUpdateCommand,
                Field(discriminator='command'),
            ]
        ],
        Field(max_length=10000, title='Commands'),
    ],
)


class GridAxis99(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['schedule.commands'], Field(max_length=300, min_length=1, title='Path')
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value70], Field(max_length=10000, min_length=1, title='Values')
    ]


class GridAxis100(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['schedule.auto_scan_after_acquisition'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[list[bool], Field(max_length=10000, min_length=1, title='Values')]


Value71 = TypeAliasType(
    "Value71", Annotated[float, Field(ge=0.001, le=3600.0, title='Sample Interval S')]
)
"""
telemetry sample interval [s]
"""


class GridAxis102(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['telemetry.sample_interval_s'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[Value71], Field(max_length=10000, min_length=1, title='Values')
    ]


class GridAxis103(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['telemetry.channels'], Field(max_length=300, min_length=1, title='Path')
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[
            list[
                Literal[
                    't',
                    'mode',
                    'q0',
                    'q1',
                    'q2',
                    'q3',
                    'theta',
                    'phi',
                    'psi',
                    'delta_x',
                    'delta_y',
                    'error',
                    'ref_error',
                    'omega_x',
                    'omega_y',
                    'omega_z',
                    'spin_rate_error',
                    'mu_x',
                    'mu_y',
                    'sun_valid',
                    'gyro_x',
                    'gyro_y',
                    'gyro_z',
                    'err_x',
                    'err_y',
                    'psi1',
                    'thr_x',
                    'thr_y',
                    'thr_z',
                    'torque_gg_x',
                    'torque_gg_y',
                    'torque_gg_z',
                    'h_x',
                    'h_y',
                    'h_z',
                    'impulse',
                    'propellant',
                    'in_eclipse',
                    'control_active',
                ]
            ]
            | None
        ],
        Field(max_length=10000, min_length=1, title='Values'),
    ]


class MonteCarlo(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    count: Annotated[int, Field(ge=1, le=100000, title='Count')]
    """
    number of members
    """
    seed: Annotated[int, Field(ge=0, le=9223372036854775807, title='Seed')] = 0
    """
    sweep seed; member i draws from (seed, i)
    """
    dispersions: Annotated[
        list[Dispersion1 | Dispersion2],
        Field(max_length=200, min_length=1, title='Dispersions'),
    ]


class SweepCreate1(SpinaxisModel):
    grid: Any
    monte_carlo: Annotated[None, Field(None)] = None


class SweepCreate2(SpinaxisModel):
    monte_carlo: Any
    grid: Annotated[None, Field(None)] = None


class PartialThrusters(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    torque_nm: Annotated[
        tuple[TorqueNmItem, TorqueNmItem, TorqueNmItem], Field(title='Torque Nm')
    ] = [10.168634612485503, 30.505903837456508, 30.505903837456508]
    """
    couple torque about x_b, y_b, z_b [N·m]; paper: 7.5, 22.5, 22.5 ft·lb
    """
    min_pulse_s: Annotated[float, Field(ge=0.0, le=10.0, title='Min Pulse S')] = 0.02
    """
    minimum valve-open time [s]; unstated in the paper
    """
    isp_s: Annotated[float, Field(gt=0.0, le=10000.0, title='Isp S')] = 220.0
    """
    specific impulse [s]; unstated in the paper
    """
    moment_arm_m: Annotated[
        tuple[MomentArmMItem, MomentArmMItem, MomentArmMItem],
        Field(title='Moment Arm M'),
    ] = [2.0, 4.0, 4.0]
    """
    distance between the two thrusters of each couple [m]; unstated in the paper
    """
    misalignment_deg: Annotated[
        tuple[MisalignmentDegItem, MisalignmentDegItem, MisalignmentDegItem],
        Field(title='Misalignment Deg'),
    ] = [0.0, 0.0, 0.0]
    """
    small tilt of each couple's torque axis, within ±10 [deg]: x toward y, y toward z, z toward x
    """
    torque_scale_error: Annotated[
        tuple[TorqueScaleErrorItem, TorqueScaleErrorItem, TorqueScaleErrorItem],
        Field(title='Torque Scale Error'),
    ] = [0.0, 0.0, 0.0]
    """
    fractional torque error per axis, within [-0.9, 1] (0.05 = 5 % high) [-]
    """


class PartialOrbit(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    altitude_m: Annotated[float, Field(gt=0.0, le=100000000.0, title='Altitude M')] = (
        370400.0
    )
    """
    circular altitude [m]; 200 nmi
    """
    inclination_deg: Annotated[
        float, Field(ge=0.0, le=180.0, title='Inclination Deg')
    ] = 28.5
    """
    inclination xi [deg]
    """
    node_deg: Annotated[float, Field(ge=-360.0, le=360.0, title='Node Deg')] = 0.0
    """
    nodal regression angle beta at t = 0, from the autumnal equinox [deg]
    """
    arg_latitude_deg: Annotated[
        float, Field(ge=-360.0, le=360.0, title='Arg Latitude Deg')
    ] = 0.0
    """
    orbit position alpha from the ascending node at t = 0 [deg]
    """
    sun_angle_deg: Annotated[
        float, Field(ge=-360.0, le=360.0, title='Sun Angle Deg')
    ] = 0.0
    """
    Sun ecliptic angle theta_s from the autumnal equinox at t = 0 [deg]
    """
    j2_regression: Annotated[bool, Field(title='J2 Regression')] = True
    """
    include J2 nodal regression of the orbit
    """
    sun_motion: Annotated[bool, Field(title='Sun Motion')] = True
    """
    include the Sun's apparent motion (~0.9856 deg/day)
    """
    obliquity_deg: Annotated[float, Field(ge=0.0, le=90.0, title='Obliquity Deg')] = (
        23.45
    )
    """
    ecliptic obliquity gamma [deg]; 23°27'
    """


class PartialInitialState(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    pitch_deg: Annotated[float, Field(ge=-360.0, le=360.0, title='Pitch Deg')] = 0.0
    """
    theta about y_i at t = 0 (Eq. 2) [deg]
    """
    roll_deg: Annotated[float, Field(ge=-90.0, le=90.0, title='Roll Deg')] = 0.0
    """
    phi about x_i' at t = 0 [deg]
    """
    yaw_deg: Annotated[float, Field(ge=-360.0, le=360.0, title='Yaw Deg')] = 0.0
    """
    psi about z_b at t = 0 [deg]
    """
    spin_rate_rpm: Annotated[float, Field(ge=-60.0, le=60.0, title='Spin Rate Rpm')] = (
        0.109
    )
    """
    body rate about z_b at t = 0 [rpm]
    """
    transverse_rates_deg_s: Annotated[
        tuple[TransverseRatesDeg, TransverseRatesDeg],
        Field(title='Transverse Rates Deg S'),
    ] = [0.0, 0.0]
    """
    body rates about x_b and y_b at t = 0, within ±360 [deg/s]
    """


class PartialFineSunSensor(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    fov_half_angle_deg: Annotated[
        float, Field(gt=0.0, le=90.0, title='Fov Half Angle Deg')
    ] = 32.0
    """
    half-angle of the fine sensors' view [deg]; unstated in the paper
    """
    noise_deg: Annotated[float, Field(ge=0.0, le=10.0, title='Noise Deg')] = 0.0
    """
    1-sigma white noise per sample [deg]
    """
    bias_deg: Annotated[tuple[float, float], Field(title='Bias Deg')] = [0.0, 0.0]
    """
    bias of the x and y channels [deg]
    """
    quantization_deg: Annotated[
        float, Field(ge=0.0, le=5.0, title='Quantization Deg')
    ] = 0.0
    """
    output quantum [deg]; 0 = none
    """


class PartialCoarseSunSensor(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    noise_deg: Annotated[float, Field(ge=0.0, le=30.0, title='Noise Deg')] = 0.0
    """
    1-sigma direction noise [deg]
    """
    handover_deg: Annotated[float, Field(gt=0.0, le=90.0, title='Handover Deg')] = 20.0
    """
    errors below this angle switch to the fine sensors [deg]; unstated in the paper
    """


class PartialRateGyros(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    noise_deg_s: Annotated[float, Field(ge=0.0, le=10.0, title='Noise Deg S')] = 0.0
    """
    1-sigma white noise per sample [deg/s]
    """
    bias_deg_s: Annotated[tuple[float, float, float], Field(title='Bias Deg S')] = [
        0.0,
        0.0,
        0.0,
    ]
    """
    constant bias per axis [deg/s]
    """
    drift_deg_s_per_sqrt_s: Annotated[
        float, Field(ge=0.0, le=1.0, title='Drift Deg S Per Sqrt S')
    ] = 0.0
    """
    bias random walk [deg/s/sqrt(s)]
    """
    scale_factor_error: Annotated[
        tuple[float, float, float], Field(title='Scale Factor Error')
    ] = [0.0, 0.0, 0.0]
    """
    fractional scale error per axis [-]
    """
    quantization_deg_s: Annotated[
        float, Field(ge=0.0, le=1.0, title='Quantization Deg S')
    ] = 0.0
    """
    output quantum [deg/s]; 0 = none
    """


class PartialAxisLaw(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    deadzone_deg: Annotated[
        float | None, Field(gt=0.0, le=45.0, title='Deadzone Deg')
    ] = None
    """
    modulator deadzone: on threshold [deg]
    """
    position_gain: Annotated[
        float | None, Field(ge=0.0, le=100.0, title='Position Gain')
    ] = None
    """
    position gain Kp [deg/deg]
    """
    rate_gain_s: Annotated[
        float | None, Field(ge=0.0, le=100000.0, title='Rate Gain S')
    ] = None
    """
    rate gain KR [s] (deg of signal per deg/s)
    """
    hysteresis_pct: Annotated[
        float | None, Field(ge=0.0, lt=100.0, title='Hysteresis Pct')
    ] = None
    """
    modulator hysteresis: off threshold = deadzone x (1 - pct/100)
    """
    error_limit_deg: Annotated[ErrorLimitDeg | None, Field(title='Error Limit Deg')] = (
        None
    )
    """
    limit on the position error signal [deg]; None = no limit
    """


class PartialScanParams(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    roll: PartialAxisLaw | None = None
    pitch: PartialAxisLaw | None = None
    yaw: PartialAxisLaw | None = None
    revs_per_orbit: Annotated[int, Field(ge=1, le=1000, title='Revs Per Orbit')] = 10
    """
    spin reference: whole spacecraft revolutions per orbit
    """
    control_interval_s: Annotated[
        float, Field(gt=0.0, le=3600.0, title='Control Interval S')
    ] = 200.0
    """
    length of each control interval [s]
    """
    arm_delay_deg: Annotated[float, Field(ge=0.0, lt=180.0, title='Arm Delay Deg')] = (
        10.0
    )
    """
    first arming point after sunrise, in orbit angle [deg]; the second is 180 deg later; unstated in the paper
    """
    zero_crossing_tolerance_deg: Annotated[
        float, Field(gt=0.0, le=10.0, title='Zero Crossing Tolerance Deg')
    ] = 0.5
    """
    an interval starts when |delta_y| is below this [deg]
    """


class PartialOffsetParams(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    offset_deg: Annotated[float, Field(ge=0.0, le=30.0, title='Offset Deg')] = 30.0
    """
    angle from the Sun line (at most 30) [deg]
    """
    azimuth_deg: Annotated[float, Field(ge=-360.0, le=360.0, title='Azimuth Deg')] = (
        90.0
    )
    """
    direction of the offset, from x_i toward y_i in the x_i-y_i plane [deg]
    """


class PartialSchedule(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    initial_mode: Annotated[
        Literal['free', 'acquisition', 'celestial_scan', 'offset_scan'],
        Field(title='Initial Mode'),
    ] = 'free'
    commands: Annotated[
        list[
            Annotated[
                ModeCommand | OffsetCommand | GainCommand | GroundUpdateCommand,
                Field(discriminator='command'),
            ]
        ]
        | None,
        Field(max_length=10000, title='Commands'),
    ] = None
    auto_scan_after_acquisition: Annotated[
        bool, Field(title='Auto Scan After Acquisition')
    ] = True
    """
    switch from acquisition to celestial scan once acquisition is complete
    """


class PartialTelemetrySettings(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    sample_interval_s: Annotated[
        float, Field(ge=0.001, le=3600.0, title='Sample Interval S')
    ] = 1.0
    """
    telemetry sample interval [s]
    """
    channels: Annotated[
        list[
            Literal[
                't',
                'mode',
                'q0',
                'q1',
                'q2',
                'q3',
                'theta',
                'phi',
                'psi',
                'delta_x',
                'delta_y',
                'error',
                'ref_error',
                'omega_x',
                'omega_y',
                'omega_z',
                'spin_rate_error',
                'mu_x',
                'mu_y',
                'sun_valid',
                'gyro_x',
                'gyro_y',
                'gyro_z',
                'err_x',
                'err_y',
                'psi1',
                'thr_x',
                'thr_y',
                'thr_z',
                'torque_gg_x',
                'torque_gg_y',
                'torque_gg_z',
                'h_x',
                'h_y',
                'h_z',
                'impulse',
                'propellant',
                'in_eclipse',
                'control_active',
            ]
        ]
        | None,
        Field(title='Channels'),
    ] = None
    """
    channels to keep (t is always kept); null = all
    """


SpacecraftInertiaKgM2Item = TypeAliasType(
    "SpacecraftInertiaKgM2Item", Annotated[float, Field(gt=0.0, le=1000000000000.0)]
)


SpacecraftProductsKgM2Item = TypeAliasType(
    "SpacecraftProductsKgM2Item",
    Annotated[float, Field(ge=-1000000000000.0, le=1000000000000.0)],
)


SpacecraftThrustersTorqueNmItem = TypeAliasType(
    "SpacecraftThrustersTorqueNmItem", Annotated[float, Field(gt=0.0)]
)


SpacecraftThrustersMomentArmMItem = TypeAliasType(
    "SpacecraftThrustersMomentArmMItem", Annotated[float, Field(gt=0.0)]
)


SpacecraftThrustersMisalignmentDegItem = TypeAliasType(
    "SpacecraftThrustersMisalignmentDegItem", Annotated[float, Field(ge=-10.0, le=10.0)]
)


SpacecraftThrustersTorqueScaleErrorItem = TypeAliasType(
    "SpacecraftThrustersTorqueScaleErrorItem", Annotated[float, Field(ge=-0.9, le=1.0)]
)


InitialTransverseRatesDeg = TypeAliasType(
    "InitialTransverseRatesDeg", Annotated[float, Field(ge=-360.0, le=360.0)]
)


ControlAcquisitionRollErrorLimitDeg = TypeAliasType(
    "ControlAcquisitionRollErrorLimitDeg",
    Annotated[float, Field(gt=0.0, le=180.0, title='Error Limit Deg')],
)
"""
limit on the position error signal [deg]; None = no limit
"""


ControlAcquisitionPitchErrorLimitDeg = TypeAliasType(
    "ControlAcquisitionPitchErrorLimitDeg",
    Annotated[float, Field(gt=0.0, le=180.0, title='Error Limit Deg')],
)
"""
limit on the position error signal [deg]; None = no limit
"""


ControlAcquisitionYawErrorLimitDeg = TypeAliasType(
    "ControlAcquisitionYawErrorLimitDeg",
    Annotated[float, Field(gt=0.0, le=180.0, title='Error Limit Deg')],
)
"""
limit on the position error signal [deg]; None = no limit
"""


ControlScanRollErrorLimitDeg = TypeAliasType(
    "ControlScanRollErrorLimitDeg",
    Annotated[float, Field(gt=0.0, le=180.0, title='Error Limit Deg')],
)
"""
limit on the position error signal [deg]; None = no limit
"""


ControlScanPitchErrorLimitDeg = TypeAliasType(
    "ControlScanPitchErrorLimitDeg",
    Annotated[float, Field(gt=0.0, le=180.0, title='Error Limit Deg')],
)
"""
limit on the position error signal [deg]; None = no limit
"""


ControlScanYawErrorLimitDeg = TypeAliasType(
    "ControlScanYawErrorLimitDeg",
    Annotated[float, Field(gt=0.0, le=180.0, title='Error Limit Deg')],
)
"""
limit on the position error signal [deg]; None = no limit
"""


class AcquisitionParams(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    roll: AxisLaw | None = None
    pitch: AxisLaw | None = None
    yaw: AxisLaw | None = None
    complete_error_deg: Annotated[
        float, Field(gt=0.0, le=45.0, title='Complete Error Deg')
    ] = 1.0
    """
    acquisition is complete when the error stays below this [deg]
    """
    complete_hold_s: Annotated[
        float, Field(ge=0.0, le=3600.0, title='Complete Hold S')
    ] = 60.0
    """
    ... for this long [s]
    """


class ChannelCatalog(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    channels: Annotated[list[TelemetryChannel], Field(title='Channels')]


class Control(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    control_period_s: Annotated[
        float, Field(ge=0.0001, le=10.0, title='Control Period S')
    ] = 0.05
    """
    flight-software period while loops are closed [s]; unstated in the paper
    """
    acquisition: AcquisitionParams | None = None
    scan: ScanParams | None = None
    offset: OffsetParams | None = None


class Health(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    status: Annotated[Literal['ok', 'unavailable'], Field(title='Status')]
    checks: Annotated[dict[str, Any] | None, Field(title='Checks')] = None


class PresetList(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    presets: Annotated[list[PresetSummary], Field(title='Presets')]


class Problem(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    type: Annotated[str, Field(examples=['/problems/not-found'], title='Type')]
    title: Annotated[str, Field(title='Title')]
    status: Annotated[int | None, Field(title='Status')] = None
    """
    the HTTP status (absent in a run's `error`)
    """
    detail: Annotated[str | None, Field(title='Detail')] = None
    instance: Annotated[str | None, Field(title='Instance')] = None
    errors: Annotated[list[ValidationIssue] | None, Field(title='Errors')] = None
    """
    validation errors, one per field
    """


class RunEvents(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    run_id: Annotated[str, Field(title='Run Id')]
    events: Annotated[
        list[
            Annotated[
                ModeChangeEvent | ThrusterPulseEvent | OffsetChangeEvent | PlainEvent,
                Field(discriminator='type'),
            ]
        ],
        Field(title='Events'),
    ]
    next_page_token: Annotated[str, Field(title='Next Page Token')]
    """
    pass as page_token for the next page; empty at the end
    """


class Spacecraft(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    inertia_kg_m2: Annotated[
        tuple[InertiaKgM2Item, InertiaKgM2Item, InertiaKgM2Item],
        Field(title='Inertia Kg M2'),
    ]
    """
    moments of inertia Ixx, Iyy, Izz about the body axes [kg·m²], at most 1e12
    """
    products_kg_m2: Annotated[
        tuple[ProductsKgM2Item, ProductsKgM2Item, ProductsKgM2Item],
        Field(title='Products Kg M2'),
    ] = [0.0, 0.0, 0.0]
    """
    tensor elements Ixy, Ixz, Iyz [kg·m²] (the paper's vehicle is principal: zeros)
    """
    thrusters: Thrusters | None = None
    propellant_kg: Annotated[
        float, Field(gt=0.0, le=1000000.0, title='Propellant Kg')
    ] = 100.0
    """
    propellant load [kg]
    """


class Sweep(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    id: Annotated[str, Field(examples=['swp_01jf3v5k9q2w8x7y6z5a4b3c2d'], title='Id')]
    name: Annotated[str, Field(title='Name')]
    kind: Annotated[Literal['grid', 'monte_carlo'], Field(title='Kind')]
    seed: Annotated[int | None, Field(title='Seed')]
    """
    the Monte Carlo seed (null for a grid)
    """
    state: Annotated[
        Literal['queued', 'running', 'succeeded', 'failed', 'cancelled'],
        Field(title='State'),
    ]
    """
    `queued` until a member starts, `running` while members are queued or running; then `cancelled`
    (a cancel stopped members), `failed` when the sweep could not run: no member succeeded (every
    member failed), or `succeeded` when at least one member succeeded. A `succeeded` sweep can have
    failed members: `completed` and `failed` count them and `failures` says why.

    """
    count: Annotated[int, Field(ge=0, title='Count')]
    """
    members created (requested minus skipped)
    """
    completed: Annotated[int, Field(ge=0, title='Completed')]
    """
    members that succeeded
    """
    failed: Annotated[int, Field(ge=0, title='Failed')]
    """
    members that failed (see failures)
    """
    cancelled: Annotated[int, Field(ge=0, title='Cancelled')]
    queued: Annotated[int, Field(ge=0, title='Queued')]
    running: Annotated[int, Field(ge=0, title='Running')]
    skipped: Annotated[int, Field(ge=0, title='Skipped')] = 0
    """
    members left out at creation (invalid_members: skip)
    """
    progress: Annotated[float, Field(ge=0.0, le=1.0, title='Progress')]
    """
    finished members / count
    """
    invalid_members: Annotated[
        Literal['refuse', 'skip', 'redraw'], Field(title='Invalid Members')
    ] = 'refuse'
    created_at: Annotated[str, Field(title='Created At')]
    cancel_requested: Annotated[bool, Field(title='Cancel Requested')]
    failures: Annotated[list[FailureReason] | None, Field(title='Failures')] = None
    """
    why members failed, by problem type
    """
    skipped_members: Annotated[
        list[SkippedMember] | None, Field(title='Skipped Members')
    ] = None
    """
    the first 20 skipped
    """
    aggregates: Annotated[dict[str, MetricStats] | None, Field(title='Aggregates')] = (
        None
    )
    """
    per scalar metric (pulses.x, impulse_nms.y, ...) of the members that succeeded
    """
    links: SweepLinks


class SweepList(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    sweeps: Annotated[list[Sweep], Field(title='Sweeps')]
    """
    newest first, without aggregates
    """
    next_page_token: Annotated[str, Field(title='Next Page Token')]
    """
    pass as page_token for the next page; empty at the end
    """


class GridAxis10(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['spacecraft.thrusters'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[PartialThrusters], Field(max_length=10000, min_length=1, title='Values')
    ]


class GridAxis18(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[Literal['orbit'], Field(max_length=300, min_length=1, title='Path')]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[PartialOrbit], Field(max_length=10000, min_length=1, title='Values')
    ]


class GridAxis27(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['initial'], Field(max_length=300, min_length=1, title='Path')
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[PartialInitialState], Field(max_length=10000, min_length=1, title='Values')
    ]


class GridAxis34(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['sensors.fine_sun'], Field(max_length=300, min_length=1, title='Path')
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[PartialFineSunSensor],
        Field(max_length=10000, min_length=1, title='Values'),
    ]


class GridAxis39(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['sensors.coarse_sun'], Field(max_length=300, min_length=1, title='Path')
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[PartialCoarseSunSensor],
        Field(max_length=10000, min_length=1, title='Values'),
    ]


class GridAxis42(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['sensors.gyros'], Field(max_length=300, min_length=1, title='Path')
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[PartialRateGyros], Field(max_length=10000, min_length=1, title='Values')
    ]


class GridAxis51(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.acquisition.roll'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[PartialAxisLaw], Field(max_length=10000, min_length=1, title='Values')
    ]


class GridAxis57(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.acquisition.pitch'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[PartialAxisLaw], Field(max_length=10000, min_length=1, title='Values')
    ]


class GridAxis63(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.acquisition.yaw'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[PartialAxisLaw], Field(max_length=10000, min_length=1, title='Values')
    ]


class GridAxis71(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.scan'], Field(max_length=300, min_length=1, title='Path')
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[PartialScanParams], Field(max_length=10000, min_length=1, title='Values')
    ]


class GridAxis72(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.scan.roll'], Field(max_length=300, min_length=1, title='Path')
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[PartialAxisLaw], Field(max_length=10000, min_length=1, title='Values')
    ]


class GridAxis78(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.scan.pitch'], Field(max_length=300, min_length=1, title='Path')
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[PartialAxisLaw], Field(max_length=10000, min_length=1, title='Values')
    ]


class GridAxis84(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.scan.yaw'], Field(max_length=300, min_length=1, title='Path')
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[PartialAxisLaw], Field(max_length=10000, min_length=1, title='Values')
    ]


class GridAxis94(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.offset'], Field(max_length=300, min_length=1, title='Path')
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[PartialOffsetParams], Field(max_length=10000, min_length=1, title='Values')
    ]


class GridAxis97(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['schedule'], Field(max_length=300, min_length=1, title='Path')
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[PartialSchedule], Field(max_length=10000, min_length=1, title='Values')
    ]


class GridAxis101(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['telemetry'], Field(max_length=300, min_length=1, title='Path')
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[PartialTelemetrySettings],
        Field(max_length=10000, min_length=1, title='Values'),
    ]


class PartialSpacecraft(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    inertia_kg_m2: Annotated[
        tuple[InertiaKgM2Item, InertiaKgM2Item, InertiaKgM2Item] | None,
        Field(title='Inertia Kg M2'),
    ] = None
    """
    moments of inertia Ixx, Iyy, Izz about the body axes [kg·m²], at most 1e12
    """
    products_kg_m2: Annotated[
        tuple[ProductsKgM2Item, ProductsKgM2Item, ProductsKgM2Item],
        Field(title='Products Kg M2'),
    ] = [0.0, 0.0, 0.0]
    """
    tensor elements Ixy, Ixz, Iyz [kg·m²] (the paper's vehicle is principal: zeros)
    """
    thrusters: PartialThrusters | None = None
    propellant_kg: Annotated[
        float, Field(gt=0.0, le=1000000.0, title='Propellant Kg')
    ] = 100.0
    """
    propellant load [kg]
    """


class PartialSensors(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    fine_sun: PartialFineSunSensor | None = None
    coarse_sun: PartialCoarseSunSensor | None = None
    gyros: PartialRateGyros | None = None


class PartialAcquisitionParams(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    roll: PartialAxisLaw | None = None
    pitch: PartialAxisLaw | None = None
    yaw: PartialAxisLaw | None = None
    complete_error_deg: Annotated[
        float, Field(gt=0.0, le=45.0, title='Complete Error Deg')
    ] = 1.0
    """
    acquisition is complete when the error stays below this [deg]
    """
    complete_hold_s: Annotated[
        float, Field(ge=0.0, le=3600.0, title='Complete Hold S')
    ] = 60.0
    """
    ... for this long [s]
    """


class Scenario(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    name: Annotated[str, Field(max_length=200, min_length=1, title='Name')] = 'scenario'
    description: Annotated[str, Field(max_length=4000, title='Description')] = ''
    duration_s: Annotated[float, Field(gt=0.0, le=10000000.0, title='Duration S')]
    """
    simulated duration [s]
    """
    step_s: Annotated[float, Field(ge=0.001, le=60.0, title='Step S')] = 0.5
    """
    RK4 step while the loops are open [s]; a whole multiple of the control period
    """
    seed: Annotated[int, Field(ge=0, le=9223372036854776000, title='Seed')] = 0
    """
    random seed of every noise source
    """
    max_rate_deg_s: Annotated[
        float, Field(gt=0.0, le=10000.0, title='Max Rate Deg S')
    ] = 60.0
    """
    a body rate above this fails the run as diverged [deg/s]
    """
    spacecraft: Spacecraft
    orbit: Orbit | None = None
    initial: InitialState | None = None
    sensors: Sensors | None = None
    control: Control | None = None
    schedule: Schedule | None = None
    telemetry: TelemetrySettings | None = None


class ScenarioValidation(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    valid: Annotated[bool, Field(title='Valid')] = True
    scenario: Scenario
    """
    the fully resolved scenario (defaults filled in)
    """
    telemetry_samples: Annotated[int, Field(title='Telemetry Samples')]
    """
    time points the run would record
    """


class GridAxis7(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['spacecraft'], Field(max_length=300, min_length=1, title='Path')
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[PartialSpacecraft], Field(max_length=10000, min_length=1, title='Values')
    ]


class GridAxis33(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['sensors'], Field(max_length=300, min_length=1, title='Path')
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[PartialSensors], Field(max_length=10000, min_length=1, title='Values')
    ]


class GridAxis50(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control.acquisition'],
        Field(max_length=300, min_length=1, title='Path'),
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[PartialAcquisitionParams],
        Field(max_length=10000, min_length=1, title='Values'),
    ]


class PartialControl(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    control_period_s: Annotated[
        float, Field(ge=0.0001, le=10.0, title='Control Period S')
    ] = 0.05
    """
    flight-software period while loops are closed [s]; unstated in the paper
    """
    acquisition: PartialAcquisitionParams | None = None
    scan: PartialScanParams | None = None
    offset: PartialOffsetParams | None = None


class ScenarioOverrides(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    name: Annotated[str, Field(max_length=200, min_length=1, title='Name')] = 'scenario'
    description: Annotated[str, Field(max_length=4000, title='Description')] = ''
    duration_s: Annotated[
        float | None, Field(gt=0.0, le=10000000.0, title='Duration S')
    ] = None
    """
    simulated duration [s]
    """
    step_s: Annotated[float, Field(ge=0.001, le=60.0, title='Step S')] = 0.5
    """
    RK4 step while the loops are open [s]; a whole multiple of the control period
    """
    seed: Annotated[int, Field(ge=0, le=9223372036854775807, title='Seed')] = 0
    """
    random seed of every noise source
    """
    max_rate_deg_s: Annotated[
        float, Field(gt=0.0, le=10000.0, title='Max Rate Deg S')
    ] = 60.0
    """
    a body rate above this fails the run as diverged [deg/s]
    """
    spacecraft: PartialSpacecraft | None = None
    spacecraft_inertia_kg_m2: Annotated[
        tuple[
            SpacecraftInertiaKgM2Item,
            SpacecraftInertiaKgM2Item,
            SpacecraftInertiaKgM2Item,
        ]
        | None,
        Field(alias='spacecraft.inertia_kg_m2', title='Inertia Kg M2'),
    ] = None
    """
    moments of inertia Ixx, Iyy, Izz about the body axes [kg·m²], at most 1e12
    """
    spacecraft_products_kg_m2: Annotated[
        tuple[
            SpacecraftProductsKgM2Item,
            SpacecraftProductsKgM2Item,
            SpacecraftProductsKgM2Item,
        ],
        Field(alias='spacecraft.products_kg_m2', title='Products Kg M2'),
    ] = [0.0, 0.0, 0.0]
    """
    tensor elements Ixy, Ixz, Iyz [kg·m²] (the paper's vehicle is principal: zeros)
    """
    spacecraft_thrusters: Annotated[
        PartialThrusters | None, Field(alias='spacecraft.thrusters')
    ] = None
    spacecraft_thrusters_torque_nm: Annotated[
        tuple[
            SpacecraftThrustersTorqueNmItem,
            SpacecraftThrustersTorqueNmItem,
            SpacecraftThrustersTorqueNmItem,
        ],
        Field(alias='spacecraft.thrusters.torque_nm', title='Torque Nm'),
    ] = [10.168634612485503, 30.505903837456508, 30.505903837456508]
    """
    couple torque about x_b, y_b, z_b [N·m]; paper: 7.5, 22.5, 22.5 ft·lb
    """
    spacecraft_thrusters_min_pulse_s: Annotated[
        float,
        Field(
            alias='spacecraft.thrusters.min_pulse_s',
            ge=0.0,
            le=10.0,
            title='Min Pulse S',
        ),
    ] = 0.02
    """
    minimum valve-open time [s]; unstated in the paper
    """
    spacecraft_thrusters_isp_s: Annotated[
        float,
        Field(alias='spacecraft.thrusters.isp_s', gt=0.0, le=10000.0, title='Isp S'),
    ] = 220.0
    """
    specific impulse [s]; unstated in the paper
    """
    spacecraft_thrusters_moment_arm_m: Annotated[
        tuple[
            SpacecraftThrustersMomentArmMItem,
            SpacecraftThrustersMomentArmMItem,
            SpacecraftThrustersMomentArmMItem,
        ],
        Field(alias='spacecraft.thrusters.moment_arm_m', title='Moment Arm M'),
    ] = [2.0, 4.0, 4.0]
    """
    distance between the two thrusters of each couple [m]; unstated in the paper
    """
    spacecraft_thrusters_misalignment_deg: Annotated[
        tuple[
            SpacecraftThrustersMisalignmentDegItem,
            SpacecraftThrustersMisalignmentDegItem,
            SpacecraftThrustersMisalignmentDegItem,
        ],
        Field(alias='spacecraft.thrusters.misalignment_deg', title='Misalignment Deg'),
    ] = [0.0, 0.0, 0.0]
    """
    small tilt of each couple's torque axis, within ±10 [deg]: x toward y, y toward z, z toward x
    """
    spacecraft_thrusters_torque_scale_error: Annotated[
        tuple[
            SpacecraftThrustersTorqueScaleErrorItem,
            SpacecraftThrustersTorqueScaleErrorItem,
            SpacecraftThrustersTorqueScaleErrorItem,
        ],
        Field(
            alias='spacecraft.thrusters.torque_scale_error', title='Torque Scale Error'
        ),
    ] = [0.0, 0.0, 0.0]
    """
    fractional torque error per axis, within [-0.9, 1] (0.05 = 5 % high) [-]
    """
    spacecraft_propellant_kg: Annotated[
        float,
        Field(
            alias='spacecraft.propellant_kg',
            gt=0.0,
            le=1000000.0,
            title='Propellant Kg',
        ),
    ] = 100.0
    """
    propellant load [kg]
    """
    orbit: PartialOrbit | None = None
    orbit_altitude_m: Annotated[
        float,
        Field(alias='orbit.altitude_m', gt=0.0, le=100000000.0, title='Altitude M'),
    ] = 370400.0
    """
    circular altitude [m]; 200 nmi
    """
    orbit_inclination_deg: Annotated[
        float,
        Field(alias='orbit.inclination_deg', ge=0.0, le=180.0, title='Inclination Deg'),
    ] = 28.5
    """
    inclination xi [deg]
    """
    orbit_node_deg: Annotated[
        float, Field(alias='orbit.node_deg', ge=-360.0, le=360.0, title='Node Deg')
    ] = 0.0
    """
    nodal regression angle beta at t = 0, from the autumnal equinox [deg]
    """
    orbit_arg_latitude_deg: Annotated[
        float,
        Field(
            alias='orbit.arg_latitude_deg',
            ge=-360.0,
            le=360.0,
            title='Arg Latitude Deg',
        ),
    ] = 0.0
    """
    orbit position alpha from the ascending node at t = 0 [deg]
    """
    orbit_sun_angle_deg: Annotated[
        float,
        Field(alias='orbit.sun_angle_deg', ge=-360.0, le=360.0, title='Sun Angle Deg'),
    ] = 0.0
    """
    Sun ecliptic angle theta_s from the autumnal equinox at t = 0 [deg]
    """
    orbit_j2_regression: Annotated[
        bool, Field(alias='orbit.j2_regression', title='J2 Regression')
    ] = True
    """
    include J2 nodal regression of the orbit
    """
    orbit_sun_motion: Annotated[
        bool, Field(alias='orbit.sun_motion', title='Sun Motion')
    ] = True
    """
    include the Sun's apparent motion (~0.9856 deg/day)
    """
    orbit_obliquity_deg: Annotated[
        float,
        Field(alias='orbit.obliquity_deg', ge=0.0, le=90.0, title='Obliquity Deg'),
    ] = 23.45
    """
    ecliptic obliquity gamma [deg]; 23°27'
    """
    initial: PartialInitialState | None = None
    initial_pitch_deg: Annotated[
        float, Field(alias='initial.pitch_deg', ge=-360.0, le=360.0, title='Pitch Deg')
    ] = 0.0
    """
    theta about y_i at t = 0 (Eq. 2) [deg]
    """
    initial_roll_deg: Annotated[
        float, Field(alias='initial.roll_deg', ge=-90.0, le=90.0, title='Roll Deg')
    ] = 0.0
    """
    phi about x_i' at t = 0 [deg]
    """
    initial_yaw_deg: Annotated[
        float, Field(alias='initial.yaw_deg', ge=-360.0, le=360.0, title='Yaw Deg')
    ] = 0.0
    """
    psi about z_b at t = 0 [deg]
    """
    initial_spin_rate_rpm: Annotated[
        float,
        Field(alias='initial.spin_rate_rpm', ge=-60.0, le=60.0, title='Spin Rate Rpm'),
    ] = 0.109
    """
    body rate about z_b at t = 0 [rpm]
    """
    initial_transverse_rates_deg_s: Annotated[
        tuple[InitialTransverseRatesDeg, InitialTransverseRatesDeg],
        Field(alias='initial.transverse_rates_deg_s', title='Transverse Rates Deg S'),
    ] = [0.0, 0.0]
    """
    body rates about x_b and y_b at t = 0, within ±360 [deg/s]
    """
    sensors: PartialSensors | None = None
    sensors_fine_sun: Annotated[
        PartialFineSunSensor | None, Field(alias='sensors.fine_sun')
    ] = None
    sensors_fine_sun_fov_half_angle_deg: Annotated[
        float,
        Field(
            alias='sensors.fine_sun.fov_half_angle_deg',
            gt=0.0,
            le=90.0,
            title='Fov Half Angle Deg',
        ),
    ] = 32.0
    """
    half-angle of the fine sensors' view [deg]; unstated in the paper
    """
    sensors_fine_sun_noise_deg: Annotated[
        float,
        Field(alias='sensors.fine_sun.noise_deg', ge=0.0, le=10.0, title='Noise Deg'),
    ] = 0.0
    """
    1-sigma white noise per sample [deg]
    """
    sensors_fine_sun_bias_deg: Annotated[
        tuple[float, float], Field(alias='sensors.fine_sun.bias_deg', title='Bias Deg')
    ] = [0.0, 0.0]
    """
    bias of the x and y channels [deg]
    """
    sensors_fine_sun_quantization_deg: Annotated[
        float,
        Field(
            alias='sensors.fine_sun.quantization_deg',
            ge=0.0,
            le=5.0,
            title='Quantization Deg',
        ),
    ] = 0.0
    """
    output quantum [deg]; 0 = none
    """
    sensors_coarse_sun: Annotated[
        PartialCoarseSunSensor | None, Field(alias='sensors.coarse_sun')
    ] = None
    sensors_coarse_sun_noise_deg: Annotated[
        float,
        Field(alias='sensors.coarse_sun.noise_deg', ge=0.0, le=30.0, title='Noise Deg'),
    ] = 0.0
    """
    1-sigma direction noise [deg]
    """
    sensors_coarse_sun_handover_deg: Annotated[
        float,
        Field(
            alias='sensors.coarse_sun.handover_deg',
            gt=0.0,
            le=90.0,
            title='Handover Deg',
        ),
    ] = 20.0
    """
    errors below this angle switch to the fine sensors [deg]; unstated in the paper
    """
    sensors_gyros: Annotated[PartialRateGyros | None, Field(alias='sensors.gyros')] = (
        None
    )
    sensors_gyros_noise_deg_s: Annotated[
        float,
        Field(alias='sensors.gyros.noise_deg_s', ge=0.0, le=10.0, title='Noise Deg S'),
    ] = 0.0
    """
    1-sigma white noise per sample [deg/s]
    """
    sensors_gyros_bias_deg_s: Annotated[
        tuple[float, float, float],
        Field(alias='sensors.gyros.bias_deg_s', title='Bias Deg S'),
    ] = [0.0, 0.0, 0.0]
    """
    constant bias per axis [deg/s]
    """
    sensors_gyros_drift_deg_s_per_sqrt_s: Annotated[
        float,
        Field(
            alias='sensors.gyros.drift_deg_s_per_sqrt_s',
            ge=0.0,
            le=1.0,
            title='Drift Deg S Per Sqrt S',
        ),
    ] = 0.0
    """
    bias random walk [deg/s/sqrt(s)]
    """
    sensors_gyros_scale_factor_error: Annotated[
        tuple[float, float, float],
        Field(alias='sensors.gyros.scale_factor_error', title='Scale Factor Error'),
    ] = [0.0, 0.0, 0.0]
    """
    fractional scale error per axis [-]
    """
    sensors_gyros_quantization_deg_s: Annotated[
        float,
        Field(
            alias='sensors.gyros.quantization_deg_s',
            ge=0.0,
            le=1.0,
            title='Quantization Deg S',
        ),
    ] = 0.0
    """
    output quantum [deg/s]; 0 = none
    """
    control: PartialControl | None = None
    control_control_period_s: Annotated[
        float,
        Field(
            alias='control.control_period_s',
            ge=0.0001,
            le=10.0,
            title='Control Period S',
        ),
    ] = 0.05
    """
    flight-software period while loops are closed [s]; unstated in the paper
    """
    control_acquisition: Annotated[
        PartialAcquisitionParams | None, Field(alias='control.acquisition')
    ] = None
    control_acquisition_roll: Annotated[
        PartialAxisLaw | None, Field(alias='control.acquisition.roll')
    ] = None
    control_acquisition_roll_deadzone_deg: Annotated[
        float | None,
        Field(
            alias='control.acquisition.roll.deadzone_deg',
            gt=0.0,
            le=45.0,
            title='Deadzone Deg',
        ),
    ] = None
    """
    modulator deadzone: on threshold [deg]
    """
    control_acquisition_roll_position_gain: Annotated[
        float | None,
        Field(
            alias='control.acquisition.roll.position_gain',
            ge=0.0,
            le=100.0,
            title='Position Gain',
        ),
    ] = None
    """
    position gain Kp [deg/deg]
    """
    control_acquisition_roll_rate_gain_s: Annotated[
        float | None,
        Field(
            alias='control.acquisition.roll.rate_gain_s',
            ge=0.0,
            le=100000.0,
            title='Rate Gain S',
        ),
    ] = None
    """
    rate gain KR [s] (deg of signal per deg/s)
    """
    control_acquisition_roll_hysteresis_pct: Annotated[
        float | None,
        Field(
            alias='control.acquisition.roll.hysteresis_pct',
            ge=0.0,
            lt=100.0,
            title='Hysteresis Pct',
        ),
    ] = None
    """
    modulator hysteresis: off threshold = deadzone x (1 - pct/100)
    """
    control_acquisition_roll_error_limit_deg: Annotated[
        ControlAcquisitionRollErrorLimitDeg | None,
        Field(
            alias='control.acquisition.roll.error_limit_deg', title='Error Limit Deg'
        ),
    ] = None
    """
    limit on the position error signal [deg]; None = no limit
    """
    control_acquisition_pitch: Annotated[
        PartialAxisLaw | None, Field(alias='control.acquisition.pitch')
    ] = None
    control_acquisition_pitch_deadzone_deg: Annotated[
        float | None,
        Field(
            alias='control.acquisition.pitch.deadzone_deg',
            gt=0.0,
            le=45.0,
            title='Deadzone Deg',
        ),
    ] = None
    """
    modulator deadzone: on threshold [deg]
    """
    control_acquisition_pitch_position_gain: Annotated[
        float | None,
        Field(
            alias='control.acquisition.pitch.position_gain',
            ge=0.0,
            le=100.0,
            title='Position Gain',
        ),
    ] = None
    """
    position gain Kp [deg/deg]
    """
    control_acquisition_pitch_rate_gain_s: Annotated[
        float | None,
        Field(
            alias='control.acquisition.pitch.rate_gain_s',
            ge=0.0,
            le=100000.0,
            title='Rate Gain S',
        ),
    ] = None
    """
    rate gain KR [s] (deg of signal per deg/s)
    """
    control_acquisition_pitch_hysteresis_pct: Annotated[
        float | None,
        Field(
            alias='control.acquisition.pitch.hysteresis_pct',
            ge=0.0,
            lt=100.0,
            title='Hysteresis Pct',
        ),
    ] = None
    """
    modulator hysteresis: off threshold = deadzone x (1 - pct/100)
    """
    control_acquisition_pitch_error_limit_deg: Annotated[
        ControlAcquisitionPitchErrorLimitDeg | None,
        Field(
            alias='control.acquisition.pitch.error_limit_deg', title='Error Limit Deg'
        ),
    ] = None
    """
    limit on the position error signal [deg]; None = no limit
    """
    control_acquisition_yaw: Annotated[
        PartialAxisLaw | None, Field(alias='control.acquisition.yaw')
    ] = None
    control_acquisition_yaw_deadzone_deg: Annotated[
        float | None,
        Field(
            alias='control.acquisition.yaw.deadzone_deg',
            gt=0.0,
            le=45.0,
            title='Deadzone Deg',
        ),
    ] = None
    """
    modulator deadzone: on threshold [deg]
    """
    control_acquisition_yaw_position_gain: Annotated[
        float | None,
        Field(
            alias='control.acquisition.yaw.position_gain',
            ge=0.0,
            le=100.0,
            title='Position Gain',
        ),
    ] = None
    """
    position gain Kp [deg/deg]
    """
    control_acquisition_yaw_rate_gain_s: Annotated[
        float | None,
        Field(
            alias='control.acquisition.yaw.rate_gain_s',
            ge=0.0,
            le=100000.0,
            title='Rate Gain S',
        ),
    ] = None
    """
    rate gain KR [s] (deg of signal per deg/s)
    """
    control_acquisition_yaw_hysteresis_pct: Annotated[
        float | None,
        Field(
            alias='control.acquisition.yaw.hysteresis_pct',
            ge=0.0,
            lt=100.0,
            title='Hysteresis Pct',
        ),
    ] = None
    """
    modulator hysteresis: off threshold = deadzone x (1 - pct/100)
    """
    control_acquisition_yaw_error_limit_deg: Annotated[
        ControlAcquisitionYawErrorLimitDeg | None,
        Field(alias='control.acquisition.yaw.error_limit_deg', title='Error Limit Deg'),
    ] = None
    """
    limit on the position error signal [deg]; None = no limit
    """
    control_acquisition_complete_error_deg: Annotated[
        float,
        Field(
            alias='control.acquisition.complete_error_deg',
            gt=0.0,
            le=45.0,
            title='Complete Error Deg',
        ),
    ] = 1.0
    """
    acquisition is complete when the error stays below this [deg]
    """
    control_acquisition_complete_hold_s: Annotated[
        float,
        Field(
            alias='control.acquisition.complete_hold_s',
            ge=0.0,
            le=3600.0,
            title='Complete Hold S',
        ),
    ] = 60.0
    """
    ... for this long [s]
    """
    control_scan: Annotated[PartialScanParams | None, Field(alias='control.scan')] = (
        None
    )
    control_scan_roll: Annotated[
        PartialAxisLaw | None, Field(alias='control.scan.roll')
    ] = None
    control_scan_roll_deadzone_deg: Annotated[
        float | None,
        Field(
            alias='control.scan.roll.deadzone_deg',
            gt=0.0,
            le=45.0,
            title='Deadzone Deg',
        ),
    ] = None
    """
    modulator deadzone: on threshold [deg]
    """
    control_scan_roll_position_gain: Annotated[
        float | None,
        Field(
            alias='control.scan.roll.position_gain',
            ge=0.0,
            le=100.0,
            title='Position Gain',
        ),
    ] = None
    """
    position gain Kp [deg/deg]
    """
    control_scan_roll_rate_gain_s: Annotated[
        float | None,
        Field(
            alias='control.scan.roll.rate_gain_s',
            ge=0.0,
            le=100000.0,
            title='Rate Gain S',
        ),
    ] = None
    """
    rate gain KR [s] (deg of signal per deg/s)
    """
    control_scan_roll_hysteresis_pct: Annotated[
        float | None,
        Field(
            alias='control.scan.roll.hysteresis_pct',
            ge=0.0,
            lt=100.0,
            title='Hysteresis Pct',
        ),
    ] = None
    """
    modulator hysteresis: off threshold = deadzone x (1 - pct/100)
    """
    control_scan_roll_error_limit_deg: Annotated[
        ControlScanRollErrorLimitDeg | None,
        Field(alias='control.scan.roll.error_limit_deg', title='Error Limit Deg'),
    ] = None
    """
    limit on the position error signal [deg]; None = no limit
    """
    control_scan_pitch: Annotated[
        PartialAxisLaw | None, Field(alias='control.scan.pitch')
    ] = None
    control_scan_pitch_deadzone_deg: Annotated[
        float | None,
        Field(
            alias='control.scan.pitch.deadzone_deg',
            gt=0.0,
            le=45.0,
            title='Deadzone Deg',
        ),
    ] = None
    """
    modulator deadzone: on threshold [deg]
    """
    control_scan_pitch_position_gain: Annotated[
        float | None,
        Field(
            alias='control.scan.pitch.position_gain',
            ge=0.0,
            le=100.0,
            title='Position Gain',
        ),
    ] = None
    """
    position gain Kp [deg/deg]
    """
    control_scan_pitch_rate_gain_s: Annotated[
        float | None,
        Field(
            alias='control.scan.pitch.rate_gain_s',
            ge=0.0,
            le=100000.0,
            title='Rate Gain S',
        ),
    ] = None
    """
    rate gain KR [s] (deg of signal per deg/s)
    """
    control_scan_pitch_hysteresis_pct: Annotated[
        float | None,
        Field(
            alias='control.scan.pitch.hysteresis_pct',
            ge=0.0,
            lt=100.0,
            title='Hysteresis Pct',
        ),
    ] = None
    """
    modulator hysteresis: off threshold = deadzone x (1 - pct/100)
    """
    control_scan_pitch_error_limit_deg: Annotated[
        ControlScanPitchErrorLimitDeg | None,
        Field(alias='control.scan.pitch.error_limit_deg', title='Error Limit Deg'),
    ] = None
    """
    limit on the position error signal [deg]; None = no limit
    """
    control_scan_yaw: Annotated[
        PartialAxisLaw | None, Field(alias='control.scan.yaw')
    ] = None
    control_scan_yaw_deadzone_deg: Annotated[
        float | None,
        Field(
            alias='control.scan.yaw.deadzone_deg', gt=0.0, le=45.0, title='Deadzone Deg'
        ),
    ] = None
    """
    modulator deadzone: on threshold [deg]
    """
    control_scan_yaw_position_gain: Annotated[
        float | None,
        Field(
            alias='control.scan.yaw.position_gain',
            ge=0.0,
            le=100.0,
            title='Position Gain',
        ),
    ] = None
    """
    position gain Kp [deg/deg]
    """
    control_scan_yaw_rate_gain_s: Annotated[
        float | None,
        Field(
            alias='control.scan.yaw.rate_gain_s',
            ge=0.0,
            le=100000.0,
            title='Rate Gain S',
        ),
    ] = None
    """
    rate gain KR [s] (deg of signal per deg/s)
    """
    control_scan_yaw_hysteresis_pct: Annotated[
        float | None,
        Field(
            alias='control.scan.yaw.hysteresis_pct',
            ge=0.0,
            lt=100.0,
            title='Hysteresis Pct',
        ),
    ] = None
    """
    modulator hysteresis: off threshold = deadzone x (1 - pct/100)
    """
    control_scan_yaw_error_limit_deg: Annotated[
        ControlScanYawErrorLimitDeg | None,
        Field(alias='control.scan.yaw.error_limit_deg', title='Error Limit Deg'),
    ] = None
    """
    limit on the position error signal [deg]; None = no limit
    """
    control_scan_revs_per_orbit: Annotated[
        int,
        Field(
            alias='control.scan.revs_per_orbit', ge=1, le=1000, title='Revs Per Orbit'
        ),
    ] = 10
    """
    spin reference: whole spacecraft revolutions per orbit
    """
    control_scan_control_interval_s: Annotated[
        float,
        Field(
            alias='control.scan.control_interval_s',
            gt=0.0,
            le=3600.0,
            title='Control Interval S',
        ),
    ] = 200.0
    """
    length of each control interval [s]
    """
    control_scan_arm_delay_deg: Annotated[
        float,
        Field(
            alias='control.scan.arm_delay_deg', ge=0.0, lt=180.0, title='Arm Delay Deg'
        ),
    ] = 10.0
    """
    first arming point after sunrise, in orbit angle [deg]; the second is 180 deg later; unstated in the paper
    """
    control_scan_zero_crossing_tolerance_deg: Annotated[
        float,
        Field(
            alias='control.scan.zero_crossing_tolerance_deg',
            gt=0.0,
            le=10.0,
            title='Zero Crossing Tolerance Deg',
        ),
    ] = 0.5
    """
    an interval starts when |delta_y| is below this [deg]
    """
    control_offset: Annotated[
        PartialOffsetParams | None, Field(alias='control.offset')
    ] = None
    control_offset_offset_deg: Annotated[
        float,
        Field(alias='control.offset.offset_deg', ge=0.0, le=30.0, title='Offset Deg'),
    ] = 30.0
    """
    angle from the Sun line (at most 30) [deg]
    """
    control_offset_azimuth_deg: Annotated[
        float,
        Field(
            alias='control.offset.azimuth_deg', ge=-360.0, le=360.0, title='Azimuth Deg'
        ),
    ] = 90.0
    """
    direction of the offset, from x_i toward y_i in the x_i-y_i plane [deg]
    """
    schedule: PartialSchedule | None = None
    schedule_initial_mode: Annotated[
        Literal['free', 'acquisition', 'celestial_scan', 'offset_scan'],
        Field(alias='schedule.initial_mode', title='Initial Mode'),
    ] = 'free'
    schedule_commands: Annotated[
        list[
            Annotated[
                ModeCommand | OffsetCommand | GainCommand | GroundUpdateCommand,
                Field(discriminator='command'),
            ]
        ]
        | None,
        Field(alias='schedule.commands', max_length=10000, title='Commands'),
    ] = None
    schedule_auto_scan_after_acquisition: Annotated[
        bool,
        Field(
            alias='schedule.auto_scan_after_acquisition',
            title='Auto Scan After Acquisition',
        ),
    ] = True
    """
    switch from acquisition to celestial scan once acquisition is complete
    """
    telemetry: PartialTelemetrySettings | None = None
    telemetry_sample_interval_s: Annotated[
        float,
        Field(
            alias='telemetry.sample_interval_s',
            ge=0.001,
            le=3600.0,
            title='Sample Interval S',
        ),
    ] = 1.0
    """
    telemetry sample interval [s]
    """
    telemetry_channels: Annotated[
        list[
            Literal[
                't',
                'mode',
                'q0',
                'q1',
                'q2',
                'q3',
                'theta',
                'phi',
                'psi',
                'delta_x',
                'delta_y',
                'error',
                'ref_error',
                'omega_x',
                'omega_y',
                'omega_z',
                'spin_rate_error',
                'mu_x',
                'mu_y',
                'sun_valid',
                'gyro_x',
                'gyro_y',
                'gyro_z',
                'err_x',
                'err_y',
                'psi1',
                'thr_x',
                'thr_y',
                'thr_z',
                'torque_gg_x',
                'torque_gg_y',
                'torque_gg_z',
                'h_x',
                'h_y',
                'h_z',
                'impulse',
                'propellant',
                'in_eclipse',
                'control_active',
            ]
        ]
        | None,
        Field(alias='telemetry.channels', title='Channels'),
    ] = None
    """
    channels to keep (t is always kept); null = all
    """


class Preset(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    name: Annotated[str, Field(title='Name')]
    scenario: Scenario
    """
    the preset's resolved scenario
    """


class Run(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    id: Annotated[str, Field(examples=['run_01jf3v5k9q2w8x7y6z5a4b3c2d'], title='Id')]
    state: Annotated[
        Literal['queued', 'running', 'succeeded', 'failed', 'cancelled'],
        Field(title='State'),
    ]
    created_at: Annotated[str, Field(title='Created At')]
    updated_at: Annotated[str, Field(title='Updated At')]
    started_at: Annotated[str | None, Field(title='Started At')] = None
    finished_at: Annotated[str | None, Field(title='Finished At')] = None
    progress: Annotated[float, Field(ge=0.0, le=1.0, title='Progress')]
    """
    simulated-time fraction done
    """
    sim_time_s: Annotated[float, Field(title='Sim Time S')]
    """
    simulated time reached [s]
    """
    duration_s: Annotated[float, Field(title='Duration S')]
    """
    simulated duration of the run [s]
    """
    scenario_name: Annotated[str, Field(title='Scenario Name')]
    preset: Annotated[str | None, Field(title='Preset')] = None
    overrides: Annotated[dict[str, Any] | None, Field(title='Overrides')] = None
    """
    the request's overrides, if any
    """
    sweep_id: Annotated[
        str | None, Field(examples=['swp_01jf3v5k9q2w8x7y6z5a4b3c2d'], title='Sweep Id')
    ] = None
    """
    the sweep this run is a member of (null for a run of its own)
    """
    member_index: Annotated[MemberIndex | None, Field(title='Member Index')] = None
    """
    its index in the sweep (null when no member)
    """
    attempt: Annotated[int, Field(title='Attempt')]
    """
    number of times a worker claimed this run
    """
    cancel_requested: Annotated[bool, Field(title='Cancel Requested')] = False
    error: Problem | None = None
    """
    why the run failed (a problem object)
    """
    telemetry_info: Annotated[RunTelemetryInfo | None, Field(alias='telemetry')] = None
    scenario: Scenario | None = None
    """
    the fully resolved scenario (GET /v1/runs/{id}; null in lists); POST it to repeat the run
    """
    links: RunLinks


class RunList(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    runs: Annotated[list[Run], Field(title='Runs')]
    """
    without their scenario (GET /v1/runs/{id} has it)
    """
    next_page_token: Annotated[str, Field(title='Next Page Token')]
    """
    pass as page_token for the next page; empty at the end
    """


class RunCreate1(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    preset: Annotated[
        Literal[
            'gg-free-spin',
            'sun-acquisition',
            'celestial-scan',
            'offset-scan',
            'mission',
        ]
        | None,
        Field(title='Preset'),
    ]
    """
    name from GET /v1/presets
    """
    overrides: Annotated[ScenarioOverrides, Field(validate_default=True)] = cast(
        'ScenarioOverrides', {}
    )
    scenario: Scenario | None = None
    """
    a complete scenario (instead of a preset)
    """


class RunCreate2(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    preset: Annotated[
        Literal[
            'gg-free-spin',
            'sun-acquisition',
            'celestial-scan',
            'offset-scan',
            'mission',
        ]
        | None,
        Field(title='Preset'),
    ] = None
    """
    name from GET /v1/presets
    """
    overrides: Annotated[ScenarioOverrides, Field(validate_default=True)] = cast(
        'ScenarioOverrides', {}
    )
    scenario: Scenario | None
    """
    a complete scenario (instead of a preset)
    """


RunCreate = TypeAliasType(
    "RunCreate",
    Annotated[
        RunCreate1 | RunCreate2,
        Field(
            examples=[
                {'preset': 'celestial-scan'},
                {
                    'overrides': {'duration_s': 600, 'orbit.altitude_m': 400000},
                    'preset': 'gg-free-spin',
                },
            ],
            title='RunCreate',
        ),
    ],
)
"""
A run: a preset by name with dotted-path overrides, or a complete scenario (overrides apply to either).
"""


class GridAxis48(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[
        Literal['control'], Field(max_length=300, min_length=1, title='Path')
    ]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[
        list[PartialControl], Field(max_length=10000, min_length=1, title='Values')
    ]


GridAxis = TypeAliasType(
    "GridAxis",
    Annotated[
        GridAxis1
        | GridAxis2
        | GridAxis3
        | GridAxis4
        | GridAxis5
        | GridAxis6
        | GridAxis7
        | GridAxis8
        | GridAxis9
        | GridAxis10
        | GridAxis11
        | GridAxis12
        | GridAxis13
        | GridAxis14
        | GridAxis15
        | GridAxis16
        | GridAxis17
        | GridAxis18
        | GridAxis19
        | GridAxis20
        | GridAxis21
        | GridAxis22
        | GridAxis23
        | GridAxis24
        | GridAxis25
        | GridAxis26
        | GridAxis27
        | GridAxis28
        | GridAxis29
        | GridAxis30
        | GridAxis31
        | GridAxis32
        | GridAxis33
        | GridAxis34
        | GridAxis35
        | GridAxis36
        | GridAxis37
        | GridAxis38
        | GridAxis39
        | GridAxis40
        | GridAxis41
        | GridAxis42
        | GridAxis43
        | GridAxis44
        | GridAxis45
        | GridAxis46
        | GridAxis47
        | GridAxis48
        | GridAxis49
        | GridAxis50
        | GridAxis51
        | GridAxis52
        | GridAxis53
        | GridAxis54
        | GridAxis55
        | GridAxis56
        | GridAxis57
        | GridAxis58
        | GridAxis59
        | GridAxis60
        | GridAxis61
        | GridAxis62
        | GridAxis63
        | GridAxis64
        | GridAxis65
        | GridAxis66
        | GridAxis67
        | GridAxis68
        | GridAxis69
        | GridAxis70
        | GridAxis71
        | GridAxis72
        | GridAxis73
        | GridAxis74
        | GridAxis75
        | GridAxis76
        | GridAxis77
        | GridAxis78
        | GridAxis79
        | GridAxis80
        | GridAxis81
        | GridAxis82
        | GridAxis83
        | GridAxis84
        | GridAxis85
        | GridAxis86
        | GridAxis87
        | GridAxis88
        | GridAxis89
        | GridAxis90
        | GridAxis91
        | GridAxis92
        | GridAxis93
        | GridAxis94
        | GridAxis95
        | GridAxis96
        | GridAxis97
        | GridAxis98
        | GridAxis99
        | GridAxis100
        | GridAxis101
        | GridAxis102
        | GridAxis103,
        Field(title='GridAxis'),
    ],
)
"""
One swept field: every member takes one of these values (the grid is the product of axes).
"""


Grid = TypeAliasType(
    "Grid",
    Annotated[
        list[
            GridAxis1
            | GridAxis2
            | GridAxis3
            | GridAxis4
            | GridAxis5
            | GridAxis6
            | GridAxis7
            | GridAxis8
            | GridAxis9
            | GridAxis10
            | GridAxis11
            | GridAxis12
            | GridAxis13
            | GridAxis14
            | GridAxis15
            | GridAxis16
            | GridAxis17
            | GridAxis18
            | GridAxis19
            | GridAxis20
            | GridAxis21
            | GridAxis22
            | GridAxis23
            | GridAxis24
            | GridAxis25
            | GridAxis26
            | GridAxis27
            | GridAxis28
            | GridAxis29
            | GridAxis30
            | GridAxis31
            | GridAxis32
            | GridAxis33
            | GridAxis34
            | GridAxis35
            | GridAxis36
            | GridAxis37
            | GridAxis38
            | GridAxis39
            | GridAxis40
            | GridAxis41
            | GridAxis42
            | GridAxis43
            | GridAxis44
            | GridAxis45
            | GridAxis46
            | GridAxis47
            | GridAxis48
            | GridAxis49
            | GridAxis50
            | GridAxis51
            | GridAxis52
            | GridAxis53
            | GridAxis54
            | GridAxis55
            | GridAxis56
            | GridAxis57
            | GridAxis58
            | GridAxis59
            | GridAxis60
            | GridAxis61
            | GridAxis62
            | GridAxis63
            | GridAxis64
            | GridAxis65
            | GridAxis66
            | GridAxis67
            | GridAxis68
            | GridAxis69
            | GridAxis70
            | GridAxis71
            | GridAxis72
            | GridAxis73
            | GridAxis74
            | GridAxis75
            | GridAxis76
            | GridAxis77
            | GridAxis78
            | GridAxis79
            | GridAxis80
            | GridAxis81
            | GridAxis82
            | GridAxis83
            | GridAxis84
            | GridAxis85
            | GridAxis86
            | GridAxis87
            | GridAxis88
            | GridAxis89
            | GridAxis90
            | GridAxis91
            | GridAxis92
            | GridAxis93
            | GridAxis94
            | GridAxis95
            | GridAxis96
            | GridAxis97
            | GridAxis98
            | GridAxis99
            | GridAxis100
            | GridAxis101
            | GridAxis102
            | GridAxis103
        ],
        Field(max_length=20, min_length=1, title='Grid'),
    ],
)


class SweepCreate3(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    name: Annotated[str, Field(max_length=200, min_length=1, title='Name')] = 'sweep'
    preset: Annotated[
        Literal[
            'gg-free-spin',
            'sun-acquisition',
            'celestial-scan',
            'offset-scan',
            'mission',
        ]
        | None,
        Field(title='Preset'),
    ] = None
    """
    name from GET /v1/presets
    """
    scenario: Scenario | None = None
    """
    a complete base scenario (instead of a preset)
    """
    overrides: Annotated[ScenarioOverrides, Field(validate_default=True)] = cast(
        'ScenarioOverrides', {}
    )
    grid: Annotated[Grid | None, Field(title='Grid')] = None
    monte_carlo: MonteCarlo | None = None
    invalid_members: Annotated[
        Literal['refuse', 'skip', 'redraw'], Field(title='Invalid Members')
    ] = 'refuse'
    """
    What to do with members whose values make no valid scenario (a draw that breaks a rule of the
    scenario schema, such as principal moments of inertia that violate the triangle inequality, or a
    grid value out of bounds). Every member is validated at creation with the very model a worker
    validates it with, so no member fails later for this reason.

    - `refuse` (default): the sweep is not created; 422 `/problems/validation-error` whose `errors`
      name each invalid member (up to 20, then a count) and the rule it breaks.
    - `skip`: the sweep is created without them; the sweep document counts them (`skipped`) and lists
      them with their reason (`skipped_members`, up to 20).
    - `redraw` (Monte Carlo only): an invalid member draws again, from the next stream of its own seed
      sequence (`SeedSequence(seed, spawn_key=(index, k))`, k = 1, 2, ...), so the result depends on the
      seed and the index alone; after 100 invalid draws the sweep is refused as with `refuse`. The
      member's row in runs.csv gives the number of redraws.

    """


class SweepCreate4(SweepCreate1, SweepCreate3):
    model_config = ConfigDict(
        extra='forbid',
    )
    name: Annotated[str, Field(max_length=200, min_length=1, title='Name')] = 'sweep'
    preset: Annotated[
        Literal[
            'gg-free-spin',
            'sun-acquisition',
            'celestial-scan',
            'offset-scan',
            'mission',
        ]
        | None,
        Field(title='Preset'),
    ] = None
    """
    name from GET /v1/presets
    """
    scenario: Scenario | None = None
    """
    a complete base scenario (instead of a preset)
    """
    overrides: Annotated[ScenarioOverrides, Field(validate_default=True)] = cast(
        'ScenarioOverrides', {}
    )
    grid: Annotated[Grid | None, Field(title='Grid')]
    monte_carlo: MonteCarlo | None = None
    invalid_members: Annotated[
        Literal['refuse', 'skip', 'redraw'], Field(title='Invalid Members')
    ] = 'refuse'
    """
    What to do with members whose values make no valid scenario (a draw that breaks a rule of the
    scenario schema, such as principal moments of inertia that violate the triangle inequality, or a
    grid value out of bounds). Every member is validated at creation with the very model a worker
    validates it with, so no member fails later for this reason.

    - `refuse` (default): the sweep is not created; 422 `/problems/validation-error` whose `errors`
      name each invalid member (up to 20, then a count) and the rule it breaks.
    - `skip`: the sweep is created without them; the sweep document counts them (`skipped`) and lists
      them with their reason (`skipped_members`, up to 20).
    - `redraw` (Monte Carlo only): an invalid member draws again, from the next stream of its own seed
      sequence (`SeedSequence(seed, spawn_key=(index, k))`, k = 1, 2, ...), so the result depends on the
      seed and the index alone; after 100 invalid draws the sweep is refused as with `refuse`. The
      member's row in runs.csv gives the number of redraws.

    """


class SweepCreate5(SweepCreate2, SweepCreate3):
    model_config = ConfigDict(
        extra='forbid',
    )
    name: Annotated[str, Field(max_length=200, min_length=1, title='Name')] = 'sweep'
    preset: Annotated[
        Literal[
            'gg-free-spin',
            'sun-acquisition',
            'celestial-scan',
            'offset-scan',
            'mission',
        ]
        | None,
        Field(title='Preset'),
    ] = None
    """
    name from GET /v1/presets
    """
    scenario: Scenario | None = None
    """
    a complete base scenario (instead of a preset)
    """
    overrides: Annotated[ScenarioOverrides, Field(validate_default=True)] = cast(
        'ScenarioOverrides', {}
    )
    grid: Annotated[Grid | None, Field(title='Grid')] = None
    monte_carlo: MonteCarlo | None
    invalid_members: Annotated[
        Literal['refuse', 'skip', 'redraw'], Field(title='Invalid Members')
    ] = 'refuse'
    """
    What to do with members whose values make no valid scenario (a draw that breaks a rule of the
    scenario schema, such as principal moments of inertia that violate the triangle inequality, or a
    grid value out of bounds). Every member is validated at creation with the very model a worker
    validates it with, so no member fails later for this reason.

    - `refuse` (default): the sweep is not created; 422 `/problems/validation-error` whose `errors`
      name each invalid member (up to 20, then a count) and the rule it breaks.
    - `skip`: the sweep is created without them; the sweep document counts them (`skipped`) and lists
      them with their reason (`skipped_members`, up to 20).
    - `redraw` (Monte Carlo only): an invalid member draws again, from the next stream of its own seed
      sequence (`SeedSequence(seed, spawn_key=(index, k))`, k = 1, 2, ...), so the result depends on the
      seed and the index alone; after 100 invalid draws the sweep is refused as with `refuse`. The
      member's row in runs.csv gives the number of redraws.

    """


class SweepCreate6(SweepCreate1, SweepCreate3):
    model_config = ConfigDict(
        extra='forbid',
    )
    name: Annotated[str, Field(max_length=200, min_length=1, title='Name')] = 'sweep'
    preset: Annotated[
        Literal[
            'gg-free-spin',
            'sun-acquisition',
            'celestial-scan',
            'offset-scan',
            'mission',
        ]
        | None,
        Field(title='Preset'),
    ] = None
    """
    name from GET /v1/presets
    """
    scenario: Scenario | None = None
    """
    a complete base scenario (instead of a preset)
    """
    overrides: Annotated[ScenarioOverrides, Field(validate_default=True)] = cast(
        'ScenarioOverrides', {}
    )
    grid: Annotated[Grid | None, Field(title='Grid')]
    monte_carlo: MonteCarlo | None = None
    invalid_members: Annotated[
        Literal['refuse', 'skip', 'redraw'], Field(title='Invalid Members')
    ] = 'refuse'
    """
    What to do with members whose values make no valid scenario (a draw that breaks a rule of the
    scenario schema, such as principal moments of inertia that violate the triangle inequality, or a
    grid value out of bounds). Every member is validated at creation with the very model a worker
    validates it with, so no member fails later for this reason.

    - `refuse` (default): the sweep is not created; 422 `/problems/validation-error` whose `errors`
      name each invalid member (up to 20, then a count) and the rule it breaks.
    - `skip`: the sweep is created without them; the sweep document counts them (`skipped`) and lists
      them with their reason (`skipped_members`, up to 20).
    - `redraw` (Monte Carlo only): an invalid member draws again, from the next stream of its own seed
      sequence (`SeedSequence(seed, spawn_key=(index, k))`, k = 1, 2, ...), so the result depends on the
      seed and the index alone; after 100 invalid draws the sweep is refused as with `refuse`. The
      member's row in runs.csv gives the number of redraws.

    """


class SweepCreate7(SweepCreate2, SweepCreate3):
    model_config = ConfigDict(
        extra='forbid',
    )
    name: Annotated[str, Field(max_length=200, min_length=1, title='Name')] = 'sweep'
    preset: Annotated[
        Literal[
            'gg-free-spin',
            'sun-acquisition',
            'celestial-scan',
            'offset-scan',
            'mission',
        ]
        | None,
        Field(title='Preset'),
    ] = None
    """
    name from GET /v1/presets
    """
    scenario: Scenario | None = None
    """
    a complete base scenario (instead of a preset)
    """
    overrides: Annotated[ScenarioOverrides, Field(validate_default=True)] = cast(
        'ScenarioOverrides', {}
    )
    grid: Annotated[Grid | None, Field(title='Grid')] = None
    monte_carlo: MonteCarlo | None
    invalid_members: Annotated[
        Literal['refuse', 'skip', 'redraw'], Field(title='Invalid Members')
    ] = 'refuse'
    """
    What to do with members whose values make no valid scenario (a draw that breaks a rule of the
    scenario schema, such as principal moments of inertia that violate the triangle inequality, or a
    grid value out of bounds). Every member is validated at creation with the very model a worker
    validates it with, so no member fails later for this reason.

    - `refuse` (default): the sweep is not created; 422 `/problems/validation-error` whose `errors`
      name each invalid member (up to 20, then a count) and the rule it breaks.
    - `skip`: the sweep is created without them; the sweep document counts them (`skipped`) and lists
      them with their reason (`skipped_members`, up to 20).
    - `redraw` (Monte Carlo only): an invalid member draws again, from the next stream of its own seed
      sequence (`SeedSequence(seed, spawn_key=(index, k))`, k = 1, 2, ...), so the result depends on the
      seed and the index alone; after 100 invalid draws the sweep is refused as with `refuse`. The
      member's row in runs.csv gives the number of redraws.

    """


SweepCreate = TypeAliasType(
    "SweepCreate",
    Annotated[
        SweepCreate4 | SweepCreate5 | SweepCreate6 | SweepCreate7,
        Field(
            examples=[
                {
                    'grid': [
                        {
                            'path': 'control.scan.roll.deadzone_deg',
                            'values': [0.2, 0.3, 0.4],
                        }
                    ],
                    'name': 'deadzone',
                    'overrides': {'duration_s': 3000},
                    'preset': 'celestial-scan',
                },
                {
                    'invalid_members': 'redraw',
                    'monte_carlo': {
                        'count': 100,
                        'dispersions': [
                            {
                                'kind': 'normal',
                                'path': 'spacecraft.inertia_kg_m2',
                                'per_axis': True,
                                'relative': True,
                                'sigma': 0.01,
                            }
                        ],
                        'seed': 2026,
                    },
                    'name': 'inertia-1pct',
                    'preset': 'celestial-scan',
                },
            ],
            title='SweepCreate',
        ),
    ],
)
"""
A sweep: exactly one of ``preset`` / ``scenario``, and exactly one of ``grid`` / ``monte_carlo``.

The overrides apply to the base (preset or scenario) before the swept values. A grid's product of
axes has at most 100,000 members (and at most this service's SPINAXIS_MAX_SWEEP_MEMBERS).
"""
