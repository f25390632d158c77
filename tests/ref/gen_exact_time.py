#!/usr/bin/python3
"""Reference data for the exact distributed time response (`slew step
--model exact`), computed with mpmath at 30 digits independently of the C
code (src/analysis/exact_time.c sums poles and residues; this inverts the
Laplace transform numerically and never looks for a pole).

Writes tests/ref/exact_time/overdamped.ini and tests/ref/exact_time.json.
Run with /usr/bin/python3 (Debian's python3-mpmath, python3-numpy and
python3-scipy, which tests/ref/gen_rig.py imports); about 3 minutes.

Transfer functions.  H_o(s) of every output per unit theta_ref comes from
tests/ref/gen_rig.py (its general 6x6 boundary-value system of the beam,
hub, servo and armature, solved by LU at s with |beta| / ln 10 extra
digits): the same derivation as the frequency-response references, here
evaluated on the line Re s = gamma > 0.

Inversion.  y(t) = (1/2 pi i) int e^{s t} Y(s) ds on Re s = gamma, with
Y = H U and U the profile's transform, is summed by the trapezoidal rule
in Im s with step pi / P (the Fourier-series form of the Bromwich
integral):
    y~(t) = e^{gamma t} / P [Re Y(gamma) / 2
                             + sum_{n=1..N} Re(Y(gamma + i n pi / P)
                                                e^{i n pi t / P})],
which equals sum_k e^{-2 k gamma P} y(t + 2 k P) exactly for an infinite
sum (Poisson), so the aliasing error is e^{-2 gamma P} |y| (gamma P = 13:
5e-12), and the truncation error is the tail of the sum.  To make the tail
short the slowly decaying part of Y is subtracted and inverted in closed
form: the hub alone, H_l = kappa / (j sigma^2 + (cv + be) sigma + kappa)
(sigma = s tau0; the beam's moment on the hub grows only like
sigma^{3/2}), so H - H_l = O(sigma^{-5/2}); for the hub angle H_l is
subtracted, for the tip deflection -L H_l (the tip stays behind at high
frequency); the tip angle decays by itself.  The step's remainder is
O(s^{-7/2}) and the cycloid's O(s^{-11/2}) with U.  H_l U is inverted by
its residues (a rational function: the poles of H_l, s = 0 and for the
cycloid +-i w).
Cycloid: u(t) = v(t) - v(t - T) with v(t) = a (t/T - sin(w t)/(2 pi)) for
all t >= 0 (w = 2 pi / T; v(t) - v(t - T) = a for t >= T), V(s) =
(a/T) (1/s^2 - 1/(s^2 + w^2)) = (a/T) w^2 / (s^2 (s^2 + w^2)), so
y = y_v(t) - y_v(t - T).

Which outputs.  The step's sum converges for the hub angle only: a step
excites mode k with amplitude |R_k / p_k| (~k^-4 at the tip), and cutting
the Fourier sum at w_N drops the modes above w_N just as a truncated modal
sum would, which at the tip leaves ~1e-8 with N = 20000 (w_N = 2.6e4
rad/s); the hub, heavy, barely takes part in the high modes.  The cycloid
(whose transform falls like s^-4 above 2 pi / T) converges for all three.

Self-checks (the run fails if one does not hold): the sum with N and N/2
terms and with a second gamma (gamma P = 11, N/2 terms) agree to 2e-9
(tip deflection per unit length) at every time; the largest deviation is
written as "self_check". The slowest output, the tip's (its remainder
falls like s^{-7/2}, the tail of the sum like N^{-5/2}), is then within
about 2e-9 / (2^{5/2} - 1) = 4e-10 with N terms; the overdamped system has a
real pole (the 6x6 determinant changes sign on the negative real axis).
t = 0 itself is left out: the Fourier series converges slowly at the
start of a step, where it jumps from the images of the periodic
extension (the C tests check the continuity there on their own).
"""
import json
import os
import sys

import mpmath as mp

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gen_rig as rig  # noqa: E402

