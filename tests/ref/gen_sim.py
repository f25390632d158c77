#!/usr/bin/python3
"""Reference time responses for the simulator (tests/unit/test_sim.c).

Independent of the C code in method, not only in precision: the C side
discretizes with a cubic Hermite hold and a double-precision matrix
exponential; here every profile is written as the output of a small linear
*exosystem* w' = S w, u = c.w (constant, polynomial, sin/cos generators), so
that x(t) is exactly the top block of expm([[A, B c^T], [0, S]] t) applied to
[x0; w0], evaluated with mpmath.expm at 40 significant digits. After the
end of a rest-to-rest profile, the state at t = duration is propagated with
the constant-input exosystem.

The models are made here (a case-1-like closed-loop chain and an open-loop
chain with a rigid-body mode, whose A has a Jordan block at 0), rounded to
doubles, and written into sim.json; both sides use those exact doubles.

Run: /usr/bin/python3 tests/ref/gen_sim.py  (writes tests/ref/sim.json)."""
import json
import os
import mpmath as mp

mp.mp.dps = 40
NOUT = 6


def closed_chain(nmodes):
    """Case-1-like closed loop: q = [theta, q1..qn], SI-ish numbers close to
    the default rig (tau0 = 0.2268 s), light damping, 6 outputs."""
    tau0 = mp.mpf("0.2268")
    beta = [mp.mpf("1.8751040687"), mp.mpf("4.6940911330"),
            mp.mpf("7.8547574382"), mp.mpf("10.9955407349")]
    beta += [(2 * i - 1) * mp.pi / 2 for i in range(5, nmodes + 1)]
    beta = beta[:nmodes]
    m = nmodes + 1
    Ib, J, k, bv = mp.mpf("0.135"), mp.mpf("0.01"), mp.mpf("7.875"), mp.mpf("0.05")
    M = mp.eye(m)
    M[0, 0] = Ib + J
    for i in range(1, m):
        M[0, i] = M[i, 0] = mp.mpf("0.3") / i ** 2 * mp.sqrt(Ib)
    K = mp.zeros(m, m)
    D = mp.zeros(m, m)
    K[0, 0] = k
    D[0, 0] = bv
    for i in range(1, m):
        w = beta[i - 1] ** 2 / tau0
        K[i, i] = w ** 2
        D[i, i] = 2 * mp.mpf("0.002") * w  # light structural damping
    Bq = mp.zeros(m, 1)
    Bq[0] = k
    C = mp.zeros(NOUT, 2 * m)
    Du = [mp.mpf(0)] * NOUT
    tip = [2 * (-1) ** (i + 1) / mp.sqrt(mp.mpf("0.405")) for i in range(1, m)]
    C[0, 0] = 1  # hub angle
    for i in range(1, m):
        C[1, i] = tip[i - 1]  # tip deflection [m], L = 1
        C[2, i] = tip[i - 1]
    C[2, 0] = 1  # tip angle
    Kp, Kb, Ra, Kt = mp.mpf("157.5"), mp.mpf("0.1"), mp.mpf(2), mp.mpf("0.1")
    C[3, 0] = -Kp
    Du[3] = Kp  # voltage
    for j in range(2 * m):
        C[4, j] = C[3, j] / Ra
    C[4, m] = C[4, m] - Kb / Ra  # current
    Du[4] = Kp / Ra
    for j in range(2 * m):
        C[5, j] = Kt * C[4, j]
    Du[5] = Kt * Du[4]
    return state_space(M, D, K, Bq, C, Du)


