"""Small-angle sin, cos and asin as inlined polynomials, for the flight software's sample-rate path.

A libm call in the compiled loop clobbers every floating-point register (all are caller-saved on
x86-64), so each call costs the spills and reloads of whatever the pass keeps live around it. The
flight software calls these functions at every sample with small arguments (gyro rotation over one
sample, sun-sensor angles near null); there a few Taylor terms are exact to within an ulp or two of
libm (tests/engine/core/test_series.py), and larger arguments take the libm call as before.
"""

from __future__ import annotations

import math

from engine.core.jit import inline_kernel

# [rad²] below which cos_sinc_sq uses its series: |x| < 0.1, the first term left out (x^12 / 12!,
# x^12 / 13!) below 2.1e-21 relative.
COS_SINC_SERIES_MAX_SQ = 0.01
# |x| up to which asin_small uses its series: the first term left out (k = 9) is 5.5e-19 relative.
ASIN_SERIES_MAX = 0.125

# Taylor coefficients of cos x and sin x / x in x²: (-1)^k / (2k)! and (-1)^k / (2k + 1)!, k = 1..5.
_C1, _C2, _C3, _C4, _C5 = -1.0 / 2.0, 1.0 / 24.0, -1.0 / 720.0, 1.0 / 40320.0, -1.0 / 3628800.0
_S1, _S2, _S3, _S4, _S5 = -1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0, 1.0 / 362880.0, -1.0 / 39916800.0

# Taylor coefficients of asin: (2k)! / (4^k (k!)^2 (2k + 1)), k = 1..8.
_A1 = 1.0 / 6.0
_A2 = 3.0 / 40.0
_A3 = 5.0 / 112.0
_A4 = 35.0 / 1152.0
_A5 = 63.0 / 2816.0
_A6 = 231.0 / 13312.0
_A7 = 143.0 / 10240.0
_A8 = 6435.0 / 557056.0


@inline_kernel
def _sinc_series(x2: float) -> float:
    return 1.0 + x2 * (_S1 + x2 * (_S2 + x2 * (_S3 + x2 * (_S4 + x2 * _S5))))


@inline_kernel
def cos_sinc_series(x2: float) -> tuple[float, float]:
    """``(cos x, sin x / x)`` from ``x2 = x²`` [rad²] by the series alone: x2 < COS_SINC_SERIES_MAX_SQ.

    No branch and no call, so a loop over samples of it can be vectorised."""
    return 1.0 + x2 * (_C1 + x2 * (_C2 + x2 * (_C3 + x2 * (_C4 + x2 * _C5)))), _sinc_series(x2)


@inline_kernel
def cos_sinc_sq(x2: float) -> tuple[float, float]:
    """``(cos x, sin x / x)`` from ``x2 = x²`` [rad²]; the series when x2 < COS_SINC_SERIES_MAX_SQ."""
    if x2 < COS_SINC_SERIES_MAX_SQ:
        return cos_sinc_series(x2)
    x = math.sqrt(x2)
    return math.cos(x), math.sin(x) / x


@inline_kernel
def asin_series(x: float) -> float:
    """asin(x) [rad] by the Taylor series alone: |x| <= ASIN_SERIES_MAX (no branch, no call)."""
    z = x * x
    p = _A1 + z * (_A2 + z * (_A3 + z * (_A4 + z * (_A5 + z * (_A6 + z * (_A7 + z * _A8))))))
    return x + x * z * p


@inline_kernel
def asin_small(x: float) -> float:
    """asin(x) [rad]: the Taylor series for |x| <= ASIN_SERIES_MAX, libm beyond (x in [-1, 1])."""
    if abs(x) <= ASIN_SERIES_MAX:
        return asin_series(x)
    return math.asin(x)


@inline_kernel
def sin_small(x: float) -> float:
    """sin(x): x (sin x / x) from :func:`cos_sinc_sq`'s series for |x| < 0.1, libm beyond."""
    x2 = x * x
    if x2 < COS_SINC_SERIES_MAX_SQ:
        return x * _sinc_series(x2)
    return math.sin(x)


@inline_kernel
def atan2_nonneg(s: float, c: float) -> float:
    """atan2(s, c) [rad] for s >= 0 (an angle between two directions from |a x b| and a . b).

    atan2(s, c) = asin(s / sqrt(s² + c²)): below ASIN_SERIES_MAX with c > 0 the asin series, without
    a call; the norm cancels as in atan2. libm beyond.
    """
    sin_unit = s / math.sqrt(s * s + c * c)
    if c > 0.0 and sin_unit <= ASIN_SERIES_MAX:
        return asin_small(sin_unit)
    return math.atan2(s, c)
