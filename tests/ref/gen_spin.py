#!/usr/bin/python3
"""Reference data for centripetal stiffening (tests/ref/spin.json).

The rotating cantilever, clamped at the slewing axis (hub radius 0) with a
free tip or a tip payload, bending in the plane of rotation, solved
directly at 40 significant digits with mpmath, independently of the C code
(src/spin.c builds a Ritz matrix from the library's mode shapes; nothing of
it is used here).

Equations (docs/physics.md §19), nondimensional: xi = x/L, time by
tau0 = L^2 sqrt(rho/EI), W = Omega tau0 the spin rate, lam = (omega tau0)^2
the squared frequency in the rotating frame, MU = m/(rho L),
IOTA = J_p/(rho L^3), C = c/L.  The centrifugal tension is
    p(xi) = W^2 (A0 - xi^2/2),  A0 = 1/2 + MU (1 + C),
and the in-plane deflection w(xi) from the rotating hub line obeys
    w'''' - (p w')' - (lam + W^2) w = 0,   w(0) = w'(0) = 0,
with the tip conditions that Hamilton's principle gives for the energy
    V = 1/2 int w''^2 + 1/2 int p w'^2 + 1/2 W^2 MU (1 + C) C w'(1)^2
        - 1/2 W^2 int w^2 - 1/2 W^2 MU P^2,      P = w(1) + C w'(1),
    T = 1/2 int w_t^2 + 1/2 MU P_t^2 + 1/2 IOTA w_t'(1)^2:
    shear:  -w'''(1) + p(1) w'(1) - (lam + W^2) MU P = 0,
    moment:  w''(1) + W^2 MU (1 + C) C w'(1) - (lam + W^2) MU C P
             - lam IOTA w'(1) = 0.
Out of the plane of rotation (flapping, used only to meet the published
tables) the deflection does not change the distance from the axis: the
terms in W^2 w drop out (only the bare beam is solved there).

Solution: the equation has polynomial coefficients and no singular point,
so w = sum a_n xi^n (an entire function) with a_0 = a_1 = 0, a_2, a_3 free
and, from the coefficient of xi^n,
    (n+4)(n+3)(n+2)(n+1) a_(n+4) = W^2 A0 (n+2)(n+1) a_(n+2)
                                   + (Lam - W^2 n (n+1)/2) a_n,
Lam = lam + W^2 in the plane, lam out of it.  The two solutions
(a_2, a_3) = (1, 0), (0, 1) are summed at xi = 1 until the terms fall below
1e-45 of the largest; the frequency equation is the 2x2 determinant of the
tip conditions on them.  Its first root in lam is bracketed by a scan and
polished by mpmath.findroot (Illinois).

The whole slewing beam on its own hub (the servo spring kappa = kL/EI,
motor and hub inertias j_m, j_h per rho L^3, a shaft ks = k_s L/EI between
them, no damping) replaces w'(0) = 0 by the moment balance of the hub,
w''(0) = kappa_eff(lam) w'(0), kappa_eff = kappa - (j_m + j_h) lam, or
behind a shaft -j_h lam + ks z / (ks + z), z = kappa - j_m lam (the rows
multiplied by ks + z); the spin does not enter it (the hub turns about its
own axis).  Its first frequency above 0 is listed for W up to 4.

Southwell coefficients: omega^2 = omega_0^2 + K Omega^2 to first order.
K_i = int (1 - xi^2)/2 phi_i'^2 / int phi_i^2 for the exact clamped-free
mode phi_i (first-order perturbation; mp.quad on the closed form), checked
against the finite difference of the series eigenvalue at W = 1e-12.
In the plane, omega^2 = omega_0^2 + (K_i - 1) Omega^2; without a payload
omega_in^2 = omega_out^2 - Omega^2 holds exactly at every rate (checked).

Published values met (asserted below): K_1 = 1.1933 (uniform cantilever,
zero hub radius; the coefficient of Southwell & Gough, 1921, as tabulated
in the rotor-blade literature), and the flapping frequencies of the uniform
rotating cantilever at W = 12 (Wright, Smith, Thresher & Wang, J. Appl.
Mech. 49, 1982; Hodges & Rutkowski, AIAA J. 19, 1981): 13.1702, 37.6031.

Run with /usr/bin/python3 (Debian's python3-mpmath); about a minute.
"""
import json
import os

import mpmath as mp

mp.mp.dps = 40
HERE = os.path.dirname(os.path.abspath(__file__))


