"""Secular gravity-gradient torque (Eqs. A16-A20, Fig. 9) and ``spinaxis analyze secular``."""

from __future__ import annotations

import csv
import io
import json
import math

import numpy as np
import pytest
from scipy.integrate import quad

from engine.analysis.gravity_gradient import spin_axis_inertia_excess
from engine.analysis.orbit import dcm_iI, gg_constant, orbit_normal_I, y3_row, y_matrix
from engine.analysis.secular import (
    computer_search,
    fig9_table,
    max_condition,
    normalized_secular_torque,
    orbit_normal_i,
    peak_secular_torque,
    precession_rate,
    secular_report,
    secular_torque_quadrature,
    secular_torque_vector_i,
    zero_condition_theta_s,
    zero_condition_theta_s_printed_A20,
)
from engine.constants import OBLIQUITY_PAPER_RAD, R_EARTH_M
from engine.reports import claims as paper
from schemas.units import n_m_to_ft_lb, nmi_to_m, rpm_to_rad_s, slug_ft2_to_kg_m2
from service.cli.main import main
from tests.engine.oracles import sun_orbit_plane_sine

XI_PAPER = math.radians(28.5)
INERTIA_SLUG_FT2 = (4580.0, 53700.0, 55700.0)
RNG_SEED = 160


def _geometries(n: int = 200) -> np.ndarray:
    rng = np.random.default_rng(RNG_SEED)
    out = rng.uniform(0.0, 2.0 * math.pi, size=(n, 4))
    out[:, 2] = rng.uniform(0.0, math.pi, size=n)  # inclination
    out[:, 3] = rng.uniform(0.0, 0.5 * math.pi, size=n)  # obliquity
    return out


# ---------------------------------------------------------------- geometry helpers


def test_orbit_normal_i_and_A19_match_the_frame_code() -> None:
    for theta_s, beta, xi, gamma in _geometries(50):
        h_i = dcm_iI(theta_s, gamma) @ orbit_normal_I(beta, xi)
        np.testing.assert_allclose(orbit_normal_i(theta_s, beta, xi, gamma), h_i, atol=1e-15)
        assert max_condition(theta_s, beta, xi, gamma) == pytest.approx(
            sun_orbit_plane_sine(theta_s, beta, xi, gamma), abs=1e-15
        )


# ---------------------------------------------------------------- Eq. A17 quadrature vs closed form


def test_quadrature_of_A17_equals_closed_form() -> None:
    worst = 0.0
    for theta_s, beta, xi, gamma in _geometries():
        tsx, tsy = secular_torque_quadrature(theta_s, beta, xi, gamma)
        vec = secular_torque_vector_i(theta_s, beta, xi, gamma)
        worst = max(worst, abs(tsx - vec[0]), abs(tsy - vec[1]))
        assert math.hypot(tsx, tsy) == pytest.approx(
            float(normalized_secular_torque(theta_s, beta, xi, gamma)), abs=1e-12
        )  # Eq. A18
    assert worst < 1e-12  # measured ~1e-16


def test_quadrature_agrees_with_adaptive_integration_of_the_frame_built_Y() -> None:
    """Independent of A7 and of the trapezoid rule: scipy quad over the Y matrix from the frames."""
    for theta_s, beta, xi, gamma in _geometries(5):

        def f(a: float, j: int, th: float = theta_s, b: float = beta, x: float = xi, g: float = gamma) -> float:
            y = y_matrix(a, b, x, th, g)[2]
            return float(y[2] * y[j])

        tsx = quad(f, 0.0, 2.0 * math.pi, args=(1,), epsabs=1e-14)[0] / (2.0 * math.pi)
        tsy = -quad(f, 0.0, 2.0 * math.pi, args=(0,), epsabs=1e-14)[0] / (2.0 * math.pi)
        np.testing.assert_allclose(secular_torque_quadrature(theta_s, beta, xi, gamma), (tsx, tsy), atol=1e-12)


@pytest.mark.parametrize("n", [3, 4, 8, 17])
def test_periodic_trapezoid_is_exact_from_three_points(n: int) -> None:
    for theta_s, beta, xi, gamma in _geometries(20):
        exact = secular_torque_vector_i(theta_s, beta, xi, gamma)[:2]
        np.testing.assert_allclose(secular_torque_quadrature(theta_s, beta, xi, gamma, n=n), exact, atol=1e-14)


def test_two_point_trapezoid_is_not_exact() -> None:
    errs = [
        np.abs(np.subtract(secular_torque_quadrature(t, b, x, g, n=2), secular_torque_vector_i(t, b, x, g)[:2])).max()
        for t, b, x, g in _geometries(20)
    ]
    assert max(errs) > 1e-2  # the 2nd harmonic in alpha aliases onto the mean


