#!/usr/bin/python3
"""Synthetic measurements for the calibration tests (slew fit, issue 13),
computed with mpmath independently of the C code.

Writes tests/ref/fit/<case>/ (truth.ini: the system the data come from;
start.ini: the same with the free keys 30 % off; frf.csv or response.csv:
the measurement) and tests/ref/fit.json (per case: the free keys, their
true and start values, the signal, the noise, what the fit must find).
Run with /usr/bin/python3 (Debian's python3-mpmath, -numpy, -scipy);
about 20 s.

The exact frequency response is tests/ref/gen_rig.py's derivation (the
6x6 boundary-value problem of the beam, hub, shaft, motor and armature at
s = i w, solved by LU in mpmath with extra digits; its docstring derives
the rows), imported, not the C code: response(p, q, w) for every output.

Frequency grids: log-spaced from a quarter of the first pole's frequency
to twice the last fitted one, plus 11 points across each lightly damped
resonance (w_n (1 + zeta k / 2), k = -5..5, zeta at least 1e-3): a swept
sine resolves its peaks, and so must the data.

Noise: "1 % complex noise" is H (1 + 0.01 (g1 + i g2) / sqrt 2), g1, g2
standard normal from numpy's RandomState(seed) (a stable stream): an
error of 1 % rms of |H| at every point, the proportional error the fit's
relative residual assumes.

Time record (case "decay"): the step response of the tip deflection from
the exact poles and residues, y(t) = H(0) + sum_p 2 Re(Res_p H e^{p t} / p)
(real poles once), which holds for t > 0 since H(s) -> 0 as |s| -> inf.
The poles are those of gen_rig.closed_loop_poles (all with |s| < 0.5/T,
counted by the argument principle); the residues are the mean of
(s - p) H(s) over 32 points on |s - p| = 1e-3 |p| (the trapezoidal rule
on a circle: exact to the Laurent tail, ~1e-3^32). Omitted poles have
|s| > 0.5/T: Kelvin-Voigt damping gives them decay rates above
min(|s| zeta) ~ 0.25 / T (T = 1e-4 s: 2500 /s), so from the record's
first sample at 5 ms on they are below e^-12 of their amplitude. The
self-check requires the last listed pole's term to be below 1e-8 of
max |y| at the first sample (the omitted ones decay faster) and H(0) = 0
(the tip deflection at rest).
"""
import json
import os
import textwrap

import mpmath as mp
import numpy as np

import gen_rig as rig

HERE = os.path.dirname(os.path.abspath(__file__))
OUTDIR = os.path.join(HERE, "fit")

SHORT = {"hub": "hub_angle", "tip": "tip_angle", "tipdef": "tip_deflection",
         "strain": "strain"}

# name, what, changes to gen_rig.BASE, signal, free keys (section.key),
# start factors, noise (None or a seed), w_max [rad/s], expectation
CASES = [
    ("base2", "the base rig, EI and Kp from the hub angle", {}, "hub",
     ["beam.EI", "servo.Kp"], [1.3, 0.7], None, 300.0, "recover"),
    ("payload3", "a tip payload: EI, payload mass and hub inertia from the "
     "tip angle", {"payload": {"mass": "0.03", "inertia": "1.5e-5",
                               "offset": "0.015"}}, "tip",
     ["beam.EI", "payload.mass", "hub.inertia"], [1.3, 0.7, 1.3], None,
     300.0, "recover"),
    ("shaft4", "a compliant shaft: EI, shaft stiffness, Kv and hub inertia "
     "from the hub angle", {"shaft": {"stiffness": "2.0"}}, "hub",
     ["beam.EI", "shaft.stiffness", "servo.Kv", "hub.inertia"],
     [0.7, 1.3, 1.3, 0.7], None, 300.0, "recover"),
    ("unid_kt_ra", "Kt and Ra enter the hub angle only as Kt/Ra", {}, "hub",
     ["motor.Kt", "motor.Ra"], [1.3, 0.7], None, 300.0, "unidentifiable"),
    ("unid_ei_rho", "a servo 1e8 times stiffer than the beam: the tip "
     "deflection of a clamped beam sees EI/rho only (Kelvin-Voigt damped)",
     {"servo": {"Kp": "8e8"}, "beam": {"kelvin_voigt": "1e-3"}},
     "tipdef", ["beam.EI", "beam.rho"], [1.3, 0.7], 11, 600.0,
     "unidentifiable"),
]
NOISE_SEEDS = [1, 2, 3, 4, 5, 6]
NOISE_CASE = ("noise", "the base rig with 1 % complex noise: EI, Kp and Kv "
              "from the tip deflection", {}, "tipdef",
              ["beam.EI", "servo.Kp", "servo.Kv"], [1.3, 0.7, 1.3], None,
              300.0, "within3se")
