#!/usr/bin/python3
"""Reference data for the truncated models (tests/ref/models.json).

An independent re-derivation at 40 significant digits with mpmath, not a
port of the C code:
  - eigenvalues: sign changes of the characteristic function on a fine scan,
    refined by mpmath.findroot inside each bracket (clamped, pinned and
    spring+hub-inertia conditions), their count checked against the known
    interlacing with the clamped-free roots;
  - mode shapes: the null vector (SVD) of the 4x4 boundary-condition matrix
    of A sin + B cos + C sinh + D cosh, normalized by quadrature
    (int phi^2 + j phi'(0)^2 = 1), sign phi(1) > 0;
  - modal inertia int xi phi by quadrature, Gamma = phi'(0);
  - M, D, K, B from the paper's equations (11, 19, 26-28, 31) and the servo
    model of docs/physics.md §9, in SI (docs/physics.md §7);
  - A = [0 I; -M^-1 K, -M^-1 D] by mpmath's LU, poles by mpmath.eig,
    frequency responses C (i w I - A)^-1 Bu + Du by mpmath's complex LU.
The systems: the embedded default, the examples (parsed here with
configparser, independently of the C loader), and two extra ones (a stiff
geared servo, case 1; a soft one, case 3).

Run with /usr/bin/python3 (Debian's mpmath); takes about a minute.
"""
import configparser
import json
import os

import mpmath as mp

mp.mp.dps = 40
HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLES = os.path.join(HERE, "..", "..", "examples")

DEFAULT = dict(length=1.0, EI=7.875, rho=0.405, Kt=0.1, Kb=0.1, Ra=2.0,
               Im=1e-4, cv=1e-4, gear_ratio=1.0, hub_inertia=0.0, Kp=157.5,
               Kv=0.0)


def load_ini(path):
    cp = configparser.ConfigParser(inline_comment_prefixes=("#", ";"),
                                   comment_prefixes=("#", ";"))
    cp.optionxform = str
    cp.read(path)
    b = cp["beam"]
    EI = float(b["EI"]) if "EI" in b else float(b["E"]) * float(b["I"])
    rho = float(b["rho"]) if "rho" in b else float(b["density"]) * float(b["area"])
    m = cp["motor"]
    g = cp["gear"] if cp.has_section("gear") else {}
    h = cp["hub"] if cp.has_section("hub") else {}
    s = cp["servo"]
    return dict(length=float(b["length"]), EI=EI, rho=rho, Kt=float(m["Kt"]),
                Kb=float(m["Kb"]), Ra=float(m["Ra"]), Im=float(m["Im"]),
                cv=float(m.get("cv", 0)), gear_ratio=float(g.get("ratio", 1)),
                hub_inertia=float(h.get("inertia", 0)), Kp=float(s["Kp"]),
                Kv=float(s.get("Kv", 0)))


def derived(s):
    f = {k: mp.mpf(v) for k, v in s.items()}
    ng = f["gear_ratio"]
    d = {}
    d["k"] = ng * f["Kt"] * f["Kp"] / f["Ra"]
    d["b_v"] = (f["cv"] + f["Kb"] * f["Kt"] / f["Ra"]) * ng**2 + ng * f["Kt"] * f["Kv"] / f["Ra"]
    d["J"] = f["Im"] * ng**2 + f["hub_inertia"]
    d["I_b"] = f["rho"] * f["length"]**3 / 3
    d["tau0"] = f["length"]**2 * mp.sqrt(f["rho"] / f["EI"])
    d["ratio"] = d["k"] * f["length"] / f["EI"]
    d["hub_inertia_nd"] = d["J"] / (f["rho"] * f["length"]**3)
    d["damping_nd"] = d["b_v"] * f["length"] / (f["EI"] * d["tau0"])
    d["case"] = 1 if d["ratio"] > 10 else (2 if d["ratio"] >= 1 else 3)
    return f, d


# ---- eigenvalues -----------------------------------------------------------

def charfun(bc, kappa, j):
    """Characteristic function divided by cosh(beta) (bounded growth)."""
    if bc == "clamped":
        return lambda b: mp.sech(b) + mp.cos(b)
    if bc == "pinned":
        return lambda b: mp.sin(b) - mp.cos(b) * mp.tanh(b)
    return lambda b: (b * (mp.sin(b) - mp.cos(b) * mp.tanh(b))
                      - (kappa - j * b**4) * (mp.sech(b) + mp.cos(b)))


