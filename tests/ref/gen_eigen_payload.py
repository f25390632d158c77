#!/usr/bin/env python3
"""Reference eigenvalues and modal quantities of the beam with a tip payload.

Independent of the C code: the boundary-value problem phi'''' = lam phi
(lam = beta^4) on [0, 1] is written in the textbook basis sin, cos, sinh,
cosh (beta xi) at 40 digits, its 4x4 boundary determinant is scanned for sign
changes and each root polished by bisection-type findroot.  Conditions
(docs/physics.md §3, §16):
  hub:  phi(0) = 0 and  phi'(0) = 0 (clamped)  or
        phi''(0) = (kappa - j lam) phi'(0) (spring; pinned: kappa = j = 0)
  tip:  phi'''(1) = -MU lam (phi(1) + C phi'(1))
        phi''(1)  =  lam (IOTA phi'(1) + MU C (phi(1) + C phi'(1)))
Count check: the scan is repeated with a three times finer step and must
find the same roots, and the roots must interlace with those of the same hub
without payload (a payload of rank r only adds mass: beta_k <= beta_k(free)
and beta_k >= beta_(k-r)(free)).

Modes: the null vector of the boundary matrix (smallest singular vector),
normalized by quadrature, int phi^2 + j phi'(0)^2 + MU (phi(1) + C
phi'(1))^2 + IOTA phi'(1)^2 = 1 with phi(1) > 0; stored: slope0 = phi'(0),
tip = phi(1), tip_slope = phi'(1), inertia = int xi phi + MU (1 + C)
(phi(1) + C phi'(1)) + IOTA phi'(1) (quadrature).

Published checks:
  * duality: phi -> phi'' maps the cantilever with a tip mass MU (IOTA = C =
    0) onto the beam with a spring kappa = 1/MU at the free end's mirror
    image, i.e. the spring-hub free-tip beam with kL/EI = 1/MU and j = 0:
    the same nonzero eigenvalues (verified here to 1e-30; it fails with C or
    IOTA nonzero, as the mapped tip conditions then leave the class);
  * Blevins (Formulas for natural frequency and mode shape, table 8-8):
    cantilever with tip mass ratio 1: beta_1 = 1.2479; 0.5: 1.4200.

Writes eigen_payload.json next to this file.
"""
import json
import os

from mpmath import mp, mpf, sin, cos, sinh, cosh, quad, svd_r, findroot

mp.dps = 40
NROOTS = 10


def derivs(b, x):
    """Values and three derivatives of sin, cos, sinh, cosh (b x)."""
    s, c, S, C = sin(b * x), cos(b * x), sinh(b * x), cosh(b * x)
    return [[s, c, S, C],
            [b * c, -b * s, b * C, b * S],
            [-b**2 * s, -b**2 * c, b**2 * S, b**2 * C],
            [-b**3 * c, b**3 * s, b**3 * C, b**3 * S]]


def matrix(b, case):
    lam = b**4
    d0, d1 = derivs(b, mpf(0)), derivs(b, mpf(1))
    mu, io, off = case["tip_mass"], case["tip_inertia"], case["tip_offset"]
    rows = [d0[0]]
    if case["bc"] == "clamped":
        rows.append(d0[1])
    else:
        keff = case["ratio"] - case["hub_inertia"] * lam
        rows.append([d0[2][k] - keff * d0[1][k] for k in range(4)])
    pay = [d1[0][k] + off * d1[1][k] for k in range(4)]
    rows.append([d1[3][k] + mu * lam * pay[k] for k in range(4)])
    rows.append([d1[2][k] - lam * (io * d1[1][k] + mu * off * pay[k])
                 for k in range(4)])
    return rows


def det(m):
    """Determinant by cofactor expansion along the first row (plain lists;
    no pivoting to fail on a matrix that is singular at an exact root)."""
    if len(m) == 1:
        return m[0][0]
    total = mpf(0)
    for k in range(len(m)):
        sub = [row[:k] + row[k + 1:] for row in m[1:]]
        total += (-1)**k * m[0][k] * det(sub)
    return total


def char(b, case):
    # Divided by cosh(b)^2 so that the scan's values stay moderate (a
    # positive factor: the signs are unchanged).
    return det(matrix(b, case)) / cosh(b)**2


def rigid(case):
    return case["bc"] != "clamped" and case["ratio"] == 0


def scan(case, n, step):
    roots = [mpf(0)] if rigid(case) else []
    b0 = mpf("1e-3")
    f0 = char(b0, case)
    while len(roots) < n:
        b1 = b0 + step
        f1 = char(b1, case)
        if f0 == 0:
            roots.append(b0)
        elif f0 * f1 < 0:
            r = findroot(lambda x: char(x, case), (b0, b1), solver="illinois")
            roots.append(r)
        b0, f0 = b1, f1
    return roots[:n]


def free_case(case):
    c = dict(case)
    c.update(tip_mass=0, tip_inertia=0, tip_offset=0)
    return c


def check_count(case, roots):
    fine = scan(case, len(roots), mpf(1) / 70)
    for a, b in zip(roots, fine):
        assert abs(a - b) < mpf("1e-30") * (1 + b), (case, a, b)
    free = scan(free_case(case), len(roots), mpf(1) / 25)
    rank = (1 if case["tip_mass"] > 0 else 0) + (1 if case["tip_inertia"] > 0 else 0)
    for k, r in enumerate(roots):
        assert r <= free[k] + mpf("1e-30"), (case, k, r, free[k])
        if k >= rank:
            assert r >= free[k - rank] - mpf("1e-30"), (case, k)


