"""The engine's 1,000-member Monte Carlo against Basilisk one run at a time, in paired rounds.

Each round: Basilisk's free spin (benchmarks/basilisk_free_spin.py) twice at once, one process per
core, three times, then alone three times; the engine alone on 2 threads
(benchmarks/scale_engine.py, 1,000 celestial-scan members); Basilisk again. 1,000 Basilisk runs one
by one on two cores take 500 times the mean of the two medians (each the median of the three
pairs' means): the ratio "2 at once". The ratio "alone" takes Basilisk's single-run speed, one
process on an otherwise idle machine, as if two cores ran at that speed each: the stricter of the
two. The machine's speed drifts between neighbouring runs, so only the ratios within a round, and
their medians over rounds, mean anything; "fixed" divides the issue's figure of 140 s (11.7 us a
step, measured on another machine of the kind) by the engine's time.

    python benchmarks/vs_basilisk.py --rounds 6     # needs `pip install -e '.[bench]'`
    python benchmarks/vs_basilisk.py --rounds 6 --stream   # the engine hands each result on
"""

from __future__ import annotations

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
_LOOP_S = re.compile(r" in ([0-9.]+) s ")
FIXED_1000_S = 140.0  # [s] the 1,000 Basilisk runs one by one on two cores


def _basilisk_run() -> float:
    """In-loop time [s] of one Basilisk run on its own."""
    cmd = [sys.executable, str(REPO / "benchmarks" / "basilisk_free_spin.py")]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    match = _LOOP_S.search(out)
    if match is None:
        raise SystemExit(f"basilisk_free_spin.py printed no time: {out.strip()}")
    return float(match.group(1))


def _basilisk_pair() -> float:
    """Mean in-loop time [s] of two Basilisk runs started together."""
    cmd = [sys.executable, str(REPO / "benchmarks" / "basilisk_free_spin.py")]
    procs = [subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True) for _ in range(2)]
    times = []
    for proc in procs:
        out, _ = proc.communicate()
        match = _LOOP_S.search(out)
        if proc.returncode != 0 or match is None:
            raise SystemExit(f"basilisk_free_spin.py failed: {out.strip()}")
        times.append(float(match.group(1)))
    return statistics.fmean(times)


def _basilisk_s() -> tuple[float, float]:
    """Basilisk's run [s]: two at once, and alone (medians of three)."""
    pair = statistics.median(_basilisk_pair() for _ in range(3))
    return pair, statistics.median(_basilisk_run() for _ in range(3))


def _engine(members: int, stream: bool) -> dict[str, float]:
    env = {**os.environ, "NUMBA_NUM_THREADS": "2"}
    cmd = [sys.executable, "-m", "benchmarks.scale_engine", "--child", "--members", str(members)]
    cmd += ["--stream"] if stream else []
    out = subprocess.run(cmd, cwd=REPO, env=env, check=True, capture_output=True, text=True).stdout
    result: dict[str, float] = json.loads(out.strip().splitlines()[-1])
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=6)
    parser.add_argument("--members", type=int, default=1000)
    parser.add_argument("--stream", action="store_true", help="the engine drops each result's telemetry")
    args = parser.parse_args()
    ratios: dict[str, list[float]] = {"2 at once": [], "alone": [], "fixed": []}
    for r in range(1, args.rounds + 1):
        pair0, alone0 = _basilisk_s()
        engine = _engine(args.members, args.stream)
        pair1, alone1 = _basilisk_s()
        one_by_one = args.members / 2 * statistics.fmean((pair0, pair1))
        one_by_one_alone = args.members / 2 * statistics.fmean((alone0, alone1))
        wall = engine["wall_s"]
        ratios["2 at once"].append(one_by_one / wall)
        ratios["alone"].append(one_by_one_alone / wall)
        ratios["fixed"].append(FIXED_1000_S * args.members / 1000 / wall)
        print(
            f"round {r}: Basilisk 2 at once {pair0 * 1e3:.0f} / {pair1 * 1e3:.0f} ms, alone {alone0 * 1e3:.0f} / "
            f"{alone1 * 1e3:.0f} ms -> {args.members} on 2 cores {one_by_one:.1f} / {one_by_one_alone:.1f} s; "
            f"engine {wall:.3f} s (loop {engine['loop_thread_s']:.2f} s of thread time, "
            f"{engine['ns_per_member_step']:.0f} ns per member-step, peak {engine['peak_rss_mib']:.0f} MiB); "
            + ", ".join(f"{name} {values[-1]:.1f}x" for name, values in ratios.items()),
            flush=True,
        )
    for name, values in ratios.items():
        spread = f"{min(values):.1f}x-{max(values):.1f}x"
        print(f"{name}: median {statistics.median(values):.1f}x over {len(values)} rounds, {spread}")


if __name__ == "__main__":
    main()
