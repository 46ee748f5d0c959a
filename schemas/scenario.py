"""The scenario: everything a run needs, with the unit of every number in its name.

Defaults are the paper's values where it gives them (Tables 1-2, the text); choices the paper leaves
open are marked "unstated in the paper" in their description and listed in docs/paper-notes.md.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import Field, ValidationError, WithJsonSchema, field_validator, model_validator
from pydantic_core import InitErrorDetails

from schemas._base import InputModel
from schemas.telemetry import CHANNEL_NAMES
from schemas.units import ft_lb_to_n_m

Vec3 = tuple[float, float, float]
PositiveVec3 = tuple[Annotated[float, Field(gt=0)], Annotated[float, Field(gt=0)], Annotated[float, Field(gt=0)]]
# Physical bounds that also keep the inertia checks' arithmetic finite [kg·m²].
_INERTIA = Annotated[float, Field(gt=0, le=1e12)]
_PRODUCT = Annotated[float, Field(ge=-1e12, le=1e12)]
ModeName = Literal["free", "acquisition", "celestial_scan", "offset_scan"]

# Bounds per element of a vector, in the schema (a validator's bound would be invisible to clients).
_Tilt = Annotated[float, Field(ge=-10, le=10)]
_Tilt3 = tuple[_Tilt, _Tilt, _Tilt]
_Scale = Annotated[float, Field(ge=-0.9, le=1.0)]
_Scale3 = tuple[_Scale, _Scale, _Scale]
_Rate = Annotated[float, Field(ge=-360, le=360)]

_TIME_QUANTUM_S = 1e-9  # [s] all times are whole nanoseconds


def _to_ns(value_s: float) -> int:
    return round(value_s * 1e9)


def _fail(model: str, loc: tuple[str | int, ...], value: object, message: str) -> ValidationError:
    """A validation error that names the field it is about (a plain ValueError in a model
    validator would carry no location)."""
    detail = InitErrorDetails(type="value_error", loc=loc, input=value, ctx={"error": ValueError(message)})
    return ValidationError.from_exception_data(model, [detail])


class Thrusters(InputModel):
    """Pulse-modulated mass-expulsion torque couples about the body axes."""

    torque_nm: PositiveVec3 = Field(
        default=(ft_lb_to_n_m(7.5), ft_lb_to_n_m(22.5), ft_lb_to_n_m(22.5)),
        description="couple torque about x_b, y_b, z_b [N·m]; paper: 7.5, 22.5, 22.5 ft·lb",
    )
    min_pulse_s: float = Field(
        default=0.02, ge=0, le=10, description="minimum valve-open time [s]; unstated in the paper"
    )
    isp_s: float = Field(default=220.0, gt=0, le=1e4, description="specific impulse [s]; unstated in the paper")
    moment_arm_m: PositiveVec3 = Field(
        default=(2.0, 4.0, 4.0),
        description="distance between the two thrusters of each couple [m]; unstated in the paper",
    )
    misalignment_deg: _Tilt3 = Field(
        default=(0.0, 0.0, 0.0),
        description="small tilt of each couple's torque axis, within ±10 [deg]: x toward y, y toward z, z toward x",
    )
    torque_scale_error: _Scale3 = Field(
        default=(0.0, 0.0, 0.0), description="fractional torque error per axis, within [-0.9, 1] (0.05 = 5 % high) [-]"
    )


class Spacecraft(InputModel):
    inertia_kg_m2: tuple[_INERTIA, _INERTIA, _INERTIA] = Field(
        description="moments of inertia Ixx, Iyy, Izz about the body axes [kg·m²], at most 1e12",
    )
    products_kg_m2: tuple[_PRODUCT, _PRODUCT, _PRODUCT] = Field(
        default=(0.0, 0.0, 0.0),
        description="tensor elements Ixy, Ixz, Iyz [kg·m²] (the paper's vehicle is principal: zeros)",
    )
    thrusters: Thrusters = Field(default_factory=Thrusters)
    propellant_kg: float = Field(default=100.0, gt=0, le=1e6, description="propellant load [kg]")

    @model_validator(mode="after")
    def _physical_inertia(self) -> Spacecraft:
        Ixx, Iyy, Izz = self.inertia_kg_m2
        Ixy, Ixz, Iyz = self.products_kg_m2
        # Eigenvalues of the symmetric tensor by the closed form for 3x3 (no numpy in schemas).
        eig = _sym3_eigenvalues(Ixx, Iyy, Izz, Ixy, Ixz, Iyz)
        if min(eig) <= 0.0:
            raise _fail(
                "Spacecraft", ("products_kg_m2",), self.products_kg_m2, "inertia tensor is not positive definite"
            )
        a, b, c = sorted(eig)
        if c > a + b + 1e-9 * c:
            raise _fail(
                "Spacecraft",
                ("inertia_kg_m2",),
                self.inertia_kg_m2,
                f"principal moments {a:.6g}, {b:.6g}, {c:.6g} kg·m² violate the triangle inequality "
                "(no rigid body has one moment larger than the sum of the other two)",
            )
        return self


def _sym3_eigenvalues(a: float, b: float, c: float, d: float, e: float, f: float) -> list[float]:
    """Eigenvalues of [[a, d, e], [d, b, f], [e, f, c]] (trigonometric method)."""
    p1 = d * d + e * e + f * f
    if p1 == 0.0:
        return [a, b, c]
    q = (a + b + c) / 3.0
    p2 = (a - q) ** 2 + (b - q) ** 2 + (c - q) ** 2 + 2.0 * p1
    p = math.sqrt(p2 / 6.0)
    B = [[(a - q) / p, d / p, e / p], [d / p, (b - q) / p, f / p], [e / p, f / p, (c - q) / p]]
    detB = (
        B[0][0] * (B[1][1] * B[2][2] - B[1][2] * B[2][1])
        - B[0][1] * (B[1][0] * B[2][2] - B[1][2] * B[2][0])
        + B[0][2] * (B[1][0] * B[2][1] - B[1][1] * B[2][0])
    )
    r = max(-1.0, min(1.0, detB / 2.0))
    phi = math.acos(r) / 3.0
    e1 = q + 2.0 * p * math.cos(phi)
    e3 = q + 2.0 * p * math.cos(phi + 2.0 * math.pi / 3.0)
    return [e1, 3.0 * q - e1 - e3, e3]


class Orbit(InputModel):
    """Circular orbit and Sun geometry in the Appendix's angles (Fig. 1)."""

    altitude_m: float = Field(default=370400.0, gt=0, le=1e8, description="circular altitude [m]; 200 nmi")
    inclination_deg: float = Field(default=28.5, ge=0, le=180, description="inclination xi [deg]")
    node_deg: float = Field(
        default=0.0,
        ge=-360,
        le=360,
        description="nodal regression angle beta at t = 0, from the autumnal equinox [deg]",
    )
    arg_latitude_deg: float = Field(
        default=0.0, ge=-360, le=360, description="orbit position alpha from the ascending node at t = 0 [deg]"
    )
    sun_angle_deg: float = Field(
        default=0.0, ge=-360, le=360, description="Sun ecliptic angle theta_s from the autumnal equinox at t = 0 [deg]"
    )
    j2_regression: bool = Field(default=True, description="include J2 nodal regression of the orbit")
    sun_motion: bool = Field(default=True, description="include the Sun's apparent motion (~0.9856 deg/day)")
    obliquity_deg: float = Field(default=23.45, ge=0, le=90, description="ecliptic obliquity gamma [deg]; 23°27'")


