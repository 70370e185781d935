"""Vectorisable log and exp (fdlibm's, under 1 ulp), for loops over sites."""
import numpy as np
from numba import njit

# fdlibm's log and exp (e_log.c, e_exp.c: under 1 ulp), written branch-free on bit
# patterns so that a loop over sites vectorises; libm's, called once per site, cannot
# (llvmlite has no vector math library here). 1.5 2^52 added to a small integer k gives
# a double whose low bits are k: int <-> float without a conversion AVX2 lacks.
LN2_HI, LN2_LO = 6.93147180369123816490e-01, 1.90821492927058770002e-10
INV_LN2 = 1.44269504088896338700e+00
LOG_C = (6.666666666666735130e-01, 3.999999999940941908e-01, 2.857142874366239149e-01,
         2.222219843214978396e-01, 1.818357216161805012e-01, 1.531383769920937332e-01,
         1.479819860511658591e-01)
EXP_C = (1.66666666666666019037e-01, -2.77777777770155933842e-03, 6.61375632143793436117e-05,
         -1.65339022054652515390e-06, 4.13813679705723846039e-08)
_SQRT_HALF_BITS = np.int64(0x3fe6a09e00000000)       # mantissas reduced to [sqrt(1/2), sqrt(2))
_ROUND = 6755399441055744.0                          # 1.5 2^52
_ROUND_BITS = np.int64(0x4338000000000000)
EXP_FLOOR = -708.0                                   # exp(x) = 0 below: 2^k stays a normal number
EXP_CEILING = 709.0                                  # exp(x) = inf above (a true overflow only past 709.78)


# error_model="numpy": no zero-division check, which would keep the divisions scalar
@njit(cache=True, error_model="numpy")
def vector_log(x, out, scratch):
    """out = log(x) for positive normal x (``out`` may be ``x``; ``scratch``: n floats)."""
    xb, ob, kb = x.view(np.int64), out.view(np.int64), scratch.view(np.int64)
    L1, L2, L3, L4, L5, L6, L7 = LOG_C
    for i in range(x.size):                              # x = 2^k m, m in [sqrt(1/2), sqrt(2))
        b = xb[i]
        k = (b - _SQRT_HALF_BITS) >> 52
        kb[i] = k + _ROUND_BITS
        ob[i] = b - (k << 52)
    for i in range(x.size):
        f = out[i] - 1.0
        dk = scratch[i] - _ROUND
        hfsq = 0.5 * f * f
        s = f / (2.0 + f)
        z = s * s
        w = z * z
        R = z * (L1 + w * (L3 + w * (L5 + w * L7))) + w * (L2 + w * (L4 + w * L6))
        out[i] = s * (hfsq + R) + dk * LN2_LO - hfsq + f + dk * LN2_HI


@njit(cache=True, error_model="numpy")
def vector_exp(x, out, scratch):
    """out = exp(x) for x <= EXP_CEILING, 0 below EXP_FLOOR and inf above the ceiling
    (``out`` may be ``x``)."""
    ob, kb = out.view(np.int64), scratch.view(np.int64)
    P1, P2, P3, P4, P5 = EXP_C
    for i in range(x.size):                              # x = k ln2 + r, |r| <= ln2 / 2
        xv = x[i]
        xi = min(max(xv, EXP_FLOOR), EXP_CEILING)
        tk = xi * INV_LN2 + _ROUND                       # rounds k to the nearest integer
        kf = tk - _ROUND
        hi = xi - kf * LN2_HI
        lo = kf * LN2_LO
        r = hi - lo
        t = r * r
        c = r - t * (P1 + t * (P2 + t * (P3 + t * (P4 + t * P5))))
        y = 1.0 - ((lo - (r * c) / (2.0 - c)) - hi)
        keep = xv >= EXP_FLOOR
        big = xv > EXP_CEILING
        out[i] = (np.inf if big else y) if keep else 0.0
        scratch[i] = tk if keep and not big else _ROUND  # k = 0 for the zeros and infs
    for i in range(x.size):
        ob[i] += (kb[i] - _ROUND_BITS) << 52             # times 2^k
