#!/usr/bin/env python3
"""Baseline for bench/coarsen1d_bench.sh: the straightforward SciPy way to run one realisation of
the 1D slope model (eq. 4.4-4.5, periodic ring): solve_ivp with DOP853 and one terminal event
(the smallest slope length reaching zero), restarted after each merge. Prints CPU seconds per
realisation from N0 heaps at the given rtol. Usage: scipy_baseline.py N0 RTOL REALISATIONS"""
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp


def flux(u, v):
    return u * (u - v) / ((u * u + v * v) * (u + v))


def rhs(_t, y):
    l, r = y[0::2], y[1::2]
    a, b = flux(l, r), flux(r, l)
    out = np.empty_like(y)
    out[0::2] = a - np.roll(a, 1)
    out[1::2] = b - np.roll(b, -1)
    return out


def smallest_slope(_t, y):
    return np.min(y)


smallest_slope.terminal = True
smallest_slope.direction = -1


def realisation(n0, rtol, rng):
    l = rng.uniform(0, 1, n0)
    r = rng.uniform(0, 1, n0)
    l *= 0.5 / l.sum()
    r *= 0.5 / r.sum()
    y = np.empty(2 * n0)
    y[0::2], y[1::2] = l, r
    t = 0.0
    while y.size > 2:
        sol = solve_ivp(rhs, (t, t + 1e3), y, method="DOP853", rtol=rtol, atol=rtol * 1e-3 / (2 * n0),
                        events=smallest_slope)
        t = sol.t[-1]
        y = sol.y[:, -1]
        k = int(np.argmin(y))
        heaps = y.size // 2
        i = k // 2
        l, r = list(y[0::2]), list(y[1::2])
        if k % 2 == 1:
            l[(i + 1) % heaps] += l[i]
        else:
            r[(i - 1) % heaps] += r[i]
        del l[i], r[i]
        y = np.empty(2 * len(l))
        y[0::2], y[1::2] = l, r
    return t


def main():
    n0, rtol, count = int(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3])
    rng = np.random.default_rng(1)
    start = time.process_time()
    for _ in range(count):
        realisation(n0, rtol, rng)
    print((time.process_time() - start) / count)


if __name__ == "__main__":
    main()