def test_orbit_average_derivation_identity() -> None:
    """<y33 y32> = -1/2 s (h.y_i), <y33 y31> = -1/2 s (h.x_i): the lead's derivation, checked pointwise."""
    for theta_s, beta, xi, gamma in _geometries(50):
        alphas = 2.0 * math.pi * np.arange(16) / 16
        y = np.array([y3_row(a, beta, xi, theta_s, gamma) for a in alphas])
        hx, hy, hz = orbit_normal_i(theta_s, beta, xi, gamma)
        assert np.mean(y[:, 2] * y[:, 1]) == pytest.approx(-0.5 * hz * hy, abs=1e-14)
        assert np.mean(y[:, 2] * y[:, 0]) == pytest.approx(-0.5 * hz * hx, abs=1e-14)


def test_normalized_torque_is_vectorised() -> None:
    g = _geometries(30)
    vec = normalized_secular_torque(g[:, 0], g[:, 1], g[:, 2], g[:, 3])
    assert vec.shape == (30,)
    np.testing.assert_allclose(vec, [float(normalized_secular_torque(*row)) for row in g], atol=0)
    assert secular_torque_vector_i(g[:, 0], g[:, 1], g[:, 2], g[:, 3]).shape == (30, 3)


# ---------------------------------------------------------------- maximum (Eq. A19) and zero (Eq. A20)


def test_maximum_is_one_quarter_at_45_degrees() -> None:
    th = np.radians(np.linspace(0.0, 360.0, 721))
    T, B = np.meshgrid(th, th, indexing="ij")
    v = normalized_secular_torque(T, B, XI_PAPER)
    assert v.max() == pytest.approx(0.25, abs=1e-5)
    assert v.max() <= 0.25 + 1e-15
    k = np.unravel_index(np.argmax(v), v.shape)
    assert abs(float(max_condition(T[k], B[k], XI_PAPER))) == pytest.approx(1.0 / math.sqrt(2.0), abs=3e-3)
    # exactly at |s| = cos 45° (beta = 0: s = -sin(theta_s) sin(gamma + xi); root by bisection),
    # quadrature gives 1/4
    lo, hi = 0.0, 0.5 * math.pi
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if abs(float(max_condition(mid, 0.0, XI_PAPER))) < math.cos(math.pi / 4):
            lo = mid
        else:
            hi = mid
    assert math.degrees(lo) == pytest.approx(
        math.degrees(math.asin(math.cos(math.pi / 4) / math.sin(OBLIQUITY_PAPER_RAD + XI_PAPER))), abs=1e-9
    )
    tsx, tsy = secular_torque_quadrature(lo, 0.0, XI_PAPER)
    assert math.hypot(tsx, tsy) == pytest.approx(0.25, abs=1e-12)


def test_corrected_A20_gives_zero_secular_torque() -> None:
    for theta_s, beta, xi, gamma in _geometries():
        del theta_s
        t0 = float(zero_condition_theta_s(beta, xi, gamma))
        assert 0.0 <= t0 < math.pi
        for t in (t0, t0 + math.pi):
            assert math.hypot(*secular_torque_quadrature(t, beta, xi, gamma)) < 1e-12
            assert float(normalized_secular_torque(t, beta, xi, gamma)) < 1e-12


def test_printed_A20_does_not_give_zero() -> None:
    betas = np.radians(np.arange(0.0, 360.0, 1.0))
    printed = normalized_secular_torque(zero_condition_theta_s_printed_A20(betas, XI_PAPER), betas, XI_PAPER)
    corrected = normalized_secular_torque(zero_condition_theta_s(betas, XI_PAPER), betas, XI_PAPER)
    assert corrected.max() < 1e-15
    assert printed.max() == pytest.approx(0.0899, abs=1e-4)  # 36 % of the 1/4 peak, at beta = 112°/248°
    # the two agree only where sin(beta) = 0
    b90 = math.pi / 2
    assert math.degrees(float(zero_condition_theta_s(b90, XI_PAPER))) == pytest.approx(53.7612, abs=1e-4)
    assert math.degrees(float(zero_condition_theta_s_printed_A20(b90, XI_PAPER))) == pytest.approx(70.7240, abs=1e-4)
    assert float(normalized_secular_torque(zero_condition_theta_s_printed_A20(b90, XI_PAPER), b90, XI_PAPER)) == (
        pytest.approx(0.0850, abs=1e-4)
    )


# ---------------------------------------------------------------- Fig. 9


