"""Secular (orbit-averaged) gravity-gradient torque of the paper's Appendix (Eqs. A12, A16-A20, Fig. 9).

Angles are in radians unless a name ends in ``_deg``; torques in N·m, inertias in kg·m², K in rad/s².

Closed form. Over one orbit the nadir direction is ``-(cos(alpha) n + sin(alpha) m)`` with n the line
of nodes and m = h x n, so the orbit average of ``(r.u)(r.v)`` is ``1/2 (u.v - (h.u)(h.v))``. For the
orthogonal axes of frame i this gives ``<y33 y32> = -1/2 s (h.y_i)`` and ``<y33 y31> = -1/2 s (h.x_i)``
with ``s = h.z_i`` the left side of Eq. A19 (the sine of the Sun-line/orbit-plane angle). Eqs. A17-A18
then reduce to ``Ts / (K I) = 1/2 |s| sqrt(1 - s²)``: largest (1/4) at ``|s| = cos 45°`` and zero at
``s = 0``. The derivation is checked against quadrature of Eq. A17 in tests/engine/analysis/test_secular.py and
recorded in docs/paper-notes.md.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from engine.analysis.gravity_gradient import spin_axis_inertia_excess
from engine.analysis.orbit import gg_constant, y3_row
from engine.constants import OBLIQUITY_PAPER_RAD, R_EARTH_M
from schemas.units import n_m_to_ft_lb

MAX_CONDITION_SINE = math.cos(math.pi / 4.0)  # [-] right side of Eq. A19: |s| at the secular-torque maximum
PEAK_NORMALIZED_TORQUE = 0.25  # [-] max of Ts/(K I) = 1/2 |s| sqrt(1 - s²) at |s| = cos 45°


def orbit_normal_i(
    theta_s: ArrayLike, beta: ArrayLike, xi: ArrayLike, gamma: ArrayLike = OBLIQUITY_PAPER_RAD
) -> tuple[Any, Any, Any]:
    """Components ``(h.x_i, h.y_i, h.z_i)`` [-] of the orbit normal in the quasi-inertial frame i.

    Equal to ``dcm_iI(theta_s, gamma) @ orbit_normal_I(beta, xi)`` (engine.analysis.orbit), written out so that
    it broadcasts over numpy arrays (vectorised).
    """
    ct, st = np.cos(theta_s), np.sin(theta_s)
    cb, sb = np.cos(beta), np.sin(beta)
    cx, sx = np.cos(xi), np.sin(xi)
    cg, sg = np.cos(gamma), np.sin(gamma)
    hx = sg * sx * cb - cg * cx
    hy = -ct * (cg * sx * cb + sg * cx) - st * sx * sb
    hz = ct * sx * sb - st * (cg * sx * cb + sg * cx)  # Eq. A19 left side
    return hx, hy, hz


def max_condition(theta_s: ArrayLike, beta: ArrayLike, xi: ArrayLike, gamma: ArrayLike = OBLIQUITY_PAPER_RAD) -> Any:
    """Left side of Eq. A19, ``s = h.z_i`` [-]: sine of the angle between the Sun line and the orbit plane.

    The secular torque is largest where ``s = ±cos(pi/4)`` and zero where ``s = 0``. Vectorised.
    """
    # Eq. A19
    return np.cos(theta_s) * (np.sin(xi) * np.sin(beta)) - np.sin(theta_s) * (
        np.cos(gamma) * np.sin(xi) * np.cos(beta) + np.sin(gamma) * np.cos(xi)
    )


def secular_torque_quadrature(
    theta_s: float, beta: float, xi: float, gamma: float = OBLIQUITY_PAPER_RAD, n: int = 8
) -> tuple[float, float]:
    """``(Tsx/(K I), Tsy/(K I))`` [-] by integrating Eq. A17 over the orbit angle alpha.

    Uses the printed Eq. A7 (``engine.analysis.orbit.y3_row``) and the periodic trapezoid rule on ``n`` equally
    spaced alphas. ``y33 y32`` and ``y33 y31`` are trigonometric polynomials of degree 2 in alpha, and
    the n-point periodic trapezoid rule integrates every harmonic of order below n exactly, so any
    ``n >= 3`` gives the integral to rounding (n = 2 does not; see the tests).
    """
    if n < 1:
        raise ValueError(f"n must be >= 1, got {n}")
    sum32 = 0.0
    sum31 = 0.0
    for k in range(n):
        y31, y32, y33 = y3_row(2.0 * math.pi * k / n, beta, xi, theta_s, gamma)
        sum32 += y33 * y32
        sum31 += y33 * y31
    # Eq. A17: Tsx = KI/(2 pi) ∫ y33 y32 dalpha, Tsy = -KI/(2 pi) ∫ y33 y31 dalpha
    return sum32 / n, -sum31 / n


def secular_torque_vector_i(
    theta_s: ArrayLike, beta: ArrayLike, xi: ArrayLike, gamma: ArrayLike = OBLIQUITY_PAPER_RAD
) -> np.ndarray:
    """Closed form of Eq. A17: ``[Tsx, Tsy, Tsz] / (K I)`` [-] in frame i, shape ``(..., 3)``.

    ``Tsx/(KI) = -1/2 s (h.y_i)``, ``Tsy/(KI) = +1/2 s (h.x_i)``, ``Tsz = 0`` (Eq. A15 has no z term).
    """
    hx, hy, hz = orbit_normal_i(theta_s, beta, xi, gamma)
    hx, hy, hz = np.broadcast_arrays(hx, hy, hz)
    # Eq. A17 (closed form)
    return np.stack([-0.5 * hz * hy, 0.5 * hz * hx, np.zeros_like(hz)], axis=-1)


def normalized_secular_torque(
    theta_s: ArrayLike, beta: ArrayLike, xi: ArrayLike, gamma: ArrayLike = OBLIQUITY_PAPER_RAD
) -> Any:
    """``Ts/(K I) = 1/2 |s| sqrt(1 - s²)`` [-] (Eq. A18 in closed form; s from Eq. A19). Vectorised."""
    s = max_condition(theta_s, beta, xi, gamma)
    # Eq. A18
    return 0.5 * np.abs(s) * np.sqrt(np.clip(1.0 - s * s, 0.0, None))


def _fold_half_turn(angle: Any) -> Any:
    """Angle [rad] reduced to ``[0, pi)``; values within 1e-12 of pi (rounding of sin(pi)) become 0."""
    folded = np.mod(angle, np.pi)
    return np.where(folded > np.pi - 1e-12, 0.0, folded)


def zero_condition_theta_s(beta: ArrayLike, xi: ArrayLike, gamma: ArrayLike = OBLIQUITY_PAPER_RAD) -> Any:
    """Sun angle theta_s in ``[0, pi)`` [rad] where the secular torque vanishes (Eq. A20, corrected).

    From ``s = 0``: ``tan(theta_s) = sin(xi) sin(beta) / (cos(gamma) sin(xi) cos(beta) + sin(gamma) cos(xi))
    = sin(beta) / (cos(gamma) cos(beta) + sin(gamma) cot(xi))``. The printed A20 has ``cos(xi)`` in place
    of ``cot(xi)``. The second zero is theta_s + pi. If the orbit plane is the ecliptic every theta_s is
    a zero and 0 is returned.
    """
    num = np.sin(xi) * np.sin(beta)
    den = np.cos(gamma) * np.sin(xi) * np.cos(beta) + np.sin(gamma) * np.cos(xi)
    # Eq. A20 (corrected: cot xi)
    return _fold_half_turn(np.arctan2(num, den))


def zero_condition_theta_s_printed_A20(beta: ArrayLike, xi: ArrayLike, gamma: ArrayLike = OBLIQUITY_PAPER_RAD) -> Any:
    """Eq. A20 exactly as printed, ``tan(theta_s) = sin(beta)/(cos(gamma) cos(beta) + sin(gamma) cos(xi))``.

    Returns theta_s in ``[0, pi)`` [rad]. Kept only to show the misprint: in general it does not give
    ``Ts = 0`` (docs/paper-notes.md, "Eq. A20").
    """
    # Eq. A20 (as printed; wrong)
    return _fold_half_turn(np.arctan2(np.sin(beta), np.cos(gamma) * np.cos(beta) + np.sin(gamma) * np.cos(xi)))


def gg_torque_i_A12(
    K: float, Ixx: float, Iyy: float, Izz: float, nadir_B: np.ndarray, dcm_Bi: np.ndarray
) -> np.ndarray:
    """Eq. A12 (corrected): the principal-axis torque of Eq. A8 written in frame i [N·m].

    ``nadir_B = (A, B, C)`` of Eq. A6 and ``dcm_Bi = [b_jk]`` (rows are the body axes in frame i), so
    ``T_i = dcm_Bi.T @ T_B``. The printed first line has ``AB b21``; the y_b torque is ``AC``, so it
    reads ``AC b21`` (as in the other two lines).
    """
    A, B, C = nadir_B[0], nadir_B[1], nadir_B[2]
    b = dcm_Bi
    tx, ty, tz = (Izz - Iyy) * B * C, (Ixx - Izz) * A * C, (Iyy - Ixx) * A * B
    # Eq. A12 (first line corrected: AC b21)
    return K * np.array(
        [
            tx * b[0, 0] + ty * b[1, 0] + tz * b[2, 0],
            tx * b[0, 1] + ty * b[1, 1] + tz * b[2, 1],
            tx * b[0, 2] + ty * b[1, 2] + tz * b[2, 2],
        ]
    )


def fig9_table(
    xi: float,
    betas_deg: Iterable[float] = range(0, 361, 45),
    theta_s_deg: Iterable[float] | None = None,
    gamma: float = OBLIQUITY_PAPER_RAD,
) -> list[dict[str, float]]:
    """Rows ``{beta_deg, theta_s_deg, ts_over_ki}`` of Fig. 9 (normalised secular torque, Eq. A18).

    ``xi`` is the inclination [rad]; theta_s defaults to 0..180° in 5° steps (the figure's range: the
    curve repeats every 180°). Rows are ordered by beta, then theta_s.
    """
    thetas = np.arange(0.0, 181.0, 5.0) if theta_s_deg is None else np.asarray(list(theta_s_deg), dtype=float)
    rows: list[dict[str, float]] = []
    for beta_deg in betas_deg:
        values = normalized_secular_torque(np.radians(thetas), math.radians(beta_deg), xi, gamma)
        for th, v in zip(thetas, np.atleast_1d(values), strict=True):
            rows.append({"beta_deg": float(beta_deg), "theta_s_deg": float(th), "ts_over_ki": float(v)})
    return rows


@dataclass(frozen=True)
class SearchResult:
    """Outcome of :func:`computer_search`: hit count, hits ``(theta_s_deg, beta_deg)``, rule used."""

    count: int
    hits: list[tuple[float, float]]
    interpretation: str


def computer_search(
    xi: float,
    tolerance: float = 1e-3,
    relative: bool = True,
    step_deg: float = 1.0,
    theta_range_deg: float = 360.0,
    gamma: float = OBLIQUITY_PAPER_RAD,
) -> SearchResult:
    """The Appendix's "computer search" for secular-torque maxima (Eq. A19) on a grid [deg].

    theta_s runs over ``[0, theta_range_deg)`` and beta over ``[0, 360)``, both in ``step_deg`` steps; a
    grid point is a hit when ``| |s| - cos(pi/4) | <= tolerance * cos(pi/4)`` (``relative=True``, the
    reading of "±0.1 %" that reproduces the paper's 160 for xi = 28.5°) or ``<= tolerance``
    (``relative=False``, gives 212). ``xi`` [rad].
    """
    if not step_deg > 0.0:
        raise ValueError(f"step_deg must be > 0, got {step_deg}")
    thetas = np.arange(0.0, theta_range_deg, step_deg)
    betas = np.arange(0.0, 360.0, step_deg)
    T, Bt = np.meshgrid(thetas, betas, indexing="ij")
    s = max_condition(np.radians(T), np.radians(Bt), xi, gamma)
    limit = tolerance * MAX_CONDITION_SINE if relative else tolerance
    mask = np.abs(np.abs(s) - MAX_CONDITION_SINE) <= limit
    hits = [(float(t), float(b)) for t, b in zip(T[mask], Bt[mask], strict=True)]
    kind = f"relative ±{tolerance * 100:g} % of cos 45°" if relative else f"absolute ±{tolerance:g}"
    text = (
        f"theta_s in [0, {theta_range_deg:g}) deg and beta in [0, 360) deg, {step_deg:g} deg steps; "
        f"hit when | |s| - cos 45° | within {kind}, s = left side of Eq. A19 (paper: 160)"
    )
    return SearchResult(len(hits), hits, text)


def peak_secular_torque(K: float, I: float) -> float:
    """Largest secular torque ``K |I| / 4`` [N·m] for K [rad/s²] and I = Izz - (Ixx+Iyy)/2 [kg·m²]."""
    # Eq. A18 at |s| = cos 45° (Eq. A19)
    return PEAK_NORMALIZED_TORQUE * K * abs(I)


def precession_rate(Ts: float, H: float) -> float:
    """Spin-axis precession rate ``Ts / H`` [rad/s] for torque Ts [N·m] and spin momentum H [N·m·s]."""
    return Ts / H


@dataclass(frozen=True)
class SecularReport:
    """Everything ``spinaxis analyze secular`` prints (SI, degrees where the key says so)."""

    inclination_deg: float
    altitude_m: float
    radius_m: float
    inertia_kg_m2: tuple[float, float, float]
    K_rad_s2: float
    I_kg_m2: float
    peak_secular_torque_nm: float
    peak_secular_torque_ftlb: float
    spin_rate_rad_s: float | None
    peak_precession_rate_deg_hr: float | None
    fig9: list[dict[str, float]]
    maxima_count: int
    maxima: list[dict[str, float]]
    maxima_count_variants: dict[str, int]
    search_interpretation: str
    zero_condition: list[dict[str, float]]
    notes: list[str] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        out = asdict(self)
        out["inertia_kg_m2"] = list(self.inertia_kg_m2)
        return out


def secular_report(
    inclination_rad: float,
    altitude_m: float,
    Ixx: float,
    Iyy: float,
    Izz: float,
    *,
    theta_step_deg: float = 5.0,
    spin_rate_rad_s: float | None = None,
    gamma: float = OBLIQUITY_PAPER_RAD,
) -> SecularReport:
    """Secular-torque analysis of the Appendix for one orbit and spacecraft.

    inclination [rad], altitude above the equatorial radius [m], principal inertias [kg·m²]; the
    Fig. 9 table uses theta_s = 0..180° in ``theta_step_deg`` steps and beta = 0..360° in 45° steps.
    If ``spin_rate_rad_s`` is given the peak precession rate ``Ts / (Izz w)`` is included.
    """
    values = (inclination_rad, altitude_m, Ixx, Iyy, Izz, theta_step_deg)
    if not all(math.isfinite(v) for v in values):
        raise ValueError("inputs must be finite")
    if altitude_m <= 0.0 or min(Ixx, Iyy, Izz) <= 0.0 or theta_step_deg <= 0.0:
        raise ValueError("altitude, inertias and theta step must be positive")
    radius = R_EARTH_M + altitude_m
    K = gg_constant(radius)
    I = spin_axis_inertia_excess(Ixx, Iyy, Izz)  # Eq. A16
    peak = peak_secular_torque(K, I)
    precession = None
    if spin_rate_rad_s is not None:
        precession = math.degrees(precession_rate(peak, Izz * spin_rate_rad_s)) * 3600.0
    thetas = np.arange(0.0, 180.0 + 1e-9, theta_step_deg)
    betas = list(range(0, 361, 45))
    search = computer_search(inclination_rad, gamma=gamma)
    variants = {
        "relative_0.1pct_theta_0_359": search.count,
        "absolute_0.001_theta_0_359": computer_search(inclination_rad, relative=False, gamma=gamma).count,
        "relative_0.1pct_theta_0_179": computer_search(inclination_rad, theta_range_deg=180.0, gamma=gamma).count,
    }
    zeros = zero_condition_theta_s(np.radians(betas), inclination_rad, gamma)
    return SecularReport(
        inclination_deg=round(math.degrees(inclination_rad), 12),
        altitude_m=altitude_m,
        radius_m=radius,
        inertia_kg_m2=(Ixx, Iyy, Izz),
        K_rad_s2=K,
        I_kg_m2=I,
        peak_secular_torque_nm=peak,
        peak_secular_torque_ftlb=n_m_to_ft_lb(peak),
        spin_rate_rad_s=spin_rate_rad_s,
        peak_precession_rate_deg_hr=precession,
        fig9=fig9_table(inclination_rad, betas, thetas, gamma),
        maxima_count=search.count,
        maxima=[{"theta_s_deg": t, "beta_deg": b} for t, b in search.hits],
        maxima_count_variants=variants,
        search_interpretation=search.interpretation,
        zero_condition=[
            {"beta_deg": float(b), "theta_s_deg": float(math.degrees(z))} for b, z in zip(betas, zeros, strict=True)
        ],
        notes=[
            "Ts/(K I) = 1/2 |s| sqrt(1 - s^2), s = left side of Eq. A19; peak 1/4 at |s| = cos 45 deg",
            "zero condition from s = 0 (Eq. A20 with cot(xi) in place of the printed cos(xi)); "
            "the second zero is theta_s + 180 deg",
        ],
    )