def roots(bc, kappa, j, n):
    """First n positive roots (the pinned rigid mode beta = 0 excluded)."""
    f = charfun(bc, kappa, j)
    out = []
    h = mp.mpf("0.01")
    a = mp.mpf("1e-6")
    fa = f(a)
    while len(out) < n:
        b = a + h
        fb = f(b)
        if fa == 0:
            out.append(a)
        elif fa * fb < 0:
            out.append(mp.findroot(f, (a, b), solver="anderson"))
        a, fa = b, fb
    return out


CLAMPED = None


def clamped_roots(n):
    global CLAMPED
    if CLAMPED is None or len(CLAMPED) < n:
        CLAMPED = roots("clamped", 0, 0, max(n, 12))
    return CLAMPED[:n]


# ---- mode shapes -----------------------------------------------------------

def shape(bc, beta, kappa, j):
    """Coefficients (A, B, C, D) of A sin + B cos + C sinh + D cosh."""
    s, c, S, C = mp.sin(beta), mp.cos(beta), mp.sinh(beta), mp.cosh(beta)
    b = beta
    rows = [[0, 1, 0, 1]]  # phi(0) = 0
    if bc == "clamped":
        rows.append([b, 0, b, 0])  # phi'(0) = 0
    elif bc == "pinned":
        rows.append([0, -b**2, 0, b**2])  # phi''(0) = 0
    else:
        ke = kappa - j * b**4  # phi''(0) = ke phi'(0)
        rows.append([-ke * b, -b**2, -ke * b, b**2])
    rows.append([-b**2 * s, -b**2 * c, b**2 * S, b**2 * C])  # phi''(1) = 0
    rows.append([-b**3 * c, b**3 * s, b**3 * C, b**3 * S])  # phi'''(1) = 0
    Mx = mp.matrix(rows)
    U, Sv, V = mp.svd_r(Mx)
    # The smallest singular value is ~0 at an eigenvalue; its right vector.
    k = min(range(4), key=lambda i: Sv[i])
    assert Sv[k] < mp.mpf(10) ** (-25) * max(Sv), (bc, beta, Sv)
    return [V[k, i] for i in range(4)]


def mode(bc, beta, kappa, j):
    A, B, C, D = shape(bc, beta, kappa, j)
    b = beta
    phi = lambda x: A * mp.sin(b * x) + B * mp.cos(b * x) + C * mp.sinh(b * x) + D * mp.cosh(b * x)
    dphi0 = b * (A + C)
    norm = mp.quad(lambda x: phi(x)**2, [0, 0.5, 1]) + j * dphi0**2
    sc = 1 / mp.sqrt(norm)
    if phi(1) < 0:
        sc = -sc
    return dict(beta=beta, slope0=sc * dphi0, tip=sc * phi(1),
                inertia=sc * mp.quad(lambda x: x * phi(x), [0, 0.5, 1]),
                phi=lambda x, sc=sc: sc * phi(x))


def basis(bc, kappa, j, n):
    bs = roots(bc, kappa, j, n)
    cl = clamped_roots(n + 1)
    if bc == "spring":
        # Interlacing (one root in each (c_(i-1), c_i), c_0 = 0): none
        # missed, none doubled.
        lo = [mp.mpf(0)] + cl
        for i, b in enumerate(bs):
            assert lo[i] < b < lo[i + 1], (kappa, j, i, b)
    ms = [mode(bc, b, kappa, j) for b in bs]
    # Orthogonality in the weight of the normalization.
    for a in range(min(n, 3)):
        for c in range(a + 1, min(n, 3)):
            o = mp.quad(lambda x: ms[a]["phi"](x) * ms[c]["phi"](x), [0, 0.5, 1]) \
                + j * ms[a]["slope0"] * ms[c]["slope0"]
            assert abs(o) < mp.mpf(10) ** (-25), (bc, a, c, o)
    return ms


# ---- models ----------------------------------------------------------------

MODELS = ["open-clamped", "open-pinned", "case1", "case2", "case3", "servo"]
OUTPUTS = ["hub_angle", "tip_deflection", "tip_angle", "voltage", "current", "torque"]


