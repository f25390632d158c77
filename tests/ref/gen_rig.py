#!/usr/bin/python3
"""Reference data for the exact (distributed) closed loop of the real rig
(issue 10: tip payload, compliant shaft, Kelvin-Voigt damping, armature
inductance, a velocity gain of either sign, strain gauge), computed with
mpmath independently of the C code (src/exact.c was not read).

Writes tests/ref/rig/*.ini (the systems, in the project's system-file
format) and tests/ref/rig_exact.json (SI).  Run with /usr/bin/python3
(Debian's python3-mpmath and python3-scipy); it takes about 20 s.

Derivation (SI equations of the common brief, then scaled)
-----------------------------------------------------------
Lengths by L, time by tau0 = L^2 sqrt(rho/EI), moments by EI/L, inertias
by rho L^3; sigma = s tau0, xi = x/L, w(x) = L W(xi), E = 1 + (T/tau0)
sigma.  The beam EI (1 + T s) w'''' + rho s^2 w = 0 becomes
W'''' = mu W with mu = -sigma^2 / E.  Its solutions are spanned by
    y_k(xi) = sum_n mu^n xi^(4n+k) / (4n+k)!,   k = 0..3,
entire in mu, with y_k^(j)(0) = delta_jk and y_k' = y_(k-1), y_0' = mu y_3;
in closed form y_0 = (cosh + cos)/2, y_1 = (sinh + sin)/(2b),
y_2 = (cosh - cos)/(2b^2), y_3 = (sinh - sin)/(2b^3) of b xi, b^4 = mu (any
fourth root: the y_k do not depend on which).  W = sum a_k y_k, so
a_k = W^(k)(0).  The unknowns are x = [a0, a1, a2, a3, theta_g, tau] with
tau the gear-output torque N Kt i / (EI/L), theta = W'(0) = a1.  Rows:
  R1  w(0) = 0:                          a0 = 0
  R2  shear at the tip:  E W'''(1) - MU sigma^2 (W(1) + C W'(1)) = 0
  R3  moment at the tip: E W''(1) + IOTA sigma^2 W'(1)
                                 + MU C sigma^2 (W(1) + C W'(1)) = 0
  R4  hub, beam side, rigid coupling (k_s = 0):
          (j sigma^2 + cv~ sigma) a1 - E a2 - tau = 0,   j = (Im N^2 + J_h)
      with a shaft: j_h sigma^2 a1 - ks~ (theta_g - a1) - E a2 = 0
  R5  rigid coupling: theta_g - a1 = 0;
      with a shaft (motor side): (j_m sigma^2 + cv~ sigma + ks~) theta_g
                                 - ks~ a1 - tau = 0
  R6  armature and servo:  (kappa + b_e~ sigma) theta_g + (1 + eps sigma) tau
                           = kappa theta_ref
with MU = m/(rho L), IOTA = J_p/(rho L^3), C = c/L, cv~ = cv N^2 L/(EI
tau0), kappa = N Kt Kp L/(Ra EI), b_e~ = N Kt (Kv + Kb N) L/(Ra EI tau0),
eps = La/(Ra tau0), ks~ = k_s L/EI.  R1-R4 are the general 4x4 beam
boundary-value rows; R5 and R6 add the drive, multiplied through by
(Ra + La s) so that no entry has a denominator.  R6 is
(Ra + La s) i = Kp (theta_ref - theta_g) - (Kv + Kb N) s theta_g times
N Kt / Ra.

Poles.  D(sigma) = det of the 6x6 matrix (theta_ref = 0) is entire in
sigma when T = 0, and analytic in |sigma| < tau0/T otherwise (mu has its
pole at sigma = -tau0/T, where the real poles accumulate); the y_k never
become dependent, so its zeros are exactly the closed-loop poles (a
double pole would count twice).  Guesses come from an independent finite-element model
(Hermite cubic beam elements with consistent mass from the energies, the
payload's kinetic energy 1/2 m (d/dt (w + c w_x))^2 + 1/2 J_p (d/dt w_x)^2
at the tip node, the hub inertia, shaft, motor and armature as lumped
terms; numpy/scipy generalized eigenvalues of its quadratic pencil), each
polished by mpmath.findroot on D.
Completeness: the number of zeros of D in |s| < R is the winding number
of D on that circle (adaptive steps, each phase step below 0.35 rad; by
D(conj s) = conj D(s) only the upper half circle is walked and doubled),
compared with the poles listed (2 per complex pair, 1 per real pole).
R is the geometric mean of the 8th and 9th pole moduli, or 0.5/T with
Kelvin-Voigt damping (only poles with |s| < 0.5/T are listed then).

Responses per unit theta_ref at s = i w: the same matrix with right-hand
side kappa in R6, solved by LU with |beta|/ln 10 extra digits (what the
e^|beta| growth of the y_k cancels); the outputs follow from x by the
definitions of the brief (see outputs_si).

Beam-only checks (payload system): the undamped beam with the tip payload
and a clamped, pinned or spring (kappa, j) hub: mu = beta^4 real, rows R1,
the hub row and R2, R3 with sigma^2 = -beta^4; beta's from sign changes of
the determinant on a fine grid, refined by findroot, and counted against
the finite-element eigenvalues below a cut between two roots.

Self-checks (the run fails if one does not hold): every count matches;
at w -> 0 the beam turns rigidly with theta_ref (angles 1, no torque);
each pole's last Newton step is below 1e-20 relative; the finite-element
poles (1e-4) and responses (1e-4, strain 1e-2) agree with the exact ones,
which would catch a wrong sign or factor in any row; a shaft of 1e6 times
the servo stiffness and La = 1e-9 H reproduce the base rig (1e-4 below
its 8th pole) and a 100 times stiffer shaft / smaller La 100 times closer;
poles and responses of base and all again at 45 digits agree to 1e-24;
the beam rows give the cantilever-tip-mass / spring-hub duality and
Blevins' beta_1 = 1.24792 for a tip mass equal to the beam's.
"""
import json
import os
import sys
import textwrap