class InitialState(InputModel):
    pitch_deg: float = Field(default=0.0, ge=-360, le=360, description="theta about y_i at t = 0 (Eq. 2) [deg]")
    roll_deg: float = Field(default=0.0, ge=-90, le=90, description="phi about x_i' at t = 0 [deg]")
    yaw_deg: float = Field(default=0.0, ge=-360, le=360, description="psi about z_b at t = 0 [deg]")
    spin_rate_rpm: float = Field(default=0.109, ge=-60, le=60, description="body rate about z_b at t = 0 [rpm]")
    transverse_rates_deg_s: tuple[_Rate, _Rate] = Field(
        default=(0.0, 0.0), description="body rates about x_b and y_b at t = 0, within ±360 [deg/s]"
    )


class FineSunSensor(InputModel):
    fov_half_angle_deg: float = Field(
        default=32.0, gt=0, le=90, description="half-angle of the fine sensors' view [deg]; unstated in the paper"
    )
    noise_deg: float = Field(default=0.0, ge=0, le=10, description="1-sigma white noise per sample [deg]")
    bias_deg: tuple[float, float] = Field(default=(0.0, 0.0), description="bias of the x and y channels [deg]")
    quantization_deg: float = Field(default=0.0, ge=0, le=5, description="output quantum [deg]; 0 = none")


