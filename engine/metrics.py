"""Summary metrics of a run, from the telemetry (catalog units) and the loop's truth bookkeeping.

Definitions (docs/paper-notes.md, "Metrics"):

* ``acquisition_time_s``: in a run that starts in Mode 1, the first time from which the Sun-pointing
  error stays below 1 deg until acquisition ends (the run's end, or the hand-over to scan).
* ``spin_rate_variation_pct``: max |omega_z - mean| / mean over the uncontrolled samples (loops open,
  spin set up: see :func:`engine.core.open_loop.open_loop_statistics`).
* ``precession_rate_deg_per_hr``: angular rate of the inertial angular-momentum direction over the
  stretches with the loops open (at least 10 minutes each), weighted by duration.
* per control interval, ``efficiency``: the gravity-gradient angular impulse accumulated since the
  previous interval's end (up to this one's end), its component normal to the Sun line, divided by
  the thruster angular impulse spent in the interval (sum over axes of |torque| x on-time);
  ``efficiency_transverse`` divides by the x and y thrusters only; ``efficiency_secular`` uses the
  Appendix's secular torque x elapsed time as the numerator.
"""

from __future__ import annotations

import math
from collections.abc import Collection
from typing import Any

import numpy as np

from engine.analysis.gravity_gradient import spin_axis_inertia_excess
from engine.analysis.secular import normalized_secular_torque
from engine.arrays import RunArrays
from engine.core import jit
from engine.core import layout as L
from engine.core.layout import A_IMP_AXIS, A_IMPULSE, A_PROP, A_PULSES, AXES, TRUTH_ROW_NAMES
from engine.core.open_loop import open_loop_statistics
from engine.core.truth import NO_ROW, truth_rows
from engine.telemetry import sun_I_batch
from schemas.units import DEG

ACQUIRED_DEG = 1.0  # [deg]
MIN_STRETCH_S = 600.0  # [s]


def _r(value: Any, digits: int = 6) -> float | None:
    v = float(value)
    return None if not math.isfinite(v) else round(v, digits)


def secular_torque_nm(run: RunArrays, t_s: np.ndarray) -> np.ndarray:
    """Appendix secular torque magnitude [N·m] for the geometry at the times t [s] (Eqs. A16-A18)."""
    o = run.orbit
    _, beta, theta = o.angles(np.asarray(t_s, dtype=float))
    Ixx, Iyy, Izz = np.diag(run.I_B)
    KI = o.K_rad_s2 * abs(spin_axis_inertia_excess(Ixx, Iyy, Izz))
    return np.asarray(KI * normalized_secular_torque(theta, beta, o.inclination_rad, o.gamma_rad), dtype=float)


def acquisition_time(t: np.ndarray, err_deg: np.ndarray, mode: np.ndarray) -> float | None:
    """Time from which the error stays below 1 deg until acquisition ends (None without Mode 1)."""
    in_acq = np.nonzero(mode == L.MODE_ACQ)[0]
    if in_acq.size == 0:
        return None
    last = in_acq[-1] + 1 if in_acq[-1] + 1 < len(t) else in_acq[-1]
    err = err_deg[: last + 1]
    if err[-1] >= ACQUIRED_DEG:
        return None
    above = np.nonzero(err >= ACQUIRED_DEG)[0]
    return 0.0 if above.size == 0 else float(t[above[-1] + 1])


def precession_rate(t: np.ndarray, H: tuple[np.ndarray, ...], stretches: list[tuple[int, int]]) -> float | None:
    """Duration-weighted drift rate of the angular-momentum direction [deg/hr]; ``H`` its frame-I components."""
    hx, hy, hz = H
    total_angle = 0.0
    total_time = 0.0
    for i0, i1 in stretches:
        # Python floats: a stretch's two 3-vectors cost a few numpy calls each (59 -> 7 us, 5 stretches).
        a0, a1, a2 = float(hx[i0]), float(hy[i0]), float(hz[i0])
        b0, b1, b2 = float(hx[i1]), float(hy[i1]), float(hz[i1])
        c = (a0 * b0 + a1 * b1 + a2 * b2) / (
            math.sqrt(a0 * a0 + a1 * a1 + a2 * a2) * math.sqrt(b0 * b0 + b1 * b1 + b2 * b2)
        )
        total_angle += math.degrees(math.acos(max(-1.0, min(1.0, c))))
        total_time += float(t[i1] - t[i0])
    return total_angle / (total_time / 3600.0) if total_time > 0 else None


