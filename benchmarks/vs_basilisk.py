"""The engine's 1,000-member Monte Carlo against Basilisk one run at a time, in paired rounds.

Each round: Basilisk's free spin (benchmarks/basilisk_free_spin.py) twice at once, one process per
core, three times; the engine alone on 2 threads (benchmarks/scale_engine.py, 1,000 celestial-scan
members); Basilisk again. 1,000 Basilisk runs one by one on two cores take 500 times the mean of the
two medians (each the median of the three pairs' means). The machine's speed drifts between
neighbouring runs, so only the ratio within a round, and the median over rounds, mean anything.

    python benchmarks/vs_basilisk.py --rounds 6     # needs `pip install -e '.[bench]'`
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


def _basilisk_s() -> float:
    return statistics.median(_basilisk_pair() for _ in range(3))


def _engine(members: int) -> dict[str, float]:
    env = {**os.environ, "NUMBA_NUM_THREADS": "2"}
    cmd = [sys.executable, "-m", "benchmarks.scale_engine", "--child", "--members", str(members)]
    out = subprocess.run(cmd, cwd=REPO, env=env, check=True, capture_output=True, text=True).stdout
    result: dict[str, float] = json.loads(out.strip().splitlines()[-1])
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=6)
    parser.add_argument("--members", type=int, default=1000)
    args = parser.parse_args()
    ratios = []
    for r in range(1, args.rounds + 1):
        before = _basilisk_s()
        engine = _engine(args.members)
        after = _basilisk_s()
        one_by_one = args.members / 2 * statistics.fmean((before, after))
        ratio = one_by_one / engine["wall_s"]
        ratios.append(ratio)
        print(
            f"round {r}: Basilisk 2 at once {before * 1e3:.0f} / {after * 1e3:.0f} ms -> {args.members} on 2 cores "
            f"{one_by_one:.1f} s; engine {engine['wall_s']:.3f} s (loop {engine['loop_thread_s']:.2f} s of thread "
            f"time, {engine['ns_per_member_step']:.0f} ns per member-step); {ratio:.1f}x",
            flush=True,
        )
    print(f"median over {len(ratios)} rounds: {statistics.median(ratios):.1f}x")


if __name__ == "__main__":
    main()