DECAY = ("decay", "the tip deflection's ringing after a 1 rad step, "
         "Kelvin-Voigt damped: EI and beam.kelvin_voigt",
         {"beam": {"kelvin_voigt": "1e-4"}}, "tipdef",
         ["beam.EI", "beam.kelvin_voigt"], [1.3, 0.7])
DECAY_T0, DECAY_DT, DECAY_N = 0.005, 0.001, 996


def key_get(sysd, key):
    sec, k = key.split(".")
    return sysd.get(sec, {}).get(k, "0")


def key_set(sysd, key, text):
    sec, k = key.split(".")
    out = {s: dict(v) for s, v in sysd.items()}
    out.setdefault(sec, {})[k] = text
    return out


def ini(name, what, sysd):
    """gen_rig's system file with this generator's head comment."""
    head = "Calibration case '%s' of tests/ref/fit.json: %s. Written by " \
           "tests/ref/gen_fit.py (do not edit by hand)." % (name, what)
    body = [l for l in rig.ini_text(name, what, sysd).splitlines()
            if not l.startswith("#")]
    return "\n".join(["# " + l for l in textwrap.wrap(head, 72)] + body) \
        + "\n"


def truth_and_start(changes, keys, factors):
    """The true system and the start (the free keys times factors)."""
    truth = rig.with_(rig.BASE, **changes)
    start = truth
    for k, f in zip(keys, factors):
        start = key_set(start, k, "%.6g" % (float(key_get(truth, k)) * f))
    return truth, start


def write_systems(label, what, truth, start):
    """truth.ini and start.ini of a case; its directory."""
    d = os.path.join(OUTDIR, label)
    os.makedirs(d, exist_ok=True)
    write(os.path.join(d, "truth.ini"), ini(label, what, truth))
    write(os.path.join(d, "start.ini"), ini(label, what + " (start: the "
                                             "free keys 30 % off)", start))
    return d


def grid(q, wmax):
    """Log grid plus points across each resonance below wmax."""
    tau0 = float(q["tau0"])
    poles = sorted((e for e in rig.fe_poles(q) if e.imag > 0), key=abs)
    wn = [abs(e) / tau0 for e in poles]
    zeta = [-e.real / abs(e) for e in poles]
    lo = wn[0] / 4
    ws = set(np.geomspace(lo, wmax, 120))
    for w, z in zip(wn, zeta):
        if w < wmax and z < 0.2:
            z = max(z, 1e-3)
            for k in range(-5, 6):
                ws.add(w * (1 + z * k / 2))
    return sorted(float("%.12g" % w) for w in ws if lo <= w <= wmax)


def write(path, text):
    with open(path, "w") as f:
        f.write(text)


def frf_case(case, seed=None, label=None):
    name, what, changes, signal, keys, factors, noise, wmax, expect = case
    if seed is not None:
        noise = seed
    label = label or name
    truth, start = truth_and_start(changes, keys, factors)
    p = rig.params(truth)
    q = rig.scaled(p)
    ws = grid(q, wmax)
    out = SHORT[signal]
    rows = ["w,re,im"]
    rng = np.random.RandomState(noise) if noise is not None else None
    for w in ws:
        h = complex(rig.response(p, q, w)[out])
        if rng is not None:
            g = rng.standard_normal(2)
            h *= 1 + 0.01 * complex(g[0], g[1]) / np.sqrt(2)
        rows.append("%.17g,%.17g,%.17g" % (w, h.real, h.imag))
    d = write_systems(label, what, truth, start)
    write(os.path.join(d, "frf.csv"), "\n".join(rows) + "\n")
    return {"dir": "fit/" + label, "what": what, "signal": signal,
            "free": keys, "truth": [float(key_get(truth, k)) for k in keys],
            "start": [float(key_get(start, k)) for k in keys],
            "noise": None if noise is None else {"seed": noise,
                                                 "relative_rms": 0.01},
            "points": len(ws), "expect": expect}


