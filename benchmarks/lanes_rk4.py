"""The coasting RK4 step of many members side by side in lanes, against the engine's scalar step.

Not used by the engine: a measurement of the lever the scale-out notes leave open. Each member
takes the engine's own ``rk4_step_principal`` (gravity gradient only, 0.5-s steps, its orbit trig
carried from step to step), one member after another (scalar), or a block of members at once with
the state laid out (quantity, member) in one flat array so that the compiler vectorises across
members. Prints ns per member-step for each and whether the lanes give the scalar bits.

    python benchmarks/lanes_rk4.py --lanes 8,16,64 --steps 24000
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from engine.core import jit
from engine.core.dynamics import principal_coefficients
from engine.core.environment import half_step_rotation, orbit_trig
from engine.core.integrators import momentum_I, rk4_step_principal
from engine.core.layout import S_X
from engine.presets import resolve
from engine.setup import build

# Rows of the flat block: x 0-6, orbit trig 7-10, H 11-13, principal inertia 14-16, coefficients 17-19.
ROWS = 20


def _lane_kernel(lanes: int):  # type: ignore[no-untyped-def]
    """The block step for a block of ``lanes`` members (a constant: the rows' offsets must be known
    when compiling, or every row needs a runtime overlap check and the loop stays scalar)."""
    import numba

    L = lanes

    @numba.njit(fastmath={"contract"}, error_model="numpy", nogil=True)
    def run(ST: np.ndarray, orb: np.ndarray, h: float, steps: int, out: np.ndarray) -> None:
        rot = half_step_rotation(h, orb)
        for m in range(steps):
            for b in range(L):
                x = (ST[b], ST[L + b], ST[2 * L + b], ST[3 * L + b], ST[4 * L + b], ST[5 * L + b], ST[6 * L + b])
                trig = (ST[7 * L + b], ST[8 * L + b], ST[9 * L + b], ST[10 * L + b])
                H = (ST[11 * L + b], ST[12 * L + b], ST[13 * L + b])
                I_diag = (ST[14 * L + b], ST[15 * L + b], ST[16 * L + b])
                coef = (ST[17 * L + b], ST[18 * L + b], ST[19 * L + b])
                xn, trig1, _, _, H1 = rk4_step_principal(x, h, trig, rot, orb, I_diag, coef, H, 0.0, 0.0, 0.0)
                # Each store written out: a tuple indexed by a loop variable goes through the stack,
                # which the vectoriser takes for a dependence between iterations.
                ST[b], ST[L + b], ST[2 * L + b], ST[3 * L + b] = xn[0], xn[1], xn[2], xn[3]
                ST[4 * L + b], ST[5 * L + b], ST[6 * L + b] = xn[4], xn[5], xn[6]
                ST[7 * L + b], ST[8 * L + b], ST[9 * L + b], ST[10 * L + b] = trig1
                ST[11 * L + b], ST[12 * L + b], ST[13 * L + b] = H1
            for j in range(7):
                for b in range(L):
                    out[m, j, b] = ST[j * L + b]

    return run


def _scalar_kernel():  # type: ignore[no-untyped-def]
    import numba

    @numba.njit(fastmath={"contract"}, error_model="numpy", nogil=True)
    def run(x, trig, orb, I_diag, coef, h, steps, out, b):  # type: ignore[no-untyped-def]
        rot = half_step_rotation(h, orb)
        H = momentum_I(x, I_diag)
        for m in range(steps):
            x, trig, _, _, H = rk4_step_principal(x, h, trig, rot, orb, I_diag, coef, H, 0.0, 0.0, 0.0)
            for j in range(7):
                out[m, j, b] = x[j]

    return run


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lanes", default="8,16,64", help="block sizes, comma-separated")
    parser.add_argument("--steps", type=int, default=24000)
    parser.add_argument("--repeat", type=int, default=10)
    args = parser.parse_args()
    if not jit.JIT_ENABLED:
        raise SystemExit("needs numba")
    run = build(resolve("celestial-scan"))
    x0 = np.array([float(run.S[S_X + j]) for j in range(7)])
    trig0 = orbit_trig(0.0, run.orb)
    scalar = _scalar_kernel()
    h = float(run.scenario.step_s)
    for lanes in [int(v) for v in args.lanes.split(",")]:
        rng = np.random.default_rng(lanes)
        I_diag = np.diag(run.I_B)[:, None] * (1.0 + 0.01 * rng.standard_normal((3, lanes)))  # 1 % per axis
        X = np.repeat(x0[:, None], lanes, axis=1)
        X[4:] += 1e-4 * rng.standard_normal((3, lanes))  # [rad/s]
        coef = np.array([principal_coefficients(*I_diag[:, b]) for b in range(lanes)]).T
        H = np.array([momentum_I(tuple(X[:, b]), tuple(I_diag[:, b])) for b in range(lanes)]).T
        block = np.vstack([X, np.repeat(np.array(trig0)[:, None], lanes, axis=1), H, I_diag, coef]).ravel()
        lane_out = np.empty((args.steps, 7, lanes))
        kernel = _lane_kernel(lanes)
        kernel(block.copy(), run.orb, h, 2, lane_out)
        best = np.inf
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            kernel(block.copy(), run.orb, h, args.steps, lane_out)
            best = min(best, time.perf_counter() - t0)
        scalar_out = np.empty_like(lane_out)
        scalar_best = np.inf
        for b in range(lanes):
            t0 = time.perf_counter()
            scalar(tuple(X[:, b]), trig0, run.orb, tuple(I_diag[:, b]), tuple(coef[:, b]), h, args.steps, scalar_out, b)
            scalar_best = min(scalar_best, time.perf_counter() - t0)
        print(
            f"{lanes:3d} lanes: {best / (args.steps * lanes) * 1e9:5.1f} ns per member-step; one member at a "
            f"time {scalar_best / args.steps * 1e9:5.1f} ns (min of {lanes} members); the same bits: "
            f"{np.array_equal(lane_out, scalar_out)}",
            flush=True,
        )


if __name__ == "__main__":
    main()
