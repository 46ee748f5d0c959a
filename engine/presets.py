"""The paper's runs as scenarios (Scenario JSON dicts); the imperial values converted once, here."""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import cache
from typing import Any

from engine.constants import OBLIQUITY_PAPER_RAD
from schemas.units import slug_ft2_to_kg_m2

SCAN_INERTIA_SLUG_FT2 = (4580.0, 53700.0, 55700.0)  # celestial-scan simulation, "System Performance"
ACQ_INERTIA_SLUG_FT2 = (4824.0, 77140.0, 78214.0)  # sun-acquisition simulation
ALTITUDE_M = 370400.0  # [m] 200 nmi
INCLINATION_DEG = 28.5  # [deg]
PEAK_NODE_DEG = 0.0  # [deg] beta; the Sun angle below then puts the Sun 45 deg from the orbit plane


def _inertia(values: tuple[float, float, float]) -> list[float]:
    return [slug_ft2_to_kg_m2(v) for v in values]


@cache
def peak_secular_sun_angle_deg(node_deg: float = PEAK_NODE_DEG, inclination_deg: float = INCLINATION_DEG) -> float:
    """theta_s [deg] in (0, 180) where the Sun is 45 deg from the orbit plane (Eq. A19, + sign branch).

    Eq. A19's left side is A cos(theta) - B sin(theta) = R cos(theta + p); solve R cos(theta + p) = -1/sqrt(2)
    (the Sun below the orbit plane for beta = 0) for the smallest positive theta.
    """
    xi, beta, g = math.radians(inclination_deg), math.radians(node_deg), OBLIQUITY_PAPER_RAD
    A = math.sin(xi) * math.sin(beta)
    B = math.cos(g) * math.sin(xi) * math.cos(beta) + math.sin(g) * math.cos(xi)
    R, p = math.hypot(A, B), math.atan2(B, A)
    target = math.cos(math.pi / 4.0) / R
    if target > 1.0:
        raise ValueError("no geometry with the Sun 45 deg from this orbit plane")
    candidates = []
    for sign in (1.0, -1.0):
        for base in (math.acos(sign * target), -math.acos(sign * target)):
            th = (base - p) % (2.0 * math.pi)
            candidates.append(th)
    return math.degrees(min(th for th in candidates if 0.0 < th < math.pi))


@cache
def sunrise_arg_latitude_deg(node_deg: float, inclination_deg: float, sun_angle_deg: float) -> float:
    """Orbit position alpha [deg] of sunrise (shadow exit), cylindrical shadow, frozen geometry."""
    from engine.analysis.orbit import CircularOrbit

    orbit = CircularOrbit.from_altitude(
        ALTITUDE_M, math.radians(inclination_deg), math.radians(node_deg), 0.0, math.radians(sun_angle_deg),
        j2_regression=False, sun_motion=False,
    )  # fmt: skip
    crossings = orbit.shadow_crossings(0.0, orbit.period_s, step_s=5.0)
    sunrise = [t for t, kind in crossings if kind == "sunrise"]
    if not sunrise:
        raise ValueError("this orbit has no eclipse")
    return math.degrees(orbit.mean_motion_rad_s * sunrise[0]) % 360.0


def _orbit(alpha_after_sunrise_deg: float) -> dict[str, Any]:
    theta = peak_secular_sun_angle_deg()
    alpha0 = sunrise_arg_latitude_deg(PEAK_NODE_DEG, INCLINATION_DEG, theta) + alpha_after_sunrise_deg
    return {
        "altitude_m": ALTITUDE_M,
        "inclination_deg": INCLINATION_DEG,
        "node_deg": PEAK_NODE_DEG,
        "arg_latitude_deg": round(alpha0 % 360.0, 9),
        "sun_angle_deg": round(theta, 9),
        "j2_regression": True,
        "sun_motion": True,
        "obliquity_deg": 23.45,
    }


def _revs_rpm(revs_per_orbit: int) -> float:
    from engine.analysis.orbit import orbit_period
    from engine.constants import R_EARTH_M

    return revs_per_orbit / orbit_period(R_EARTH_M + ALTITUDE_M) * 60.0


def gg_free_spin() -> dict[str, Any]:
    return {
        "name": "gg-free-spin",
        "description": "The celestial-scan vehicle spinning freely at 0.109 rpm under gravity gradient, "
        "200 nmi / 28.5 deg orbit at the peak secular torque, no control, 200 minutes.",
        "duration_s": 12000.0,
        "step_s": 0.5,
        "spacecraft": {"inertia_kg_m2": _inertia(SCAN_INERTIA_SLUG_FT2)},
        "orbit": _orbit(10.0),
        "initial": {"spin_rate_rpm": 0.109},
        "schedule": {"initial_mode": "free"},
        "telemetry": {"sample_interval_s": 1.0},
    }