import mpmath as mp
import numpy as np
import scipy.linalg

mp.mp.dps = 32
HERE = os.path.dirname(os.path.abspath(__file__))
NPOLES = 8
DIGITS = 25
STEP_MAX = mp.mpf(10) ** -20  # largest relative Newton step left on a pole

OUTPUTS = ("hub_angle", "tip_deflection", "tip_angle", "voltage", "current",
           "torque", "root_angle", "root_moment", "strain",
           "tip_acceleration", "payload_position")


# ---------------------------------------------------------------- systems
BASE = {
    "beam": {"length": "0.419", "EI": "0.28", "rho": "0.24"},
    "motor": {"Kt": "0.00768", "Kb": "0.00768", "Ra": "2.6", "Im": "3.9e-7",
              "cv": "1e-6"},
    "gear": {"ratio": "70"},
    "hub": {"inertia": "2e-4"},
    "servo": {"Kp": "8", "Kv": "0.02"},
    "sensor": {"gauge_at": "0.03", "thickness": "0.00092"},
}


def with_(base, **changes):
    """base with the sections of changes merged in (section -> keys)."""
    out = {sec: dict(keys) for sec, keys in base.items()}
    for sec, keys in changes.items():
        out.setdefault(sec, {}).update(keys)
    return out


def params(sysd):
    """SI values of a system as mpf, each exactly the double a C program
    reads from the decimal text (so the reference is exact for its input)."""
    def g(sec, key):
        return mp.mpf(float(sysd.get(sec, {}).get(key, "0")))
    return {
        "L": g("beam", "length"), "EI": g("beam", "EI"), "rho": g("beam", "rho"),
        "T": g("beam", "kelvin_voigt"),
        "Kt": g("motor", "Kt"), "Kb": g("motor", "Kb"), "Ra": g("motor", "Ra"),
        "Im": g("motor", "Im"), "cv": g("motor", "cv"), "La": g("motor", "La"),
        "N": g("gear", "ratio"), "Jh": g("hub", "inertia"),
        "Kp": g("servo", "Kp"), "Kv": g("servo", "Kv"),
        "m": g("payload", "mass"), "Jp": g("payload", "inertia"),
        "c": g("payload", "offset"), "ks": g("shaft", "stiffness"),
        "xg": g("sensor", "gauge_at"), "h": g("sensor", "thickness"),
    }


def scaled(p):
    """The nondimensional coefficients of the rows (see the top comment)."""
    L, EI, rho = p["L"], p["EI"], p["rho"]
    tau0 = L ** 2 * mp.sqrt(rho / EI)
    I0 = rho * L ** 3
    N = p["N"]
    return {
        "tau0": tau0,
        "MU": p["m"] / (rho * L), "IOTA": p["Jp"] / I0, "C": p["c"] / L,
        "j": (p["Im"] * N ** 2 + p["Jh"]) / I0,
        "jm": p["Im"] * N ** 2 / I0, "jh": p["Jh"] / I0,
        "cv": p["cv"] * N ** 2 * L / (EI * tau0),
        "kappa": N * p["Kt"] * p["Kp"] * L / (p["Ra"] * EI),
        "be": N * p["Kt"] * (p["Kv"] + p["Kb"] * N) * L / (p["Ra"] * EI * tau0),
        "eps": p["La"] / (p["Ra"] * tau0),
        "ks": p["ks"] * L / EI, "T": p["T"] / tau0,
        "xg": p["xg"] / L,
        "shaft": p["ks"] > 0,
    }


# ------------------------------------------------------------ beam basis
def basis(mu, xi):
    """[y_0, y_1, y_2, y_3](xi) for W'''' = mu W (top comment)."""
    mu = mp.mpc(mu)
    xi = mp.mpf(xi)
    z4 = mu * xi ** 4
    if abs(z4) < 81:  # |b xi| < 3: the power series, no cancellation
        ys = []
        for k in range(4):
            term = xi ** k / mp.factorial(k)
            tot = term
            n = 0
            while True:
                n += 1
                term = term * z4 / ((4 * n + k - 3) * (4 * n + k - 2)
                                    * (4 * n + k - 1) * (4 * n + k))
                tot += term
                if abs(term) <= mp.eps * abs(tot) * mp.mpf("1e-3"):
                    break
            ys.append(tot)
        return ys
    b = mp.sqrt(mp.sqrt(mu))
    z = b * xi
    ch, co, sh, si = mp.cosh(z), mp.cos(z), mp.sinh(z), mp.sin(z)
    return [(ch + co) / 2, (sh + si) / (2 * b), (ch - co) / (2 * b ** 2),
            (sh - si) / (2 * b ** 3)]


def derivs(mu, xi):
    """d[j][k] = y_k^(j)(xi), j, k = 0..3: row j gives W^(j) from a_k."""
    y = basis(mu, xi)
    return [[y[k - j] if k >= j else mu * y[k - j + 4] for k in range(4)]
            for j in range(4)]


