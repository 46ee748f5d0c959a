"""Unit conversions: imperial and degrees at the edges, SI and radians inside the engine.

Every imperial value of the paper passes through one of these helpers exactly once. They live in
schemas/ (which imports nothing of engine/ or service/) because the scenario schema converts the
paper's inputs too; the engine imports them from here.
"""

from __future__ import annotations

import math

FT_M = 0.3048  # [m] per international foot (exact)
LBF_N = 4.4482216152605  # [N] per pound-force (exact)
SLUG_KG = LBF_N / FT_M  # [kg] per slug: the mass that 1 lbf accelerates at 1 ft/s²
NMI_M = 1852.0  # [m] per nautical mile (exact)
SLUG_FT2_KG_M2 = SLUG_KG * FT_M**2  # [kg·m²] per slug·ft² (= 1.3558179483314 N·m·s²)
FT_LB_NM = LBF_N * FT_M  # [N·m] per ft·lbf (= 1.3558179483314004)
RPM_RAD_S = 2.0 * math.pi / 60.0  # [rad/s] per rpm
DEG = math.pi / 180.0  # [rad] per degree


def slug_ft2_to_kg_m2(value: float) -> float:
    """Inertia: slug·ft² -> kg·m²."""
    return value * SLUG_FT2_KG_M2


def kg_m2_to_slug_ft2(value: float) -> float:
    """Inertia: kg·m² -> slug·ft²."""
    return value / SLUG_FT2_KG_M2


def ft_lb_to_n_m(value: float) -> float:
    """Torque: ft·lbf -> N·m."""
    return value * FT_LB_NM


def n_m_to_ft_lb(value: float) -> float:
    """Torque: N·m -> ft·lbf."""
    return value / FT_LB_NM


def nmi_to_m(value: float) -> float:
    """Distance: nautical miles -> m."""
    return value * NMI_M


def rpm_to_rad_s(value: float) -> float:
    """Rate: rev/min -> rad/s."""
    return value * RPM_RAD_S


def rad_s_to_rpm(value: float) -> float:
    """Rate: rad/s -> rev/min."""
    return value / RPM_RAD_S


def deg_to_rad(value: float) -> float:
    """Angle: deg -> rad."""
    return value * DEG


def rad_to_deg(value: float) -> float:
    """Angle: rad -> deg."""
    return value / DEG
