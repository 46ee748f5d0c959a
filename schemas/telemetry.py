"""The telemetry channel catalog: every recorded channel with its unit and meaning.

Units are UCUM codes (case-sensitive, https://ucum.org): ``s``, ``deg``, ``deg/s``, ``%``, ``kg``,
``N.m`` (newton metre), ``N.m.s`` (newton metre second, angular momentum and impulse); ``1`` marks a
dimensionless channel (quaternion parts, sensor outputs, 0/1 flags, mode codes and thruster states).
This catalog is the one place where a channel's unit is written; the API serves it at
``GET /v1/telemetry/channels`` and in every telemetry JSON document.

CSV column headers are ``{name}_{suffix}`` (``delta_x_deg``, ``omega_z_deg_s``, ``torque_gg_x_N_m``),
the suffix being the UCUM code spelled for an identifier (:func:`column_suffix`); dimensionless
channels keep their bare name.
"""

from __future__ import annotations

from dataclasses import dataclass

DIMENSIONLESS = "1"  # UCUM's unity


def column_suffix(ucum: str) -> str:
    """The UCUM code as an identifier: ``.`` and ``/`` become ``_``, ``%`` becomes ``pct``; unity is empty."""
    if ucum == DIMENSIONLESS:
        return ""
    return ucum.replace("%", "pct").replace(".", "_").replace("/", "_")


@dataclass(frozen=True)
class Channel:
    name: str
    ucum: str  # UCUM code of the unit; "1" when dimensionless
    description: str

    @property
    def unit(self) -> str:
        """The unit as a column suffix (``deg_s``, ``pct``; empty when dimensionless), as the engine keys its scales."""
        return column_suffix(self.ucum)

    @property
    def column(self) -> str:
        """CSV header: ``name_suffix``, or the bare name of a dimensionless channel."""
        return f"{self.name}_{self.unit}" if self.unit else self.name


CHANNELS: tuple[Channel, ...] = (
    Channel("t", "s", "simulated time since the start of the run"),
    Channel("mode", "1", "control mode: 0 free, 1 sun acquisition, 2 celestial scan, 3 offset scan"),
    Channel("q0", "1", "attitude quaternion q_BI, scalar part (body from inertial frame I)"),
    Channel("q1", "1", "attitude quaternion q_BI, x part"),
    Channel("q2", "1", "attitude quaternion q_BI, y part"),
    Channel("q3", "1", "attitude quaternion q_BI, z part"),
    Channel("theta", "deg", "pitch angle about y_i (Eq. 2), true attitude relative to the quasi-inertial frame"),
    Channel("phi", "deg", "roll angle about x_i' (Eq. 2)"),
    Channel("psi", "deg", "yaw (spin) angle about z_b (Eq. 2), wrapped to (-180, 180]"),
    Channel("delta_x", "deg", "true sun-pointing error in the body y-z plane: asin(y_b . z_i) (Eq. 15)"),
    Channel("delta_y", "deg", "true sun-pointing error in the body x-z plane: -asin(x_b . z_i) (Eq. 15)"),
    Channel("error", "deg", "true angle between the spin axis z_b and the Sun line z_i"),
    Channel(
        "ref_error", "deg", "true angle between z_b and the commanded reference axis (the Sun line or the offset axis)"
    ),
    Channel("omega_x", "deg/s", "true body rate about x_b"),
    Channel("omega_y", "deg/s", "true body rate about y_b"),
    Channel("omega_z", "deg/s", "true body rate about z_b (spin rate)"),
    Channel("spin_rate_error", "%", "spin rate relative to the scan reference (revs per orbit), in percent"),
    Channel("mu_x", "1", "fine sun sensor output, roll channel (sin delta_x with sensor errors); 0 when invalid"),
    Channel("mu_y", "1", "fine sun sensor output, pitch channel (-sin delta_y with sensor errors); 0 when invalid"),
    Channel("sun_valid", "1", "1 when a sun sensor sees the Sun (not in eclipse, within field of view)"),
    Channel("gyro_x", "deg/s", "rate gyro output about x_b"),
    Channel("gyro_y", "deg/s", "rate gyro output about y_b"),
    Channel("gyro_z", "deg/s", "rate gyro output about z_b"),
    Channel("err_x", "deg", "flight-software roll error (delta_x or the gyro-derived delta_x1), after limiting"),
    Channel("err_y", "deg", "flight-software pitch error (delta_y or delta_y1), after limiting"),
    Channel("psi1", "deg", "gyro-derived yaw attitude psi_1, telemetered for ground updates (Fig. 3)"),
    Channel("thr_x", "1", "roll thruster state: -1, 0, +1 (fraction of the sample interval, signed, when averaged)"),
    Channel("thr_y", "1", "pitch thruster state, as thr_x"),
    Channel("thr_z", "1", "yaw thruster state, as thr_x"),
    Channel("torque_gg_x", "N.m", "gravity-gradient torque about x_b"),
    Channel("torque_gg_y", "N.m", "gravity-gradient torque about y_b"),
    Channel("torque_gg_z", "N.m", "gravity-gradient torque about z_b"),
    Channel("h_x", "N.m.s", "inertial angular momentum, frame I x component"),
    Channel("h_y", "N.m.s", "inertial angular momentum, frame I y component"),
    Channel("h_z", "N.m.s", "inertial angular momentum, frame I z component"),
    Channel("impulse", "N.m.s", "cumulative thruster angular impulse, all axes (sum of |torque| x on-time)"),
    Channel("propellant", "kg", "cumulative propellant used"),
    Channel("in_eclipse", "1", "1 while the spacecraft is in the Earth's shadow (cylindrical model)"),
    Channel("control_active", "1", "1 while the attitude loops are closed"),
)

CHANNELS_BY_NAME: dict[str, Channel] = {c.name: c for c in CHANNELS}
CHANNEL_NAMES: tuple[str, ...] = tuple(c.name for c in CHANNELS)
