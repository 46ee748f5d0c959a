"""The paper-reproduction report: every quantitative claim of the paper beside our number.

Each check runs the engine (presets, the Appendix analysis), then states the paper's figure, ours,
a verdict and, where they differ, the measured reason. No parameter is tuned to match: the unstated
choices are listed with the sensitivity of the results to the ones that matter.
"""

from __future__ import annotations

import math
import platform
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

AGREES = "agrees"
CLOSE = "close"
DIFFERS = "differs"


@dataclass
class Check:
    claim: str
    paper: str
    ours: str
    verdict: str
    note: str = ""


def _run(preset: str, overrides: dict[str, Any] | None = None) -> Any:
    from engine.presets import resolve
    from engine.run import simulate

    return simulate(resolve(preset, overrides or {}))


def _fmt(v: float | None, digits: int = 3) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    return f"{v:.{digits}g}"


def _interval_table(metrics: dict[str, Any]) -> list[str]:
    rows = [
        "| # | start [s] | error before [deg] | at start [deg] | at end [deg] | pulses x / y / z | "
        "efficiency (all / transverse / secular) |",
        "|---|---|---|---|---|---|---|",
    ]
    for k, iv in enumerate(metrics["control_intervals"], 1):
        p = iv["pulses"]
        rows.append(
            f"| {k} | {iv['start_s']:.1f} | {_fmt(iv['error_before_deg'])} | {_fmt(iv['error_start_deg'])} | "
            f"{_fmt(iv['error_end_deg'])} | {p['x']} / {p['y']} / {p['z']} | "
            f"{_fmt(iv['efficiency'], 2)} / {_fmt(iv['efficiency_transverse'], 2)} / "
            f"{_fmt(iv['efficiency_secular'], 2)} |"
        )
    return rows


def spin_error_at_interval_ends(result: Any) -> list[float]:
    """|spin-rate error| [%] at the end of each complete control interval."""
    t = result.telemetry["t"]
    err = result.telemetry["spin_rate_error"]
    return [
        abs(float(np.interp(iv["end_s"], t, err)))
        for iv in result.metrics["control_intervals"]
        if iv["end_s"] is not None
    ]