# The telemetry channels summary_metrics reads (computed even when a run records fewer). The Sun
# error it computes itself, only where it needs it (an atan2 and a hypot a sample otherwise).
METRIC_CHANNELS = frozenset(("t", "mode", "control_active", "ref_error", "omega_z", "h_x", "h_y", "h_z", "in_eclipse"))


def sun_error_deg(run: RunArrays, tel: dict[str, np.ndarray], rec: np.ndarray) -> tuple[np.ndarray, float | None]:
    """The Sun error [deg] up to the sample after acquisition (empty without Mode 1), and at the last sample.

    Its telemetry channel when the run kept it, else computed from the record's columns.
    """
    in_acq = np.nonzero(tel["mode"] == L.MODE_ACQ)[0]
    end = in_acq[-1] + 2 if in_acq.size else 0
    if "error" in tel:
        err = tel["error"]
        return err[:end], float(err[-1]) if len(err) else None
    acq = _sun_error_rad(run, rec[:, :end]) * (1.0 / DEG) if end else np.empty(0)
    last = float(_sun_error_rad(run, rec[:, -1:])[0] * (1.0 / DEG)) if rec.shape[1] else None
    return acq, last


_WANT_ERROR = np.array([name == "error" for name in TRUTH_ROW_NAMES], dtype=np.uint8)


def _sun_error_rad(run: RunArrays, rec: np.ndarray) -> np.ndarray:
    """The true Sun error [rad] at the record's columns (truth_rows' ``error``)."""
    X = rec[L.REC_X : L.REC_X + 7]
    err = jit.compiled(truth_rows)(
        rec[L.REC_T], X, run.orb, np.ascontiguousarray(run.I_B), float(run.spin_ref_rad_s), _WANT_ERROR, NO_ROW
    )
    return np.asarray(err[0])


def computed_channels(channels: Collection[str] | None) -> frozenset[str] | None:
    """The channels a run computes: those it keeps and those its metrics need (None: all)."""
    return None if channels is None else METRIC_CHANNELS.union(channels)


def summary_metrics(run: RunArrays, tel: dict[str, np.ndarray], IV: np.ndarray, rec: np.ndarray) -> dict[str, Any]:
    """The metrics of a run from its METRIC_CHANNELS ``tel``, its intervals and its record ``rec``."""
    t = tel["t"]
    err_acq, err_last = sun_error_deg(run, tel, rec)
    ref_err = tel["ref_error"]
    wz = tel["omega_z"]
    iv_ends = IV[:, L.IV_END] if len(IV) else np.empty(0)
    iv_ends = iv_ends[np.isfinite(iv_ends)]
    stats, stretch_rows = jit.compiled(open_loop_statistics)(
        t, tel["mode"], tel["control_active"], wz, tel["h_x"], tel["h_y"], tel["h_z"],
        float(iv_ends[0]) if iv_ends.size else math.inf, MIN_STRETCH_S,
    )  # fmt: skip
    stretches = [(int(i), int(j)) for i, j in stretch_rows]
    mean_w = float(stats[1])
    spin_var = float(stats[2] / abs(mean_w) * 100.0) if stats[0] and mean_w else math.nan
    # The momentum that precesses is that of the uncontrolled spin, not a tumbling start's.
    H0 = float(stats[3])
    # The secular torque at the start and in the middle of each interval's window, in one call.
    prev_end, until = interval_windows(IV)
    secular_nm = secular_torque_nm(run, np.concatenate([[0.0], 0.5 * (prev_end + until)]))
    Ts0 = float(secular_nm[0])
    H_I = (tel["h_x"], tel["h_y"], tel["h_z"])
    A = run.A
    metrics: dict[str, Any] = {
        "duration_s": _r(run.scenario.duration_s),
        "samples": int(len(t)),
        "acquisition_time_s": acquisition_time(t, err_acq, tel["mode"]),
        "final_pointing_error_deg": _r(ref_err[-1]) if len(t) else None,
        "max_pointing_error_deg": _r(np.max(ref_err)) if len(t) else None,
        "final_sun_error_deg": _r(err_last) if err_last is not None else None,
        "spin_rate_mean_rpm": _r(mean_w / 6.0, 9),  # deg/s -> rpm, loops open
        "spin_rate_reference_rpm": _r(run.spin_ref_rad_s * 60.0 / (2.0 * math.pi), 9),
        "spin_rate_variation_pct": _r(spin_var),
        "precession_rate_deg_per_hr": _r(precession_rate(t, H_I, stretches) or math.nan),
        "predicted_precession_rate_deg_per_hr": _r(math.degrees(Ts0 / H0) * 3600.0) if H0 else None,
        "secular_torque_nm": _r(Ts0, 9),
        "propellant_kg": _r(A[A_PROP], 9),
        "total_impulse_nms": _r(A[A_IMPULSE], 9),
        "pulses": {ax: int(A[A_PULSES + j]) for j, ax in enumerate(AXES)},
        "impulse_nms": {ax: _r(A[A_IMP_AXIS + j], 9) for j, ax in enumerate(AXES)},
        "eclipse_fraction": _r(float(np.mean(tel["in_eclipse"]))) if len(t) else None,
    }
    intervals = control_intervals(run, t, ref_err, IV, secular_nm[1:])
    metrics["control_intervals"] = intervals
    metrics["control_interval_count"] = len(intervals)
    ends = [iv["error_end_deg"] for iv in intervals if iv["error_end_deg"] is not None]
    metrics["max_error_after_interval_deg"] = max(ends) if ends else None
    effs = [iv["efficiency"] for iv in intervals if iv["efficiency"] is not None]
    metrics["min_efficiency"] = min(effs) if effs else None
    return metrics


