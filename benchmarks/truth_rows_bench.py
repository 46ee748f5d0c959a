"""The truth channels after the loop (engine.core.truth.truth_rows) on one recorded member.

A 200-minute member of a preset (default celestial-scan, 12,001 samples at 1 s) is run once; then
truth_rows is timed on its record for the sets of rows a run asks for: the Monte Carlo's kept and
metric channels (delta_x, delta_y, spin_rate_error, h and the ref_error completion), the Sun error
alone (the metrics' own call), and every row. Prints min and median of --repeat calls [us].

    python benchmarks/truth_rows_bench.py --preset celestial-scan --repeat 200
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from engine.core import layout
from engine.core.layout import C_N_REC, TRUTH_ROW_NAMES
from engine.core.truth import NO_ROW, truth_rows
from engine.presets import PRESETS, resolve
from engine.run import advance
from engine.setup import build

SETS = {
    "monte-carlo rows": (("delta_x", "delta_y", "spin_rate_error", "h_x", "h_y", "h_z"), True),
    "sun error alone": (("error",), False),
    "every row": (TRUTH_ROW_NAMES, True),
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preset", default="celestial-scan", choices=list(PRESETS))
    parser.add_argument("--repeat", type=int, default=200)
    args = parser.parse_args()
    run = build(resolve(args.preset))
    advance(run, run.k_total)
    rec = run.REC[:, : int(run.C[C_N_REC])].copy()
    t, X = rec[layout.REC_T], rec[layout.REC_X : layout.REC_X + 7]
    I_B = np.ascontiguousarray(run.I_B)
    for label, (names, completes) in SETS.items():
        want = np.array([name in names for name in TRUTH_ROW_NAMES], dtype=np.uint8)
        times = []
        for _ in range(args.repeat + 1):
            ref_err = rec[layout.REC_REF_ERR].copy() if completes else NO_ROW
            t0 = time.perf_counter()
            truth_rows(t, X, run.orb, I_B, float(run.spin_ref_rad_s), want, ref_err)
            times.append(time.perf_counter() - t0)
        times = times[1:]  # the first call loads the compiled kernel
        print(
            f"{args.preset}, {t.size} samples, {label}{' + ref_error' if completes else ''}: "
            f"min {min(times) * 1e6:.1f} us, median {statistics.median(times) * 1e6:.1f} us",
            flush=True,
        )


if __name__ == "__main__":
    main()
