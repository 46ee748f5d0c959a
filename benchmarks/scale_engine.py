"""The engine alone on a Monte Carlo of the 200-minute celestial-scan preset: members side by side.

The same members as benchmarks/scale_montecarlo.py (inertia dispersed 1 % per axis, each its own
noise seed), run by engine.batch.simulate_many in one process with 1 and 2 engine threads
(NUMBA_NUM_THREADS); no service, no database. Reported: wall time, the compiled loop's share of the
threads' time, ns per member-step (wall x threads / (members x steps)), peak RSS. The thread count
must be set before numba starts, so each count runs in its own process.

By default every result stays in memory to the end. With ``--stream`` each is taken as soon as it
and those before it have finished (engine.batch.simulate_each) and its telemetry dropped, its
metrics kept: what a worker does once it has stored a member.

    python benchmarks/scale_engine.py --members 1000 --threads 1,2
    python benchmarks/scale_engine.py --members 1000 --threads 2 --stream  # results handed on
    python benchmarks/scale_engine.py --members 1000 --threads 2 --noise   # noisy sensors
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent


def _one(members: int, channels: str, noise: bool, stream: bool) -> dict[str, float]:
    from benchmarks.scale_montecarlo import sweep_body
    from engine.batch import simulate_each, simulate_many
    from engine.sweeps import base_scenario, expand
    from schemas.sweeps import SweepCreate

    request = SweepCreate.model_validate(sweep_body(members, None, channels or None, noise))
    scenarios = [m.scenario for m in expand(request, base_scenario(request)) if m.scenario is not None]
    simulate_many(scenarios[:2])  # compile / load the cached kernels outside the timing
    gc.freeze()  # as a worker does after its warm-up (service.jobs.pool.warm_up)
    t0 = time.perf_counter()
    if stream:
        results = []
        for result in simulate_each(scenarios):
            result.telemetry = {}
            results.append(result)
    else:
        results = simulate_many(scenarios)
    wall = time.perf_counter() - t0
    assert all(r.status == "succeeded" for r in results), [r.error for r in results if r.error][:1]
    steps = scenarios[0].duration_s / scenarios[0].step_s
    threads = int(os.environ["NUMBA_NUM_THREADS"])
    loop = sum(r.loop_s for r in results)  # each member's own compiled loop (thread time)
    return {
        "threads": threads,
        "members": members,
        "wall_s": round(wall, 3),
        "loop_thread_s": round(loop, 3),
        "loop_share_of_thread_time": round(loop / (wall * threads), 3),
        "ns_per_member_step": round(wall * threads / (members * steps) * 1e9, 1),
        "loop_ns_per_member_step": round(loop / (members * steps) * 1e9, 1),
        "member_runs_per_s": round(members / wall, 1),
        "peak_rss_mib": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1),
    }


def main() -> None:
    from benchmarks.scale_montecarlo import MC_CHANNELS

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--members", type=int, default=1000)
    parser.add_argument("--threads", default="1,2", help="comma-separated numba thread counts")
    parser.add_argument("--channels", default=MC_CHANNELS, help="recorded channels, comma-separated ('' = all 39)")
    parser.add_argument("--noise", action="store_true", help="noisy sun sensors and gyros (scale_montecarlo.NOISE)")
    parser.add_argument("--stream", action="store_true", help="drop each result's telemetry as it finishes")
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        result = _one(args.members, args.channels, args.noise, args.stream)
        print(json.dumps({**result, "noise": args.noise, "stream": args.stream}), flush=True)
        return
    for n in [int(t) for t in args.threads.split(",")]:
        env = {**os.environ, "NUMBA_NUM_THREADS": str(n)}
        cmd = [sys.executable, "-m", "benchmarks.scale_engine", "--child", "--members", str(args.members)]
        flags = [*(["--noise"] if args.noise else []), *(["--stream"] if args.stream else [])]
        subprocess.run([*cmd, "--channels", args.channels, *flags], cwd=REPO, env=env, check=True)


if __name__ == "__main__":
    main()