def build(f, d, kind, N):
    L, rho = f["length"], f["rho"]
    tau0 = d["tau0"]
    if kind in ("open-clamped", "case1"):
        ms = basis("clamped", 0, 0, N)
    elif kind == "open-pinned":
        ms = basis("pinned", 0, 0, N)  # flexible pinned-free modes 1..N
    elif kind in ("case2", "case3"):
        ms = basis("spring", d["ratio"], 0, N)
        if kind == "case3":
            ms = ms[1:]
    else:
        ms = basis("spring", d["ratio"], d["hub_inertia_nd"], N)
    # SI: phi_dim = phi / sqrt(rho L), Gamma = phi'(0) / (L sqrt(rho L)),
    # I_i = sqrt(rho L^3) int xi phi, w = beta^2 / tau0.
    w = [m["beta"]**2 / tau0 for m in ms]
    G = [m["slope0"] / (L * mp.sqrt(rho * L)) for m in ms]
    T = [m["tip"] / mp.sqrt(rho * L) for m in ms]
    Ii = [m["inertia"] * mp.sqrt(rho * L**3) for m in ms]
    nf = len(ms)
    closed = not kind.startswith("open")
    k, bv, J, Ib = d["k"], d["b_v"], d["J"], d["I_b"]
    if kind == "servo":
        n = nf
        M = mp.eye(n)
        K = mp.diag([x**2 for x in w])
        D = mp.matrix(n, n)
        B = mp.matrix(n, 1)
        for i in range(n):
            B[i] = k * G[i]
            for jj in range(n):
                D[i, jj] = bv * G[i] * G[jj]
        hp = G[:]
        tipdef = [T[i] - L * G[i] for i in range(n)]
        tipang = [T[i] / L for i in range(n)]
    else:
        n = nf + 1
        M = mp.matrix(n, n)
        K = mp.matrix(n, n)
        D = mp.matrix(n, n)
        B = mp.matrix(n, 1)
        M[0, 0] = Ib + J
        for i in range(nf):
            M[i + 1, i + 1] = 1
            K[i + 1, i + 1] = w[i]**2
            if kind != "case3":
                M[0, i + 1] = M[i + 1, 0] = Ii[i]
        if closed:
            D[0, 0] = bv
            K[0, 0] = k
            B[0] = k
            for i in range(nf):
                K[0, i + 1] = K[i + 1, 0] = k * G[i]
                B[i + 1] = k * G[i]
        else:
            D[0, 0] = f["cv"] * f["gear_ratio"]**2
            B[0] = 1
        hp = [mp.mpf(1)] + G
        tipdef = [mp.mpf(0)] + [T[i] - L * G[i] for i in range(nf)]
        tipang = [mp.mpf(1)] + [T[i] / L for i in range(nf)]
    ns = 2 * n
    Minv = mp.inverse(M)
    A = mp.matrix(ns, ns)
    MK = Minv * K
    MD = Minv * D
    MB = Minv * B
    Bu = mp.matrix(ns, 1)
    for i in range(n):
        A[i, n + i] = 1
        Bu[n + i] = MB[i]
        for jj in range(n):
            A[n + i, jj] = -MK[i, jj]
            A[n + i, n + jj] = -MD[i, jj]
    C = mp.matrix(6, ns)
    Du = [mp.mpf(0)] * 6
    ng, Kp, Kv, Kb, Ra, Kt = (f["gear_ratio"], f["Kp"], f["Kv"], f["Kb"], f["Ra"], f["Kt"])
    for jj in range(n):
        C[0, jj] = hp[jj]
        C[1, jj] = tipdef[jj]
        C[2, jj] = tipang[jj]
        if closed:
            # e = Kp (ref - hub) - Kv hub'; i = (e - Kb ng hub') / Ra; tau = ng Kt i
            C[3, jj] = -Kp * hp[jj]
            C[3, n + jj] = -Kv * hp[jj]
            C[4, jj] = -Kp * hp[jj] / Ra
            C[4, n + jj] = -(Kv + Kb * ng) * hp[jj] / Ra
            C[5, jj] = ng * Kt * C[4, jj]
            C[5, n + jj] = ng * Kt * C[4, n + jj]
        else:
            C[3, n + jj] = Kb * ng * hp[jj]
    if closed:
        Du[3], Du[4], Du[5] = Kp, Kp / Ra, ng * Kt * Kp / Ra
    else:
        Du[3], Du[4], Du[5] = Ra / (ng * Kt), 1 / (ng * Kt), mp.mpf(1)
    if kind == "servo":
        # Static residual (mode-acceleration) correction: the exact static
        # solution of the closed loop is the rigid rotation u = x theta_ref,
        # so hub and tip angle 1, tip deflection 0, no voltage or current.
        # Feed through whatever the truncated model misses of it, found here
        # from the model's own static response -C A^-1 Bu.
        xs = -(mp.inverse(A) * Bu)
        exact = [mp.mpf(1), mp.mpf(0), mp.mpf(1), mp.mpf(0), mp.mpf(0), mp.mpf(0)]
        for o in range(6):
            y = sum(C[o, jj] * xs[jj] for jj in range(ns)) + Du[o]
            Du[o] += exact[o] - y
    return dict(M=M, D=D, K=K, B=B, A=A, Bu=Bu, C=C, Du=Du, ndof=n,
                closed=closed, w=w, G=G, Ii=Ii)


