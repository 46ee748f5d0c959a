"""Recorded rows -> telemetry channels in the catalog units, and event rows -> event dicts.

Also the Sun direction at many times (:func:`sun_I_batch`, for the metrics).
"""

from __future__ import annotations

from collections.abc import Collection
from typing import Any

import numpy as np

from engine.arrays import RunArrays
from engine.core import jit
from engine.core import layout as L
from engine.core.frames import frame_i_rows
from engine.core.layout import (
    AXES,
    ORB_GAMMA,
    ORB_THETA0,
    ORB_THETA_RATE,
    TRUTH_ROW_NAMES,
)
from engine.core.truth import NO_ROW, truth_rows
from schemas.telemetry import CHANNELS
from schemas.units import DEG

# SI value -> catalog unit
_SCALE = {"deg": 1.0 / DEG, "deg_s": 1.0 / DEG, "pct": 100.0}


# The REC row of each channel read straight from the record (the loop writes it, this module reads
# it); every other channel is computed from the state rows (truth_rows) or is the time.
_STATE_ROWS = tuple(range(L.REC_X, L.REC_X + 7))
_REC_ROW: dict[str, int] = {}
for _name, _row in L.REC_CHANNEL_ROWS.items():
    if _row in L.REC_WIDTHS:
        _REC_ROW.update({f"{_name}_{axis}": _row + j for j, axis in enumerate(AXES)})
    else:
        _REC_ROW[_name] = _row


def record_mask(names: Collection[str] | None) -> int:
    """Bit mask of the REC rows the loop must write for the channels ``names`` (None: every row)."""
    if names is None:
        return L.REC_ALL
    mask = 1 << L.REC_T
    for name in names:
        if name != "t":
            for row in (_REC_ROW[name],) if name in _REC_ROW else _STATE_ROWS:
                mask |= 1 << row
    if "ref_error" in names:  # completed from the attitude after the loop (truth_rows)
        for row in _STATE_ROWS:
            mask |= 1 << row
    return mask


def channels_from_record(
    rec: np.ndarray, run: RunArrays, names: Collection[str] | None = None, views: Collection[str] = ()
) -> dict[str, np.ndarray]:
    """The catalog channels ``names`` (default: all) as float64 arrays in the catalog's unit, catalog order.

    ``rec`` is the loop's ``REC[:, :samples]`` (one row per recorded column), written at least in the
    rows of ``record_mask(names)``; the arrays returned are new, never views of it, except the
    channels in ``views`` that need no unit conversion: those a caller reads before the record is
    reused (the metrics' own channels) are not copied. The loop writes ``ref_error`` in Mode 3 only:
    its row in ``rec`` is completed here, in place (:func:`engine.core.truth.truth_rows`).
    """
    t = rec[L.REC_T]
    X = rec[L.REC_X : L.REC_X + 7]
    si: dict[str, np.ndarray] = {"t": t}
    # in_eclipse is the loop's own record (_REC_ROW), not recomputed here.
    want = np.array(
        [name != "in_eclipse" and (names is None or name in names) for name in TRUTH_ROW_NAMES], dtype=np.uint8
    )
    ref_err = rec[L.REC_REF_ERR] if names is None or "ref_error" in names else NO_ROW
    truth = jit.compiled(truth_rows)(
        t, X, run.orb, np.ascontiguousarray(run.I_B), float(run.spin_ref_rad_s), want, ref_err
    )
    si.update(zip((name for j, name in enumerate(TRUTH_ROW_NAMES) if want[j]), truth, strict=True))
    for j, name in enumerate(("q0", "q1", "q2", "q3", "omega_x", "omega_y", "omega_z")):
        si[name] = X[j]
    si.update({name: rec[row] for name, row in _REC_ROW.items()})
    out = {}
    for ch in CHANNELS:
        if names is not None and ch.name not in names:
            continue
        values = np.asarray(si[ch.name], dtype=np.float64)
        scale = _SCALE.get(ch.unit)
        if scale is not None:
            out[ch.name] = values * scale
        else:
            out[ch.name] = values if ch.name in views else values.copy()
    return out


def events_from_record(ev: np.ndarray) -> list[dict[str, Any]]:
    """JSON-safe event dicts, in time order; times and pulse widths rounded to the nanosecond."""
    ev = ev[np.argsort(ev[:, L.EV_T], kind="stable")]
    # Columns as Python lists up front, rounded by numpy in one pass: element by element, indexing
    # and round() cost three times the dicts (the 118 events of a celestial-scan member: 204 -> 71 us).
    kinds = ev[:, L.EV_TYPE].astype(np.int64).tolist()
    times = np.round(ev[:, L.EV_T], 9).tolist()
    axes = ev[:, L.EV_AXIS].astype(np.int64).tolist()
    signs = ev[:, L.EV_SIGN].astype(np.int64).tolist()
    values = ev[:, L.EV_VALUE].tolist()
    widths = np.round(ev[:, L.EV_VALUE], 9).tolist()
    names = L.EVENT_NAMES
    out: list[dict[str, Any]] = []
    for kind, t, axis, sign, value, width in zip(kinds, times, axes, signs, values, widths, strict=True):
        item: dict[str, Any] = {"t_s": t, "type": names.get(kind, str(kind))}
        if kind == L.EV_PULSE:
            item["axis"] = AXES[axis]
            item["sign"] = sign
            item["width_s"] = width
        elif kind == L.EV_MODE:
            item["mode"] = L.MODE_NAMES[int(value)]
        elif kind == L.EV_OFFSET:
            item["offset_deg"] = value / DEG
        out.append(item)
    return out


def dcm_iI_batch(theta_s: np.ndarray, gamma: float) -> np.ndarray:
    """``[n, 3, 3]``: rows x_i, y_i, z_i in frame I (see engine.analysis.orbit.dcm_iI)."""
    rows: Any = getattr(frame_i_rows, "py_func", frame_i_rows)  # the Python source takes arrays too
    C = rows(np.cos(theta_s), np.sin(theta_s), np.cos(gamma), np.sin(gamma))
    return np.stack(np.broadcast_arrays(*C), axis=-1).reshape(theta_s.shape[0], 3, 3)


def sun_I_batch(t: np.ndarray, orb: np.ndarray) -> np.ndarray:
    """``[n, 3]`` Sun direction z_i in frame I."""
    return dcm_iI_batch(orb[ORB_THETA0] + orb[ORB_THETA_RATE] * t, orb[ORB_GAMMA])[:, 2, :]