def mode(b, case):
    mu, io, off = case["tip_mass"], case["tip_inertia"], case["tip_offset"]
    j = case["hub_inertia"] if case["bc"] == "spring" else 0
    if b == 0:
        tipj = mu * (1 + off)**2 + io
        a = 1 / mp.sqrt(mpf(1) / 3 + j + tipj)
        return dict(slope0=a, tip=a, tip_slope=a, inertia=a * (mpf(1) / 3 + tipj))
    _, _, v = svd_r(mp.matrix(matrix(b, case)))
    coef = [v[3, k] for k in range(4)]

    def phi(x, d=0):
        if d == 0:
            y = b * x
            return (coef[0] * sin(y) + coef[1] * cos(y) + coef[2] * sinh(y) +
                    coef[3] * cosh(y))
        return sum(coef[k] * derivs(b, x)[d][k] for k in range(4))

    pts = [mpf(k) / 8 for k in range(9)]
    n2 = quad(lambda x: phi(x)**2, pts, method="gauss-legendre")
    ix = quad(lambda x: x * phi(x), pts, method="gauss-legendre")
    p1, s1, s0 = phi(mpf(1)), phi(mpf(1), 1), phi(mpf(0), 1)
    pay = p1 + off * s1
    norm = n2 + j * s0**2 + mu * pay**2 + io * s1**2
    sc = (1 if p1 > 0 else -1) / mp.sqrt(norm)
    return dict(slope0=s0 * sc, tip=p1 * sc, tip_slope=s1 * sc,
                inertia=(ix + mu * (1 + off) * pay + io * s1) * sc)


def num(x):
    return float(mp.nstr(x, 20, strip_zeros=False)) if isinstance(x, mpf) else x


PAYLOADS = [(0, 0, 0), (0.5, 0, 0), (2, 0, 0.3), (0, 0.1, 0),
            (1, 0.05, -0.4), (0.2, 0.02, 1.5)]


def cases():
    out = []
    for mu, io, off in PAYLOADS:
        for kind in ("clamped", "pinned"):
            out.append(dict(bc=kind, ratio=0, hub_inertia=0, tip_mass=mu,
                            tip_inertia=io, tip_offset=off))
    for kappa in (0.1, 1, 10, 1000):
        for j in (0, 0.5):
            pick = PAYLOADS[2:4] if j == 0 else PAYLOADS[4:6]
            for mu, io, off in pick:
                out.append(dict(bc="spring", ratio=kappa, hub_inertia=j,
                                tip_mass=mu, tip_inertia=io, tip_offset=off))
    for mu, io, off in PAYLOADS[2:5]:
        out.append(dict(bc="spring", ratio=0, hub_inertia=0.5, tip_mass=mu,
                        tip_inertia=io, tip_offset=off))
    return out


def main():
    res = {"digits": mp.dps, "roots": NROOTS, "cases": [], "duality": [],
           "blevins": []}
    for case in cases():
        print(case, flush=True)
        c = {k: (mpf(v) if k != "bc" else v) for k, v in case.items()}
        roots = scan(c, NROOTS, mpf(1) / 25)
        check_count(c, roots)
        modes = [mode(r, c) for r in roots]
        entry = dict(case)
        entry["beta"] = [num(r) for r in roots]
        for q in ("slope0", "tip", "tip_slope", "inertia"):
            entry[q] = [num(m[q]) for m in modes]
        res["cases"].append(entry)
    for mu in (0.5, 1, 2):
        cant = dict(bc="clamped", ratio=mpf(0), hub_inertia=mpf(0),
                    tip_mass=mpf(mu), tip_inertia=mpf(0), tip_offset=mpf(0))
        spring = dict(bc="spring", ratio=1 / mpf(mu), hub_inertia=mpf(0),
                      tip_mass=mpf(0), tip_inertia=mpf(0), tip_offset=mpf(0))
        a, b = scan(cant, NROOTS, mpf(1) / 100), scan(spring, NROOTS, mpf(1) / 100)
        for x, y in zip(a, b):
            assert abs(x - y) < mpf("1e-30") * y, (mu, x, y)
        res["duality"].append(dict(tip_mass=mu, ratio=1 / mu,
                                   beta=[num(x) for x in a]))
    # The duality fails with an offset or a rotary inertia (checked, so that
    # the statement above is known to be sharp).
    cant = dict(bc="clamped", ratio=mpf(0), hub_inertia=mpf(0),
                tip_mass=mpf(1), tip_inertia=mpf(0), tip_offset=mpf("0.3"))
    spring = dict(bc="spring", ratio=mpf(1), hub_inertia=mpf(0),
                  tip_mass=mpf(0), tip_inertia=mpf(0), tip_offset=mpf(0))
    assert abs(scan(cant, 1, mpf(1) / 100)[0] - scan(spring, 1, mpf(1) / 100)[0]) > 1e-3
    for mu, b1 in ((1, 1.2479), (0.5, 1.4200)):
        cant = dict(bc="clamped", ratio=mpf(0), hub_inertia=mpf(0),
                    tip_mass=mpf(mu), tip_inertia=mpf(0), tip_offset=mpf(0))
        r = scan(cant, 1, mpf(1) / 100)[0]
        assert abs(r - b1) < 5e-5, (mu, r)
        res["blevins"].append(dict(tip_mass=mu, beta1=b1, tol=5e-5))
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)),
                        "eigen_payload.json")
    with open(path, "w") as f:
        json.dump(res, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