class CoarseSunSensor(InputModel):
    noise_deg: float = Field(default=0.0, ge=0, le=30, description="1-sigma direction noise [deg]")
    handover_deg: float = Field(
        default=20.0, gt=0, le=90,
        description="errors below this angle switch to the fine sensors [deg]; unstated in the paper",
    )  # fmt: skip


class RateGyros(InputModel):
    noise_deg_s: float = Field(default=0.0, ge=0, le=10, description="1-sigma white noise per sample [deg/s]")
    bias_deg_s: Vec3 = Field(default=(0.0, 0.0, 0.0), description="constant bias per axis [deg/s]")
    drift_deg_s_per_sqrt_s: float = Field(default=0.0, ge=0, le=1, description="bias random walk [deg/s/sqrt(s)]")
    scale_factor_error: Vec3 = Field(default=(0.0, 0.0, 0.0), description="fractional scale error per axis [-]")
    quantization_deg_s: float = Field(default=0.0, ge=0, le=1, description="output quantum [deg/s]; 0 = none")


class Sensors(InputModel):
    fine_sun: FineSunSensor = Field(default_factory=FineSunSensor)
    coarse_sun: CoarseSunSensor = Field(default_factory=CoarseSunSensor)
    gyros: RateGyros = Field(default_factory=RateGyros)


class AxisLaw(InputModel):
    """Rate-plus-position law and modulator of one axis (one row of Tables 1 and 2)."""

    deadzone_deg: float = Field(gt=0, le=45, description="modulator deadzone: on threshold [deg]")
    position_gain: float = Field(ge=0, le=100, description="position gain Kp [deg/deg]")
    rate_gain_s: float = Field(ge=0, le=1e5, description="rate gain KR [s] (deg of signal per deg/s)")
    hysteresis_pct: float = Field(
        ge=0, lt=100, description="modulator hysteresis: off threshold = deadzone x (1 - pct/100)"
    )
    error_limit_deg: float | None = Field(
        default=None, gt=0, le=180, description="limit on the position error signal [deg]; None = no limit"
    )


class AcquisitionParams(InputModel):
    """Mode 1 (Table 1)."""

    roll: AxisLaw = Field(
        default_factory=lambda: AxisLaw(
            deadzone_deg=0.4, position_gain=1, rate_gain_s=20, hysteresis_pct=20, error_limit_deg=20
        )
    )
    pitch: AxisLaw = Field(
        default_factory=lambda: AxisLaw(
            deadzone_deg=0.4, position_gain=1, rate_gain_s=20, hysteresis_pct=20, error_limit_deg=20
        )
    )
    yaw: AxisLaw = Field(
        default_factory=lambda: AxisLaw(deadzone_deg=0.4, position_gain=0, rate_gain_s=61, hysteresis_pct=95)
    )
    complete_error_deg: float = Field(
        default=1.0, gt=0, le=45, description="acquisition is complete when the error stays below this [deg]"
    )
    complete_hold_s: float = Field(default=60.0, ge=0, le=3600, description="... for this long [s]")


