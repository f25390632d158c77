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
    d1 = lambda x: b * (A * mp.cos(b * x) - B * mp.sin(b * x) + C * mp.cosh(b * x) + D * mp.sinh(b * x))
    d2 = lambda x: b**2 * (-A * mp.sin(b * x) - B * mp.cos(b * x) + C * mp.sinh(b * x) + D * mp.cosh(b * x))
    return dict(beta=beta, slope0=sc * dphi0, tip=sc * phi(1),
                tipslope=sc * d1(1),
                inertia=sc * mp.quad(lambda x: x * phi(x), [0, 0.5, 1]),
                phi=lambda x, sc=sc: sc * phi(x),
                phi2=lambda x, sc=sc: sc * d2(x))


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
OUTPUTS = ["hub_angle", "tip_deflection", "tip_angle", "voltage", "current", "torque",
           "root_angle", "root_moment", "strain", "tip_acceleration", "payload_position"]
RIG = dict(shaft_stiffness=0, kelvin_voigt=0, modal_damping=0, gauge_at=0, thickness=0, La=0)


def rig(**kw):
    s = dict(DEFAULT, **RIG)
    s.update(kw)
    return s


def build(f, d, kind, N):
    """M q'' + D q' + K q = B u from the energies (docs/physics.md §8-§9,
    §17): kinetic T = 1/2 (int rho w_t^2 + J_theta theta'^2 + J_m
    theta_g'^2), potential V = 1/2 (int EI w''^2 + root springs), with
    w = x theta + sum phi_i q_i. The beam's stiffness EI int phi_i'' phi_j''
    is integrated here (not taken from the identity of the basis), and so
    is the Kelvin-Voigt damping T EI int phi_i'' phi_j''."""
    L, rho, EI = f["length"], f["rho"], f["EI"]
    tau0 = d["tau0"]
    ks = f.get("shaft_stiffness", mp.mpf(0))
    shaft = ks > 0
    sig = ks * L / EI
    spring = d["ratio"] if not shaft else (
        0 if d["ratio"] == 0 else d["ratio"] * sig / (d["ratio"] + sig))
    if kind in ("open-clamped", "case1"):
        ms = basis("clamped", 0, 0, N)
    elif kind == "open-pinned":
        ms = basis("pinned", 0, 0, N)  # flexible pinned-free modes 1..N
    elif kind in ("case2", "case3"):
        ms = basis("spring", spring, 0, N)
        if kind == "case3":
            ms = ms[1:]
    else:
        ms = basis("spring", spring, d["hub_inertia_nd"], N)
    # SI: phi_dim = phi / sqrt(rho L), Gamma = phi'(0) / (L sqrt(rho L)),
    # I_i = sqrt(rho L^3) int xi phi, w = beta^2 / tau0.
    srl = mp.sqrt(rho * L)
    w = [m["beta"]**2 / tau0 for m in ms]
    G = [m["slope0"] / (L * srl) for m in ms]
    T = [m["tip"] / srl for m in ms]
    Ii = [m["inertia"] * mp.sqrt(rho * L**3) for m in ms]
    xg = f.get("gauge_at", mp.mpf(0)) / L
    curv = [m["phi2"](xg) / (L**2 * srl) for m in ms]
    nf = len(ms)
    Kbeam = mp.matrix(nf, nf)
    for i in range(nf):
        for jj in range(i, nf):
            v = EI / (rho * L**4) * mp.quad(
                lambda x: ms[i]["phi2"](x) * ms[jj]["phi2"](x), [0, 0.25, 0.5, 0.75, 1])
            Kbeam[i, jj] = Kbeam[jj, i] = v
    closed = not kind.startswith("open")
    k, bv, J, Ib = d["k"], d["b_v"], d["J"], d["I_b"]
    Jm = f["Im"] * f["gear_ratio"]**2
    Jh = f["hub_inertia"]
    La = f.get("La", mp.mpf(0))
    elec = closed and La > 0  # the armature current is a state
    bhub = bv if closed and not elec else f["cv"] * f["gear_ratio"]**2
    kserv = k if closed and not elec else 0
    theta = kind != "servo"
    idx = 0
    g = t = None
    if shaft:
        g, idx = idx, idx + 1
    if theta:
        t, idx = idx, idx + 1
    q0 = idx
    n = q0 + nf
    M, K, D, B = mp.matrix(n, n), mp.matrix(n, n), mp.matrix(n, n), mp.matrix(n, 1)
    root = [mp.mpf(0)] * n  # beam-root angle theta + sum Gamma q
    if theta:
        root[t] = mp.mpf(1)
    for i in range(nf):
        root[q0 + i] = G[i]
    # kinetic energy: the modes' weight is int rho phi^2 + J_basis Gamma^2
    jb = d["hub_inertia_nd"] * rho * L**3 if kind == "servo" else 0
    for i in range(nf):
        for jj in range(nf):
            M[q0 + i, q0 + jj] = (1 if i == jj else 0) - jb * G[i] * G[jj]
    if theta:
        M[t, t] = Ib + (Jh if shaft else J)
        for i in range(nf):
            if kind != "case3":
                M[t, q0 + i] = M[q0 + i, t] = Ii[i]
    hubJ = Jh if shaft else J  # inertia on the root angle (servo) or theta
    if not theta:
        for i in range(nf):
            for jj in range(nf):
                M[q0 + i, q0 + jj] += hubJ * G[i] * G[jj]
    if shaft:
        M[g, g] = Jm
    # potential energy
    for i in range(nf):
        for jj in range(nf):
            K[q0 + i, q0 + jj] = Kbeam[i, jj]
            D[q0 + i, q0 + jj] = f.get("kelvin_voigt", 0) * Kbeam[i, jj]
        D[q0 + i, q0 + i] += 2 * f.get("modal_damping", 0) * w[i]
    if shaft:
        # 1/2 ks (theta_g - root)^2 + 1/2 k theta_g^2
        e = [-r for r in root]
        e[g] = mp.mpf(1)
        for a in range(n):
            for c in range(n):
                K[a, c] += ks * e[a] * e[c]
        K[g, g] += kserv
        D[g, g] += bhub
        B[g] = kserv if closed else 1
        hub = [mp.mpf(0)] * n
        hub[g] = mp.mpf(1)
    else:
        hub = root
        if closed:
            for a in range(n):
                for c in range(n):
                    K[a, c] += kserv * root[a] * root[c]
                B[a] = kserv * root[a]
        else:
            B[t] = 1
        if theta:
            D[t, t] += bhub  # the paper's Eq. 18: the damper on theta'
        else:
            for a in range(n):
                for c in range(n):
                    D[a, c] += bhub * root[a] * root[c]
    if kind in ("case2", "case3") and not shaft and not elec:
        # The paper keeps diag(w^2) (Eqs. 26-28), i.e. drops nothing: the
        # integrated stiffness plus k Gamma Gamma^T is diag(w^2).
        for i in range(nf):
            for jj in range(nf):
                want = w[i]**2 if i == jj else 0
                assert abs(K[q0 + i, q0 + jj] - want) < mp.mpf(10)**-20 * w[-1]**2
    if shaft and theta:
        # Coordinates [twist theta_g - theta, theta, q]: q_old = Tr q_new.
        Tr = mp.eye(n)
        Tr[g, t] = 1
        M, D, K = Tr.T * M * Tr, Tr.T * D * Tr, Tr.T * K * Tr
        B = Tr.T * B
        def tr(v):
            v = v[:]
            v[t] += v[g]
            return v
        hub, root = tr(hub), tr(root)
    ng, Kt = f["gear_ratio"], f["Kt"]
    if elec:
        # the torque N Kt i_a does virtual work on the encoder angle
        for a in range(n):
            B[a] = ng * Kt * hub[a]
    ns = 2 * n + (1 if elec else 0)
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
    if elec:
        # La i' = Kp (ref - hub) - (Kv + Kb ng) hub' - Ra i
        e = 2 * n
        for i in range(n):
            A[n + i, e] = MB[i]
            Bu[n + i] = 0
            A[e, i] = -f["Kp"] * hub[i] / La
            A[e, n + i] = -(f["Kv"] + f["Kb"] * ng) * hub[i] / La
        A[e, e] = -f["Ra"] / La
        Bu[e] = f["Kp"] / La
    no = len(OUTPUTS)
    C = mp.matrix(no, ns)
    Du = [mp.mpf(0)] * no
    c = f.get("payload_offset", mp.mpf(0))
    h = f.get("thickness", mp.mpf(0))
    ng, Kp, Kv, Kb, Ra, Kt = (f["gear_ratio"], f["Kp"], f["Kv"], f["Kb"], f["Ra"], f["Kt"])
    tipw = [mp.mpf(0)] * n  # w(L)
    mom = [mp.mpf(0)] * n   # beam's moment of momentum about the hub
    if theta:
        tipw[t] = L
        mom[t] = Ib
    for i in range(nf):
        tipw[q0 + i] = T[i]
        mom[q0 + i] = 0 if kind == "case3" else Ii[i]
    for jj in range(n):
        C[0, jj] = hub[jj]
        C[1, jj] = tipw[jj] - L * root[jj]
        C[2, jj] = tipw[jj] / L
        C[6, jj] = root[jj]
        C[10, jj] = tipw[jj] + c * (ms[jj - q0]["tipslope"] / (L * srl) if jj >= q0 else (1 if jj == t else 0))
        if jj >= q0:
            C[8, jj] = h / 2 * curv[jj - q0]
        if closed:
            # e = Kp (ref - hub) - Kv hub'; i = (e - Kb ng hub') / Ra; tau = ng Kt i
            C[3, jj] = -Kp * hub[jj]
            C[3, n + jj] = -Kv * hub[jj]
            C[4, jj] = -Kp * hub[jj] / Ra
            C[4, n + jj] = -(Kv + Kb * ng) * hub[jj] / Ra
            C[5, jj] = ng * Kt * C[4, jj]
            C[5, n + jj] = ng * Kt * C[4, n + jj]
        else:
            C[3, n + jj] = Kb * ng * hub[jj]
    # Accelerations: q'' = rows n.. of A x + Bu u. Root moment EI w''(0) =
    # minus the rate of the beam's moment of momentum; tip acceleration.
    for col in range(ns):
        C[7, col] = -sum(mom[a] * A[n + a, col] for a in range(n))
        C[9, col] = sum(tipw[a] * A[n + a, col] for a in range(n))
    Du[7] = -sum(mom[a] * Bu[n + a] for a in range(n))
    Du[9] = sum(tipw[a] * Bu[n + a] for a in range(n))
    if elec:
        for col in range(ns):
            C[4, col] = C[5, col] = 0
        C[4, 2 * n], C[5, 2 * n] = 1, ng * Kt
        Du[3] = Kp
    elif closed:
        Du[3], Du[4], Du[5] = Kp, Kp / Ra, ng * Kt * Kp / Ra
    else:
        Du[3], Du[4], Du[5] = Ra / (ng * Kt), 1 / (ng * Kt), mp.mpf(1)
    if kind == "servo":
        # Static residual (mode-acceleration) correction: the exact static
        # solution of the closed loop is the rigid rotation u = x theta_ref,
        # so hub, root and tip angle 1, tip deflection, strain, root moment
        # 0, payload at L + c, no voltage or current. Feed through whatever
        # the truncated model misses of it, found here from the model's own
        # static response -C A^-1 Bu.
        xs = -(mp.inverse(A) * Bu)
        exact = [1, 0, 1, 0, 0, 0, 1, 0, 0, 0, L + c]
        for o in range(no):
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
    # Rig extensions (issue 10): Kelvin-Voigt and modal damping with a
    # strain gauge and a negative velocity gain (an unstable loop: b_v < 0),
    # and a compliant shaft between the motor (inertia on theta_g) and a
    # hub inertia on the beam side.
    systems["rig-damped"] = rig(kelvin_voigt=1e-3, modal_damping=0.02,
                                 thickness=0.003, gauge_at=0.05, Kv=-0.2)
    # armature inductance (the current as a state) with Kelvin-Voigt, and
    # with a shaft
    systems["rig-inductance"] = rig(La=2e-3, kelvin_voigt=2e-4, Kv=0.1,
                                    thickness=0.003, gauge_at=0.3)
    systems["rig-shaft-inductance"] = rig(La=2e-3, shaft_stiffness=30.0, Im=1e-3,
                                          hub_inertia=1e-3)
    systems["rig-shaft"] = rig(shaft_stiffness=20.0, Im=1e-3,
                                hub_inertia=2e-3, thickness=0.003, gauge_at=0.2,
                                kelvin_voigt=2e-4)
    out = {"generator": "gen_models.py (mpmath, 40 digits)", "systems": []}
    for name, s in systems.items():
        f, d = derived(s)
        entry = {"name": name, "system": s,
                 "derived": {k: (float(v) if k != "case" else v) for k, v in d.items()},
                 "models": []}
        for kind in MODELS:
            if kind.startswith("open") and s.get("La", 0) > 0:
                continue  # a torque input takes the current as given: refused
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