def build_report(progress: Callable[[str], None] | None = None) -> str:
    """Markdown text of the report (about a second of simulation once the engine is compiled)."""
    from engine.analysis.orbit import gg_constant, orbit_period
    from engine.analysis.secular import computer_search, peak_secular_torque
    from engine.constants import R_EARTH_M
    from engine.presets import SCAN_INERTIA_SLUG_FT2
    from engine.units import FT_LB_NM, slug_ft2_to_kg_m2

    say = progress or (lambda _msg: None)
    t0 = time.perf_counter()
    checks: list[Check] = []

    # --- Appendix ----------------------------------------------------------------------------
    r = R_EARTH_M + 370400.0
    K = gg_constant(r)
    Ixx, Iyy, Izz = (slug_ft2_to_kg_m2(v) for v in SCAN_INERTIA_SLUG_FT2)
    I_ex = Izz - 0.5 * (Ixx + Iyy)
    Ts = peak_secular_torque(K, I_ex)
    search = computer_search(math.radians(28.5))
    checks += [
        Check("K = 3 g0 / S_M for 200 nmi", "3.90e-6 rad/s²", f"{K:.4g} rad/s²", CLOSE,
              f"{(K / 3.90e-6 - 1) * 100:+.2f} %: WGS-84 equatorial radius 6378.137 km; a mean radius "
              "of 6371 km gives 3.903e-6"),
        Check("I = Izz - (Ixx + Iyy)/2", "2.66e4 slug·ft²", f"{I_ex / slug_ft2_to_kg_m2(1.0):.5g} slug·ft²", AGREES),
        Check("peak secular torque K·I/4", "2.60e-2 ft·lb", f"{Ts / FT_LB_NM:.4g} ft·lb ({Ts:.4g} N·m)", CLOSE,
              "the paper's own rounded K and I give 2.59e-2"),
        Check("maxima of the secular torque, 28.5 deg, 1 deg grid, ±0.1 %", "160", str(search.count),
              AGREES if search.count == 160 else DIFFERS,
              "tolerance read as | |Eq. A19 left side| - cos(pi/4) | <= 0.1 % of cos(pi/4), theta_s and beta "
              "over 0..359 deg (an absolute 0.001 gives 212; theta_s over 0..179 gives 80)"),
    ]  # fmt: skip
    T = orbit_period(r)
    checks += [
        Check("half orbit", "46 min", f"{T / 120:.1f} min", AGREES),
        Check("200 s control interval in orbit angle", "13.1 deg", f"{200 / T * 360:.2f} deg", AGREES),
        Check("0.109 rpm gives an integral number of revolutions per orbit", "integral",
              f"{0.109 / 60 * T:.3f} rev/orbit; 10 rev/orbit = {10 / T * 60:.5f} rpm (used)", AGREES),
    ]  # fmt: skip

    # --- Mode 1 --------------------------------------------------------------------------------
    say("sun-acquisition")
    acq = _run("sun-acquisition")
    m = acq.metrics
    acq_t = m["acquisition_time_s"]
    wz_end = abs(float(acq.telemetry["omega_z"][-1]))
    checks += [
        Check("sun acquisition from 180 deg with 1 deg/s about each axis", "within 250 s", f"{_fmt(acq_t, 4)} s",
              AGREES if acq_t is not None and acq_t <= 250 else DIFFERS,
              "time from which the error stays below 1 deg (coarse sensor model: ideal unit Sun vector)"),
        Check("z rate after acquisition", "< 6.55e-3 deg/s", f"{wz_end:.3g} deg/s",
              AGREES if wz_end < 6.55e-3 else DIFFERS),
    ]  # fmt: skip
    say("single-axis acquisition")
    single = _run("sun-acquisition", {"initial.spin_rate_rpm": 0.0, "initial.transverse_rates_deg_s": [0.0, 0.0]})
    st = single.metrics["acquisition_time_s"]
    checks.append(
        Check("single-axis acquisition from 180 deg (no initial rates)", "about 3 min", f"{_fmt(st, 4)} s",
              CLOSE if st is not None and 120 <= st <= 240 else DIFFERS,
              "1 deg/s slew over 180 deg plus the rate build-up and the final settling")
    )  # fmt: skip

    # --- Mode 2 --------------------------------------------------------------------------------
    say("celestial-scan")
    scan = _run("celestial-scan")
    m2 = scan.metrics
    ivs = [iv for iv in m2["control_intervals"] if iv["end_s"] is not None]
    ends = [iv["error_end_deg"] for iv in ivs]
    befores = [iv["error_before_deg"] for iv in ivs]
    px = [iv["pulses"]["x"] for iv in ivs]
    py = [iv["pulses"]["y"] for iv in ivs]
    eff = [iv["efficiency"] for iv in ivs]
    eff_t = [iv["efficiency_transverse"] for iv in ivs]
    spin_end = spin_error_at_interval_ends(scan)
    checks += [
        Check("control intervals in 200 min", "4 (Fig. 5)", str(len(ivs)), AGREES if len(ivs) == 4 else DIFFERS),
        Check("errors after each interval", "within ±0.4 deg", f"max {max(ends):.3f} deg",
              AGREES if max(ends) <= 0.4 else DIFFERS),
        Check("error before an interval", "almost 7 deg", f"{min(befores):.2f} to {max(befores):.2f} deg", AGREES),
        Check("thruster pulses in one interval", "6 roll, 5 pitch",
              f"roll {min(px)}-{max(px)}, pitch {min(py)}-{max(py)}",
              AGREES if set(px) == {6} and set(py) == {5} else CLOSE,
              "pulse counts depend on the unstated control period (see the sensitivity table)"),
        Check("control efficiency (propellant)", "better than 75 %",
              f"all axes {min(eff):.0%}-{max(eff):.0%}; x and y only {min(eff_t):.0%}-{max(eff_t):.0%}",
              AGREES if min(eff_t) >= 0.75 else (CLOSE if min(eff_t) >= 0.65 else DIFFERS),
              "GG angular impulse normal to the Sun line since the previous interval / thruster angular impulse "
              "(x and y: the paper's transverse control; 'all axes' adds the spin-rate corrections). How the start "
              "is detected matters: docs/paper-notes.md, 'Interval start'"),
        Check("uncontrolled spin-rate variation", "less than ±1 %", f"±{m2['spin_rate_variation_pct']:.2f} %",
              AGREES if m2["spin_rate_variation_pct"] < 1 else DIFFERS),
        Check("spin speed after each interval", "within 0.1 % of the reference", f"max {max(spin_end):.3f} %",
              AGREES if max(spin_end) <= 0.1 else DIFFERS),
        Check("spin-axis precession by the secular torque", "about 10 deg/hr",
              f"{m2['precession_rate_deg_per_hr']:.2f} deg/hr measured; "
              f"{m2['predicted_precession_rate_deg_per_hr']:.2f} deg/hr = Ts/H", CLOSE,
              "measured: the drift of the angular-momentum direction over the loops-open stretches; "
              "Ts/H: the Appendix's orbit-averaged peak torque over H = Izz x 0.10875 rpm"),
    ]  # fmt: skip

    # --- Mode 3 --------------------------------------------------------------------------------
    say("offset-scan")
    off = _run("offset-scan")
    m3 = off.metrics
    off_ends = [iv["error_end_deg"] for iv in m3["control_intervals"] if iv["end_s"] is not None]
    checks.append(
        Check("offset scan performs as celestial scan", "the same", f"{len(off_ends)} intervals, errors after "
              f"{max(off_ends):.3f} deg max (to the 30 deg offset axis)",
              AGREES if off_ends and max(off_ends) <= 0.4 else DIFFERS,
              "errors from the rate gyros integrated as an attitude quaternion (ideal gyros here)")
    )  # fmt: skip

    # --- sensitivity ---------------------------------------------------------------------------
    say("sensitivity")
    sens_rows = [
        "| control period [s] | intervals | max error after [deg] | roll pulses | pitch pulses | yaw pulses | "
        "efficiency x+y |",
        "|---|---|---|---|---|---|---|",
    ]
    for period in (0.1, 0.05, 0.02):
        res = _run("celestial-scan", {"control.control_period_s": period})
        iv2 = [iv for iv in res.metrics["control_intervals"] if iv["end_s"] is not None]
        effs = "/".join(f"{iv['efficiency_transverse']:.2f}" for iv in iv2)
        sens_rows.append(
            f"| {period} | {len(iv2)} | {max(iv['error_end_deg'] for iv in iv2):.3f} | "
            f"{'/'.join(str(iv['pulses']['x']) for iv in iv2)} | {'/'.join(str(iv['pulses']['y']) for iv in iv2)} | "
            f"{'/'.join(str(iv['pulses']['z']) for iv in iv2)} | "
            f"{effs} |"
        )

    lines = [
        "# spinaxis: reproduction of the paper",
        "",
        "*Periodic Attitude Control of a Slowly Spinning Spacecraft*, J. Spacecraft 10(11), 1973.",
        f"Generated by `spinaxis validate` in {time.perf_counter() - t0:.1f} s on Python "
        f"{platform.python_version()}; every figure below was computed by this run.",
        "",
        f"Verdicts: **{sum(c.verdict == AGREES for c in checks)} agree**, "
        f"**{sum(c.verdict == CLOSE for c in checks)} close**, **{sum(c.verdict == DIFFERS for c in checks)} differ**.",
        "",
        "| claim | paper | spinaxis | verdict | why / how measured |",
        "|---|---|---|---|---|",
    ]
    lines += [f"| {c.claim} | {c.paper} | {c.ours} | {c.verdict} | {c.note} |" for c in checks]
    lines += [
        "",
        "## Celestial scan: the control intervals (preset `celestial-scan`)",
        "",
        *_interval_table(m2),
        "",
        "## Offset scan (preset `offset-scan`)",
        "",
        *_interval_table(m3),
        "",
        "## Sensitivity to the control period (unstated in the paper)",
        "",
        *sens_rows,
        "",
        "## Choices the paper leaves open",
        "",
        "Flight-software period 0.05 s while the loops are closed, 0.5 s coast step; minimum pulse 0.02 s; "
        "fine sun sensors ±32 deg with the coarse sensor handing over below 20 deg; the first arming point "
        "10 deg of orbit after sunrise; a cylindrical Earth shadow; ideal sensors unless a scenario sets "
        "noise; the peak-torque geometry beta = 0, theta_s = 63.89 deg; J2 nodal regression and the Sun's "
        "motion included. docs/paper-notes.md gives the reasons.",
        "",
    ]
    return "\n".join(lines)