def tip_values(W, Lam, A0, a1, a2, a3):
    """w, w', w'', w''' at xi = 1 of the series solution with w'(0), w''(0),
    w'''(0) = a1, a2, a3."""
    W2 = W * W
    a = [mp.mpf(0), mp.mpf(a1), mp.mpf(a2) / 2, mp.mpf(a3) / 6]
    big = mp.mpf(1)
    n = 0
    small = 0
    while True:
        an4 = (W2 * A0 * (n + 2) * (n + 1) * a[n + 2]
               + (Lam - W2 * n * (n + 1) / 2) * a[n]) / (
                   (n + 4) * (n + 3) * (n + 2) * (n + 1))
        a.append(an4)
        big = max(big, abs(an4) * (n + 4) ** 3)
        small = small + 1 if abs(an4) * (n + 4) ** 3 < mp.mpf(10) ** -45 * big else 0
        n += 1
        if small >= 8 and n > 8:
            break
        if n > 4000:
            raise RuntimeError("series did not converge")
    d = [mp.mpf(0)] * 4
    for k, ak in enumerate(a):
        d[0] += ak
        if k >= 1:
            d[1] += k * ak
        if k >= 2:
            d[2] += k * (k - 1) * ak
        if k >= 3:
            d[3] += k * (k - 1) * (k - 2) * ak
    return d


def hub_rows(lam, hub):
    """(a1, a2, a3) of the two hub solutions: clamped (hub None) w'(0) = 0;
    else w''(0) = kappa_eff(lam) w'(0) with kappa_eff = num/den, the
    servo spring kappa and the inertias j_m (motor side), j_h (beam side),
    behind a shaft ks if ks > 0 (rows multiplied by den: entire in lam)."""
    if hub is None:
        return ((0, 1, 0), (0, 0, 1))
    kappa, jm, jh, ks = (mp.mpf(hub[k]) for k in ("kappa", "j_motor", "j_hub", "shaft"))
    if ks == 0:
        num, den = kappa - (jm + jh) * lam, mp.mpf(1)
    else:
        z = kappa - jm * lam
        num, den = -jh * lam * (ks + z) + ks * z, ks + z
    return ((den, num, 0), (0, 0, 1))


def frequency_det(lam, W, MU, IOTA, C, inplane, hub):
    W2 = W * W
    A0 = mp.mpf(1) / 2 + MU * (1 + C)
    Lam = lam + W2 if inplane else lam
    p1 = W2 * MU * (1 + C)
    rows = []
    for a1, a2, a3 in hub_rows(lam, hub):
        w, w1, w2, w3 = tip_values(W, Lam, A0, a1, a2, a3)
        P = w + C * w1
        if inplane:
            shear = -w3 + p1 * w1 - Lam * MU * P
            moment = (w2 + W2 * MU * (1 + C) * C * w1 - Lam * MU * C * P
                      - lam * IOTA * w1)
        else:  # flapping of the bare beam (no payload: asserted below)
            shear, moment = -w3, w2
        rows.append((shear, moment))
    return rows[0][0] * rows[1][1] - rows[0][1] * rows[1][0]


def frequency(W, MU=0, IOTA=0, C=0, inplane=True, mode=1, step=mp.mpf("0.05"),
              hub=None):
    """omega_mode tau0 of the rotating beam (the mode-th root in omega > 0)."""
    W, MU, IOTA, C = (mp.mpf(v) for v in (W, MU, IOTA, C))
    assert inplane or MU == IOTA == 0
    f = lambda om: frequency_det(om * om, W, MU, IOTA, C, inplane, hub)
    om, fo, found = step, f(step), 0
    while True:
        on = om + step
        fn = f(on)
        if mp.sign(fn) != mp.sign(fo):
            found += 1
            if found == mode:
                r = mp.findroot(f, (om, on), solver="illinois")
                return r
        om, fo = on, fn


def clamped_root(i):
    g = lambda b: 1 + mp.cos(b) * mp.cosh(b)
    return mp.findroot(g, (2 * i - 1) * mp.pi / 2 + (0.3 if i == 1 else 0.0))