def interval_windows(IV: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per control interval, the window its efficiency integrates over [s]: from the end of the
    previous interval (the run's start for the first) to its own end (its start if incomplete)."""
    start, end = IV[:, L.IV_START], IV[:, L.IV_END]
    prev_end = np.concatenate([[0.0], end[:-1]])[: len(end)]
    return prev_end, np.where(np.isfinite(end), end, start)


def control_intervals(
    run: RunArrays, t: np.ndarray, ref_err: np.ndarray, IV: np.ndarray, secular_mid_nm: np.ndarray
) -> list[dict[str, Any]]:
    """Per control interval: times, errors, pulses, impulses and efficiencies (module docstring).

    Only the last interval can be incomplete (the run ended inside it); the window of interval i
    runs from the end of interval i - 1 (the start of the run for the first). ``secular_mid_nm``:
    :func:`secular_torque_nm` at the middle of each window (:func:`interval_windows`).
    """
    if len(IV) == 0:
        return []
    prev_end, until = interval_windows(IV)
    start = IV[:, L.IV_START]
    hgg = IV[:, L.IV_HGG_I : L.IV_HGG_I + 3]  # cumulative at each end
    dh = hgg - np.concatenate([np.zeros((1, 3)), hgg[:-1]])
    sun = sun_I_batch(until, run.orb)
    dh_perp = np.linalg.norm(dh - np.einsum("ij,ij->i", dh, sun)[:, None] * sun, axis=1)
    secular = secular_mid_nm * (until - prev_end)
    # The samples in (prev_end, start]: t is increasing.
    lo, hi = np.searchsorted(t, prev_end, side="right"), np.searchsorted(t, start, side="right")
    at_start = np.interp(start, t, ref_err)
    at_end = np.interp(until, t, ref_err)
    # Plain floats, one row per interval: numpy's scalars cost a call each (283 -> 120 us, 4 intervals).
    columns = (at_start, at_end, dh_perp, secular)
    out: list[dict[str, Any]] = []
    for row, (a_start, a_end, gg, sec), i0, i1 in zip(
        IV.tolist(), np.column_stack(columns).tolist(), lo.tolist(), hi.tolist(), strict=True
    ):
        done = math.isfinite(row[L.IV_END])
        imp = row[L.IV_IMP_X : L.IV_IMP_X + 3]
        spent, spent_xy = imp[0] + imp[1] + imp[2], imp[0] + imp[1]
        item: dict[str, Any] = {
            "start_s": _r(row[L.IV_START]),
            "end_s": _r(row[L.IV_END]) if done else None,
            "error_before_deg": _r(ref_err[i0:i1].max() if i1 > i0 else a_start),
            "error_start_deg": _r(a_start),
            "error_end_deg": _r(a_end) if done else None,
            "pulses": {ax: int(row[L.IV_PULSES_X + j]) if done else None for j, ax in enumerate(AXES)},
            "impulse_nms": {ax: _r(imp[j], 9) if done else None for j, ax in enumerate(AXES)},
            "gg_impulse_nms": None,
            "secular_impulse_nms": None,
            "efficiency": None,
            "efficiency_transverse": None,
            "efficiency_secular": None,
        }
        if done:
            item["gg_impulse_nms"] = _r(gg, 9)
            item["secular_impulse_nms"] = _r(sec, 9)
            if spent > 0:
                item["efficiency"] = _r(gg / spent)
                item["efficiency_secular"] = _r(sec / spent)
            if spent_xy > 0:
                item["efficiency_transverse"] = _r(gg / spent_xy)
        out.append(item)
    return out
