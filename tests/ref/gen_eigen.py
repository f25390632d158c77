#!/usr/bin/python3
"""Reference eigenvalues and mode shapes for tests/unit/test_eigen.c,
tests/unit/test_modes.c and tests/e2e/test_eigen_cli.py.

Independent of the C code on purpose:
- roots: the characteristic function of physics.md section 2 in its
  textbook-divided form b (sin - cos tanh) - (kappa - j b^4)(sech + cos),
  at 50 digits, scanned on a grid of step pi/8 from 0 (sign changes only: no
  assumed brackets, no Wittrick-Williams count, no phase function) and each
  sign change refined by bisection-type iteration to 45 digits.  The
  pinned and kappa = 0 cases add the rigid mode beta = 0.
- modes: the textbook form A sin + B cos + C sinh + D cosh (physics.md
  section 3, paper Table 1) evaluated with enough digits to absorb the
  cosh/sinh cancellation (50 + beta / ln 10), normalized with the exact
  integrals of products of sin, cos, sinh, cosh (not the eigenfunction
  identities the C code uses), cross-checked against mpmath.quad for the
  low modes.
- SI (--si, eigen_si.json alone, seconds): the example systems' beams on
  their servo springs, kL/EI = N_g Kt Kp L / (Ra EI) and j = J / (rho L^3)
  from gen_models.py's re-derivation, omega_i = beta_i^2 sqrt(EI / (rho
  L^4)), f_i = omega_i / (2 pi), phi_si(x) = phi(x / L) / sqrt(rho L),
  Gamma_si = Gamma / (L sqrt(rho L)), tip_si = phi(1) / sqrt(rho L),
  inertia_si = sqrt(rho L^3) int xi phi dxi (physics.md, SI scaling).
Writes eigen_roots.json and eigen_modes.json beside this script (about
15 minutes; --modes-only rewrites eigen_modes.json alone in ~3 minutes).
Run with /usr/bin/python3 (Debian's python3-mpmath)."""
import json
import os
import sys

from mpmath import mp, mpf, sin, cos, sinh, cosh, tanh, sech, pi, sqrt, quad, inf, findroot, nstr

HERE = os.path.dirname(os.path.abspath(__file__))
DIGITS = 25  # digits written: beyond double precision


def s(x):
    return nstr(x, DIGITS, strip_zeros=False, min_fixed=-3, max_fixed=3) if x != inf else "inf"


def charf(kappa, j):
    """Characteristic function divided by cosh b; clamped: sech + cos."""
    if kappa == inf:
        return lambda b: sech(b) + cos(b)
    return lambda b: b * (sin(b) - cos(b) * tanh(b)) - (kappa - j * b**4) * (sech(b) + cos(b))


def bisect_root(f, lo, hi):
    flo = f(lo)
    for _ in range(400):
        mid = (lo + hi) / 2
        fm = f(mid)
        if fm == 0:
            return mid
        if (fm > 0) == (flo > 0):
            lo, flo = mid, fm
        else:
            hi = mid
        if hi - lo < mpf(10) ** (-46) * hi:
            break
    return (lo + hi) / 2


def roots(kappa, j, n):
    """First n roots by grid scan + refinement."""
    mp.dps = 50
    kappa = mpf(kappa) if kappa != inf else inf
    j = mpf(j)
    f = charf(kappa, j)
    out = []
    if kappa == 0:
        out.append(mpf(0))
    h = pi / 8
    a = mpf(10) ** -30 if kappa != 0 else mpf(10) ** -6
    fa = f(a)
    k = 0
    while len(out) < n:
        k += 1
        b = k * h
        fb = f(b)
        if (fa > 0) != (fb > 0):
            lo, hi = a, b
            # refine: secant-bisection via findroot anderson, guarded
            try:
                r = findroot(f, (lo, hi), solver="anderson", tol=mpf(10) ** -90)
                if not (lo <= r <= hi):
                    raise ValueError
            except Exception:
                r = bisect_root(f, lo, hi)
            out.append(r)
        a, fa = b, fb
    return out


