"""Engine speed: ns per RK4 step in the loop, and the 200-minute scan preset end to end.

Measures, in one process so that the machine's drift hits every figure alike:
  1. the dynamics loop alone (RK4 + gravity gradient, engine.core.integrators.propagate), gg-free-spin;
  2. the full simulation loop (sensors, flight software, valves, telemetry), gg-free-spin preset;
  3. the full loop on the celestial-scan preset (200 minutes, four control intervals);
  4. Basilisk on the same free-spin case, when `bsk` is installed, and the ratios.
Each figure is the median of --repeat runs after a warm-up (the numba compile is cached on disk).
Run: python benchmarks/engine_bench.py [--repeat 7]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np


def dynamics_only(repeat: int) -> float:
    from engine.core.dynamics import inertia9
    from engine.core.integrators import propagate
    from engine.presets import resolve
    from engine.setup import build

    run = build(resolve("gg-free-spin"))
    x0 = run.S[:7].copy()
    dt = run.scenario.step_s
    n = round(run.scenario.duration_s / dt)
    out = np.zeros((n // 2 + 1, 7))
    I9, Ii9 = inertia9(run.I_B), inertia9(np.linalg.inv(run.I_B))
    propagate(x0, run.orb, I9, Ii9, dt, n, 2, 1.0, out)  # warm-up
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        propagate(x0, run.orb, I9, Ii9, dt, n, 2, 1.0, out)
        times.append(time.perf_counter() - t0)
    return statistics.median(times) / n * 1e9


def full_loop(preset: str, repeat: int) -> tuple[float, int]:
    from engine.presets import resolve
    from engine.run import advance
    from engine.setup import build

    scenario = resolve(preset)
    advance(build(scenario), 1)  # warm-up / load the compiled loop
    times = []
    for _ in range(repeat):
        run = build(scenario)
        t0 = time.perf_counter()
        advance(run, run.k_total)
        times.append(time.perf_counter() - t0)
    steps = round(scenario.duration_s / scenario.step_s)
    return statistics.median(times), steps


def basilisk(repeat: int) -> float | None:
    try:
        from benchmarks.basilisk_free_spin import run
    except ImportError:
        return None
    try:
        return statistics.median(run()["loop_s"] for _ in range(repeat))
    except ImportError:
        return None


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    ns_dyn = dynamics_only(args.repeat)
    free_s, free_steps = full_loop("gg-free-spin", args.repeat)
    scan_s, _ = full_loop("celestial-scan", args.repeat)
    bsk_s = basilisk(max(3, args.repeat // 2))
    print(f"dynamics loop (RK4 + gravity gradient), gg-free-spin: {ns_dyn:.0f} ns/step")
    print(f"full loop, gg-free-spin (12000 s, 0.5 s):            {free_s * 1e3:.2f} ms, "
          f"{free_s / free_steps * 1e9:.0f} ns/step")  # fmt: skip
    print(f"full loop, celestial-scan (12000 s, 4 intervals):    {scan_s * 1e3:.2f} ms")
    if bsk_s is None:
        print("basilisk: not installed (pip install bsk) - no ratio")
        return
    print(f"basilisk, gg-free-spin (12000 s, 0.5 s):             {bsk_s * 1e3:.1f} ms, "
          f"{bsk_s / free_steps * 1e9:.0f} ns/step")  # fmt: skip
    print(f"ratio basilisk / dynamics loop:                      {bsk_s / free_steps * 1e9 / ns_dyn:.0f}x")
    print(f"ratio basilisk / full loop (free spin):              {bsk_s / free_s:.0f}x")
    print(f"celestial-scan / basilisk free spin:                 1/{bsk_s / scan_s:.1f}")


if __name__ == "__main__":
    main()
