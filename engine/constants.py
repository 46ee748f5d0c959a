"""Physical constants of the Earth and the ecliptic (SI)."""

from __future__ import annotations

import math

MU_EARTH_M3_S2 = 3.986004418e14  # [m³/s²] WGS-84 / IERS gravitational parameter
R_EARTH_M = 6378137.0  # [m] WGS-84 equatorial radius
J2_EARTH = 1.08262668e-3  # [-] second zonal harmonic (EGM2008)
OBLIQUITY_PAPER_RAD = math.radians(23.0 + 27.0 / 60.0)  # [rad] gamma = 23°27', as in the paper's Appendix
G0_M_S2 = 9.80665  # [m/s²] standard gravity (the definition of specific impulse)
SUN_RATE_RAD_S = math.radians(360.0 / 365.2422) / 86400.0  # [rad/s] mean apparent motion of the Sun, ~0.9856 deg/day