def test_fig9_table_shape_and_180_degree_repeat() -> None:
    rows = fig9_table(XI_PAPER)
    assert len(rows) == 9 * 37
    assert set(rows[0]) == {"beta_deg", "theta_s_deg", "ts_over_ki"}
    assert sorted({r["beta_deg"] for r in rows}) == [0, 45, 90, 135, 180, 225, 270, 315, 360]
    th = np.radians(np.arange(0.0, 180.0, 7.0))
    for beta in np.radians(np.arange(0.0, 360.0, 45.0)):
        np.testing.assert_allclose(
            normalized_secular_torque(th, beta, XI_PAPER),
            normalized_secular_torque(th + math.pi, beta, XI_PAPER),
            atol=1e-15,
        )
    by_key = {(r["beta_deg"], r["theta_s_deg"]): r["ts_over_ki"] for r in rows}
    assert by_key[(0.0, 90.0)] == pytest.approx(
        0.5 * math.sin(math.radians(51.95)) * math.cos(math.radians(51.95)), abs=1e-12
    )
    assert by_key[(0.0, 0.0)] == 0.0  # beta = 0, theta_s = 0: Sun on the line of nodes
    assert max(by_key.values()) <= 0.25


# ---------------------------------------------------------------- the paper's numbers


def test_K_for_200_nmi() -> None:
    K = gg_constant(R_EARTH_M + nmi_to_m(200.0))
    assert K == pytest.approx(3.8907e-6, rel=1e-4)
    assert abs(K - paper.K_RAD_S2) / paper.K_RAD_S2 < 0.005  # paper: 3.90e-6 rad/s² (measured -0.24 %)
    # with a mean Earth radius of 6371 km instead of the equatorial one, K rounds to the paper's value
    assert gg_constant(6371000.0 + nmi_to_m(200.0)) == pytest.approx(3.9031e-6, rel=1e-4)


def test_peak_secular_torque_of_the_scan_spacecraft() -> None:
    I_slug = spin_axis_inertia_excess(*INERTIA_SLUG_FT2)
    assert I_slug == pytest.approx(26560.0)
    assert I_slug == pytest.approx(paper.I_EXCESS_SLUG_FT2, rel=2e-3)  # paper: 2.66e4 slug ft²
    K = gg_constant(R_EARTH_M + nmi_to_m(200.0))
    Ixx, Iyy, Izz = (slug_ft2_to_kg_m2(v) for v in INERTIA_SLUG_FT2)
    peak = peak_secular_torque(K, spin_axis_inertia_excess(Ixx, Iyy, Izz))
    assert peak == pytest.approx(0.035027, rel=1e-4)  # [N·m]
    assert n_m_to_ft_lb(peak) == pytest.approx(0.025834, rel=1e-4)
    assert abs(n_m_to_ft_lb(peak) - paper.PEAK_SECULAR_TORQUE_FT_LB) / paper.PEAK_SECULAR_TORQUE_FT_LB < 0.01  # -0.64 %
    assert peak_secular_torque(K, -spin_axis_inertia_excess(Ixx, Iyy, Izz)) == peak


def test_precession_rate() -> None:
    assert precession_rate(2.0, 4.0) == 0.5
    Ixx, Iyy, Izz = (slug_ft2_to_kg_m2(v) for v in INERTIA_SLUG_FT2)
    rep = secular_report(XI_PAPER, nmi_to_m(200.0), Ixx, Iyy, Izz, spin_rate_rad_s=rpm_to_rad_s(0.109))
    assert rep.peak_precession_rate_deg_hr == pytest.approx(8.381, abs=1e-3)  # paper: "about 10°/hr"


def test_computer_search_counts_pin_the_tolerance_interpretation() -> None:
    rel = computer_search(XI_PAPER)
    assert rel.count == paper.MAXIMA_COUNT  # 160 maxima for ±0.1 %, read as relative to cos 45°
    assert len(rel.hits) == paper.MAXIMA_COUNT
    assert computer_search(XI_PAPER, relative=False).count == 212  # absolute ±0.001 would give 212
    assert computer_search(XI_PAPER, theta_range_deg=180.0).count == 80  # theta_s 0..179 only: half
    c = math.cos(math.pi / 4)
    for t, b in rel.hits:
        s = sun_orbit_plane_sine(math.radians(t), math.radians(b), XI_PAPER, OBLIQUITY_PAPER_RAD)
        assert abs(abs(s) - c) <= 1e-3 * c
        assert float(normalized_secular_torque(math.radians(t), math.radians(b), XI_PAPER)) > 0.25 - 1e-6


def test_computer_search_count_is_not_on_a_rounding_edge() -> None:
    th = np.radians(np.arange(360.0))
    T, B = np.meshgrid(th, th, indexing="ij")
    d = np.abs(np.abs(max_condition(T, B, XI_PAPER)) - math.cos(math.pi / 4))
    margin = np.abs(d - 1e-3 * math.cos(math.pi / 4)).min()
    assert margin > 1e-5  # measured 1.4e-5: no grid point sits within rounding of the tolerance