def poles_of(A):
    ev = mp.eig(A, left=False, right=False)
    scale = max(abs(e) for e in ev) if len(ev) else 1
    out = []
    for e in ev:
        re, im = mp.re(e), mp.im(e)
        if abs(im) < mp.mpf(10) ** (-25) * (1 + scale):
            im = mp.mpf(0)
        if abs(re) < mp.mpf(10) ** (-25) * (1 + scale):
            re = mp.mpf(0)
        if im < 0:
            continue
        wn = mp.sqrt(re**2 + im**2)
        zeta = -re / wn if wn > 0 else mp.mpf(1)
        out.append((wn, zeta, re, im))
    out.sort(key=lambda p: (p[0], p[1]))
    return [dict(re=float(r), im=float(i), wn=float(wn), zeta=float(z)) for wn, z, r, i in out]


def freqresp(m, ws):
    A, Bu, C, Du = m["A"], m["Bu"], m["C"], m["Du"]
    ns = A.rows
    res = {o: [] for o in OUTPUTS}
    for w in ws:
        Z = mp.matrix(ns, ns)
        for i in range(ns):
            for jj in range(ns):
                Z[i, jj] = -A[i, jj]
            Z[i, i] += 1j * mp.mpf(w)
        x = mp.lu_solve(Z, Bu)
        for o, name in enumerate(OUTPUTS):
            y = Du[o] + sum(C[o, jj] * x[jj] for jj in range(ns))
            res[name].append([float(mp.re(y)), float(mp.im(y))])
    return res


def mat_rows(X):
    return [[float(X[i, j]) for j in range(X.cols)] for i in range(X.rows)]


def vec(X):
    return [float(X[i]) for i in range(X.rows)] if hasattr(X, "rows") else [float(x) for x in X]


def main():
    systems = {"default": dict(DEFAULT)}
    for name in ("direct-drive", "geared", "hub-inertia"):
        systems[name] = load_ini(os.path.join(EXAMPLES, name + ".ini"))
    # A stiff geared servo (kL/EI = 100, case 1) with hub inertia and rate
    # feedback, and a soft direct drive (kL/EI = 0.1, case 3).
    systems["stiff"] = dict(DEFAULT, Kt=0.05, Kb=0.05, Ra=1.0, gear_ratio=20.0,
                            Im=2e-5, hub_inertia=0.01, Kp=787.5, Kv=1.0)
    systems["soft"] = dict(DEFAULT, Kp=15.75, cv=5e-4)
    out = {"generator": "gen_models.py (mpmath, 40 digits)", "systems": []}
    for name, s in systems.items():
        f, d = derived(s)
        entry = {"name": name, "system": s,
                 "derived": {k: (float(v) if k != "case" else v) for k, v in d.items()},
                 "models": []}
        for kind in MODELS:
            for N in (1, 2, 5):
                m = build(f, d, kind, N)
                ws = [0.0, 1.0, 10.0, 30.0, 100.0, 300.0] if m["closed"] else \
                     [1.0, 10.0, 30.0, 100.0, 300.0]
                entry["models"].append({
                    "model": kind, "modes": N,
                    "M": mat_rows(m["M"]), "D": mat_rows(m["D"]),
                    "K": mat_rows(m["K"]), "B": vec(m["B"]),
                    "A": mat_rows(m["A"]), "Bu": vec(m["Bu"]),
                    "C": mat_rows(m["C"]), "Du": vec(m["Du"]),
                    "poles": poles_of(m["A"]),
                    "freq_w": ws, "freq": freqresp(m, ws),
                })
                print(name, kind, N, "ok", flush=True)
        out["systems"].append(entry)
    with open(os.path.join(HERE, "models.json"), "w") as fp:
        json.dump(out, fp, indent=None, separators=(",", ":"))
        fp.write("\n")


if __name__ == "__main__":
    main()