mp.mp.dps = 30
HERE = os.path.dirname(os.path.abspath(__file__))
OUTPUTS = ("hub_angle", "tip_deflection", "tip_angle")
# A step excites every mode with amplitude |R_k / p_k| (k^-4 at the tip):
# the Fourier sum, cut at w_N, misses the modes above w_N just as a
# truncated modal sum would, so the tip's step response converges like
# N^-3/2 (1e-8 needs w_N ~ 1e6 rad/s). Only the hub angle, which the
# heavy hub keeps out of the high modes, converges within 2e-9 here.
PROFILE_OUTPUTS = {"step": ("hub_angle",), "cycloidal": OUTPUTS}
TIMES = ["0.01", "0.05", "0.1", "0.25", "0.4", "0.6"]
P = mp.mpf("2.4")          # half period of the Fourier series [s]
NTERMS = 20000
SELF_TOL = mp.mpf("2e-9")  # N vs N/2 and gamma vs gamma': see the top
GAMMA_P = (13, 11)
CYCLOID_T = mp.mpf("0.3")  # duration of the cycloidal slew [s]

SYSTEMS = [
    ("base", "rig/base.ini", {}),
    ("overdamped", "exact_time/overdamped.ini", {"servo": {"Kv": "0.4"}}),
]


def lumped(q):
    """Coefficients (j, b, kappa) of the hub-alone loop in sigma."""
    return q["j"], q["cv"] + q["be"], q["kappa"]


def lumped_h(q, sig):
    j, b, k = lumped(q)
    return k / (j * sig ** 2 + b * sig + k)


def rational_inverse(num, poles, t):
    """Inverse Laplace transform at t of num(s) / prod(s - p) with simple
    poles p: sum of residues num(p) / prod'(p) e^{p t}."""
    tot = mp.mpf(0)
    for i, pi in enumerate(poles):
        den = mp.mpf(1)
        for k, pk in enumerate(poles):
            if k != i:
                den *= pi - pk
        tot += num(pi) / den * mp.exp(pi * t)
    return mp.re(tot)


def lumped_time(q, kind, t):
    """Inverse of H_l(s) U(s) at t [s] (H_l in SI: s = sigma / tau0)."""
    j, b, k = lumped(q)
    tau0 = q["tau0"]
    # H_l(s) = (k / j / tau0^2) / ((s - r1)(s - r2))
    disc = mp.sqrt(mp.mpc(b * b - 4 * j * k))
    r = [(-b + disc) / (2 * j) / tau0, (-b - disc) / (2 * j) / tau0]
    g = k / j / tau0 ** 2
    if t < 0:
        return mp.mpf(0)
    if kind == "step":
        return rational_inverse(lambda s: g, [mp.mpf(0)] + r, t)
    T = CYCLOID_T
    w = 2 * mp.pi / T
    # V = (1/T)(1/s^2 - 1/((s - iw)(s + iw))): two rational parts
    iw = mp.mpc(0, w)
    part2 = rational_inverse(lambda s: g / T, r + [iw, -iw], t)
    # 1/s^2: the double pole as the derivative of 1/(s - e) at e -> 0
    # (the residue of g e^{st} / (s^2 (s-r1)(s-r2)) at 0 in closed form)
    r1, r2 = r
    res0 = g * (t / (r1 * r2) + (r1 + r2) / (r1 * r2) ** 2)
    resr = sum(g * mp.exp(ri * t) / (ri ** 2 * (ri - rk))
               for ri, rk in ((r1, r2), (r2, r1)))
    part1 = mp.re(res0 + resr) / T
    return part1 - part2


def profile_transform(kind, s):
    if kind == "step":
        return 1 / s
    T = CYCLOID_T
    w = 2 * mp.pi / T
    return (1 / T) * (1 / s ** 2 - 1 / (s ** 2 + w ** 2))


def sample(p, q, gamma, n):
    """H (all outputs) at s_k = gamma + i k pi / P, k = 0..n."""
    tau0 = q["tau0"]
    out = []
    for k in range(n + 1):
        s = mp.mpc(gamma, k * mp.pi / P)
        sig = s * tau0
        beta = abs(sig ** 2 / (1 + q["T"] * sig)) ** 0.25
        with mp.extradps(int(beta / 2.3) + 8):
            r = rig.response_at(p, q, sig)
            out.append({o: +r[o] for o in OUTPUTS})
    return out


def subtracted(p, q, o, s, h):
    """H_o minus its closed-form part at s."""
    hl = lumped_h(q, s * q["tau0"])
    if o == "hub_angle":
        return h - hl
    if o == "tip_deflection":
        return h + p["L"] * hl
    return h


def closed_part(p, o, q, kind, t):
    if o == "hub_angle":
        return lumped_time(q, kind, t)
    if o == "tip_deflection":
        return -p["L"] * lumped_time(q, kind, t)
    return mp.mpf(0)