def test_report_rejects_bad_input() -> None:
    with pytest.raises(ValueError):
        secular_report(XI_PAPER, -1.0, 1.0, 1.0, 1.0)
    with pytest.raises(ValueError):
        secular_report(XI_PAPER, float("nan"), 1.0, 1.0, 1.0)


# ---------------------------------------------------------------- CLI


def test_cli_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["analyze", "secular", "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    for key in (
        "K_rad_s2",
        "I_kg_m2",
        "peak_secular_torque_nm",
        "peak_secular_torque_ftlb",
        "fig9",
        "maxima_count",
        "zero_condition",
        "search_interpretation",
    ):
        assert key in data
    assert data["K_rad_s2"] == pytest.approx(3.8907e-6, rel=1e-4)
    assert data["I_kg_m2"] == pytest.approx(slug_ft2_to_kg_m2(26560.0), rel=1e-12)
    assert data["peak_secular_torque_ftlb"] == pytest.approx(0.025834, rel=1e-4)
    assert data["peak_secular_torque_nm"] == pytest.approx(0.035027, rel=1e-4)
    assert data["maxima_count"] == 160
    assert len(data["fig9"]) == 9 * 37
    assert set(data["fig9"][0]) == {"beta_deg", "theta_s_deg", "ts_over_ki"}
    zc = {z["beta_deg"]: z["theta_s_deg"] for z in data["zero_condition"]}
    assert zc[90.0] == pytest.approx(53.7612, abs=1e-4)
    assert zc[0.0] == 0.0 and zc[180.0] == 0.0


def test_cli_options_change_the_result(capsys: pytest.CaptureFixture[str]) -> None:
    args = [
        "analyze",
        "secular",
        "--format",
        "json",
        "--inertia-kg-m2",
        "100",
        "200",
        "250",
        "--altitude-m",
        "1e6",
    ]
    assert main([*args, "--inclination-deg", "60", "--theta-step-deg", "30"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["I_kg_m2"] == pytest.approx(100.0)
    assert data["K_rad_s2"] == pytest.approx(gg_constant(R_EARTH_M + 1e6), rel=1e-12)
    assert len(data["fig9"]) == 9 * 7
    assert main(["analyze", "secular", "--format", "json", "--inertia-slug-ft2", "4580", "53700", "55700"]) == 0
    assert json.loads(capsys.readouterr().out)["I_kg_m2"] == pytest.approx(slug_ft2_to_kg_m2(26560.0))


def test_cli_csv(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["analyze", "secular", "--format", "csv"]) == 0
    out = capsys.readouterr().out
    assert out.splitlines()[0] == "beta_deg,theta_s_deg,ts_over_ki"
    rows = list(csv.DictReader(io.StringIO(out)))
    assert len(rows) == 9 * 37
    assert max(float(r["ts_over_ki"]) for r in rows) <= 0.25


def test_cli_table(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["analyze", "secular"]) == 0
    out = capsys.readouterr().out
    assert "3.8907e-06 rad/s^2" in out
    assert "160 grid points" in out


@pytest.mark.parametrize(
    ("argv", "option"),
    [
        (["--altitude-m", "0"], "--altitude-m"),
        (["--altitude-m", "-5"], "--altitude-m"),
        (["--altitude-m", "nan"], "--altitude-m"),
        (["--altitude-m", "abc"], "--altitude-m"),
        (["--inclination-deg", "181"], "--inclination-deg"),
        (["--inclination-deg", "-1"], "--inclination-deg"),
        (["--inclination-deg", "nan"], "--inclination-deg"),
        (["--inertia-kg-m2", "0", "1", "1"], "--inertia-kg-m2"),
        (["--inertia-kg-m2", "-1", "2", "2"], "--inertia-kg-m2"),
        (["--inertia-kg-m2", "1", "2", "10"], "--inertia-kg-m2"),
        (["--inertia-kg-m2", "10", "2", "1"], "--inertia-kg-m2"),
        (["--inertia-slug-ft2", "4580", "53700", "inf"], "--inertia-slug-ft2"),
        (["--theta-step-deg", "0"], "--theta-step-deg"),
        (["--spin-rate-rpm", "-0.1"], "--spin-rate-rpm"),
    ],
)
def test_cli_bad_input_exits_2_with_one_line(capsys: pytest.CaptureFixture[str], argv: list[str], option: str) -> None:
    assert main(["analyze", "secular", *argv]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1
    assert lines[0].startswith("spinaxis: error: ")
    assert option in lines[0]
