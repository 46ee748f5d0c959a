"""PNG plots of a run in the manner of the paper's Figs. 4-8 (matplotlib, no display needed)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _shade_intervals(ax: Any, intervals: Sequence[Mapping[str, Any]]) -> None:
    for iv in intervals:
        if iv.get("end_s") is not None:
            ax.axvspan(iv["start_s"] / 60.0, iv["end_s"] / 60.0, color="tab:orange", alpha=0.2, lw=0)


def write_plots(out_dir: Path, tel: Mapping[str, np.ndarray], metrics: Mapping[str, Any]) -> list[Path]:
    """Write the figures that apply to this run; returns their paths."""
    plt = _pyplot()
    t_min = tel["t"] / 60.0
    intervals = metrics.get("control_intervals") or []
    written: list[Path] = []

    def save(fig: Any, name: str) -> None:
        path = out_dir / name
        fig.tight_layout()
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)

    modes = tel["mode"]
    if np.any(modes == 1):
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
        t_s = tel["t"]
        mask = t_s <= max(600.0, float(t_s[np.nonzero(modes == 1)[0][-1]]) + 60.0)
        a1.plot(t_s[mask], tel["delta_x"][mask], label="δx")
        a1.plot(t_s[mask], tel["delta_y"][mask], label="δy")
        a1.plot(t_s[mask], tel["error"][mask], label="total", color="k", lw=0.8)
        a1.set_ylabel("sun-pointing error [deg]")
        a1.legend(loc="upper right")
        a1.set_title("Sun acquisition (Fig. 4)")
        for axis in ("x", "y", "z"):
            a2.plot(t_s[mask], tel[f"omega_{axis}"][mask], label=f"ω{axis}")
        a2.set_ylabel("body rate [deg/s]")
        a2.set_xlabel("time [s]")
        a2.legend(loc="upper right")
        save(fig, "fig4_acquisition.png")

    fig, ax = plt.subplots(figsize=(9, 4.5))
    ax.plot(t_min, tel["delta_x"], label="δx", lw=0.8)
    ax.plot(t_min, tel["delta_y"], label="δy", lw=0.8)
    ax.plot(t_min, tel["ref_error"], label="error to reference", color="k", lw=0.8)
    _shade_intervals(ax, intervals)
    ax.set_xlabel("time [min]")
    ax.set_ylabel("[deg]")
    ax.set_title("Attitude errors of the scan axis (Fig. 5); control intervals shaded")
    ax.legend(loc="upper right")
    save(fig, "fig5_errors.png")

    fig, axes = plt.subplots(3, 1, figsize=(9, 6), sharex=True)
    for a, axis in zip(axes, ("x", "y", "z"), strict=True):
        a.plot(t_min, tel[f"omega_{axis}"], lw=0.8)
        a.set_ylabel(f"ω{axis} [deg/s]")
        _shade_intervals(a, intervals)
    axes[0].set_title("Body rates (Fig. 6)")
    axes[-1].set_xlabel("time [min]")
    save(fig, "fig6_rates.png")

    complete = [iv for iv in intervals if iv.get("end_s") is not None]
    if complete:
        iv = complete[min(1, len(complete) - 1)]
        t0, t1 = iv["start_s"] - 20.0, iv["end_s"] + 20.0
        m = (tel["t"] >= t0) & (tel["t"] <= t1)
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
        a1.plot(tel["t"][m] - iv["start_s"], tel["delta_x"][m], label="δx")
        a1.plot(tel["t"][m] - iv["start_s"], tel["delta_y"][m], label="δy")
        a1.axhspan(-0.4, 0.4, color="grey", alpha=0.2, lw=0)
        a1.set_ylabel("[deg]")
        a1.legend(loc="upper right")
        a1.set_title(f"Control interval at t = {iv['start_s']:.0f} s (Fig. 7)")
        for k, axis in enumerate(("x", "y", "z")):
            a2.step(
                tel["t"][m] - iv["start_s"],
                tel[f"thr_{axis}"][m] + 2.5 * (1 - k),
                where="post",
                label=f"thruster {axis}",
            )
        a2.set_yticks([2.5, 0.0, -2.5], ["x", "y", "z"])
        a2.set_xlabel("time from interval start [s]")
        save(fig, "fig7_interval.png")

    fig, ax = plt.subplots(figsize=(6, 6))
    ax.plot(tel["delta_x"], tel["delta_y"], lw=0.6)
    ax.set_aspect("equal")
    ax.set_xlabel("δx [deg]")
    ax.set_ylabel("δy [deg]")
    ax.set_title("Locus of the Sun seen from the spacecraft (Fig. 8)")
    save(fig, "fig8_sun_locus.png")
    return written