def open_chain(nmodes):
    """Open loop, torque input, no friction: a double pole at 0 (Jordan
    block), which the simulator must step in its dense form."""
    m = nmodes + 1
    M = mp.eye(m)
    M[0, 0] = mp.mpf("0.145")
    for i in range(1, m):
        M[0, i] = M[i, 0] = mp.mpf("0.2") / i
    K = mp.zeros(m, m)
    D = mp.zeros(m, m)
    for i in range(1, m):
        w = mp.mpf(15) * (2 * i - 1) ** 2
        K[i, i] = w ** 2
        D[i, i] = mp.mpf("0.01") * w
    Bq = mp.zeros(m, 1)
    Bq[0] = 1
    C = mp.zeros(NOUT, 2 * m)
    Du = [mp.mpf(0)] * NOUT
    C[0, 0] = 1
    for i in range(1, m):
        C[1, i] = mp.mpf("1.5") * (-1) ** i
        C[2, i] = C[1, i]
    C[2, 0] = 1
    C[3, m] = mp.mpf("0.1")  # back-emf-like rate output
    C[4, m] = 1
    Du[5] = 1  # torque passes straight through
    return state_space(M, D, K, Bq, C, Du)


def state_space(M, D, K, Bq, C, Du):
    m = M.rows
    Mi = M ** -1
    A = mp.zeros(2 * m, 2 * m)
    for i in range(m):
        A[i, m + i] = 1
    MK, MD, MB = Mi * K, Mi * D, Mi * Bq
    for i in range(m):
        for j in range(m):
            A[m + i, j] = -MK[i, j]
            A[m + i, m + j] = -MD[i, j]
    B = mp.zeros(2 * m, 1)
    for i in range(m):
        B[m + i] = MB[i]
    # Round to doubles: both sides use exactly these numbers.
    rnd = lambda x: float(x)
    n = 2 * m
    return {
        "nstates": n,
        "A": [[rnd(A[i, j]) for j in range(n)] for i in range(n)],
        "Bu": [rnd(B[i]) for i in range(n)],
        "C": [[rnd(C[o, j]) for j in range(n)] for o in range(NOUT)],
        "Du": [rnd(x) for x in Du],
    }


def mats(model):
    n = model["nstates"]
    A = mp.matrix([[mp.mpf(v) for v in row] for row in model["A"]])
    B = mp.matrix([mp.mpf(v) for v in model["Bu"]])
    C = mp.matrix([[mp.mpf(v) for v in row] for row in model["C"]])
    Du = [mp.mpf(v) for v in model["Du"]]
    return n, A, B, C, Du


def exo(kind, a, T):
    """(S, w0, c): u(t) = c . w(t), w' = S w, for t in [0, T] (or all t)."""
    a, T = mp.mpf(a), mp.mpf(T)
    if kind == "step":
        return mp.zeros(1, 1), [1], [a]
    if kind == "free":
        return mp.zeros(1, 1), [0], [0]
    if kind == "ramp":  # w = [1, t]
        S = mp.zeros(2, 2); S[1, 0] = 1
        return S, [1, 0], [0, a / T]
    if kind == "cycloidal":  # w = [1, t, sin Wt, cos Wt]
        W = 2 * mp.pi / T
        S = mp.zeros(4, 4); S[1, 0] = 1; S[2, 3] = W; S[3, 2] = -W
        return S, [1, 0, 0, 1], [0, a / T, -a / (2 * mp.pi), 0]
    if kind == "quintic":  # w_j = t^j / j!
        S = mp.zeros(6, 6)
        for j in range(1, 6):
            S[j, j - 1] = 1
        c = [0, 0, 0, a * 10 * 6 / T ** 3, -a * 15 * 24 / T ** 4, a * 6 * 120 / T ** 5]
        return S, [1, 0, 0, 0, 0, 0], c
    if kind == "sine":  # w = [sin Wt, cos Wt]
        W = 2 * mp.pi / T
        S = mp.zeros(2, 2); S[0, 1] = W; S[1, 0] = -W
        return S, [0, 1], [a, 0]
    raise ValueError(kind)


