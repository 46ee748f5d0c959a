"""The control law (engine.core.fsw.law) against the paper's Tables 1 and 2.

**Validation Test Description**

Fig. 3's law per axis is e = Kp limit(delta) + KR omega on roll and pitch, and a rate loop about the
spin reference on yaw, e_z = KR_z (omega_z - omega_ref). The gains are read from the scenario into
LAW; here they are compared with the tables as printed, then the signals are worked out by hand
for given errors and rates.

**Test Parameters**

Table 1 (sun acquisition): deadzone 0.4 deg, position gain 1, 1, 0, rate gain 20, 20, 61 s,
hysteresis 20, 20, 95 %. Table 2 (celestial scan): 0.4 deg, 1, 1, 0, 30, 30, 610 s, 95, 95, 95 %.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from engine.core import layout
from engine.core.fsw.law import control_law, control_signals, limited_errors
from engine.presets import resolve
from engine.setup import build
from schemas.units import DEG

# (deadzone [deg], position gain, rate gain [s], hysteresis [%]) per axis, as printed.
TABLE_1 = ((0.4, 1.0, 20.0, 20.0), (0.4, 1.0, 20.0, 20.0), (0.4, 0.0, 61.0, 95.0))
TABLE_2 = ((0.4, 1.0, 30.0, 95.0), (0.4, 1.0, 30.0, 95.0), (0.4, 0.0, 610.0, 95.0))


@pytest.mark.parametrize(("law_set", "table"), [(layout.LAW_ACQ, TABLE_1), (layout.LAW_SCAN, TABLE_2)])
def test_the_presets_take_the_tables_gains(law_set: int, table: tuple) -> None:
    LAW = build(resolve("mission")).LAW
    for axis, (d_deg, kp, kr, h_pct) in enumerate(table):
        assert LAW[law_set, axis, layout.LAW_D] == pytest.approx(d_deg * DEG, rel=1e-15)
        assert LAW[law_set, axis, layout.LAW_KP] == kp
        assert LAW[law_set, axis, layout.LAW_KR] == kr
        assert LAW[law_set, axis, layout.LAW_H] == pytest.approx(h_pct / 100.0, rel=1e-15)


def _table_law(law_set: int, table: tuple, limit_rad: float = math.inf) -> np.ndarray:
    LAW = np.zeros((2, 3, layout.LAW_FIELDS))
    for axis, (d_deg, kp, kr, h_pct) in enumerate(table):
        LAW[law_set, axis] = (d_deg * DEG, kp, kr, h_pct / 100.0, limit_rad)
    return LAW


def test_signals_of_table_2_by_hand() -> None:
    """Roll 0.2 deg and 0.001 deg/s: 0.2 + 30 x 0.001 = 0.23 deg; pitch -0.1 deg, 0.002 deg/s:
    -0.1 + 0.06 = -0.04 deg; yaw 0.1 % above a 0.6 deg/s reference: 610 x 6e-4 = 0.366 deg."""
    LAW = _table_law(layout.LAW_SCAN, TABLE_2)
    e = control_signals(0.2 * DEG, -0.1 * DEG, True, 0.001 * DEG, 0.002 * DEG, 0.6006 * DEG, 0.6 * DEG, LAW, 1)
    assert e == pytest.approx((0.23 * DEG, -0.04 * DEG, 0.366 * DEG), rel=1e-12)


def test_without_a_position_the_law_is_rate_only() -> None:
    """No valid position error (eclipse): the position gains drop out, e = KR omega (Table 1: 20 s)."""
    LAW = _table_law(layout.LAW_ACQ, TABLE_1)
    e = control_signals(5.0 * DEG, -5.0 * DEG, False, 0.01 * DEG, -0.02 * DEG, 0.0, 0.0, LAW, 0)
    assert e == pytest.approx((0.2 * DEG, -0.4 * DEG, 0.0), rel=1e-12, abs=0.0)


def test_errors_are_limited_and_kept() -> None:
    """Mode 2 limits the roll sensor at 1 deg: 3 deg and -3 deg come out as +-1 deg, and F keeps them."""
    LAW = _table_law(layout.LAW_SCAN, TABLE_2, limit_rad=1.0 * DEG)
    F = np.zeros(layout.F_SIZE)
    assert limited_errors(3.0 * DEG, -3.0 * DEG, LAW, 1, F) == (1.0 * DEG, -1.0 * DEG)
    assert (F[layout.F_ERR_X], F[layout.F_ERR_Y]) == (1.0 * DEG, -1.0 * DEG)


@pytest.mark.parametrize(
    ("mode", "active", "closed", "law_set"),
    [
        (layout.MODE_FREE, False, False, layout.LAW_SCAN),
        (layout.MODE_SCAN, False, False, layout.LAW_SCAN),
        (layout.MODE_SCAN, True, True, layout.LAW_SCAN),
        (layout.MODE_OFFSET, True, True, layout.LAW_SCAN),
        (layout.MODE_ACQ, True, True, layout.LAW_ACQ),
    ],
)
def test_the_law_of_each_mode(mode: int, active: bool, closed: bool, law_set: int) -> None:
    """Table 1 in Mode 1 (yaw about zero rate), Table 2 in the scan modes (yaw about the spin
    reference); the loops open outside acquisition and the control intervals."""
    LAW = np.zeros((2, 3, layout.LAW_FIELDS))
    LAW[layout.LAW_ACQ] = _table_law(layout.LAW_ACQ, TABLE_1)[layout.LAW_ACQ]
    LAW[layout.LAW_SCAN] = _table_law(layout.LAW_SCAN, TABLE_2)[layout.LAW_SCAN]
    P = np.zeros(layout.P_SIZE)
    P[layout.P_SPIN_REF] = 0.6 * DEG
    PI = np.zeros(layout.PI_SIZE, dtype=np.int64)
    F = np.zeros(layout.F_SIZE)
    out = control_law(mode, active, 0.0, 0.0, True, False, 0.0, 0.0, 0.6 * DEG, F, P, PI, LAW)
    got_set, e_z, got_closed = out[0], out[3], out[4]
    assert (got_set, got_closed) == (law_set, closed)
    if closed:
        spin_ref = 0.0 if mode == layout.MODE_ACQ else 0.6 * DEG
        kr_z = TABLE_1[2][2] if mode == layout.MODE_ACQ else TABLE_2[2][2]
        assert e_z == pytest.approx(kr_z * (0.6 * DEG - spin_ref), abs=1e-15)
