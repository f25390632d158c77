#!/usr/bin/python3
"""Reference data for the exact closed loop (docs/physics.md §11-§12), computed
independently of the C code with mpmath at 40 digits.

F(s) = kappa(s) N - P, kappa(s) = kappa + b s + j s^2, beta^4 = -s^2,
N = 1 + cos(beta) cosh(beta), P = beta (sin(beta) cosh(beta) - cos(beta)
sinh(beta)), evaluated directly (mpmath has no overflow), roots by
mpmath.findroot from a dense grid of starting points, real roots from sign
changes on the negative real axis, and completeness checked by a winding
number computed here with small steps. The C code uses scaled forms,
series, asymptotic guesses and its own count: nothing is shared.

Writes exact.json next to this script. Run with /usr/bin/python3.
"""
import json
import os

import mpmath as mp

mp.mp.dps = 40
NROOTS = 12

CASES = [
    # kappa, j, b, what
    (1.0, 0.0, 0.0, "spring only, undamped (case 2 basis)"),
    (1.0, 0.1, 0.05, "direct drive, light damping"),
    (0.0, 0.0, 0.0, "no servo, no damper: rigid double root"),
    (0.0, 0.2, 0.3, "no servo, damper: s = 0 simple plus a real root"),
    (5.0, 0.5, 2.0, "strong damping"),
    (0.1, 0.0, 3.0, "overdamped first mode: real poles"),
    (50.0, 0.05, 0.5, "stiff servo (case 1)"),
    (0.3, 2.0, 0.02, "heavy hub"),
    (20.0, 0.0, 8.0, "very strong damper, no hub inertia"),
]

WS = ["0", "0.001", "0.37", "3", "12.36", "61.7", "500", "2.5e4", "1e6",
      "4.0e7"]


def F(s, kap, j, b):
    if s == 0:
        return mp.mpf(2) * kap
    beta = mp.sqrt(-1j * s)
    c, ch = mp.cos(beta), mp.cosh(beta)
    N = 1 + c * ch
    P = beta * (mp.sin(beta) * ch - c * mp.sinh(beta))
    return (kap + b * s + j * s * s) * N - P


def roots(kap, j, b, nwant):
    kap, j, b = mp.mpf(kap), mp.mpf(j), mp.mpf(b)
    found = []

    def add(s):
        if mp.im(s) < 0:
            s = mp.conj(s)
        if abs(mp.im(s)) < mp.mpf(10) ** -30 * (abs(s) + 1):
            s = mp.mpc(mp.re(s), 0)
        for r in found:
            if abs(r - s) < mp.mpf(10) ** -12 * (abs(s) + 1):
                return
        found.append(s)

    if kap == 0:
        found.append(mp.mpc(0))
    bmax = (nwant + 3) * mp.pi
    r = mp.mpf("0.2")
    while r < bmax:
        for k in range(6):
            ph = (k + mp.mpf("0.5")) * mp.pi / 4 / 6
            beta0 = r * mp.expjpi(ph / mp.pi)
            try:
                s = mp.findroot(lambda s: F(s, kap, j, b), 1j * beta0 ** 2,
                                tol=mp.mpf(10) ** -34, maxsteps=80)
            except (ValueError, ZeroDivisionError):
                continue
            if abs(s) > 1e-25 and mp.re(s) < 1e-20 * abs(s):
                add(s)
        r += mp.mpf("0.25")
    # real roots: sign changes of F on the negative real axis
    sig = [mp.mpf(10) ** (e / mp.mpf(20)) for e in range(-200, 121)]
    vals = [F(-x, kap, j, b).real for x in sig]
    for a, c, fa, fc in zip(sig, sig[1:], vals, vals[1:]):
        if fa * fc < 0:
            x = mp.findroot(lambda x: F(-x, kap, j, b).real, (a, c),
                            solver="anderson")
            add(mp.mpc(-x, 0))
    polished = []
    for s in found:
        if s != 0:
            s = mp.findroot(lambda t: F(t, kap, j, b), s,
                            tol=mp.mpf(10) ** -50, maxsteps=100, verify=False)
            if abs(mp.im(s)) < mp.mpf(10) ** -30 * abs(s):
                s = mp.mpc(mp.re(s), 0)
            if abs(mp.re(s)) < mp.mpf(10) ** -30 * abs(s):
                s = mp.mpc(0, mp.im(s))
        if all(abs(r - s) > mp.mpf(10) ** -25 * (abs(s) + 1)
               for r in polished):
            polished.append(s)
    found = polished
    found.sort(key=lambda s: abs(s))
    return found


def winding(kap, j, b, R, n=6000):
    """Zeros of F in |s| < R: phase change over the circle / 2 pi."""
    kap, j, b = mp.mpf(kap), mp.mpf(j), mp.mpf(b)
    tot = mp.mpf(0)
    prev = F(R, kap, j, b)
    for k in range(1, n + 1):
        s = R * mp.expjpi(mp.mpf(2 * k) / n)
        cur = F(s, kap, j, b)
        d = mp.arg(cur / prev)
        tot += d
        prev = cur
    return int(mp.nint(tot / (2 * mp.pi)))