def invert(p, q, samples, gamma, n, o, kind, t):
    """y_o(t) for the base profile v (step, or the unbounded cycloid),
    with its aliased images: at t < 0 (the cycloid's second copy before
    it starts) the sum is the images alone, which then cancel those of the
    first copy (y_v(t + 2P) - y_v(t - T + 2P) = y(t + 2P) is bounded, while
    y_v grows like t / T)."""
    tot = mp.mpf(0)
    for k in range(n + 1):
        s = mp.mpc(gamma, k * mp.pi / P)
        y = subtracted(p, q, o, s, samples[k][o]) * profile_transform(kind, s)
        term = mp.re(y * mp.expj(k * mp.pi * t / P))
        tot += term / 2 if k == 0 else term
    return mp.exp(gamma * t) / P * tot + closed_part(p, o, q, kind, t)


def response(p, q, samples, gamma, n, o, kind, t):
    y = invert(p, q, samples, gamma, n, o, kind, t)
    if kind == "cycloidal":
        y -= invert(p, q, samples, gamma, n, o, kind, t - CYCLOID_T)
    return y


def ini_text(name, base_file, changes):
    with open(os.path.join(HERE, base_file)) as f:
        lines = [l for l in f.read().splitlines() if not l.startswith("#")]
    out = ["# System '%s' of tests/ref/exact_time.json: the base rig with"
           % name, "# Kv = 0.4 V s/rad (overdamped: two real closed-loop "
           "poles). Written by", "# tests/ref/gen_exact_time.py (do not "
           "edit by hand)."]
    for l in lines:
        key = l.split("=")[0].strip()
        for sec, kv in changes.items():
            if key in kv:
                l = "%s = %s" % (key, kv[key])
        out.append(l)
    return "\n".join(out) + "\n"


def check(cond, what):
    if not cond:
        sys.exit("gen_exact_time: self-check failed: " + what)


def has_real_pole(q):
    """A sign change of the 6x6 determinant on the negative real axis."""
    xs = [-mp.mpf(10) ** (e / mp.mpf(8)) for e in range(-8, 32)]
    signs = [mp.sign(mp.re(rig.charfun(x, q))) for x in xs]
    return any(a != b for a, b in zip(signs, signs[1:]))


def main():
    systems = []
    for name, path, changes in SYSTEMS:
        sysd = rig.with_(rig.BASE, **changes)
        if changes:
            with open(os.path.join(HERE, path), "w") as f:
                f.write(ini_text(name, "rig/base.ini", changes))
        p = rig.params(sysd)
        q = rig.scaled(p)
        if name == "overdamped":
            check(has_real_pole(q), "overdamped system has a real pole")
        g1 = GAMMA_P[0] / P
        g2 = GAMMA_P[1] / P
        s1 = sample(p, q, g1, NTERMS)
        s2 = sample(p, q, g2, NTERMS // 2)
        profiles = []
        for kind in ("step", "cycloidal"):
            outs = {}
            worst = mp.mpf(0)
            for o in PROFILE_OUTPUTS[kind]:
                vals = []
                for ts in TIMES:
                    t = mp.mpf(ts)
                    y = response(p, q, s1, g1, NTERMS, o, kind, t)
                    yh = response(p, q, s1, g1, NTERMS // 2, o, kind, t)
                    yg = response(p, q, s2, g2, NTERMS // 2, o, kind, t)
                    scale = p["L"] if o == "tip_deflection" else 1
                    dev = max(abs(y - yh), abs(y - yg)) / scale
                    check(dev < SELF_TOL, "%s %s %s t=%s: %s" %
                          (name, kind, o, ts, mp.nstr(dev, 3)))
                    worst = max(worst, dev)
                    vals.append(float(y))
                outs[o] = vals
            prof = {"profile": kind, "angle": 1.0, "outputs": outs,
                    "self_check": float(worst)}
            if kind == "cycloidal":
                prof["duration"] = float(CYCLOID_T)
            profiles.append(prof)
            print(name, kind, "self-check", mp.nstr(worst, 3), file=sys.stderr)
        systems.append({"name": name, "file": path, "profiles": profiles})
    ref = {"generator": "tests/ref/gen_exact_time.py",
           "digits": mp.mp.dps, "times": [float(t) for t in TIMES],
           "systems": systems}
    with open(os.path.join(HERE, "exact_time.json"), "w") as f:
        json.dump(ref, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