def propagate(A, B, S, w0, c, x0, t):
    """[x(t); w(t)] for x' = A x + B c.w, w' = S w."""
    n, p = A.rows, S.rows
    Z = mp.zeros(n + p, n + p)
    for i in range(n):
        for j in range(n):
            Z[i, j] = A[i, j]
        for j in range(p):
            Z[i, n + j] = B[i] * c[j]
    for i in range(p):
        for j in range(p):
            Z[n + i, n + j] = S[i, j]
    z0 = mp.matrix([x for x in x0] + [mp.mpf(v) for v in w0])
    z = mp.expm(Z * t) * z0
    return [z[i] for i in range(n)], [z[n + i] for i in range(p)]


def response(model, kind, a, T, x0, times):
    n, A, B, C, Du = mats(model)
    S, w0, c = exo(kind, a, T)
    rest_to_rest = kind in ("ramp", "cycloidal", "quintic")
    x0 = [mp.mpf(v) for v in x0] if x0 else [mp.mpf(0)] * n
    Tm = mp.mpf(T) if T else None
    if rest_to_rest:
        xT, _ = propagate(A, B, S, w0, c, x0, Tm)
        Sh, wh, ch = exo("step", a, 1)
    rows = []
    for t in times:
        if rest_to_rest and t > Tm:
            x, _ = propagate(A, B, Sh, wh, ch, xT, t - Tm)
            u = mp.mpf(a)
        else:
            x, w = propagate(A, B, S, w0, c, x0, t)
            u = sum(ci * wi for ci, wi in zip(c, w)) if t > 0 or kind == "step" else mp.mpf(0)
            if kind == "step":
                u = mp.mpf(a)
        y = [sum(C[o, j] * x[j] for j in range(n)) + Du[o] * u for o in range(NOUT)]
        rows.append({"u": mp.nstr(u, 25), "y": [mp.nstr(v, 25) for v in y],
                     "x": [mp.nstr(v, 25) for v in x]})
    return rows


def main():
    chain = closed_chain(10)  # 22 states
    opn = open_chain(3)  # 8 states, Jordan block at 0
    dt = 1e-4
    ks = [0, 1, 3, 50, 123, 124, 500, 777, 4000]
    x0 = [0.0] * chain["nstates"]
    x0[0] = 0.2
    x0[3] = -1e-4
    x0[chain["nstates"] // 2] = 0.5
    x0[chain["nstates"] // 2 + 2] = 0.01
    cases = [
        ("chain", chain, "step", 0.7, 0.0, None),
        ("chain", chain, "ramp", 1.0, 0.01234, None),
        ("chain", chain, "cycloidal", 1.0, 0.05, None),
        ("chain", chain, "quintic", -0.5, 0.05, None),
        ("chain", chain, "sine", 0.3, 0.05, None),
        ("chain", chain, "free", 0.0, 0.0, x0),
        ("open", opn, "step", 0.02, 0.0, None),
        ("open", opn, "cycloidal", 0.02, 0.0377, None),
        # A coarse step that aliases the fastest modes (w dt up to 14): the
        # zero-order hold of a step is still exact at the samples.
        ("chain", chain, "step", 1.0, 0.0, None, 3.7e-3, [0, 1, 2, 5, 40, 100]),
        ("open", opn, "ramp", 0.05, 0.02, None, 3.7e-3, [0, 1, 5, 6, 40, 100]),
    ]
    out = {"about": "x(t) = expm of the model augmented with an exosystem "
                    "generating the profile, mpmath 40 digits; see gen_sim.py",
           "dt": dt, "k": ks, "models": {"chain": chain, "open": opn},
           "cases": []}
    for case in cases:
        name, model, kind, a, T, xi = case[:6]
        cdt, cks = (case[6], case[7]) if len(case) > 6 else (dt, ks)
        times = [k * mp.mpf(cdt) for k in cks]
        rows = response(model, kind, a, T, xi, times)
        out["cases"].append({"model": name, "profile": kind, "angle": a,
                             "duration": T, "x0": xi, "dt": cdt, "k": cks,
                             "rows": rows})
        print(name, kind, "done", flush=True)
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "sim.json")
    with open(path, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