def mode_ref(kappa, j, beta, xis):
    """Shape values and modal quantities of the mode at root beta."""
    if beta == 0:
        mp.dps = 40
        a = 1 / sqrt(mpf(1) / 3 + j)
        return {"beta": "0", "omega": "0", "slope0": s(a), "tip": s(a), "inertia": s(a / 3),
                "xi": [s(mpf(x)) for x in xis],
                "d": [[s(a * mpf(x)), s(a), "0", "0"] for x in xis]}
    # Digits for e^(2 beta) cancelling in the integrals of sinh^2, cosh^2.
    mp.dps = 60 + int(2 * float(beta) / 2.302585) + 10
    j = mpf(j)
    # The textbook form amplifies an error of beta by cosh(beta): refine the
    # root to the working precision first.
    f = charf(kappa if kappa == inf else mpf(kappa), j)
    b = findroot(f, mpf(beta), tol=mpf(10) ** (-(mp.dps - 5)))
    assert abs(b - beta) < mpf(10) ** -40 * b
    sb, cb, Sb, Cb = sin(b), cos(b), sinh(b), cosh(b)
    if kappa == inf:
        # clamped-free: phi = (cosh - cos) - sg (sinh - sin)
        sg = (Cb + cb) / (Sb + sb)
        A, B, C, D = sg, -1, -sg, 1
    else:
        keff = mpf(kappa) - j * b**4
        r = keff / (2 * b)
        C1 = r * (Sb - sb) + Cb
        C2 = r * (Sb - sb) - cb
        A = -C1 / C2
        C = mpf(1)
        D = r * (A + 1)
        B = -D

    def d(x, k):
        x = mpf(x)
        z = b * x
        sz, cz, Sz, Cz = sin(z), cos(z), sinh(z), cosh(z)
        vals = [
            A * sz + B * cz + C * Sz + D * Cz,
            A * cz - B * sz + C * Cz + D * Sz,
            -A * sz - B * cz + C * Sz + D * Cz,
            -A * cz + B * sz + C * Cz + D * Sz,
        ]
        return vals[k] * b**k

    # Boundary residuals: the shape must satisfy the free-tip conditions.
    scale = abs(A) + abs(B) + abs(C) * Cb + abs(D) * Cb
    assert abs(d(1, 2)) / b**2 < scale * mpf(10) ** -40
    assert abs(d(1, 3)) / b**3 < scale * mpf(10) ** -40
    # Exact integral of phi^2 over [0, 1] (products of sin, cos, sinh, cosh).
    s2, c2 = sin(2 * b), cos(2 * b)
    S2 = sinh(2 * b)
    I = {}
    I["ss"] = mpf(1) / 2 - s2 / (4 * b)
    I["cc"] = mpf(1) / 2 + s2 / (4 * b)
    I["sc"] = sb**2 / (2 * b)
    I["SS"] = S2 / (4 * b) - mpf(1) / 2
    I["CC"] = S2 / (4 * b) + mpf(1) / 2
    I["SC"] = Sb**2 / (2 * b)
    I["sS"] = (sb * Cb - cb * Sb) / (2 * b)
    I["sC"] = (sb * Sb - cb * Cb + 1) / (2 * b)
    I["cS"] = (sb * Sb + cb * Cb - 1) / (2 * b)
    I["cC"] = (sb * Cb + cb * Sb) / (2 * b)
    co = {"s": A, "c": B, "S": C, "C": D}
    norm2 = mpf(0)
    for p in "scSC":
        for q in "scSC":
            key = p + q if p + q in I else q + p
            norm2 += co[p] * co[q] * I[key]
    d1_0 = d(0, 1)
    norm2 += j * d1_0**2 if kappa != inf else 0
    # int x phi dx
    xs = (sb - b * cb) / b**2
    xc = (cb + b * sb - 1) / b**2
    xS = (b * Cb - Sb) / b**2
    xC = (b * Sb - Cb + 1) / b**2
    inert = A * xs + B * xc + C * xS + D * xC
    if float(beta) < 12:  # cross-check the closed forms by quadrature
        q2 = quad(lambda x: d(x, 0) ** 2, [0, 0.25, 0.5, 0.75, 1])
        assert abs(q2 + (j * d1_0**2 if kappa != inf else 0) - norm2) < mpf(10) ** -30 * norm2
        qi = quad(lambda x: x * d(x, 0), [0, 0.5, 1])
        assert abs(qi - inert) < mpf(10) ** -30 * sqrt(norm2)
    if norm2 <= 0:
        raise RuntimeError(f"norm2={norm2} A={A} B={B} C={C} D={D}")
    sc = 1 / sqrt(norm2)
    if d(1, 0) < 0:
        sc = -sc
    return {"beta": s(b), "omega": s(b * b), "slope0": s(d1_0 * sc) if kappa != inf else "0",
            "tip": s(d(1, 0) * sc), "inertia": s(inert * sc),
            "xi": [s(mpf(x)) for x in xis],
            "d": [[s(d(x, k) * sc) for k in range(4)] for x in xis]}


def case_name(kappa, j):
    if kappa == inf:
        return "clamped"
    return f"spring kappa={kappa} j={j}"


