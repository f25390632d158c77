#!/usr/bin/env python3
"""Peer of bench_exact: the exact tip-angle response H_tip(i w) of the
closed loop (docs/physics.md §12), the same formula as src/exact.c's closed
form (terms divided by cosh(beta), everything divided by w^2 above w = 1),
vectorized with numpy. Prints the median time per point in ns.

usage: peer_exact_numpy.py KAPPA J B WMIN WMAX N [REPEATS]
(nondimensional; bench_exact prints the line for its grid)"""
import ctypes
import sys
import time

import numpy as np


def tip_response(kappa, j, b, w):
    beta = np.sqrt(w)
    sech, th = 1.0 / np.cosh(beta), np.tanh(beta)
    c, s = np.cos(beta), np.sin(beta)
    n = sech + c
    p = beta * (s - c * th)
    t = (s * sech + th) / beta
    sc = np.where(w > 1, 1.0 / (w * w), 1.0)
    dks = np.where(w > 1, -j + 1j * b / w, -j * w * w + 1j * b * w)
    ksc = kappa * sc
    return ksc * t / ((ksc + dks) * n - p * sc)


def keep_temporaries_on_the_heap():
    """glibc serves numpy's 160 kB complex temporaries by mmap, so each
    call faults fresh pages in; on a loaded machine that cost 30x the
    arithmetic. Raising the thresholds (M_MMAP_THRESHOLD = -3,
    M_TRIM_THRESHOLD = -1) gives numpy its fair, steady-state speed."""
    libc = ctypes.CDLL(None)
    libc.mallopt(-3, 1 << 30)
    libc.mallopt(-1, 1 << 30)


def main():
    if len(sys.argv) not in (7, 8):
        sys.exit(__doc__)
    keep_temporaries_on_the_heap()
    kappa, j, b, wmin, wmax = map(float, sys.argv[1:6])
    n = int(sys.argv[6])
    reps = int(sys.argv[7]) if len(sys.argv) == 8 else 51
    w = np.geomspace(wmin, wmax, n)
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        tip_response(kappa, j, b, w)
        times.append(time.perf_counter() - t0)
    print(f"numpy {np.__version__}, {n} points: "
          f"{1e9 * float(np.median(times)) / n:.1f} ns per point (tip angle)")


if __name__ == "__main__":
    main()