def residue(p, q, s0, out):
    """Res of H at s0 (rad/s) by the mean of (s - s0) H(s) on a circle."""
    r = abs(s0) * mp.mpf("1e-3")
    tot = 0
    for k in range(32):
        e = mp.expj(2 * mp.pi * k / 32)
        s = s0 + r * e
        sig = s * q["tau0"]
        with mp.extradps(10):
            tot += r * e * rig.response_at(p, q, sig)[out]
    return tot / 32


def decay_case():
    name, what, changes, signal, keys, factors = DECAY
    truth, start = truth_and_start(changes, keys, factors)
    p = rig.params(truth)
    q = rig.scaled(p)
    out = SHORT[signal]
    listed, _, _, _, _ = rig.closed_loop_poles(q, name)
    poles = [s / q["tau0"] for s, _ in listed]
    terms = []
    for s0 in poles:
        res = residue(p, q, s0, out)
        terms.append((s0, res, mp.im(s0) > 0))
    h0 = rig.response(p, q, mp.mpf("1e-12"))[out]

    def y(t, upto=None):
        tot = h0
        for s0, res, pair in terms[:upto]:
            v = res * mp.exp(s0 * t) / s0
            tot += 2 * mp.re(v) if pair else mp.re(v)
        return tot
    ts = [DECAY_T0 + k * DECAY_DT for k in range(DECAY_N)]
    ys = [y(mp.mpf(t)) for t in ts]
    assert max(abs(mp.im(v)) for v in ys) < 1e-20 * max(abs(v) for v in ys)
    ys = [mp.re(v) for v in ys]
    # self-checks: the static tip deflection is 0; the last pole's term
    # (the fastest decaying; the omitted ones decay faster still) is
    # negligible from the first sample on
    assert abs(h0) < 1e-12, h0
    s_l, r_l, pair_l = terms[-1]
    last = (2 if pair_l else 1) * abs(r_l * mp.exp(s_l * ts[0]) / s_l)
    conv = last / max(abs(v) for v in ys)
    print("decay: %d poles, the last one's term at t0 %.1e of max |y|"
          % (len(terms), conv))
    assert conv < 1e-8, conv
    d = write_systems(name, what, truth, start)
    write(os.path.join(d, "response.csv"), "t,%s\n" % out + "".join(
        "%.17g,%.17g\n" % (t, float(v)) for t, v in zip(ts, ys)))
    return {"dir": "fit/" + name, "what": what, "signal": signal,
            "free": keys, "truth": [float(key_get(truth, k)) for k in keys],
            "start": [float(key_get(start, k)) for k in keys],
            "profile": {"kind": "step", "angle": 1.0},
            "t0": DECAY_T0, "dt": DECAY_DT, "samples": DECAY_N,
            "poles": len(terms), "expect": "recover"}


def main():
    res = {"generator": "tests/ref/gen_fit.py (mpmath %d digits; the exact "
                        "response of tests/ref/gen_rig.py)" % mp.mp.dps,
           "cases": {}}
    for c in CASES:
        res["cases"][c[0]] = frf_case(c)
        print(c[0], res["cases"][c[0]]["points"], "points")
    for seed in NOISE_SEEDS:
        label = "noise%d" % seed
        res["cases"][label] = frf_case(NOISE_CASE, seed, label)
        print(label)
    res["cases"]["decay"] = decay_case()
    with open(os.path.join(HERE, "fit.json"), "w") as f:
        json.dump(res, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
