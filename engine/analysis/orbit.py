"""Circular orbit and Sun geometry of the paper's Appendix (Fig. 1).

Frames, all right-handed:

* I, inertial: y_I north (normal to the equator), z_I along the equinox line toward the Sun at the
  autumnal equinox, x_I = y_I x z_I. (In the usual ECI axes X, Y, Z: z_I = -X, y_I = Z, x_I = -Y.)
* i, quasi-inertial: z_i toward the Sun, x_i normal to the ecliptic, y_i in the ecliptic. The Sun
  sits at ecliptic angle theta_s from its autumnal-equinox position.
* r, orbital: x_r along the velocity, y_r normal to the orbit plane, z_r down the local vertical.

The orbit: line of nodes ``z_beta`` at angle beta (the paper's "nodal regression angle", measured in
the equator from z_I, eastward), inclination xi about ``z_beta``, and position alpha from the node
in the orbit plane. beta equals the usual RAAN minus 180 deg.

Derivation and checks of Eq. A7 against these definitions are in docs/paper-notes.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from engine.constants import J2_EARTH, MU_EARTH_M3_S2, OBLIQUITY_PAPER_RAD, R_EARTH_M, SUN_RATE_RAD_S
from engine.core.environment import shadow_distances
from engine.core.frames import frame_i_rows
from engine.core.jit import kernel


def mean_motion(radius_m: float, mu_m3_s2: float = MU_EARTH_M3_S2) -> float:
    """Circular-orbit rate n = sqrt(mu/r³) [rad/s]."""
    return math.sqrt(mu_m3_s2 / radius_m**3)


def orbit_period(radius_m: float, mu_m3_s2: float = MU_EARTH_M3_S2) -> float:
    """Circular-orbit period [s]."""
    return 2.0 * math.pi / mean_motion(radius_m, mu_m3_s2)


def gg_constant(radius_m: float, mu_m3_s2: float = MU_EARTH_M3_S2) -> float:
    """K = 3 g0 / S_M = 3 mu / r³ [rad/s²] (Eq. A8)."""
    return 3.0 * mu_m3_s2 / radius_m**3


def nodal_regression_rate(
    radius_m: float,
    inclination_rad: float,
    mu_m3_s2: float = MU_EARTH_M3_S2,
    j2: float = J2_EARTH,
    r_body_m: float = R_EARTH_M,
) -> float:
    """J2 secular node rate d(beta)/dt [rad/s] of a circular orbit: -3/2 n J2 (R/r)² cos(xi)."""
    n = mean_motion(radius_m, mu_m3_s2)
    return -1.5 * n * j2 * (r_body_m / radius_m) ** 2 * math.cos(inclination_rad)


@kernel
def rhat_I(alpha: float, beta: float, xi: float) -> np.ndarray:
    """Unit position vector of the spacecraft in frame I [-] (up: -z_r)."""
    ca, sa = math.cos(alpha), math.sin(alpha)
    cb, sb = math.cos(beta), math.sin(beta)
    cx, sx = math.cos(xi), math.sin(xi)
    out = np.empty(3)
    out[0] = ca * sb + sa * cx * cb
    out[1] = sa * sx
    out[2] = ca * cb - sa * cx * sb
    return out


@kernel
def dcm_iI(theta_s: float, gamma: float) -> np.ndarray:
    """Rows x_i, y_i, z_i written in frame I [-]; z_i is the Sun direction."""
    rows = frame_i_rows(math.cos(theta_s), math.sin(theta_s), math.cos(gamma), math.sin(gamma))
    C = np.empty((3, 3))
    for j in range(9):
        C[j // 3, j % 3] = rows[j]
    return C


def orbit_normal_I(beta: float, xi: float) -> np.ndarray:
    """Orbit normal h (along the orbital angular velocity) in frame I [-]."""
    return np.array([-math.sin(xi) * math.cos(beta), math.cos(xi), math.sin(xi) * math.sin(beta)])


def dcm_rI(alpha: float, beta: float, xi: float) -> np.ndarray:
    """Rows x_r (velocity), y_r, z_r (down) of the orbital frame, written in frame I [-].

    y_r is taken as -h so that (x_r, y_r, z_r) is right-handed with z_r down.
    """
    r = rhat_I(alpha, beta, xi)
    h = orbit_normal_I(beta, xi)
    z_r = -r
    y_r = -h
    x_r = np.cross(y_r, z_r)
    return np.array([x_r, y_r, z_r])


def y_matrix(alpha: float, beta: float, xi: float, theta_s: float, gamma: float = OBLIQUITY_PAPER_RAD) -> np.ndarray:
    """The Y matrix of Eq. A4 (orbital frame r in terms of quasi-inertial frame i) [-]."""
    return dcm_rI(alpha, beta, xi) @ dcm_iI(theta_s, gamma).T


def y3_row(alpha: float, beta: float, xi: float, theta_s: float, gamma: float = OBLIQUITY_PAPER_RAD) -> np.ndarray:
    """``[y31, y32, y33]`` as printed in Eq. A7 (the nadir direction z_r in frame i) [-]."""
    Sa, Ca = math.sin(alpha), math.cos(alpha)
    Sb, Cb = math.sin(beta), math.cos(beta)
    Sx, Cx = math.sin(xi), math.cos(xi)
    St, Ct = math.sin(theta_s), math.cos(theta_s)
    Sg, Cg = math.sin(gamma), math.cos(gamma)
    p = Sa * Cx * Cb + Ca * Sb
    q = Sa * Cx * Sb - Ca * Cb
    y31 = Sg * p + Cg * Sa * Sx  # Eq. A7
    y32 = -Ct * Cg * p + Ct * Sg * Sa * Sx - St * q
    y33 = -St * Cg * p + St * Sg * Sa * Sx + Ct * q
    return np.array([y31, y32, y33])


@dataclass(frozen=True)
class CircularOrbit:
    """A circular orbit with the Sun's apparent motion, as simulated in the paper (SI, rad)."""

    radius_m: float
    inclination_rad: float
    beta0_rad: float
    alpha0_rad: float
    theta_s0_rad: float
    gamma_rad: float = OBLIQUITY_PAPER_RAD
    beta_rate_rad_s: float = 0.0
    theta_s_rate_rad_s: float = 0.0
    mu_m3_s2: float = MU_EARTH_M3_S2
    r_body_m: float = R_EARTH_M

    @classmethod
    def from_altitude(
        cls,
        altitude_m: float,
        inclination_rad: float,
        beta0_rad: float,
        alpha0_rad: float,
        theta_s0_rad: float,
        *,
        j2_regression: bool = True,
        sun_motion: bool = True,
        gamma_rad: float = OBLIQUITY_PAPER_RAD,
    ) -> CircularOrbit:
        r = R_EARTH_M + altitude_m
        return cls(
            radius_m=r,
            inclination_rad=inclination_rad,
            beta0_rad=beta0_rad,
            alpha0_rad=alpha0_rad,
            theta_s0_rad=theta_s0_rad,
            gamma_rad=gamma_rad,
            beta_rate_rad_s=nodal_regression_rate(r, inclination_rad) if j2_regression else 0.0,
            theta_s_rate_rad_s=SUN_RATE_RAD_S if sun_motion else 0.0,
        )

    @property
    def mean_motion_rad_s(self) -> float:
        return mean_motion(self.radius_m, self.mu_m3_s2)

    @property
    def period_s(self) -> float:
        return orbit_period(self.radius_m, self.mu_m3_s2)

    @property
    def K_rad_s2(self) -> float:
        return gg_constant(self.radius_m, self.mu_m3_s2)

    def angles(self, t_s: float | np.ndarray) -> tuple:
        """``(alpha, beta, theta_s)`` [rad] at time t [s]."""
        return (
            self.alpha0_rad + self.mean_motion_rad_s * t_s,
            self.beta0_rad + self.beta_rate_rad_s * t_s,
            self.theta_s0_rad + self.theta_s_rate_rad_s * t_s,
        )

    def shadow(self, t_s: float) -> float:
        """Shadow function [m] at time t (< 0 in Earth shadow)."""
        return float(self.shadow_batch(np.array([t_s]))[0])

    def shadow_batch(self, t_s: np.ndarray) -> np.ndarray:
        """Shadow function [m] at many times (vectorised :meth:`shadow`)."""
        a, b, th = self.angles(t_s)
        ca, sa, cb, sb = np.cos(a), np.sin(a), np.cos(b), np.sin(b)
        cx, sx = math.cos(self.inclination_rad), math.sin(self.inclination_rad)
        r = np.stack([ca * sb + sa * cx * cb, sa * sx, ca * cb - sa * cx * sb], axis=-1)
        cg, sg = math.cos(self.gamma_rad), math.sin(self.gamma_rad)
        sun = np.stack([np.sin(th) * cg, -np.sin(th) * sg, np.cos(th)], axis=-1)
        d = np.ascontiguousarray(np.sum(r * sun, axis=-1), dtype=np.float64)
        return shadow_distances(d.reshape(-1), float(self.radius_m), float(self.r_body_m)).reshape(d.shape)

    def shadow_crossings(self, t0_s: float, t1_s: float, step_s: float = 10.0) -> list[tuple[float, str]]:
        """Sunset/sunrise times in ``[t0, t1]`` as ``(t_s, "sunset" | "sunrise")``, to 1 ms.

        Sampled every ``step_s``, then every bracket bisected at once (plain numpy: no solver import).
        """
        n = max(2, int(math.ceil((t1_s - t0_s) / step_s)) + 1)
        ts = np.linspace(t0_s, t1_s, n)
        f = self.shadow_batch(ts)
        idx = np.nonzero((f[:-1] >= 0.0) != (f[1:] >= 0.0))[0]
        lo, hi = ts[idx].copy(), ts[idx + 1].copy()
        lit_lo = f[idx] >= 0.0
        while lo.size and float(np.max(hi - lo)) > 1e-4:
            mid = 0.5 * (lo + hi)
            same = (self.shadow_batch(mid) >= 0.0) == lit_lo
            lo = np.where(same, mid, lo)
            hi = np.where(same, hi, mid)
        return [
            (float(0.5 * (a + b)), "sunset" if lit else "sunrise") for a, b, lit in zip(lo, hi, lit_lo, strict=True)
        ]