# ------------------------------------------------------- the exact rows
def rows(sig, q):
    """The 6x6 matrix of the boundary-value problem at sigma and the
    right-hand side per unit theta_ref (unknowns a0..a3, theta_g, tau)."""
    sig = mp.mpc(sig)
    E = 1 + q["T"] * sig
    mu = -sig ** 2 / E
    d1 = derivs(mu, 1)
    s2 = sig ** 2
    MU, IOTA, C = q["MU"], q["IOTA"], q["C"]
    A = mp.matrix(6, 6)
    A[0, 0] = 1
    for k in range(4):
        pay = d1[0][k] + C * d1[1][k]  # payload point W(1) + C W'(1)
        A[1, k] = E * d1[3][k] - MU * s2 * pay
        A[2, k] = E * d1[2][k] + IOTA * s2 * d1[1][k] + MU * C * s2 * pay
    if q["shaft"]:
        ks = q["ks"]
        A[3, 1] = q["jh"] * s2 + ks
        A[3, 2] = -E
        A[3, 4] = -ks
        A[4, 1] = -ks
        A[4, 4] = q["jm"] * s2 + q["cv"] * sig + ks
        A[4, 5] = -1
    else:
        A[3, 1] = q["j"] * s2 + q["cv"] * sig
        A[3, 2] = -E
        A[3, 5] = -1
        A[4, 1] = -1
        A[4, 4] = 1
    A[5, 4] = q["kappa"] + q["be"] * sig
    A[5, 5] = 1 + q["eps"] * sig
    rhs = mp.matrix([0, 0, 0, 0, 0, q["kappa"]])
    return A, rhs


def charfun(sig, q):
    return mp.det(rows(sig, q)[0])


# ------------------------------------- finite elements (guesses, checks)
FE_ELEMENTS = 80


def fe_beam(MU, IOTA, C, n, ne=FE_ELEMENTS):
    """Stiffness and consistent mass (n x n, float64) of the scaled beam
    on Hermite cubic elements, dofs [w'(0), w_1, w_1', .., w_ne, w_ne']
    first (w_0 = 0), with the payload's kinetic energy
    1/2 MU (w + C w')^2 + 1/2 IOTA w'^2 at the tip node."""
    h = 1.0 / ne
    ke = np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                   [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h * h, -6 * h, 4 * h * h]]) / h ** 3
    me = np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                   [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h * h, -22 * h, 4 * h * h]]) * h / 420
    Kb, Mb = np.zeros((n, n)), np.zeros((n, n))
    for e in range(ne):
        dofs = [2 * e - 1, 2 * e, 2 * e + 1, 2 * e + 2]  # w_e, w_e', ..
        for a in range(4):
            for b in range(4):
                if dofs[a] >= 0 and dofs[b] >= 0:
                    Kb[dofs[a], dofs[b]] += ke[a, b]
                    Mb[dofs[a], dofs[b]] += me[a, b]
    wt, st = 2 * ne - 1, 2 * ne  # tip w, w'
    Mb[wt, wt] += MU
    Mb[wt, st] += MU * C
    Mb[st, wt] += MU * C
    Mb[st, st] += MU * C * C + IOTA
    return Kb, Mb


def fe_model(q, ne=FE_ELEMENTS):
    """Quadratic pencil P(sigma) = sigma^2 M2 + sigma M1 + M0 of a Hermite
    finite-element model (float64) with the drive of R4-R6: unknowns
    [theta = w'(0), w_1, w_1', .., w_ne, w_ne', (theta_g), tau]. Returns
    the three matrices, the right-hand side per unit theta_ref and the
    indices of theta, theta_g, tau and the tip node."""
    f = {k: float(v) for k, v in q.items()}
    nb = 2 * ne + 1               # beam dofs without w_0
    ig = nb if q["shaft"] else 0  # theta_g
    it = ig + 1 if q["shaft"] else nb
    n = it + 1
    Kb, Mb = fe_beam(f["MU"], f["IOTA"], f["C"], n, ne)
    wt, h = nb - 2, 1.0 / ne
    M2, M1, M0 = Mb.copy(), f["T"] * Kb, Kb.copy()
    if q["shaft"]:
        M2[0, 0] += f["jh"]
        M2[ig, ig] += f["jm"]
        M1[ig, ig] += f["cv"]
        for a, b, v in ((0, 0, 1), (ig, ig, 1), (0, ig, -1), (ig, 0, -1)):
            M0[a, b] += f["ks"] * v
    else:
        M2[0, 0] += f["j"]
        M1[0, 0] += f["cv"]
    M0[ig, it] = -1.0
    M0[it, ig] = f["kappa"]
    M1[it, ig] = f["be"]
    M0[it, it] = 1.0
    M1[it, it] = f["eps"]
    rhs = np.zeros(n)
    rhs[it] = f["kappa"]
    return (M2, M1, M0), rhs, {"theta": 0, "theta_g": ig, "tau": it,
                               "tip": wt, "h": h}


def fe_poles(q):
    """All finite eigenvalues sigma of the finite-element pencil."""
    (M2, M1, M0), _, _ = fe_model(q)
    n = M2.shape[0]
    Z, I = np.zeros((n, n)), np.eye(n)
    A = np.block([[Z, I], [-M0, -M1]])
    B = np.block([[I, Z], [Z, M2]])
    ev = scipy.linalg.eig(A, B, right=False)
    return ev[np.isfinite(ev)]