def main_si():
    """eigen_si.json: the examples' beams on their servo springs, in SI."""
    from gen_models import derived, load_ini
    xis = ["0", "0.25", "0.5", "0.75", "1"]
    out = {"generator": "tests/ref/gen_eigen.py --si", "systems": []}
    for name in ("default", "direct-drive", "geared", "hub-inertia"):
        f, d = derived(load_ini(os.path.join(HERE, "..", "..", "examples", name + ".ini")))
        mp.dps = 50
        L, EI, rho = f["length"], f["EI"], f["rho"]
        kappa, j = d["ratio"], d["hub_inertia_nd"]
        w0 = sqrt(EI / (rho * L**4))  # 1 / tau0
        modes = []
        for i, b in enumerate(roots(kappa, j, 4), start=1):
            m = mode_ref(kappa, j, b, xis)
            mp.dps = 50
            beta = mpf(m["beta"])
            modes.append({"index": i, "beta": s(beta), "omega_si": s(beta**2 * w0),
                          "freq_hz": s(beta**2 * w0 / (2 * pi)),
                          "slope0_si": s(mpf(m["slope0"]) / (L * sqrt(rho * L))),
                          "tip_si": s(mpf(m["tip"]) / sqrt(rho * L)),
                          "inertia_si": s(mpf(m["inertia"]) * sqrt(rho * L**3)),
                          "xi": xis, "phi_si": [s(mpf(v[0]) / sqrt(rho * L)) for v in m["d"]]})
        out["systems"].append({"name": name, "file": f"examples/{name}.ini", "length": s(L), "EI": s(EI),
                               "rho": s(rho), "ratio": s(kappa), "hub_inertia": s(j),
                               "tau0": s(1 / w0), "modes": modes})
        print("si", name, file=sys.stderr)
    with open(os.path.join(HERE, "eigen_si.json"), "w") as fp:
        json.dump(out, fp, indent=1)
        fp.write("\n")


def main():
    if "--si" in sys.argv:
        return main_si()
    quick = "--quick" in sys.argv
    modes_only = "--modes-only" in sys.argv  # rewrite eigen_modes.json only
    # (kind, kappa, j, number of roots scanned)
    big = 200 if quick else 10000
    cases = [
        ("clamped", inf, 0, big),
        ("pinned", 0, 0, big),
        ("spring", "1e-10", 0, big),
        ("spring", "1e-3", 0, 1000),
        ("spring", "0.01", 0, 300),
        ("spring", "0.1", 0, 300),
        ("spring", "1", 0, big),
        ("spring", "10", 0, 1000),
        ("spring", "100", 0, 300),
        ("spring", "1e3", 0, 1000),
        ("spring", "1e6", 0, 300),
        ("spring", "1e12", 0, big),
        ("spring", "0", "1", 300),
        ("spring", "1e-10", "0.01", 300),
        ("spring", "1", "0.01", 1000),
        ("spring", "1", "1", big),
        ("spring", "1", "10", 1000),
        ("spring", "10", "1", 300),
        ("spring", "1e3", "0.01", 300),
        ("spring", "1e3", "10", 300),
        ("spring", "1e12", "1", 300),
        ("spring", "1e-3", "10", 300),
    ]
    keep_idx = sorted(set(list(range(1, 41)) + [50, 99, 100, 101, 250, 299, 300, 500, 999, 1000,
                                                 2000, 4999, 5000, 9999, 10000]))
    out_roots = {"generator": "tests/ref/gen_eigen.py", "digits": DIGITS, "cases": []}
    for kind, kappa, j, n in ([] if modes_only else cases):
        kap = inf if kappa == inf else mpf(kappa)
        rs = roots(kap, mpf(j), n)
        entry = {"bc": kind, "ratio": "inf" if kappa == inf else str(kappa), "hub_inertia": str(j),
                 "scanned": n,
                 "roots": [[i, s(rs[i - 1])] for i in keep_idx if i <= n]}
        out_roots["cases"].append(entry)
        print(kind, kappa, j, n, "done", file=sys.stderr)
    if not modes_only:
        with open(os.path.join(HERE, "eigen_roots.json"), "w") as f:
            json.dump(out_roots, f, indent=1)
            f.write("\n")

    # Mode shapes: modes 1, 2, 10, 100, 1000 for a few conditions.
    xis = ["0", "0.001", "0.1", "0.25", "0.5", "0.77", "0.999", "1"]
    mode_cases = [("clamped", inf, 0), ("pinned", 0, 0), ("spring", "1", 0), ("spring", "1e-10", 0),
                  ("spring", "1e3", 0), ("spring", "1e12", 0), ("spring", "10", "1"),
                  ("spring", "0", "1"), ("spring", "1e-3", "10")]
    out_modes = {"generator": "tests/ref/gen_eigen.py", "cases": []}
    for kind, kappa, j in mode_cases:
        kap = inf if kappa == inf else mpf(kappa)
        nmax = 100 if quick else 1000
        rs = roots(kap, mpf(j), nmax)
        modes = []
        for i in [1, 2, 3, 10, 100, 1000]:
            if i > nmax:
                continue
            # "Anywhere on [0, 1]" for the high modes: a dense grid too.
            pts = xis if i < 100 else xis + [str(mpf(k) / 64) for k in range(1, 64)] + ["0.0001", "0.9999"]
            m = mode_ref(kap, mpf(j), rs[i - 1], pts)
            m["index"] = i
            modes.append(m)
        out_modes["cases"].append({"bc": kind, "ratio": "inf" if kappa == inf else str(kappa),
                                   "hub_inertia": str(j), "modes": modes})
        print("modes", kind, kappa, j, file=sys.stderr)
    with open(os.path.join(HERE, "eigen_modes.json"), "w") as f:
        json.dump(out_modes, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
