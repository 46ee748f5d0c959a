# Generated from openapi.json by client/scripts/generate_models.py: do not edit; rerun it.
# openapi.json sha256: 1dd4cf503197e4d3c2416c5095bbe11ce765ff7362058d4cb5525916a5b390d2

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import AwareDatetime, ConfigDict, Field
from ._base_model import SpinaxisModel
from typing_extensions import TypeAliasType


class Health(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    status: Annotated[Literal['ok', 'unavailable'], Field(title='Status')]
    checks: Annotated[dict[str, Any] | None, Field(title='Checks')] = None


class Preset(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    name: Annotated[str, Field(title='Name')]
    scenario: Annotated[dict[str, Any], Field(title='Scenario')]
    """
    the preset's resolved scenario
    """


class PresetSummary(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    name: Annotated[str, Field(title='Name')]
    scenario_name: Annotated[str, Field(title='Scenario Name')]
    description: Annotated[str, Field(title='Description')]
    duration_s: Annotated[float, Field(title='Duration S')]


MemberIndex = TypeAliasType(
    "MemberIndex", Annotated[int, Field(ge=0, title='Member Index')]
)
"""
its index in the sweep (null when no member)
"""


class RunEvent(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    t_s: Annotated[float, Field(title='T S')]
    type: Annotated[str, Field(title='Type')]


class RunEvents(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    run_id: Annotated[str, Field(title='Run Id')]
    events: Annotated[list[RunEvent], Field(title='Events')]
    next_page_token: Annotated[str, Field(title='Next Page Token')]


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
    metrics: Annotated[dict[str, Any], Field(title='Metrics')]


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


class ScenarioValidation(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    valid: Annotated[bool, Field(title='Valid')] = True
    scenario: Annotated[dict[str, Any], Field(title='Scenario')]
    """
    the fully resolved scenario (defaults filled in)
    """
    telemetry_samples: Annotated[int, Field(title='Telemetry Samples')]
    """
    time points the run would record
    """


class TelemetryChannel(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    name: Annotated[str, Field(examples=['delta_x'], title='Name')]
    unit: Annotated[str, Field(examples=['deg'], title='Unit')]
    column: Annotated[str, Field(examples=['delta_x_deg'], title='Column')]
    """
    CSV header: name_unit (or name when unitless)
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


class ValidationIssue(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    loc: Annotated[list[str | int], Field(title='Loc')]
    msg: Annotated[str, Field(title='Msg')]
    type: Annotated[str, Field(title='Type')]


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
        tuple[float, float], Field(title='Transverse Rates Deg S')
    ] = [0.0, 0.0]
    """
    body rates about x_b and y_b at t = 0 [deg/s]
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


InertiaKgM2Item = TypeAliasType(
    "InertiaKgM2Item", Annotated[float, Field(gt=0.0, le=1000000000000.0)]
)


ProductsKgM2Item = TypeAliasType(
    "ProductsKgM2Item", Annotated[float, Field(ge=-1000000000000.0, le=1000000000000.0)]
)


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
    channels: Annotated[list[str] | None, Field(title='Channels')] = None
    """
    channels to keep; None = all
    """


TorqueNmItem = TypeAliasType("TorqueNmItem", Annotated[float, Field(gt=0.0)])


MomentArmMItem = TypeAliasType("MomentArmMItem", Annotated[float, Field(gt=0.0)])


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
        tuple[float, float, float], Field(title='Misalignment Deg')
    ] = [0.0, 0.0, 0.0]
    """
    small tilt of each couple's torque axis [deg]: x toward y, y toward z, z toward x
    """
    torque_scale_error: Annotated[
        tuple[float, float, float], Field(title='Torque Scale Error')
    ] = [0.0, 0.0, 0.0]
    """
    fractional torque error per axis (0.05 = 5 % high) [-]
    """


Preset1 = TypeAliasType(
    "Preset1", Annotated[str, Field(max_length=64, min_length=1, title='Preset')]
)
"""
name from GET /v1/presets
"""


Sigma = TypeAliasType("Sigma", Annotated[float, Field(ge=0.0, title='Sigma')])
"""
normal: standard deviation
"""


class Dispersion(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[str, Field(max_length=300, min_length=1, title='Path')]
    """
    dotted scenario path
    """
    kind: Annotated[Literal['uniform', 'normal'], Field(title='Kind')]
    low: Annotated[float | None, Field(title='Low')] = None
    """
    uniform: lower bound
    """
    high: Annotated[float | None, Field(title='High')] = None
    """
    uniform: upper bound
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


class GridAxis(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    path: Annotated[str, Field(max_length=300, min_length=1, title='Path')]
    """
    dotted scenario path, e.g. control.scan.roll.deadzone_deg
    """
    values: Annotated[list[Any], Field(max_length=10000, min_length=1, title='Values')]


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
        list[Dispersion], Field(max_length=200, min_length=1, title='Dispersions')
    ]


Grid = TypeAliasType(
    "Grid", Annotated[list[GridAxis], Field(max_length=20, title='Grid')]
)


class SweepCreate(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    name: Annotated[str, Field(max_length=200, min_length=1, title='Name')] = 'sweep'
    preset: Annotated[str | None, Field(title='Preset')] = None
    scenario: Annotated[dict[str, Any] | None, Field(title='Scenario')] = None
    overrides: Annotated[dict[str, Any] | None, Field(title='Overrides')] = None
    grid: Annotated[Grid | None, Field(title='Grid')] = None
    monte_carlo: MonteCarlo | None = None


class ChannelCatalog(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    channels: Annotated[list[TelemetryChannel], Field(title='Channels')]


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


class Run(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    id: Annotated[str, Field(examples=['run_01jf3v5k9q2w8x7y6z5a4b3c2d'], title='Id')]
    state: Annotated[
        Literal['queued', 'running', 'succeeded', 'failed', 'cancelled'],
        Field(title='State'),
    ]
    created_at: Annotated[AwareDatetime, Field(title='Created At')]
    updated_at: Annotated[AwareDatetime, Field(title='Updated At')]
    started_at: Annotated[AwareDatetime | None, Field(title='Started At')] = None
    finished_at: Annotated[AwareDatetime | None, Field(title='Finished At')] = None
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
    scenario: Annotated[dict[str, Any] | None, Field(title='Scenario')] = None
    """
    the fully resolved scenario (GET /v1/runs/{id} only); POST it to repeat the run
    """
    links: RunLinks


class RunList(SpinaxisModel):
    model_config = ConfigDict(
        extra='allow',
    )
    runs: Annotated[list[Run], Field(title='Runs')]
    next_page_token: Annotated[str, Field(title='Next Page Token')]
    """
    pass as page_token for the next page; empty at the end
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
    spacecraft: Spacecraft
    orbit: Orbit | None = None
    initial: InitialState | None = None
    sensors: Sensors | None = None
    control: Control | None = None
    schedule: Schedule | None = None
    telemetry: TelemetrySettings | None = None


class RunCreate(SpinaxisModel):
    model_config = ConfigDict(
        extra='forbid',
    )
    preset: Annotated[Preset1 | None, Field(title='Preset')] = None
    """
    name from GET /v1/presets
    """
    overrides: Annotated[
        dict[str, Any] | None, Field(max_length=1000, title='Overrides')
    ] = None
    """
    dotted path -> value, e.g. {"duration_s": 600}
    """
    scenario: Scenario | None = None
    """
    a complete scenario (instead of a preset)
    """