def sun_acquisition() -> dict[str, Any]:
    return {
        "name": "sun-acquisition",
        "description": "Mode 1 (Table 1): z axis pointing away from the Sun, 1 deg/s about each axis; "
        "inertias 4824, 77140, 78214 slug·ft².",
        "duration_s": 600.0,
        "step_s": 0.5,
        "spacecraft": {"inertia_kg_m2": _inertia(ACQ_INERTIA_SLUG_FT2)},
        "orbit": _orbit(30.0),
        "initial": {"pitch_deg": 180.0, "spin_rate_rpm": 1.0 / 6.0, "transverse_rates_deg_s": [1.0, 1.0]},
        "schedule": {"initial_mode": "acquisition", "auto_scan_after_acquisition": False},
        "telemetry": {"sample_interval_s": 0.5},
    }


def celestial_scan() -> dict[str, Any]:
    return {
        "name": "celestial-scan",
        "description": "Mode 2 (Table 2): periodic control every half orbit at the peak secular torque, "
        "200 nmi / 28.5 deg, 10 revolutions per orbit (0.109 rpm), 200 minutes (Figs. 5-8).",
        "duration_s": 12000.0,
        "step_s": 0.5,
        "spacecraft": {"inertia_kg_m2": _inertia(SCAN_INERTIA_SLUG_FT2)},
        "orbit": _orbit(10.0),
        "initial": {"spin_rate_rpm": _revs_rpm(10)},
        "schedule": {"initial_mode": "celestial_scan"},
        "telemetry": {"sample_interval_s": 1.0},
    }


def offset_angles_deg(offset_deg: float, azimuth_deg: float) -> tuple[float, float]:
    """(pitch, roll) [deg] of Eq. 2 that put z_b on the offset axis (offset from z_i toward azimuth)."""
    o, a = math.radians(offset_deg), math.radians(azimuth_deg)
    ref = (math.sin(o) * math.cos(a), math.sin(o) * math.sin(a), math.cos(o))
    roll = -math.asin(ref[1])  # z_b = (sin th cos ph, -sin ph, cos ph cos th) in frame i
    pitch = math.atan2(ref[0], ref[2])
    return math.degrees(pitch), math.degrees(roll)


def offset_scan() -> dict[str, Any]:
    pitch, roll = offset_angles_deg(30.0, 90.0)
    scenario = celestial_scan()
    scenario.update(
        name="offset-scan",
        description="Mode 3: the scan axis 30 deg from the Sun line, errors from the rate gyros "
        "('fictitious sun'), the same control law; 200 minutes.",
    )
    scenario["initial"] = {**scenario["initial"], "pitch_deg": round(pitch, 12), "roll_deg": round(roll, 12)}
    scenario["control"] = {"offset": {"offset_deg": 30.0, "azimuth_deg": 90.0}}
    scenario["schedule"] = {
        "initial_mode": "offset_scan",
        "commands": [{"t_s": 0.0, "command": "ground_update"}],
    }
    return scenario


def mission() -> dict[str, Any]:
    return {
        "name": "mission",
        "description": "Sun acquisition from an anti-Sun attitude, automatic hand-over to celestial scan, "
        "then a 30 deg offset scan from t = 2 h with a ground update, 4 hours in all.",
        "duration_s": 14400.0,
        "step_s": 0.5,
        "spacecraft": {"inertia_kg_m2": _inertia(SCAN_INERTIA_SLUG_FT2)},
        "orbit": _orbit(30.0),
        "initial": {"pitch_deg": 180.0, "spin_rate_rpm": 1.0 / 6.0, "transverse_rates_deg_s": [1.0, 1.0]},
        "control": {"offset": {"offset_deg": 30.0, "azimuth_deg": 90.0}},
        "schedule": {
            "initial_mode": "acquisition",
            "auto_scan_after_acquisition": True,
            "commands": [
                {"t_s": 7200.0, "command": "ground_update"},
                {"t_s": 7200.0, "command": "mode", "mode": "offset_scan"},
            ],
        },
        "telemetry": {"sample_interval_s": 1.0},
    }


PRESETS: dict[str, Callable[[], dict[str, Any]]] = {
    "gg-free-spin": gg_free_spin,
    "sun-acquisition": sun_acquisition,
    "celestial-scan": celestial_scan,
    "offset-scan": offset_scan,
    "mission": mission,
}


def preset_names() -> list[str]:
    return list(PRESETS)


def get_preset(name: str) -> dict[str, Any]:
    """The preset's scenario as a plain dict (a fresh copy). KeyError for an unknown name."""
    return PRESETS[name]()


def resolve(preset: str | None, overrides: dict[str, Any] | None = None, scenario: dict[str, Any] | None = None) -> Any:
    """A validated Scenario from a preset (or a full scenario dict) with dotted-path overrides.

    Raises KeyError for an unknown preset, schemas.overrides.OverrideError for a bad path and
    pydantic.ValidationError for a bad value.
    """
    from schemas.overrides import apply_overrides
    from schemas.scenario import Scenario

    base = get_preset(preset) if preset is not None else dict(scenario or {})
    return Scenario.model_validate(apply_overrides(base, overrides or {}, Scenario))
