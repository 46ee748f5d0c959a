"""``spinaxis analyze``: closed-form analyses of the paper's Appendix (no simulation).

``spinaxis analyze secular`` prints the secular gravity-gradient torque analysis (Eqs. A16-A20, Fig. 9)
for one circular orbit and spacecraft: K, I, the peak secular torque, the Fig. 9 table, the count of
the "computer search" for maxima and the zero condition.
"""

from __future__ import annotations

import argparse
import csv
import io
import math
from collections.abc import Callable
from typing import Any

from engine.analysis.secular import SecularReport, secular_report
from engine.cli.errors import CLIError
from engine.cli.output import print_json
from schemas.units import kg_m2_to_slug_ft2, nmi_to_m, rpm_to_rad_s, slug_ft2_to_kg_m2

DEFAULT_INCLINATION_DEG = 28.5  # [deg] the paper's orbit
DEFAULT_ALTITUDE_M = nmi_to_m(200.0)  # [m] 200 naut mi = 370400 m
DEFAULT_INERTIA_SLUG_FT2 = (4580.0, 53700.0, 55700.0)  # [slug·ft²] the paper's scan spacecraft
DEFAULT_SPIN_RATE_RPM = 0.109  # [rpm] nominal celestial-scan rate (paper, Table 2 text)
DEFAULT_THETA_STEP_DEG = 5.0  # [deg] Fig. 9 table step in theta_s


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``analyze`` and its ``secular`` analysis to the top-level sub-command parser."""
    analyze = subparsers.add_parser("analyze", help="closed-form analyses of the paper's Appendix")
    kinds = analyze.add_subparsers(dest="analysis", metavar="ANALYSIS")
    kinds.required = True
    p = kinds.add_parser(
        "secular",
        help="secular gravity-gradient torque (Eqs. A16-A20, Fig. 9)",
        description="Secular (orbit-averaged) gravity-gradient torque of the paper's Appendix.",
    )
    # Numbers are read as text and checked here, so every bad value gives one line naming the option.
    p.add_argument("--inclination-deg", metavar="DEG", default=None, help="orbit inclination xi (default 28.5)")
    p.add_argument("--altitude-m", metavar="M", default=None, help="circular-orbit altitude (default 370400 = 200 nmi)")
    inertia = p.add_mutually_exclusive_group()
    inertia.add_argument(
        "--inertia-kg-m2",
        nargs=3,
        metavar=("IXX", "IYY", "IZZ"),
        default=None,
        help="principal inertias [kg m^2]",
    )
    inertia.add_argument(
        "--inertia-slug-ft2",
        nargs=3,
        metavar=("IXX", "IYY", "IZZ"),
        default=None,
        help="principal inertias [slug ft^2] (default 4580 53700 55700, the paper's spacecraft)",
    )
    p.add_argument(
        "--spin-rate-rpm",
        metavar="RPM",
        default=None,
        help="spin rate for the precession rate (default 0.109)",
    )
    p.add_argument("--theta-step-deg", metavar="DEG", default=None, help="theta_s step of the Fig. 9 table (default 5)")
    p.add_argument("--format", choices=("table", "csv", "json"), default="table", help="output format")
    p.add_argument("--json", action="store_const", const="json", dest="format", help="the same as --format json")
    p.set_defaults(func=run_secular)


def _number(text: str | None, option: str, default: float) -> float:
    if text is None:
        return default
    try:
        value = float(text)
    except ValueError:
        raise CLIError(f"{option}: not a number: {text!r}") from None
    if not math.isfinite(value):
        raise CLIError(f"{option}: must be finite, got {text!r}")
    return value


def _inertia(args: argparse.Namespace) -> tuple[float, float, float]:
    """Principal inertias [kg·m²] from the options (slug·ft² converted once, via engine.units)."""
    to_si: Callable[[float], float]
    if args.inertia_kg_m2 is not None:
        option, raw, to_si = "--inertia-kg-m2", args.inertia_kg_m2, float
    elif args.inertia_slug_ft2 is not None:
        option, raw, to_si = "--inertia-slug-ft2", args.inertia_slug_ft2, slug_ft2_to_kg_m2
    else:
        option, raw, to_si = (
            "--inertia-slug-ft2",
            [str(v) for v in DEFAULT_INERTIA_SLUG_FT2],
            slug_ft2_to_kg_m2,
        )
    values = [_number(v, option, math.nan) for v in raw]
    if min(values) <= 0.0:
        raise CLIError(f"{option}: inertias must be positive, got {' '.join(raw)}")
    a, b, c = values
    if a + b < c or b + c < a or a + c < b:
        raise CLIError(
            f"{option}: principal inertias violate the triangle inequality (each must be <= the sum of the "
            f"other two), got {' '.join(raw)}"
        )
    return to_si(a), to_si(b), to_si(c)


def run_secular(args: argparse.Namespace) -> int:
    """Handler of ``spinaxis analyze secular``."""
    inclination_deg = _number(args.inclination_deg, "--inclination-deg", DEFAULT_INCLINATION_DEG)
    if not 0.0 <= inclination_deg <= 180.0:
        raise CLIError(f"--inclination-deg: must be in [0, 180], got {args.inclination_deg}")
    altitude_m = _number(args.altitude_m, "--altitude-m", DEFAULT_ALTITUDE_M)
    if altitude_m <= 0.0:
        raise CLIError(f"--altitude-m: must be > 0, got {args.altitude_m}")
    spin_rpm = _number(args.spin_rate_rpm, "--spin-rate-rpm", DEFAULT_SPIN_RATE_RPM)
    if spin_rpm <= 0.0:
        raise CLIError(f"--spin-rate-rpm: must be > 0, got {args.spin_rate_rpm}")
    step = _number(args.theta_step_deg, "--theta-step-deg", DEFAULT_THETA_STEP_DEG)
    if not 0.0 < step <= 180.0:
        raise CLIError(f"--theta-step-deg: must be in (0, 180], got {args.theta_step_deg}")
    ixx, iyy, izz = _inertia(args)

    report = secular_report(
        math.radians(inclination_deg),
        altitude_m,
        ixx,
        iyy,
        izz,
        theta_step_deg=step,
        spin_rate_rad_s=rpm_to_rad_s(spin_rpm),
    )
    if args.format == "json":
        print_json(report.to_dict())
    elif args.format == "csv":
        print(_fig9_csv(report.fig9), end="")
    else:
        print(_table(report))
    return 0


def _fig9_csv(rows: list[dict[str, Any]]) -> str:
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=["beta_deg", "theta_s_deg", "ts_over_ki"], lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: f"{row[k]:.10g}" for k in ("beta_deg", "theta_s_deg", "ts_over_ki")})
    return buf.getvalue()


def _table(r: SecularReport) -> str:
    ixx, iyy, izz = r.inertia_kg_m2
    lines = [
        "Secular gravity-gradient torque (paper Appendix, Eqs. A16-A20, Fig. 9)",
        f"  inclination xi         {r.inclination_deg:.4g} deg",
        f"  altitude               {r.altitude_m:.6g} m (orbit radius {r.radius_m:.7g} m)",
        f"  inertia Ixx Iyy Izz    {ixx:.6g} {iyy:.6g} {izz:.6g} kg m^2",
        f"  K = 3 mu / r^3         {r.K_rad_s2:.5g} rad/s^2",
        f"  I = Izz - (Ixx+Iyy)/2  {r.I_kg_m2:.6g} kg m^2 ({kg_m2_to_slug_ft2(r.I_kg_m2):.6g} slug ft^2)",
        f"  peak Ts = K |I| / 4    {r.peak_secular_torque_nm:.5g} N m ({r.peak_secular_torque_ftlb:.5g} ft lb)",
    ]
    if r.peak_precession_rate_deg_hr is not None and r.spin_rate_rad_s is not None:
        lines.append(
            f"  peak precession Ts/H   {r.peak_precession_rate_deg_hr:.4g} deg/hr "
            f"(H = Izz w, w = {r.spin_rate_rad_s * 60.0 / (2.0 * math.pi):.4g} rpm)"
        )
    betas = sorted({row["beta_deg"] for row in r.fig9})
    thetas = sorted({row["theta_s_deg"] for row in r.fig9})
    value = {(row["beta_deg"], row["theta_s_deg"]): row["ts_over_ki"] for row in r.fig9}
    lines += ["", "Fig. 9: normalised secular torque Ts/(K I) (rows theta_s [deg], columns beta [deg])"]
    lines.append(f"  {'theta_s':>7}" + "".join(f"{b:>8g}" for b in betas))
    for t in thetas:
        lines.append(f"  {t:>7g}" + "".join(f"{value[(b, t)]:>8.4f}" for b in betas))
    lines += [
        "",
        f"Maxima (Eq. A19, |s| = cos 45 deg): {r.maxima_count} grid points (paper: 160)",
        f"  {r.search_interpretation}",
        "  other readings: " + ", ".join(f"{k} = {v}" for k, v in r.maxima_count_variants.items()),
        "",
        "Zero secular torque (Eq. A20 corrected, cot xi): theta_s in [0, 180) deg; also theta_s + 180",
        "  " + "  ".join(f"beta {z['beta_deg']:g}: {z['theta_s_deg']:.2f}" for z in r.zero_condition),
    ]
    return "\n".join(lines)