class ScanParams(InputModel):
    """Mode 2 (Table 2) and the periodic control timing; Mode 3 uses the same law."""

    roll: AxisLaw = Field(
        default_factory=lambda: AxisLaw(
            deadzone_deg=0.4, position_gain=1, rate_gain_s=30, hysteresis_pct=95, error_limit_deg=1.0
        )
    )
    pitch: AxisLaw = Field(
        default_factory=lambda: AxisLaw(deadzone_deg=0.4, position_gain=1, rate_gain_s=30, hysteresis_pct=95)
    )
    yaw: AxisLaw = Field(
        default_factory=lambda: AxisLaw(deadzone_deg=0.4, position_gain=0, rate_gain_s=610, hysteresis_pct=95)
    )
    revs_per_orbit: int = Field(
        default=10, ge=1, le=1000, description="spin reference: whole spacecraft revolutions per orbit"
    )
    control_interval_s: float = Field(default=200.0, gt=0, le=3600, description="length of each control interval [s]")
    arm_delay_deg: float = Field(
        default=10.0, ge=0, lt=180,
        description="first arming point after sunrise, in orbit angle [deg]; the second is 180 deg later; "
        "unstated in the paper",
    )  # fmt: skip
    zero_crossing_tolerance_deg: float = Field(
        default=0.5, gt=0, le=10, description="an interval starts when |delta_y| is below this [deg]"
    )


class OffsetParams(InputModel):
    """Mode 3 reference axis: offset from the Sun line."""

    offset_deg: float = Field(default=30.0, ge=0, le=30, description="angle from the Sun line (at most 30) [deg]")
    azimuth_deg: float = Field(
        default=90.0, ge=-360, le=360,
        description="direction of the offset, from x_i toward y_i in the x_i-y_i plane [deg]",
    )  # fmt: skip


class Control(InputModel):
    control_period_s: float = Field(
        default=0.05,
        ge=1e-4,
        le=10,
        description="flight-software period while loops are closed [s]; unstated in the paper",
    )
    acquisition: AcquisitionParams = Field(default_factory=AcquisitionParams)
    scan: ScanParams = Field(default_factory=ScanParams)
    offset: OffsetParams = Field(default_factory=OffsetParams)


class ModeCommand(InputModel):
    t_s: float = Field(ge=0, description="command time [s]")
    command: Literal["mode"] = "mode"
    mode: ModeName


class OffsetCommand(InputModel):
    t_s: float = Field(ge=0, description="command time [s]")
    command: Literal["offset"] = "offset"
    offset_deg: float = Field(ge=0, le=30, description="new offset of the reference from the Sun line [deg]")
    azimuth_deg: float = Field(default=90.0, ge=-360, le=360, description="direction of the offset [deg]")


class GainCommand(InputModel):
    t_s: float = Field(ge=0, description="command time [s]")
    command: Literal["gains"] = "gains"
    mode: Literal["acquisition", "scan"]
    axis: Literal["roll", "pitch", "yaw"]
    law: AxisLaw


class GroundUpdateCommand(InputModel):
    t_s: float = Field(ge=0, description="command time [s]")
    command: Literal["ground_update"] = "ground_update"
    attitude_noise_deg: float = Field(
        default=0.0, ge=0, le=10, description="1-sigma error of the star-tracker attitude sent up [deg]"
    )
    bias_correction: bool = Field(default=True, description="also upload the gyro drift-bias estimate")


ScheduleEntry = Annotated[
    ModeCommand | OffsetCommand | GainCommand | GroundUpdateCommand, Field(discriminator="command")
]


class Schedule(InputModel):
    initial_mode: ModeName = "free"
    commands: list[ScheduleEntry] = Field(default_factory=list, max_length=10000)
    auto_scan_after_acquisition: bool = Field(
        default=True, description="switch from acquisition to celestial scan once acquisition is complete"
    )


