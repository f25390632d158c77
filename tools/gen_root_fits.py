#!/usr/bin/python3
"""Starting values for roots 1-10 of the spring hub without hub inertia
(j = 0), for src/eigen.c: writes src/eigen_root_fits.h.

Root i lies in (c_(i-1), c_i), the clamped-free roots (docs/physics.md §5),
and moves monotonically from the pinned-free root (kappa = 0) to c_i
(kappa -> inf).  As a function of
    x = (kappa - s_i) / (kappa + s_i) in [-1, 1]
it is analytic on [-1, 1] (a power series in kappa at x = -1 and in
1/kappa at x = 1), so a polynomial of low degree in x fits it uniformly:
    i >= 2:  beta_i = sum_k a_k x^k;
    i = 1:   beta_1^4 = c_1^4 t rho(x), t = (1 + x) / 2, rho = sum_k a_k x^k,
             with s_1 = c_1^4 / 3, so that t c_1^4 = kappa / (kappa / c_1^4
             + 1/3) is the root of the two-term model R = (lam / 3) /
             (1 - lam / c_1^4) of the hub stiffness and rho -> 1 as kappa -> 0
             (beta_1^4 ~ 3 kappa is not a polynomial in x, rho is).
The coefficients interpolate mpmath roots at the Chebyshev points of
[-1, 1] (converted to monomials in x); s_i is chosen per root to minimise
the error, which is checked on a fine grid and written into the header.

The roots come from the characteristic function divided by cosh,
b (sin b - cos b tanh b) - kappa (sech b + cos b) (docs/physics.md §4.3),
solved at 40 digits by bisection-safeguarded iteration in the proved
bracket (c_(i-1), c_i); c_k from 1 + cos cosh = 0.  Nothing here is taken
from the C code.  Run with /usr/bin/python3 (Debian's python3-mpmath);
a few minutes."""
import os
import sys

from mpmath import mp, mpf, sin, cos, tanh, sech, cosh, findroot, pi, chebyt, nstr

mp.dps = 40
HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "src", "eigen_root_fits.h")
NROOTS = 10
DEG = 9


def clamped(k):
    if k == 0:
        return mpf(0)
    return findroot(lambda b: 1 + cos(b) * cosh(b), (k - mpf(1) / 2) * pi)


C = [clamped(k) for k in range(NROOTS + 1)]


def root(i, kappa):
    """Root i for j = 0 in (c_(i-1), c_i): sign change guaranteed."""
    def g(b):
        return b * (sin(b) - cos(b) * tanh(b)) - kappa * (sech(b) + cos(b))
    lo = C[i - 1] if i > 1 else mpf(10) ** -30
    hi = C[i]
    # Shrink a little so both ends are evaluated away from the poles of the
    # undivided form; the root is inside for every finite kappa.
    glo, ghi = g(lo + mpf(10) ** -35), g(hi - mpf(10) ** -35)
    assert (glo > 0) != (ghi > 0), (i, kappa)
    a, b = lo, hi
    for _ in range(60):  # bisection to ~1e-18, then secant polish
        m = (a + b) / 2
        if (g(m) > 0) == (glo > 0):
            a = m
        else:
            b = m
    r = findroot(g, (a, b), solver="anderson")
    assert a - mpf(10) ** -15 <= r <= b + mpf(10) ** -15
    return r


def target(i, x, s):
    """The fitted quantity at x."""
    t = (1 + x) / 2
    if t == 1:
        kappa = None
    else:
        kappa = s * t / (1 - t)
    if i == 1:
        if t == 0:
            return mpf(1)
        b = root(1, kappa) if kappa is not None else C[1]
        return b**4 / (C[1] ** 4 * t)
    if kappa is None:
        return C[i]
    return root(i, kappa)


def fit(i, s):
    """Chebyshev interpolant of degree DEG, as monomial coefficients in x."""
    n = DEG + 1
    xs = [cos(pi * (k + mpf(1) / 2) / n) for k in range(n)]
    ys = [target(i, x, s) for x in xs]
    cheb = []
    for m in range(n):
        cm = sum(ys[k] * cos(m * pi * (k + mpf(1) / 2) / n) for k in range(n)) * 2 / n
        cheb.append(cm / 2 if m == 0 else cm)
    mono = [mpf(0)] * n
    for m in range(n):  # T_m(x) = sum of chebyt coefficients
        tm = chebyt_coeffs(m)
        for p, cp in enumerate(tm):
            mono[p] += cheb[m] * cp
    return [float(c) for c in mono]