def southwell(i):
    """K_i from the exact clamped-free mode (first-order perturbation)."""
    b = clamped_root(i)
    s = (mp.sinh(b) - mp.sin(b)) / (mp.cosh(b) + mp.cos(b))
    phi = lambda x: mp.cosh(b * x) - mp.cos(b * x) - s * (mp.sinh(b * x) - mp.sin(b * x))
    dphi = lambda x: b * (mp.sinh(b * x) + mp.sin(b * x) - s * (mp.cosh(b * x) - mp.cos(b * x)))
    num = mp.quad(lambda x: (1 - x * x) / 2 * dphi(x) ** 2, [0, 0.5, 1])
    den = mp.quad(lambda x: phi(x) ** 2, [0, 0.5, 1])
    return b, num / den


def s(x, digits=25):
    return mp.nstr(x, digits, min_fixed=-mp.inf, max_fixed=mp.inf)


def main():
    out = {"about": "rotating cantilever clamped at the axis, in-plane "
                    "bending; omega and W = Omega in units of 1/tau0 "
                    "(tests/ref/gen_spin.py, docs/physics.md §19)"}

    # Southwell coefficients, two ways.
    K = []
    for i in (1, 2, 3):
        b, Ki = southwell(i)
        eps = mp.mpf(10) ** -12
        w0 = b * b
        we = frequency(eps, inplane=False, mode=i)
        Kfd = (we ** 2 - w0 ** 2) / eps ** 2
        assert abs(Kfd - Ki) < mp.mpf(10) ** -12, (i, Ki, Kfd)
        K.append(Ki)
    assert abs(K[0] - mp.mpf("1.1933")) < 5e-5, K[0]
    out["southwell"] = [s(k) for k in K]

    # Published flapping frequencies at W = 12.
    f1 = frequency(12, inplane=False, mode=1, step=mp.mpf("0.5"))
    f2 = frequency(12, inplane=False, mode=2, step=mp.mpf("0.5"))
    assert abs(f1 - mp.mpf("13.1702")) < 6e-5, f1
    assert abs(f2 - mp.mpf("37.6031")) < 1.5e-4, f2
    out["flap_w12"] = [s(f1), s(f2)]

    cases = []
    for MU, IOTA, C in ((0, 0, 0), (0.5, 0.05, 0.1), (2, 0, -0.2)):
        rates = (0, 0.5, 1, 2, 4, 8, 12) if MU == 0 else (0, 0.5, 1, 2, 4)
        omega = []
        for W in rates:
            om = frequency(W, MU, IOTA, C, inplane=True)
            if MU == 0:  # in plane = out of plane - Omega^2, exactly
                ofl = frequency(W, inplane=False, step=mp.mpf("0.25"))
                assert abs(om ** 2 - (ofl ** 2 - mp.mpf(W) ** 2)) < mp.mpf(10) ** -25, W
            omega.append(s(om))
        cases.append({"tip_mass": MU, "tip_inertia": IOTA, "tip_offset": C,
                      "rates": list(rates), "omega1": omega})
        print("MU", MU, "IOTA", IOTA, "C", C, [mp.nstr(mp.mpf(o), 12) for o in omega])
    out["cases"] = cases

    # The whole slewing beam on its own hub (no damping), spinning.
    hubs = []
    for name, hub, (MU, IOTA, C) in (
            ("servo", dict(kappa=1, j_motor=0.05, j_hub=0.02, shaft=0), (0, 0, 0)),
            ("servo", dict(kappa=1, j_motor=0.05, j_hub=0.02, shaft=0), (0.5, 0.05, 0.1)),
            ("servo", dict(kappa=1, j_motor=0.05, j_hub=0.02, shaft=20), (0, 0, 0)),
            ("open-voltage", dict(kappa=0, j_motor=0.05, j_hub=0.02, shaft=0), (0.5, 0.05, 0.1)),
            ("case2", dict(kappa=1, j_motor=0, j_hub=0, shaft=0), (0, 0, 0)),
            ("open-pinned", dict(kappa=0, j_motor=0, j_hub=0, shaft=0), (0, 0, 0))):
        rates = (0, 1, 2, 4)
        omega = [s(frequency(W, MU, IOTA, C, hub=hub)) for W in rates]
        print(name, hub, MU, [mp.nstr(mp.mpf(o), 12) for o in omega])
        hubs.append(dict(model=name, tip_mass=MU, tip_inertia=IOTA, tip_offset=C,
                         rates=list(rates), omega1=omega, **hub))
    out["hubs"] = hubs
    print("K", [mp.nstr(k, 15) for k in K], "flap12", mp.nstr(f1, 10), mp.nstr(f2, 10))
    with open(os.path.join(HERE, "spin.json"), "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
