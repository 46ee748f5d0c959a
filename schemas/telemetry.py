"""The telemetry channel catalog: every recorded channel with its unit and meaning.

Column headers in CSV are ``{name}_{unit}`` (``delta_x_deg``); unitless channels keep their name.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Channel:
    name: str
    unit: str  # "" for dimensionless / enumerations
    description: str

    @property
    def column(self) -> str:
        return f"{self.name}_{self.unit}" if self.unit else self.name


CHANNELS: tuple[Channel, ...] = (
    Channel("t", "s", "simulated time since the start of the run"),
    Channel("mode", "", "control mode: 0 free, 1 sun acquisition, 2 celestial scan, 3 offset scan"),
    Channel("q0", "", "attitude quaternion q_BI, scalar part (body from inertial frame I)"),
    Channel("q1", "", "attitude quaternion q_BI, x part"),
    Channel("q2", "", "attitude quaternion q_BI, y part"),
    Channel("q3", "", "attitude quaternion q_BI, z part"),
    Channel("theta", "deg", "pitch angle about y_i (Eq. 2), true attitude relative to the quasi-inertial frame"),
    Channel("phi", "deg", "roll angle about x_i' (Eq. 2)"),
    Channel("psi", "deg", "yaw (spin) angle about z_b (Eq. 2), wrapped to (-180, 180]"),
    Channel("delta_x", "deg", "true sun-pointing error in the body y-z plane: asin(y_b . z_i) (Eq. 15)"),
    Channel("delta_y", "deg", "true sun-pointing error in the body x-z plane: -asin(x_b . z_i) (Eq. 15)"),
    Channel("error", "deg", "true angle between the spin axis z_b and the Sun line z_i"),
    Channel(
        "ref_error", "deg", "true angle between z_b and the commanded reference axis (the Sun line or the offset axis)"
    ),
    Channel("omega_x", "deg_s", "true body rate about x_b"),
    Channel("omega_y", "deg_s", "true body rate about y_b"),
    Channel("omega_z", "deg_s", "true body rate about z_b (spin rate)"),
    Channel("spin_rate_error", "pct", "spin rate relative to the scan reference (revs per orbit), in percent"),
    Channel("mu_x", "", "fine sun sensor output, roll channel (sin delta_x with sensor errors); 0 when invalid"),
    Channel("mu_y", "", "fine sun sensor output, pitch channel (-sin delta_y with sensor errors); 0 when invalid"),
    Channel("sun_valid", "", "1 when a sun sensor sees the Sun (not in eclipse, within field of view)"),
    Channel("gyro_x", "deg_s", "rate gyro output about x_b"),
    Channel("gyro_y", "deg_s", "rate gyro output about y_b"),
    Channel("gyro_z", "deg_s", "rate gyro output about z_b"),
    Channel("err_x", "deg", "flight-software roll error (delta_x or the gyro-derived delta_x1), after limiting"),
    Channel("err_y", "deg", "flight-software pitch error (delta_y or delta_y1), after limiting"),
    Channel("psi1", "deg", "gyro-derived yaw attitude psi_1, telemetered for ground updates (Fig. 3)"),
    Channel("thr_x", "", "roll thruster state: -1, 0, +1 (fraction of the sample interval, signed, when averaged)"),
    Channel("thr_y", "", "pitch thruster state, as thr_x"),
    Channel("thr_z", "", "yaw thruster state, as thr_x"),
    Channel("torque_gg_x", "nm", "gravity-gradient torque about x_b"),
    Channel("torque_gg_y", "nm", "gravity-gradient torque about y_b"),
    Channel("torque_gg_z", "nm", "gravity-gradient torque about z_b"),
    Channel("h_x", "nms", "inertial angular momentum, frame I x component"),
    Channel("h_y", "nms", "inertial angular momentum, frame I y component"),
    Channel("h_z", "nms", "inertial angular momentum, frame I z component"),
    Channel("impulse", "nms", "cumulative thruster angular impulse, all axes (sum of |torque| x on-time)"),
    Channel("propellant", "kg", "cumulative propellant used"),
    Channel("in_eclipse", "", "1 while the spacecraft is in the Earth's shadow (cylindrical model)"),
    Channel("control_active", "", "1 while the attitude loops are closed"),
)

CHANNELS_BY_NAME: dict[str, Channel] = {c.name: c for c in CHANNELS}
CHANNEL_NAMES: tuple[str, ...] = tuple(c.name for c in CHANNELS)