# ------------------------------------------------------ poles and count
def polish(sig0, q):
    """findroot on D from sig0; the root and its relative Newton step."""
    f = lambda s: charfun(s, q)  # noqa: E731
    s = mp.findroot(f, mp.mpc(sig0), tol=mp.mpf(10) ** (-2 * mp.mp.dps + 6),
                    maxsteps=60, verify=False)
    if abs(mp.im(s)) < mp.mpf(10) ** (4 - mp.mp.dps) * abs(s):
        s = mp.mpc(mp.re(s), 0)
    h = abs(s) * mp.mpf(10) ** (-mp.mp.dps // 2)
    fs = f(s)
    dfs = (f(s + h) - f(s - h)) / (2 * h)
    return s, abs(fs / dfs) / abs(s)


def winding_upper(R, q, start=128, tol=0.35):
    """Zeros of D in |sigma| < R: twice the phase change of D on the upper
    half circle (D is real on the real axis) over 2 pi, with each step's
    phase change below tol (steps halved until it is)."""
    def f(t):
        return charfun(R * mp.expj(t), q)
    evals = [0]

    def seg(t0, f0, t1, f1, depth):
        d = mp.im(mp.log(f1 / f0))
        if abs(d) < tol or depth > 40:
            if depth > 40:
                raise RuntimeError("winding: a zero on the circle")
            return d
        tm = (t0 + t1) / 2
        fm = f(tm)
        evals[0] += 1
        return seg(t0, f0, tm, fm, depth + 1) + seg(tm, fm, t1, f1, depth + 1)
    ts = [mp.pi * k / start for k in range(start + 1)]
    fs = [f(t) for t in ts]
    evals[0] += len(fs)
    tot = sum(seg(ts[k], fs[k], ts[k + 1], fs[k + 1], 0) for k in range(start))
    n = tot / mp.pi
    if abs(n - mp.nint(n)) > 1e-6:
        raise RuntimeError("winding: not an integer: %s" % n)
    return int(mp.nint(n)), evals[0]


def closed_loop_poles(q, name):
    """Poles sigma (Im >= 0), the count radius in sigma and the count."""
    guesses = [complex(e) for e in fe_poles(q) if e.imag >= -1e-9]
    guesses.sort(key=abs)
    if q["T"] > 0:
        rmax = 0.5 / q["T"]
        guesses = [g for g in guesses if abs(g) < 1.2 * rmax]
    else:
        guesses = guesses[:NPOLES + 3]
    found = []
    for g in guesses:
        s, step = polish(g, q)
        if step > STEP_MAX:
            raise RuntimeError("%s: pole %s: Newton step %s" % (name, s, step))
        if mp.im(s) < 0:
            s = mp.conj(s)
        if all(abs(s - r) > 1e-12 * abs(s) for r, _ in found):
            found.append((s, step))
    found.sort(key=lambda r: abs(r[0]))
    mods = [abs(r[0]) for r in found]
    if q["T"] > 0:
        R = mp.mpf(0.5) / q["T"]
        listed = [r for r in found if abs(r[0]) < R]
        near = min(abs(m / R - 1) for m in mods)
        if near < 0.02:
            raise RuntimeError("%s: a pole within 2%% of 0.5/T" % name)
        note = "all poles with |s| < 0.5/T (real poles accumulate at -1/T)"
    else:
        listed = found[:NPOLES]
        R = mp.sqrt(mods[NPOLES - 1] * mods[NPOLES])
        note = "the first %d poles: |s| < radius" % NPOLES
    want = sum(2 if mp.im(s) > 0 else 1 for s, _ in listed)
    count, evals = winding_upper(R, q)
    if count != want:
        raise RuntimeError("%s: %d zeros in |sigma| < %s, %d listed"
                           % (name, count, R, want))
    return listed, R, count, note, evals


# ------------------------------------------------------------ responses
def outputs_si(p, q, sig, th, thg, tau, W1, Wp1, E_Wpp0, Wpp_g):
    """The outputs of the brief in SI from the scaled unknowns: th =
    W'(0), thg = theta_g, tau = torque / (EI/L), W1 = W(1), Wp1 = W'(1),
    E_Wpp0 = (1 + T s) W''(0), Wpp_g = W''(xi_g)."""
    L, EI = p["L"], p["EI"]
    s = sig / q["tau0"]
    torque = tau * EI / L
    return {
        "hub_angle": thg,
        "tip_deflection": L * (W1 - th),
        "tip_angle": W1,
        "voltage": p["Kp"] * (1 - thg) - p["Kv"] * s * thg,
        "current": torque / (p["N"] * p["Kt"]),
        "torque": torque,
        "root_angle": th,
        "root_moment": E_Wpp0 * EI / L,
        "strain": p["h"] / 2 * Wpp_g / L,
        "tip_acceleration": s ** 2 * L * W1,
        "payload_position": L * (W1 + q["C"] * Wp1),
    }


def response(p, q, w):
    """Exact outputs per unit theta_ref at s = i w [rad/s], with extra
    digits for the e^|beta| the solve cancels (|beta| / ln 10 lost)."""
    sig = mp.mpc(0, w * q["tau0"])
    beta = abs(sig ** 2 / (1 + q["T"] * sig)) ** 0.25
    with mp.extradps(int(beta / 2.3) + 8):
        return {k: +v for k, v in response_at(p, q, sig).items()}


def response_at(p, q, sig):
    A, rhs = rows(sig, q)
    x = mp.lu_solve(A, rhs)
    a = [x[k] for k in range(4)]
    E = 1 + q["T"] * sig
    mu = -sig ** 2 / E
    d1 = derivs(mu, 1)
    dg = derivs(mu, q["xg"])
    W = lambda d, j: sum(d[j][k] * a[k] for k in range(4))  # noqa: E731
    return outputs_si(p, q, sig, a[1], x[4], x[5], W(d1, 0), W(d1, 1),
                      E * a[2], W(dg, 2))


def fe_response(p, q, w, ne):
    """The same outputs from the finite-element model (float64)."""
    (M2, M1, M0), rhs, ix = fe_model(q, ne)
    sig = 1j * w * float(q["tau0"])
    x = np.linalg.solve(sig * sig * M2 + sig * M1 + M0, rhs.astype(complex))
    th, thg, tau = x[ix["theta"]], x[ix["theta_g"]], x[ix["tau"]]
    f = {k: float(v) for k, v in q.items()}
    # root moment from the hub's balance (the element's w'' converges slowly)
    if q["shaft"]:
        E_Wpp0 = f["jh"] * sig * sig * th - f["ks"] * (thg - th)
    else:
        E_Wpp0 = (f["j"] * sig * sig + f["cv"] * sig) * th - tau
    h = ix["h"]
    e = min(int(f["xg"] / h), ne - 1)
    u = [x[2 * e - 1] if e > 0 else 0.0, x[2 * e], x[2 * e + 1], x[2 * e + 2]]
    r = f["xg"] / h - e  # Hermite shape functions' second derivatives
    n2 = [(12 * r - 6) / h ** 2, (6 * r - 4) / h, (6 - 12 * r) / h ** 2,
          (6 * r - 2) / h]
    Wpp_g = sum(a * b for a, b in zip(n2, u))
    pf = {k: float(v) for k, v in p.items()}
    qf = dict(f, tau0=f["tau0"])
    out = outputs_si(pf, qf, sig, th, thg, tau, x[ix["tip"]],
                     x[ix["tip"] + 1], E_Wpp0, Wpp_g)
    return {k: complex(v) for k, v in out.items()}


# ---------------------------------------------------- beam-only checks
def beam_det(beta, kind, q):
    """4x4 determinant of the undamped beam with the tip payload at
    sigma^2 = -beta^4 (rows R1, the hub condition, R2, R3)."""
    mu = mp.mpf(beta) ** 4
    d1 = derivs(mu, 1)
    MU, IOTA, C = q["MU"], q["IOTA"], q["C"]
    hub = {"clamped": [0, 1, 0, 0], "pinned": [0, 0, 1, 0],
           "spring": [0, -(q["kappa"] - q["j"] * mu), 1, 0]}[kind]
    A = mp.matrix(4, 4)
    A[0, 0] = 1
    for k in range(4):
        pay = d1[0][k] + C * d1[1][k]
        A[1, k] = hub[k]
        A[2, k] = d1[3][k] + MU * mu * pay
        A[3, k] = d1[2][k] - IOTA * mu * d1[1][k] - MU * C * mu * pay
    return mp.re(mp.det(A))


def beam_roots(kind, q, n=NPOLES, step=mp.mpf("0.05")):
    """The first n eigenvalues beta (pinned: 0 first), counted against
    the finite-element eigenvalues below a cut between roots n and n+1."""
    found = [mp.mpf(0)] if kind == "pinned" else []
    b0, f0 = step, beam_det(step, kind, q)
    while len(found) < n + 1:
        b1 = b0 + step
        f1 = beam_det(b1, kind, q)
        if f0 * f1 < 0:
            found.append(mp.findroot(lambda b: beam_det(b, kind, q), (b0, b1),
                                     solver="anderson"))
        b0, f0 = b1, f1
    cut = (found[n - 1] + found[n]) / 2
    nb = 2 * FE_ELEMENTS + 1
    Kb, Mb = fe_beam(float(q["MU"]), float(q["IOTA"]), float(q["C"]), nb)
    if kind == "clamped":
        Kb, Mb = Kb[1:, 1:], Mb[1:, 1:]
    elif kind == "spring":
        Kb[0, 0] += float(q["kappa"])
        Mb[0, 0] += float(q["j"])
    lam = scipy.linalg.eigh(Kb, Mb, eigvals_only=True)
    nfe = int(np.sum(np.abs(lam) ** 0.25 < float(cut)))
    if nfe != n:
        raise RuntimeError("beam %s: %d FE roots below %s, want %d"
                           % (kind, nfe, cut, n))
    fe = np.sort(lam)[:n]  # compared as beta^4 (the rigid mode's is ~0)
    err = max(abs(float(b) ** 4 - e) / max(float(b) ** 4, 1)
              for b, e in zip(found, fe))
    if err > 1e-3:
        raise RuntimeError("beam %s: FE roots off by %g" % (kind, err))
    return found[:n]


# ----------------------------------------------------------- the files
SYSTEMS = [
    # name, what (comment in the file), changes to BASE
    ("base", "the base rig (a Quanser-like rotary flexible link; no "
     "extension but the strain gauge)", {}),
    ("payload", "a tip payload: mass, rotary inertia and offset", {
        "payload": {"mass": "0.03", "inertia": "1.5e-5", "offset": "0.015"}}),
    ("shaft", "a compliant shaft (k_s of the order of the servo's 1.654 "
     "N m/rad)", {"shaft": {"stiffness": "2.0"}}),
    ("kelvin_voigt", "Kelvin-Voigt damping: T w / 2 = 0.03 at the first "
     "flexible pole (|s| = 42.2 rad/s)", {"beam": {"kelvin_voigt": "1.4e-3"}}),
    ("inductance", "armature inductance: La/Ra = 17.3 ms, a tenth of the "
     "first flexible period", {"motor": {"La": "0.045"}}),
    ("negative_kv", "a negative velocity gain that outweighs the back-emf: "
     "an unstable loop", {"servo": {"Kv": "-1.0"}}),
    ("all", "every extension together (payload, shaft, Kelvin-Voigt, "
     "inductance, Kv < 0), stable", {
        "payload": {"mass": "0.03", "inertia": "1.5e-5", "offset": "0.015"},
        "shaft": {"stiffness": "2.0"}, "beam": {"kelvin_voigt": "1.4e-3"},
        "motor": {"La": "0.045"}, "servo": {"Kv": "-0.1"}}),
    ("stiff_shaft", "a shaft 1e6 times the servo stiffness: the base rig "
     "(hub inertia on the beam side, motor inertia on the motor side)",
     None),
    ("tiny_la", "La = 1e-9 H: the base rig", {"motor": {"La": "1e-9"}}),
]
SECTIONS = [("beam", ("length", "EI", "rho", "kelvin_voigt")),
            ("motor", ("Kt", "Kb", "Ra", "Im", "cv", "La")),
            ("gear", ("ratio",)), ("hub", ("inertia",)),
            ("servo", ("Kp", "Kv")),
            ("payload", ("mass", "inertia", "offset")),
            ("shaft", ("stiffness",)), ("sensor", ("gauge_at", "thickness"))]
UNITS = {"length": "m", "EI": "N m^2", "rho": "kg/m", "kelvin_voigt": "s",
         "Kt": "N m/A", "Kb": "V s/rad", "Ra": "ohm", "Im": "kg m^2",
         "cv": "N m s/rad", "La": "H", "ratio": "", "inertia": "kg m^2",
         "Kp": "V/rad", "Kv": "V s/rad", "mass": "kg", "offset": "m",
         "stiffness": "N m/rad", "gauge_at": "m", "thickness": "m"}


def system_changes(name, changes):
    if changes is None:  # stiff_shaft: 1e6 times k = N Kt Kp / Ra
        p = params(BASE)
        k = p["N"] * p["Kt"] * p["Kp"] / p["Ra"]
        changes = {"shaft": {"stiffness": repr(float(k * 10 ** 6))}}
    return changes


def system_of(name, changes):
    return with_(BASE, **system_changes(name, changes))


def ini_text(name, what, sysd):
    head = "Test rig '%s' of tests/ref/rig_exact.json: %s. Written by " \
           "tests/ref/gen_rig.py (do not edit by hand)." % (name, what)
    lines = ["# " + l for l in textwrap.wrap(head, 72)]
    for sec, keys in SECTIONS:
        have = [k for k in keys if k in sysd.get(sec, {})]
        if not have:
            continue
        lines.append("[%s]" % sec)
        for k in have:
            v = sysd[sec][k]
            unit = UNITS[k]
            kv = "%s = %s" % (k, v)
            lines.append(kv + " " * max(2, 28 - len(kv)) + "# " + unit
                         if unit else kv)
    return "\n".join(l.rstrip() for l in lines) + "\n"


def sig_digits(x, n=4):
    """x rounded to n significant digits (a tidy frequency)."""
    return float(mp.nstr(x, n))


def frequencies(poles_s):
    """Below the first pole, between consecutive poles, and well above."""
    m = sorted(abs(s) for s in poles_s)
    ws = [m[0] / 4]
    for a, b in zip(m, m[1:4]):
        ws.append(mp.sqrt(a * b))
    ws.append(4 * m[-1])
    if len(ws) < 5:
        ws.append(20 * m[-1])
    return [sig_digits(w) for w in ws]


def cstr(z):
    z = mp.mpc(z)
    return [mp.nstr(mp.re(z), DIGITS, min_fixed=-4, max_fixed=6),
            mp.nstr(mp.im(z), DIGITS, min_fixed=-4, max_fixed=6)]


# ------------------------------------------------------------ the run
def rel(a, b):
    return abs(mp.mpc(a) - mp.mpc(b)) / abs(mp.mpc(b))


def check_fe(name, poles, resp, p, q):
    """The exact poles and responses against the finite-element model:
    catches a wrong sign or factor in any row (the FE model is built from
    the energies, not from the boundary rows)."""
    fe = [complex(e) / float(q["tau0"]) for e in fe_poles(q)]
    for s in poles:
        d = min(abs(complex(s) - e) for e in fe) / float(abs(s))
        if d > 1e-4:
            raise RuntimeError("%s: pole %s: FE %g away" % (name, s, d))
    worst = 0.0
    top = max(abs(s) for s in poles)
    for w, r in resp:
        # above the listed poles a finer mesh (below, its conditioning in
        # float64 would cost more than its resolution gains)
        f = fe_response(p, q, w, FE_ELEMENTS if w < top else 3 * FE_ELEMENTS)
        for k in OUTPUTS:
            # FE w'' is O(h^2)
            tol = (1e-2 if k == "strain" else 1e-4) * (1 if w < top else 10)
            e = abs(f[k] - complex(r[k])) / abs(complex(r[k]))
            worst = max(worst, e / tol)
            if e > tol:
                raise RuntimeError("%s: %s at w = %g: FE off by %g"
                                   % (name, k, w, e))
    return worst


def deviation(other, base):
    """Relative difference of base's poles from the nearest of other's
    (largest), and of the responses at each frequency (largest over the
    outputs)."""
    dp = max(min(rel(t, s) for t in other["poles"]) for s in base["poles"])
    dr = []
    for (w, r), (w2, r2) in zip(base["resp"], other["resp"]):
        assert w == w2
        dr.append(max(rel(r2[k], r[k]) for k in OUTPUTS if abs(r[k]) > 0))
    return dp, dr


def check_limit(name, changes, results, tol):
    """The limit system name (stiff shaft, tiny La) reproduces the base
    rig, to tol below its highest listed pole (above it the shaft's own
    mode or the electrical pole begin to show), and a 100 times closer
    limit 100 times closer everywhere: the difference is the physics of
    the limit, not an error."""
    base, near = results["base"], results[name]
    dp, dr = deviation(near, base)
    (sec, key), = [(s, k) for s in changes for k in changes[s]]
    v = float(changes[sec][key])
    closer = dict(changes, **{sec: {key: repr(v * 100 if sec == "shaft"
                                              else v / 100)}})
    far = solve(name + "_x100", with_(BASE, **closer),
                [w for w, _ in base["resp"]])
    dp2, dr2 = deviation(far, base)
    top = max(abs(s) for s in base["poles"])
    ok = dp < tol and 50 < dp / dp2 < 200
    for (w, _), d, d2 in zip(base["resp"], dr, dr2):
        ok = ok and (w > top or d < tol) and 50 < d / d2 < 200
    print("%-12s reproduces base: poles to %.1e, responses to %s (x100 "
          "closer: %.1e, %s)" % (name, dp, ", ".join("%.1e" % d for d in dr),
                                 dp2, ", ".join("%.1e" % d for d in dr2)))
    if not ok:
        raise RuntimeError("%s does not reproduce the base rig" % name)
    return {"poles": float(dp), "responses": [float(d) for d in dr],
            "what": "largest relative difference from base: of base's poles "
                    "from the nearest pole here, and over the outputs at "
                    "each of the (same) frequencies"}


def solve(name, sysd, ws=None):
    p = params(sysd)
    q = scaled(p)
    listed, R, count, note, evals = closed_loop_poles(q, name)
    tau0 = q["tau0"]
    poles = [s / tau0 for s, _ in listed]
    if ws is None:
        ws = frequencies(poles)
    resp = [(w, response(p, q, mp.mpf(w))) for w in ws]
    worst = check_fe(name, poles, resp, p, q)
    # quasi-static limit: the beam turns rigidly with the reference
    st = response(p, q, mp.mpf("1e-12"))
    for k, v in (("hub_angle", 1), ("root_angle", 1), ("tip_angle", 1),
                 ("payload_position", p["L"] + p["c"]), ("torque", 0),
                 ("voltage", 0), ("tip_deflection", 0), ("root_moment", 0)):
        if abs(st[k] - v) > 1e-9:
            raise RuntimeError("%s: static %s = %s" % (name, k, st[k]))
    return {"sysd": sysd, "p": p, "q": q, "poles": poles, "steps": [st for _, st in listed],
            "R": R / tau0, "count": count, "note": note, "resp": resp,
            "evals": evals, "fe_worst": worst}


def to_json(name, what, r):
    q, p = r["q"], r["p"]
    f = lambda x: float(x)  # noqa: E731
    return {
        "file": "rig/%s.ini" % name,
        "what": what,
        "derived": {
            "tau0": f(q["tau0"]), "kappa": f(q["kappa"]), "j": f(q["j"]),
            "b": f(q["cv"] + q["be"]), "b_electrical_nd": f(q["be"]),
            "inductance_nd": f(q["eps"]), "shaft_nd": f(q["ks"]),
            "kelvin_voigt_nd": f(q["T"]), "tip_mass": f(q["MU"]),
            "tip_inertia": f(q["IOTA"]), "tip_offset": f(q["C"]),
            "k_servo": f(p["N"] * p["Kt"] * p["Kp"] / p["Ra"]),
        },
        "poles_rad_s": [cstr(s) for s in r["poles"]],
        "unstable": any(mp.re(s) > 0 for s in r["poles"]),
        "count": {"radius_rad_s": f(r["R"]), "zeros_inside": r["count"],
                  "listed": r["note"]},
        "responses": [dict([("w", repr(float(w)))]
                           + [(k, cstr(v[k])) for k in OUTPUTS])
                      for w, v in r["resp"]],
    }


def main():
    out = {
        "generator": "tests/ref/gen_rig.py (mpmath, %d digits; derivation "
                     "in its docstring)" % mp.mp.dps,
        "units": "SI: poles and w in rad/s; responses per unit theta_ref "
                 "[rad] at s = i w, as [re, im]: angles rad/rad, lengths "
                 "m/rad, voltage V/rad, current A/rad, torque and "
                 "root_moment N m/rad, strain 1/rad, tip_acceleration "
                 "m/s^2/rad",
        "conventions": "poles: one per conjugate pair (im > 0) and each "
                       "real pole, ascending |s|; count.zeros_inside = "
                       "zeros of the characteristic function in |s| < "
                       "radius_rad_s (2 per pair), which equals the poles "
                       "listed; hub_angle = theta_g (encoder), root_angle "
                       "= w'(0), tip_deflection = w(L) - L w'(0), "
                       "tip_angle = w(L)/L, root_moment = EI (1 + T s) "
                       "w''(0), strain = (h/2) w''(x_g), tip_acceleration "
                       "= s^2 w(L), payload_position = w(L) + c w'(L); "
                       "modal damping is not part of the exact solution "
                       "and is in no system here; responses are the "
                       "transfer functions at s = i w (for the unstable "
                       "negative_kv no steady state)",
        "outputs": list(OUTPUTS),
        "systems": {},
    }
    results, inis = {}, {}
    for name, what, changes in SYSTEMS:
        sysd = system_of(name, changes)
        ws = None
        if name in ("stiff_shaft", "tiny_la"):
            ws = [w for w, _ in results["base"]["resp"]]
        r = solve(name, sysd, ws)
        results[name] = r
        out["systems"][name] = to_json(name, what, r)
        inis[name] = ini_text(name, what, sysd)
        print("%-12s %d poles, %d zeros in |s| < %.6g rad/s (%d evaluations),"
              " max Newton step %.1e, FE agreement %.2f of tolerance%s"
              % (name, len(r["poles"]), r["count"], r["R"], r["evals"],
                 max(r["steps"]), r["fe_worst"],
                 ", UNSTABLE" if out["systems"][name]["unstable"] else ""))
    # self-checks: limits that must reproduce the base rig
    for name, _, changes in SYSTEMS:
        if name in ("stiff_shaft", "tiny_la"):
            out["systems"][name]["deviation_from_base"] = check_limit(
                name, system_changes(name, changes), results, 1e-4)
    assert out["systems"]["negative_kv"]["unstable"]
    assert not any(out["systems"][n]["unstable"] for n, _, _ in SYSTEMS
                   if n != "negative_kv")
    kv, base = results["kelvin_voigt"]["poles"], results["base"]["poles"]
    zeta = lambda s: -mp.re(s) / abs(s)  # noqa: E731
    print("Kelvin-Voigt adds to zeta: %s" % ", ".join(
        "%.4f at %.1f rad/s" % (zeta(a) - zeta(b), abs(b))
        for a, b in zip(kv, base)))

    # the working precision is ample: poles and responses again at 45 digits
    for name in ("base", "all"):
        r = results[name]
        with mp.workdps(45):
            p = params(r["sysd"])
            q = scaled(p)
            for s in r["poles"]:
                t, _ = polish(s * q["tau0"], q)
                assert rel(t / q["tau0"], s) < 1e-24, (name, s)
            for w, v in r["resp"]:
                v45 = response(p, q, mp.mpf(w))
                for k in OUTPUTS:
                    if abs(v[k]) > 0:
                        assert rel(v[k], v45[k]) < 1e-24, (name, w, k)
    print("base, all: the same poles and responses at 45 digits (to 1e-24)")

    # the beam rows against two published facts: a cantilever with a tip
    # mass ratio MU has the eigenvalues of the spring-free beam with
    # kL/EI = 1/MU (the issue's duality), and Blevins' beta_1 = 1.24792
    # for MU = 1
    q = results["payload"]["q"]
    mass_only = {"MU": q["MU"], "IOTA": 0, "C": 0, "kappa": 0, "j": 0}
    spring = {"MU": 0, "IOTA": 0, "C": 0, "kappa": 1 / q["MU"], "j": 0}
    for a, b in zip(beam_roots("clamped", mass_only),
                    beam_roots("spring", spring)):
        assert abs(a - b) < mp.mpf(10) ** -20 * b, (a, b)
    unit = {"MU": 1, "IOTA": 0, "C": 0, "kappa": 0, "j": 0}
    assert abs(beam_roots("clamped", unit, 1)[0] - mp.mpf("1.24792")) < 1e-5
    out["beam_only"] = {
        "system": "payload",
        "what": "undamped beam with the payload system's tip payload, "
                "eigenvalues beta = a L (slew_bc, slew eigen); pinned "
                "lists the rigid mode 0 first; spring uses the system's "
                "kappa = kL/EI and j = (Im N^2 + J_h)/(rho L^3)",
        "tip_mass": float(q["MU"]), "tip_inertia": float(q["IOTA"]),
        "tip_offset": float(q["C"]),
        "ratio": float(q["kappa"]), "hub_inertia": float(q["j"]),
    }
    for kind in ("clamped", "pinned", "spring"):
        out["beam_only"][kind] = [mp.nstr(b, DIGITS)
                                  for b in beam_roots(kind, q)]
    # written only once every check has passed, each file whole or not
    os.makedirs(os.path.join(HERE, "rig"), exist_ok=True)
    files = [(os.path.join(HERE, "rig", n + ".ini"), t)
             for n, t in inis.items()]
    files.append((os.path.join(HERE, "rig_exact.json"),
                  json.dumps(out, indent=1) + "\n"))
    for path, text in files:
        with open(path + ".tmp", "w") as fh:
            fh.write(text)
        os.replace(path + ".tmp", path)
    print("wrote tests/ref/rig_exact.json and %d systems in tests/ref/rig/"
          % len(inis))


if __name__ == "__main__":
    sys.exit(main())
