"""Sensor noise: the unit normals of a tick, drawn inside the loop for the ticks it visits.

Counter-based, so a tick's noise depends on the seed and the tick only, never on how the run is
chunked nor on which ticks the loop visits: tick k takes the three Philox4x64-10 blocks at counters
3k + 1 .. 3k + 3 under the key ``seed`` (the stream of NumPy's ``Philox(key=seed)`` advanced by 3k),
that is twelve uniforms ``(u >> 11) 2^-53`` as ``Generator.random`` makes them, and Box-Muller turns
each pair (u1, u2) into r cos(2 pi u2) and r sin(2 pi u2), r = sqrt(-2 ln(1 - u1)).

The loop visits about one tick in six of a 200-minute celestial-scan run (22,400 coasting steps of
ten ticks and 16,000 control ticks, of 240,000): drawing every tick's noise up front with NumPy
cost ten times the loop itself.
"""

from __future__ import annotations

import math

import numpy as np

from engine.core.jit import inline_kernel, loop_kernel
from engine.core.layout import NZ_WIDTH

ROUNDS = 10
BLOCKS_PER_TICK = 3  # 12 uniforms: 6 Box-Muller pairs for NZ_WIDTH = 11 normals
_MASK64 = (1 << 64) - 1
_W0, _W1 = 0x9E3779B97F4A7C15, 0xBB67AE8584CAA73B  # Weyl key increments (Salmon et al. 2011)
_M0 = np.uint64(0xD2E7470EE14C6C93)  # round multipliers
_M1 = np.uint64(0xCA5A826395121157)
_LO32 = np.uint64(0xFFFFFFFF)
_SH32 = np.uint64(32)
_SH11 = np.uint64(11)
_ZERO = np.uint64(0)
_TWO_M53 = 1.0 / 9007199254740992.0

assert 4 * BLOCKS_PER_TICK >= NZ_WIDTH  # four uniforms a block, one normal a uniform


def round_keys(seed: int) -> np.ndarray:
    """The ten round keys of Philox4x64-10 under ``key=seed`` (0 <= seed < 2^128), ``[2 * ROUNDS]`` uint64."""
    k0, k1 = seed & _MASK64, (seed >> 64) & _MASK64
    keys = [((k0 + r * _W0) & _MASK64, (k1 + r * _W1) & _MASK64) for r in range(ROUNDS)]
    return np.array([k for pair in keys for k in pair], dtype=np.uint64)


@inline_kernel
def mulhilo(a: np.uint64, b: np.uint64) -> tuple[np.uint64, np.uint64]:
    """High and low 64 bits of the 128-bit product a b, from 32-bit halves (no step overflows 64 bits)."""
    a_lo, a_hi = a & _LO32, a >> _SH32
    b_lo, b_hi = b & _LO32, b >> _SH32
    p0 = a_lo * b_lo
    p1 = a_lo * b_hi
    p2 = a_hi * b_lo
    mid = (p0 >> _SH32) + (p1 & _LO32) + (p2 & _LO32)
    hi = a_hi * b_hi + (p1 >> _SH32) + (p2 >> _SH32) + (mid >> _SH32)
    return hi, ((mid & _LO32) << _SH32) | (p0 & _LO32)


@inline_kernel
def philox_block(counter: np.uint64, keys: np.ndarray) -> tuple[np.uint64, np.uint64, np.uint64, np.uint64]:
    """Philox4x64-10 of the counter (counter, 0, 0, 0) under the round keys of :func:`round_keys`."""
    x0, x1, x2, x3 = counter, _ZERO, _ZERO, _ZERO
    for r in range(ROUNDS):
        hi0, lo0 = mulhilo(_M0, x0)
        hi1, lo1 = mulhilo(_M1, x2)
        x0, x1, x2, x3 = hi1 ^ x1 ^ keys[2 * r], lo1, hi0 ^ x3 ^ keys[2 * r + 1], lo0
    return x0, x1, x2, x3


@inline_kernel
def box_muller(a: np.uint64, b: np.uint64) -> tuple[float, float]:
    """Two unit normals from two uniforms' bits: r cos(2 pi u2), r sin(2 pi u2)."""
    u1 = 1.0 - float(a >> _SH11) * _TWO_M53  # (0, 1]
    u2 = float(b >> _SH11) * _TWO_M53
    r = math.sqrt(-2.0 * math.log(u1))
    angle = 2.0 * math.pi * u2
    return r * math.cos(angle), r * math.sin(angle)


@loop_kernel
def tick_normals(k: int, keys: np.ndarray, Z: np.ndarray) -> None:
    """The NZ_WIDTH unit normals of tick k into Z: pair p's cosine in Z[p], its sine in Z[6 + p]."""
    for blk in range(BLOCKS_PER_TICK):
        w0, w1, w2, w3 = philox_block(np.uint64(BLOCKS_PER_TICK * k + blk + 1), keys)
        for half in range(2):
            p = 2 * blk + half
            c, s = box_muller(w0, w1) if half == 0 else box_muller(w2, w3)
            Z[p] = c
            if 2 * BLOCKS_PER_TICK + p < NZ_WIDTH:
                Z[2 * BLOCKS_PER_TICK + p] = s