class TelemetrySettings(InputModel):
    sample_interval_s: float = Field(default=1.0, ge=1e-3, le=3600, description="telemetry sample interval [s]")
    channels: Annotated[
        list[str] | None,
        WithJsonSchema(
            {"anyOf": [{"type": "array", "items": {"type": "string", "enum": list(CHANNEL_NAMES)}}, {"type": "null"}]}
        ),
    ] = Field(default=None, description="channels to keep (t is always kept); null = all")

    @field_validator("channels")
    @classmethod
    def _known_channels(cls, v: list[str] | None) -> list[str] | None:
        if v is None:
            return v
        unknown = [c for c in v if c not in CHANNEL_NAMES]
        if unknown:
            raise ValueError(f"unknown channel(s): {', '.join(unknown)}")
        if "t" not in v:
            v = ["t", *v]
        return list(dict.fromkeys(v))


class Scenario(InputModel):
    """A complete, self-contained run definition."""

    name: str = Field(default="scenario", min_length=1, max_length=200)
    description: str = Field(default="", max_length=4000)
    duration_s: float = Field(gt=0, le=1e7, description="simulated duration [s]")
    step_s: float = Field(
        default=0.5,
        ge=1e-3,
        le=60,
        description="RK4 step while the loops are open [s]; a whole multiple of the control period",
    )
    seed: int = Field(default=0, ge=0, le=2**63 - 1, description="random seed of every noise source")
    max_rate_deg_s: float = Field(
        default=60.0, gt=0, le=1e4, description="a body rate above this fails the run as diverged [deg/s]"
    )
    spacecraft: Spacecraft
    orbit: Orbit = Field(default_factory=Orbit)
    initial: InitialState = Field(default_factory=InitialState)
    sensors: Sensors = Field(default_factory=Sensors)
    control: Control = Field(default_factory=Control)
    schedule: Schedule = Field(default_factory=Schedule)
    telemetry: TelemetrySettings = Field(default_factory=TelemetrySettings)

    @model_validator(mode="after")
    def _time_grid(self) -> Scenario:
        step_ns = _to_ns(self.step_s)
        ctrl_ns = _to_ns(self.control.control_period_s)
        if ctrl_ns <= 0 or step_ns <= 0:
            raise _fail(
                "Scenario", ("step_s",), self.step_s, "step_s and control.control_period_s must be at least 1 ns"
            )
        if step_ns % ctrl_ns:
            raise _fail(
                "Scenario", ("step_s",), self.step_s,
                f"step_s ({self.step_s} s) must be a whole multiple of control.control_period_s "
                f"({self.control.control_period_s} s)",
            )  # fmt: skip
        if _to_ns(self.duration_s) % step_ns:
            raise _fail(
                "Scenario", ("duration_s",), self.duration_s,
                f"step_s ({self.step_s} s) does not divide duration_s ({self.duration_s} s)",
            )  # fmt: skip
        if _to_ns(self.telemetry.sample_interval_s) % step_ns:
            raise _fail(
                "Scenario", ("telemetry", "sample_interval_s"), self.telemetry.sample_interval_s,
                f"telemetry.sample_interval_s ({self.telemetry.sample_interval_s} s) must be a whole multiple "
                f"of step_s ({self.step_s} s)",
            )  # fmt: skip
        if self.duration_s / self.control.control_period_s > 2e8:
            raise _fail(
                "Scenario", ("duration_s",), self.duration_s, "duration_s / control.control_period_s exceeds 2e8 ticks"
            )
        self._check_schedule()
        return self

    def _check_schedule(self) -> None:
        mode_times: set[int] = set()
        previous = -1.0
        for k, cmd in enumerate(self.schedule.commands):
            loc = ("schedule", "commands", k, "t_s")
            if cmd.t_s > self.duration_s:
                raise _fail(
                    "Scenario", loc, cmd.t_s, f"t_s {cmd.t_s} s is after the end of the run ({self.duration_s} s)"
                )
            if cmd.t_s < previous:
                raise _fail("Scenario", loc, cmd.t_s, f"commands must be in time order (t_s {cmd.t_s} < {previous})")
            previous = cmd.t_s
            if isinstance(cmd, ModeCommand):
                key = _to_ns(cmd.t_s)
                if key in mode_times:
                    raise _fail("Scenario", loc, cmd.t_s, f"two mode commands at t_s = {cmd.t_s} s overlap")
                mode_times.add(key)