def chebyt_coeffs(m):
    a, b = [mpf(1)], [mpf(0), mpf(1)]
    if m == 0:
        return a
    for _ in range(m - 1):
        c = [mpf(0)] + [2 * v for v in b]
        for p, v in enumerate(a):
            c[p] -= v
        a, b = b, c
    return b


def horner(coef, x):
    acc = 0.0
    for c in reversed(coef):
        acc = acc * x + c
    return acc


def guess(i, coef, x):
    """The guess as the C code forms it (in double), to check the error."""
    p = horner(coef, float(x))
    if i == 1:
        t = (1 + float(x)) / 2
        lam = float(C[1]) ** 4 * t * p
        return mpf(lam) ** 0.25
    return mpf(p)


def max_error(i, s, coef, npts):
    """Relative error of the guess on a grid uniform in x, ends included."""
    worst = mpf(0)
    for k in range(npts + 1):
        x = -1 + mpf(2) * k / npts
        t = (1 + x) / 2
        if i == 1 and t == 0:
            continue
        kappa = s * t / (1 - t) if t != 1 else None
        want = root(i, kappa) if kappa is not None else C[i]
        e = abs(guess(i, coef, x) - want) / want
        worst = max(worst, e)
    return worst


def best_scale(i):
    """Golden-section search for s on a coarse grid, in log s."""
    import math
    lo, hi = math.log(0.5 if i == 1 else 2.0), math.log(80.0)
    if i == 1:
        return float(C[1] ** 4 / 3), None
    f = {}

    def err(ls):
        if ls not in f:
            s = math.exp(ls)
            f[ls] = max_error(i, mpf(s), fit(i, mpf(s)), 60)
        return f[ls]
    g = (math.sqrt(5) - 1) / 2
    a, b = lo, hi
    c, d = b - g * (b - a), a + g * (b - a)
    for _ in range(14):
        if err(c) < err(d):
            b, d = d, c
            c = b - g * (b - a)
        else:
            a, c = c, d
            d = a + g * (b - a)
    s = math.exp((a + b) / 2)
    # Round s to 3 digits: it is a free parameter, written exactly.
    return float(nstr(mpf(s), 3)), None


def main():
    rows = []
    for i in range(1, NROOTS + 1):
        s, _ = best_scale(i)
        coef = fit(i, mpf(s))
        e = max_error(i, mpf(s), coef, 400)
        rows.append((i, s, coef, e))
        print(f"root {i}: s = {s!r}, max relative error {float(e):.2e}", file=sys.stderr)
        sys.stderr.flush()
    worst = max(float(r[3]) for r in rows)
    with open(OUT, "w") as fh:
        fh.write("/* Generated by tools/gen_root_fits.py (mpmath); do not edit.\n")
        fh.write(f" * Starting values for roots 1-{NROOTS} of the spring hub with j = 0:\n")
        fh.write(" * x = (kappa - s_i) / (kappa + s_i), p = sum_k a_k x^k, and\n")
        fh.write(" * beta_i = p (i >= 2), beta_1^4 = c_1^4 (1 + x) / 2 p (i = 1).\n")
        fh.write(f" * Largest relative error over kappa in [0, inf): {worst:.1e}. */\n")
        fh.write(f"#define ROOT_FIT_N {NROOTS}\n#define ROOT_FIT_DEG {DEG}\n")
        fh.write("static const double root_fit_scale[ROOT_FIT_N] = {\n")
        for i, s, coef, e in rows:
            fh.write(f"    {s!r}, /* root {i}: max relative error {float(e):.1e} */\n")
        fh.write("};\n")
        fh.write("static const double root_fit_coef[ROOT_FIT_N][ROOT_FIT_DEG + 1] = {\n")
        for i, s, coef, e in rows:
            fh.write("    {" + ", ".join(repr(c) for c in coef) + "},\n")
        fh.write("};\n")
    print(f"wrote {OUT}", file=sys.stderr)


if __name__ == "__main__":
    main()
