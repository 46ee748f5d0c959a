"""PNG plots of a run in the manner of the paper's Figs. 4-8 (matplotlib, no display needed)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from engine.core.layout import AXES, MODE_ACQ
from engine.reports.claims import DEADZONE_DEG

Telemetry = Mapping[str, np.ndarray]
Intervals = Sequence[Mapping[str, Any]]


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _shade_intervals(ax: Any, intervals: Intervals) -> None:
    for iv in intervals:
        if iv.get("end_s") is not None:
            ax.axvspan(iv["start_s"] / 60.0, iv["end_s"] / 60.0, color="tab:orange", alpha=0.2, lw=0)


def fig4_acquisition(plt: Any, tel: Telemetry) -> Any:
    """Sun acquisition: the errors and the body rates until a minute after Mode 1 ends (Fig. 4)."""
    modes = tel["mode"]
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    t_s = tel["t"]
    mask = t_s <= max(600.0, float(t_s[np.nonzero(modes == MODE_ACQ)[0][-1]]) + 60.0)
    a1.plot(t_s[mask], tel["delta_x"][mask], label="δx")
    a1.plot(t_s[mask], tel["delta_y"][mask], label="δy")
    a1.plot(t_s[mask], tel["error"][mask], label="total", color="k", lw=0.8)
    a1.set_ylabel("sun-pointing error [deg]")
    a1.legend(loc="upper right")
    a1.set_title("Sun acquisition (Fig. 4)")
    for axis in AXES:
        a2.plot(t_s[mask], tel[f"omega_{axis}"][mask], label=f"ω{axis}")
    a2.set_ylabel("body rate [deg/s]")
    a2.set_xlabel("time [s]")
    a2.legend(loc="upper right")
    return fig


def fig5_errors(plt: Any, tel: Telemetry, intervals: Intervals) -> Any:
    """The scan axis's errors over the run, control intervals shaded (Fig. 5)."""
    t_min = tel["t"] / 60.0
    fig, ax = plt.subplots(figsize=(9, 4.5))
    ax.plot(t_min, tel["delta_x"], label="δx", lw=0.8)
    ax.plot(t_min, tel["delta_y"], label="δy", lw=0.8)
    ax.plot(t_min, tel["ref_error"], label="error to reference", color="k", lw=0.8)
    _shade_intervals(ax, intervals)
    ax.set_xlabel("time [min]")
    ax.set_ylabel("[deg]")
    ax.set_title("Attitude errors of the scan axis (Fig. 5); control intervals shaded")
    ax.legend(loc="upper right")
    return fig


def fig6_rates(plt: Any, tel: Telemetry, intervals: Intervals) -> Any:
    """The body rates over the run (Fig. 6)."""
    t_min = tel["t"] / 60.0
    fig, axes = plt.subplots(3, 1, figsize=(9, 6), sharex=True)
    for a, axis in zip(axes, AXES, strict=True):
        a.plot(t_min, tel[f"omega_{axis}"], lw=0.8)
        a.set_ylabel(f"ω{axis} [deg/s]")
        _shade_intervals(a, intervals)
    axes[0].set_title("Body rates (Fig. 6)")
    axes[-1].set_xlabel("time [min]")
    return fig


def fig7_interval(plt: Any, tel: Telemetry, iv: Mapping[str, Any]) -> Any:
    """One control interval: the errors against the deadzone and the thruster firings (Fig. 7)."""
    t0, t1 = iv["start_s"] - 20.0, iv["end_s"] + 20.0
    m = (tel["t"] >= t0) & (tel["t"] <= t1)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    a1.plot(tel["t"][m] - iv["start_s"], tel["delta_x"][m], label="δx")
    a1.plot(tel["t"][m] - iv["start_s"], tel["delta_y"][m], label="δy")
    a1.axhspan(-DEADZONE_DEG, DEADZONE_DEG, color="grey", alpha=0.2, lw=0)
    a1.set_ylabel("[deg]")
    a1.legend(loc="upper right")
    a1.set_title(f"Control interval at t = {iv['start_s']:.0f} s (Fig. 7)")
    for k, axis in enumerate(AXES):
        a2.step(
            tel["t"][m] - iv["start_s"], tel[f"thr_{axis}"][m] + 2.5 * (1 - k), where="post", label=f"thruster {axis}"
        )
    a2.set_yticks([2.5, 0.0, -2.5], list(AXES))
    a2.set_xlabel("time from interval start [s]")
    return fig


def fig8_sun_locus(plt: Any, tel: Telemetry) -> Any:
    """The Sun's locus seen from the spacecraft, delta_y against delta_x (Fig. 8)."""
    fig, ax = plt.subplots(figsize=(6, 6))
    ax.plot(tel["delta_x"], tel["delta_y"], lw=0.6)
    ax.set_aspect("equal")
    ax.set_xlabel("δx [deg]")
    ax.set_ylabel("δy [deg]")
    ax.set_title("Locus of the Sun seen from the spacecraft (Fig. 8)")
    return fig


def write_plots(out_dir: Path, tel: Telemetry, metrics: Mapping[str, Any]) -> list[Path]:
    """Write the figures that apply to this run; returns their paths."""
    plt = _pyplot()
    intervals = metrics.get("control_intervals") or []
    complete = [iv for iv in intervals if iv.get("end_s") is not None]
    figures = []
    if np.any(tel["mode"] == MODE_ACQ):
        figures.append((fig4_acquisition(plt, tel), "fig4_acquisition.png"))
    figures.append((fig5_errors(plt, tel, intervals), "fig5_errors.png"))
    figures.append((fig6_rates(plt, tel, intervals), "fig6_rates.png"))
    if complete:
        figures.append((fig7_interval(plt, tel, complete[min(1, len(complete) - 1)]), "fig7_interval.png"))
    figures.append((fig8_sun_locus(plt, tel), "fig8_sun_locus.png"))
    written: list[Path] = []
    for fig, name in figures:
        path = out_dir / name
        fig.tight_layout()
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    return written
