"""The pulse modulator (engine.core.fsw.modulator.schmitt) against a hand-derived truth table (Tables 1-2).

**Validation Test Description**

``schmitt(e, state, deadzone, hysteresis)`` is a Schmitt trigger per axis (Fig. 3): the thruster fires
with the torque opposing the error e (state -1 for e > 0, +1 for e < 0) once |e| exceeds the deadzone
D, and keeps firing until |e| falls to the off threshold. The paper's tables give the modulator
hysteresis in percent; this project reads it as

    off threshold = deadzone x (1 - pct / 100)

so 20 % (Table 1, roll and pitch) switches off at 0.8 D and 95 % (Tables 1-2 yaw, Table 2 roll and
pitch) switches off at 0.05 D; 0 % is a plain relay with deadzone. The truth table below is written
out by hand from that reading, region by region, for each previous state; it is not computed from
the code under test. The hysteresis loop test sweeps e up and down and finds the switching points.

**Test Parameters**

hysteresis 0 %, 20 %, 95 %; deadzone 0.4 deg (Tables 1-2; the modulator is unit-agnostic, the value
is used as is); previous state 0, -1, +1; e in each region: beyond +D, between the off threshold and
D, inside the off band (both signs), between -D and -off, beyond -D.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from engine.core import layout
from engine.core.fsw.modulator import schmitt
from engine.presets import resolve
from engine.setup import build
from schemas.units import DEG

D = 0.4  # [deg] Tables 1-2 control deadzone, every axis
EXACT = 0.0  # the modulator returns one of -1, 0, +1: compared exactly

# Region -> error value, as a fraction of the thresholds (filled per hysteresis below).
REGIONS = ("beyond +D", "between +off and +D", "inside +off", "inside -off", "between -D and -off", "beyond -D")

# Hand-derived truth table: new command for each previous state and region (hysteresis > 0).
#   state 0 (off):            fires only beyond the deadzone, torque opposing e.
#   state -1 (firing, e > 0): stays on down to +off; a sign reversal beyond -D switches directly.
#   state +1 (firing, e < 0): mirror image.
TRUTH_WITH_HYSTERESIS = {
    0.0: (-1.0, 0.0, 0.0, 0.0, 0.0, +1.0),
    -1.0: (-1.0, -1.0, 0.0, 0.0, 0.0, +1.0),
    +1.0: (-1.0, 0.0, 0.0, 0.0, +1.0, +1.0),
}


def _region_values(deadzone: float, hysteresis: float) -> tuple[float, ...]:
    """One error value strictly inside each region of REGIONS."""
    off = deadzone * (1.0 - hysteresis)
    return (
        1.5 * deadzone,
        0.5 * (off + deadzone),
        0.5 * off,
        -0.5 * off,
        -0.5 * (off + deadzone),
        -1.5 * deadzone,
    )


@pytest.mark.parametrize("hysteresis_pct", [20.0, 95.0])
@pytest.mark.parametrize("state", [0.0, -1.0, +1.0])
def test_truth_table_with_hysteresis(hysteresis_pct: float, state: float) -> None:
    """Every (previous state, error region) cell of the hand-derived table, for Tables 1-2 hysteresis."""
    h = hysteresis_pct / 100.0
    for region, e, expected in zip(REGIONS, _region_values(D, h), TRUTH_WITH_HYSTERESIS[state], strict=True):
        got = schmitt(e, state, D, h)
        assert abs(got - expected) <= EXACT, f"h={hysteresis_pct}% state={state} {region} (e={e}): {got}"


# With 0 % hysteresis the off threshold equals the deadzone: there is no band where the state matters.
TRUTH_NO_HYSTERESIS = {  # regions: beyond +D, inside (+), inside (-), beyond -D
    0.0: (-1.0, 0.0, 0.0, +1.0),
    -1.0: (-1.0, 0.0, 0.0, +1.0),
    +1.0: (-1.0, 0.0, 0.0, +1.0),
}


@pytest.mark.parametrize("state", [0.0, -1.0, +1.0])
def test_truth_table_zero_hysteresis_is_a_relay_with_deadzone(state: float) -> None:
    """0 %: the output depends on e only (fires beyond +-D, off inside), whatever the previous state."""
    values = (1.5 * D, 0.5 * D, -0.5 * D, -1.5 * D)
    for e, expected in zip(values, TRUTH_NO_HYSTERESIS[state], strict=True):
        got = schmitt(e, state, D, 0.0)
        assert abs(got - expected) <= EXACT, f"state={state} e={e}: {got}"


@pytest.mark.parametrize("hysteresis_pct", [0.0, 20.0, 95.0])
def test_deadzone_edge_is_strict(hysteresis_pct: float) -> None:
    """Off at exactly |e| = D (the on condition is |e| > D), on just beyond it."""
    h = hysteresis_pct / 100.0
    assert schmitt(D, 0.0, D, h) == 0.0
    assert schmitt(-D, 0.0, D, h) == 0.0
    assert schmitt(math.nextafter(D, math.inf), 0.0, D, h) == -1.0
    assert schmitt(math.nextafter(-D, -math.inf), 0.0, D, h) == 1.0


def _sweep(deadzone: float, hysteresis: float, step: float) -> tuple[np.ndarray, np.ndarray]:
    """Errors from -2D up to +2D and back down to -2D and up to 0, with the modulator output at each."""
    n = round(2.0 * deadzone / step)
    k = np.concatenate([np.arange(-n, n + 1), np.arange(n - 1, -n - 1, -1), np.arange(-n + 1, 1)])
    e = k * step
    out = np.empty_like(e)
    state = 0.0
    for i, ei in enumerate(e):
        state = schmitt(float(ei), state, deadzone, hysteresis)
        out[i] = state
    return e, out


@pytest.mark.parametrize("hysteresis_pct", [0.0, 20.0, 95.0])
def test_hysteresis_loop_switching_points(hysteresis_pct: float) -> None:
    """Sweeping e up then down traces the loop: on at +-D, off at +-D (1 - pct/100).

    Going up from -2D: +1 (firing against negative e) until e reaches -off, then 0, then -1 once e
    exceeds +D; coming down, -1 persists until e reaches +off, then 0, then +1 beyond -D.
    """
    h = hysteresis_pct / 100.0
    step = 1e-5
    e, out = _sweep(D, h, step)
    off = D * (1.0 - h)
    change = np.nonzero(np.diff(out) != 0.0)[0] + 1  # indices where the output changed
    transitions = [(float(out[i - 1]), float(out[i]), float(e[i])) for i in change]
    expected = [
        (1.0, 0.0, -off),  # up: +1 -> 0 at -off
        (0.0, -1.0, D),  # up: 0 -> -1 just beyond +D
        (-1.0, 0.0, off),  # down: -1 -> 0 at +off
        (0.0, 1.0, -D),  # down: 0 -> +1 just beyond -D
        (1.0, 0.0, -off),  # up again: +1 -> 0 at -off
    ]
    assert [t[:2] for t in transitions] == [x[:2] for x in expected]
    for (_, _, got), (_, _, want) in zip(transitions, expected, strict=True):
        assert abs(got - want) <= 1.0001 * step, f"switch at {got}, expected {want} (h={hysteresis_pct}%)"


def test_tables_hysteresis_reading_in_the_built_law() -> None:
    """Tables 1-2 reach the flight software as deadzone [rad] and hysteresis fraction pct/100.

    The modulator hysteresis column (percent) is read as: off threshold = deadzone x (1 - pct/100).
    """
    run = build(resolve("celestial-scan"))
    law = run.LAW
    tol = 1e-15  # [rad] / [-] exact conversions
    table1 = {0: (0.4, 1.0, 20.0, 20.0), 1: (0.4, 1.0, 20.0, 20.0), 2: (0.4, 0.0, 61.0, 95.0)}
    table2 = {0: (0.4, 1.0, 30.0, 95.0), 1: (0.4, 1.0, 30.0, 95.0), 2: (0.4, 0.0, 610.0, 95.0)}
    for law_set, table in ((layout.LAW_ACQ, table1), (layout.LAW_SCAN, table2)):
        for axis, (dz_deg, kp, kr, pct) in table.items():
            row = law[law_set, axis]
            assert abs(row[layout.LAW_D] - dz_deg * DEG) <= tol
            assert abs(row[layout.LAW_KP] - kp) <= tol
            assert abs(row[layout.LAW_KR] - kr) <= tol
            assert abs(row[layout.LAW_H] - pct / 100.0) <= tol
            off_rad = row[layout.LAW_D] * (1.0 - row[layout.LAW_H])
            assert abs(off_rad - dz_deg * (1.0 - pct / 100.0) * DEG) <= tol


@pytest.mark.parametrize(
    ("rate_gain_s", "paper_rpm", "rel_tol"),
    [(61.0, 0.0011, 0.01), (610.0, 0.00011, 0.01)],  # Table 1 and Table 2, note a
)
def test_yaw_rate_deadzone_of_the_tables(rate_gain_s: float, paper_rpm: float, rel_tol: float) -> None:
    """Note a of Tables 1-2: a yaw deadzone of 0.4 deg with rate gain KR gives a rate deadzone D/KR.

    0.4 deg / 61 s = 6.557e-3 deg/s = 0.00109 rpm ("0.0011 rpm"; the text's 6.55e-3 deg/s), and
    0.4 / 610 = 1.09e-4 rpm ("0.00011 rpm, 0.1 percent of bias" of 0.109 rpm). The modulator fed with
    e = KR omega switches on exactly above that rate.
    """
    dz = 0.4 * DEG
    w_on = dz / rate_gain_s  # [rad/s]
    rpm = w_on * 60.0 / (2.0 * math.pi)
    assert abs(rpm - paper_rpm) <= rel_tol * paper_rpm  # the paper rounds to two digits
    assert schmitt(rate_gain_s * w_on * (1.0 - 1e-9), 0.0, dz, 0.95) == 0.0
    assert schmitt(rate_gain_s * w_on * (1.0 + 1e-9), 0.0, dz, 0.95) == -1.0