def mult(s, b):
    if s == 0:
        return 2 if b == 0 else 1
    return 1 if mp.im(s) == 0 else 2


def responses(kap, j, b, w):
    kap, j, b = mp.mpf(kap), mp.mpf(j), mp.mpf(b)
    w = mp.mpf(w)
    if w == 0:
        return [mp.mpc(1), mp.mpc(1), mp.mpc(0), mp.mpc(0)]
    s = 1j * w
    beta = mp.sqrt(w)
    N = 1 + mp.cos(beta) * mp.cosh(beta)
    T = (mp.sin(beta) + mp.sinh(beta)) / beta
    Fs = F(s, kap, j, b)
    hub = kap * N / Fs
    tip = kap * T / Fs
    return [hub, tip, tip - hub, 1 - hub]


def cplx(z):
    return [mp.nstr(mp.re(z), 25), mp.nstr(mp.im(z), 25)]


SI_INI = """# A geared rig with velocity feedback and a hub mass (test system of
# tests/e2e/test_exact_cli.py; reference from tests/ref/gen_exact.py)
[beam]
length = 0.8
EI = 12.0
rho = 0.6
[motor]
Kt = 0.05
Kb = 0.05
Ra = 1.5
Im = 2e-5
cv = 3e-5
[gear]
ratio = 20
[hub]
inertia = 0.002
[servo]
Kp = 40
Kv = 0.8
"""
SI_W = ["0.5", "5", "31", "200", "1500", "2e4"]


def si_case():
    """docs/physics.md §2 and §8, in SI, from the INI values above."""
    v = {}
    for line in SI_INI.splitlines():
        line = line.split("#")[0].strip()
        if "=" in line:
            k, x = line.split("=")
            v[k.strip()] = mp.mpf(x.strip())
    L, EI, rho = v["length"], v["EI"], v["rho"]
    Ng, Kt, Kb, Ra = v["ratio"], v["Kt"], v["Kb"], v["Ra"]
    Kp, Kv = v["Kp"], v["Kv"]
    k = Ng * Kt * Kp / Ra
    bv = (v["cv"] + Kb * Kt / Ra) * Ng ** 2 + Ng * Kt * Kv / Ra
    J = v["Im"] * Ng ** 2 + v["inertia"]
    tau0 = L ** 2 * mp.sqrt(rho / EI)
    kap, j, b = k * L / EI, J / (rho * L ** 3), bv * L / (EI * tau0)
    rs = roots(kap, j, b, 8)[:9]
    R = (abs(rs[7]) + abs(rs[8])) / 2
    assert winding(kap, j, b, R) == sum(mult(s, b) for s in rs[:8])
    resp = []
    for w in SI_W:
        wsi = mp.mpf(w)
        h = responses(kap, j, b, wsi * tau0)
        sH = 1j * wsi * h[0]
        ea = Kp * h[3] - Kv * sH
        ia = (ea - Kb * Ng * sH) / Ra
        resp.append({"w": w, "hub": cplx(h[0]), "tip": cplx(h[1]),
                     "tipdef": cplx(L * h[2]), "voltage": cplx(ea),
                     "current": cplx(ia), "torque": cplx(Ng * Kt * ia)})
    return {"ini": SI_INI, "kappa": float(kap), "j": float(j), "b": float(b),
            "tau0": float(tau0),
            "poles_rad_s": [cplx(s / tau0) for s in rs[:8]],
            "responses": resp}


def main():
    out = {"generator": "tests/ref/gen_exact.py (mpmath, 40 digits)",
           "nondimensional": "s = s_SI tau0, w = w_SI tau0", "cases": []}
    for kap, j, b, what in CASES:
        rs = roots(kap, j, b, NROOTS)
        rs = rs[:NROOTS + 1]
        R = (abs(rs[NROOTS - 1]) + abs(rs[NROOTS])) / 2
        nz = winding(kap, j, b, R)
        expect = sum(mult(s, b) for s in rs[:NROOTS])
        assert nz == expect, (kap, j, b, nz, expect)
        case = {"kappa": kap, "j": j, "b": b, "what": what,
                "roots": [cplx(s) for s in rs[:NROOTS]],
                "count_radius": float(R), "zeros_in_radius": nz,
                "responses": []}
        for w in WS:
            h = responses(kap, j, b, w)
            case["responses"].append({"w": w, "hub": cplx(h[0]),
                                      "tip": cplx(h[1]),
                                      "tip_minus_hub": cplx(h[2]),
                                      "one_minus_hub": cplx(h[3])})
        out["cases"].append(case)
        print(what, ":", len(rs), "roots, zeros in R:", nz, flush=True)
    out["si_system"] = si_case()
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)),
                        "exact.json")
    with open(path, "w") as f:
        json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
