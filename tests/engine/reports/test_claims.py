"""Numbers the paper prints, recomputed from first principles and compared with what the engine uses.

* K = 3 mu / r³ at 200 nmi: the paper gives 3.90e-6 (rad/s²); mu = 3.986004418e14 m³/s², r = R_E + 370.4 km.
* The celestial-scan spin: 10 revolutions per orbit, "0.109 rpm" in the text.
"""

from __future__ import annotations

import math

import pytest

from engine.constants import MU_EARTH_M3_S2, R_EARTH_M
from engine.core.layout import ORB_K, ORB_N
from engine.presets import resolve
from engine.reports import claims as paper
from engine.setup import build
from schemas.units import NMI_M


def test_gravity_gradient_constant_at_200_nmi() -> None:
    """K = 3 mu / r³ = 3.8907e-6 rad/s² at 200 nmi (paper: 3.90e-6, i.e. within 0.3 %); the run uses it (1e-12)."""
    r = R_EARTH_M + 200.0 * NMI_M
    K = 3.0 * MU_EARTH_M3_S2 / r**3
    assert K == pytest.approx(3.89e-6, abs=0.005e-6)
    assert K == pytest.approx(paper.K_RAD_S2, rel=3e-3)
    run = build(resolve("celestial-scan", {"duration_s": 1.0}))
    assert run.orb[ORB_K] == pytest.approx(K, rel=1e-12)


def test_celestial_scan_spin_is_ten_revolutions_per_orbit() -> None:
    """The celestial-scan preset spins at 10 revs per orbit = 0.10875 rpm (text: 0.109 rpm), period 5517 s."""
    r = R_EARTH_M + 200.0 * NMI_M
    period_s = 2.0 * math.pi * math.sqrt(r**3 / MU_EARTH_M3_S2)
    assert period_s == pytest.approx(5517.3, abs=0.1)
    rpm = 10.0 * 60.0 / period_s
    assert rpm == pytest.approx(0.1087, abs=1e-4)
    assert rpm == pytest.approx(0.109, abs=5e-4)
    scenario = resolve("celestial-scan", {"duration_s": 1.0})
    assert scenario.initial.spin_rate_rpm == pytest.approx(rpm, rel=1e-12)
    run = build(scenario)
    assert run.spin_ref_rad_s == pytest.approx(10.0 * run.orb[ORB_N], rel=1e-15)
    assert run.spin_ref_rad_s * 60.0 / (2.0 * math.pi) == pytest.approx(rpm, rel=1e-12)
