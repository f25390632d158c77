#!/usr/bin/python3
"""Reference data for the nonlinear simulation (docs/physics.md §18),
re-derived here with mpmath at 40 digits, independently of the C code.

1. The beam's first clamped-free frequency: the smallest positive root of
   the clamped-free boundary-value determinant. With w = A cosh + B sinh +
   C cos + D sin (in beta x / L), w(0) = w'(0) = 0 leave two constants and
   w''(1) = w'''(1) = 0 their 2 x 2 determinant, 1 + cos b cosh b.
2. The first flexible frequency of the beam pinned at a hub of inertia j
   (nondimensional J / (rho L^3)) without a spring (kL/EI = 0: the
   direct-drive rig turning freely): w(0) = 0, EI w''(0) = J w_tt'(0),
   i.e. u''(0) = -j beta^4 u'(0), and a free tip: the 4 x 4 determinant of
   the four conditions on (A, B, C, D), its smallest root beta > 0.
3. A single-degree-of-freedom Coulomb oscillator m x'' + k x = -T_c
   sign(x'), released at rest from x0 > T_s / k: by half cycles, each a
   cosine about the offset +-T_c / k, the amplitude about the origin
   falling by 2 T_c / k per half cycle (4 T_c / k per cycle), until a
   turning point lies in |x| <= T_s / k, where it stays. Samples of x(t).

The systems are those of the tests (tests/unit/test_nlsim.c): the embedded
default (L = 1 m, EI = 7.875 N m^2, rho = 0.405 kg/m, Im = 1e-4 kg m^2,
N_g = 1, no hub inertia). Writes nlsim.json next to this script.
"""
import json
import os

import mpmath as mp

mp.mp.dps = 40

L, EI, RHO = mp.mpf(1), mp.mpf("7.875"), mp.mpf("0.405")
IM, NG = mp.mpf("1e-4"), mp.mpf(1)
TAU0 = L * L * mp.sqrt(RHO / EI)
J_ND = IM * NG * NG / (RHO * L ** 3)


def clamped_free(b):
    return 1 + mp.cos(b) * mp.cosh(b)


def pinned_hub(b, j):
    # rows: u(0) = 0, u''(0) + j b^4 u'(0) = 0, u''(1) = 0, u'''(1) = 0 on
    # u = A cosh(b x) + B sinh(b x) + C cos(b x) + D sin(b x), derivatives
    # divided by powers of b.
    ch, sh, c, s = mp.cosh(b), mp.sinh(b), mp.cos(b), mp.sin(b)
    jb = j * b ** 3  # u'' / b^2 + j b^4 u' / b^2 = u''/b^2 + j b^3 (u'/b)
    m = mp.matrix([
        [1, 0, 1, 0],
        [1, jb, -1, jb],
        [ch, sh, -c, -s],
        [sh, ch, s, -c],
    ])
    return mp.det(m)


def first_root(f, lo, hi, n=4000):
    xs = [lo + (hi - lo) * k / n for k in range(n + 1)]
    for a, b in zip(xs, xs[1:]):
        if f(a) * f(b) < 0:
            return mp.findroot(f, (a, b), solver="anderson")
    raise RuntimeError("no root")


def coulomb(m, k, tc, ts, x0, ts_out):
    w = mp.sqrt(k / m)
    half = mp.pi / w
    # segments: start time, centre, amplitude about the centre
    segs = []
    t0, x = mp.mpf(0), mp.mpf(x0)
    while abs(x) > ts / k:
        centre = tc / k if x > 0 else -tc / k  # moving towards the origin
        segs.append((t0, centre, x - centre))
        x = centre - (x - centre)
        t0 += half
    rest_at = t0
    out = []
    for t in ts_out:
        t = mp.mpf(t)
        if t >= rest_at:
            out.append(x)
            continue
        for s0, c, a in reversed(segs):
            if t >= s0:
                out.append(c + a * mp.cos(w * (t - s0)))
                break
    return out, rest_at, x


def main():
    b1 = first_root(clamped_free, mp.mpf("0.5"), mp.mpf(3))
    bp = first_root(lambda b: pinned_hub(b, J_ND), mp.mpf("1"), mp.mpf(5))
    f_c = b1 ** 2 / (2 * mp.pi * TAU0)
    f_p = bp ** 2 / (2 * mp.pi * TAU0)
    m, k, tc, ts, x0 = 1, 4 * mp.pi ** 2, mp.mpf(3), mp.mpf("4.5"), 1
    times = [mp.mpf(i) / 50 for i in range(0, 301)]
    xs, rest_at, x_rest = coulomb(m, k, tc, ts, x0, times)
    out = {
        "system": "embedded default",
        "beta_clamped_free": mp.nstr(b1, 25),
        "f_clamped_hz": mp.nstr(f_c, 25),
        "hub_inertia_nd": mp.nstr(J_ND, 25),
        "beta_pinned_hub": mp.nstr(bp, 25),
        "f_pinned_hz": mp.nstr(f_p, 25),
        "coulomb": {
            "m": m, "k": mp.nstr(k, 25), "coulomb": mp.nstr(tc, 25),
            "static": mp.nstr(ts, 25), "x0": x0,
            "rest_at": mp.nstr(rest_at, 25), "x_rest": mp.nstr(x_rest, 25),
            "t": [mp.nstr(t, 20) for t in times],
            "x": [mp.nstr(x, 20) for x in xs],
        },
    }
    here = os.path.dirname(os.path.abspath(__file__))
    with open(os.path.join(here, "nlsim.json"), "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
