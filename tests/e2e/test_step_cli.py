"""slew step / slew bench step end to end: responses of models built by the
CLI against an independent 40-digit computation (the exosystem matrix
exponentials of ref/gen_sim.py applied to the matrices `slew model` prints),
every output format, the sample grid t_k = k dt, and every error path (one
stderr line, nothing on stdout, no file left behind)."""
import csv
import io
import json
import math
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "ref"))
from slewtest import bad, check, close, finish, run, run_json, tmpdir  # noqa: E402
import gen_sim  # noqa: E402  (reference responses, mpmath)

SERIES = ["theta_ref", "hub_angle", "tip_deflection", "tip_angle", "voltage",
          "current", "torque"]
# the rig's outputs (issue 10) follow; gen_sim's reference has the above
RIG_SERIES = ["root_angle", "root_moment", "strain", "tip_acceleration",
              "payload_position"]


def model_json(name, modes):
    m = run_json("model", "--model", name, "--modes", modes)
    # slew model's A, B, C, D under gen_sim's (struct) names
    return {"nstates": len(m["A"]), "A": m["A"], "Bu": m["B"], "C": m["C"],
            "Du": m["D"]}


def against_reference(name, modes, profile, angle, duration, tend, dt, ks):
    args = ["step", "--model", name, "--modes", modes, "--profile", profile,
            "--angle", angle, "--time", tend, "--dt", dt]
    if duration:
        args += ["--duration", duration]
    got = run_json(*args)
    if got is None:
        return
    what = f"{name} {profile}"
    n = len(got["t"])
    check(n == math.floor(tend / dt + 1e-9) + 1, f"{what}: {n} samples")
    check(all(got["t"][k] == k * dt for k in range(n)), f"{what}: t_k != k*dt")
    check(got["t"][0] == 0.0, f"{what}: first sample at t = 0")
    for s in SERIES:
        check(len(got["series"][s]) == n, f"{what}: {s} length")
    model = model_json(name, modes)
    import mpmath as mp
    times = [k * mp.mpf(dt) for k in ks]
    rows = gen_sim.response(model, profile, angle, duration or 0.0, None, times)
    for c, s in enumerate(SERIES):
        want = [float(r["u"]) if c == 0 else float(r["y"][c - 1]) for r in rows]
        scale = max(abs(w) for w in want)
        for k, w in zip(ks, want):
            close(got["series"][s][k], w, 1e-9, 1e-9 * scale,
                  f"{what} {s}[k={k}]")


# --- responses against the 40-digit reference ----------------------------
against_reference("case1", 3, "step", 0.5, None, 0.5, 1e-3, [0, 1, 10, 137, 500])
against_reference("case2", 2, "cycloidal", 1.0, 0.3, 0.6, 1e-3, [0, 7, 150, 300, 301, 600])
against_reference("case1", 2, "ramp", -0.8, 0.1234, 0.3, 1e-3, [0, 50, 123, 124, 125, 300])
against_reference("servo", 3, "quintic", 0.4, 0.25, 0.4, 5e-4, [0, 100, 499, 500, 501, 800])

# --- several models on one grid; the formats agree -----------------------
d = run_json("step", "--model", "case1,case2", "--modes", 3, "--profile",
             "cycloidal", "--duration", 0.5, "--time", 1.0, "--dt", 0.002)
if d:
    ms = d.get("models", [])
    check(len(ms) == 2 and [m["model"] for m in ms] == ["case1", "case2"],
          "two models under 'models'")
    check(all(m["t"] == ms[0]["t"] for m in ms), "one time grid for all")
    rc, out, err = run("step", "--model", "case1,case2", "--modes", 3,
                       "--profile", "cycloidal", "--duration", 0.5, "--time",
                       1.0, "--dt", 0.002, "--format", "csv")
    check(rc == 0 and err == "", f"csv run: {err}")
    rows = list(csv.reader(io.StringIO(out)))
    check(rows[0] == ["model", "t"] + SERIES + RIG_SERIES, f"csv header {rows[0]}")
    check(len(rows) == 1 + 2 * len(ms[0]["t"]), "csv rows: every sample of both")
    for r in rows[1:]:
        m = ms[0] if r[0] == "case1" else ms[1]
        k = round(float(r[1]) / 0.002)
        ok = float(r[1]) == m["t"][k] and all(
            float(r[2 + c]) == m["series"][s][k] for c, s in enumerate(SERIES))
        if not check(ok, f"csv row {r[:3]} equals the JSON"):
            break
    # Rest-to-rest: starts at rest exactly, ends at the angle within the
    # residual vibration.
    for m in ms:
        s = m["series"]
        check(all(s[x][0] == 0.0 for x in SERIES), f"{m['model']}: sample 0 at rest")
        check(s["theta_ref"][-1] == 1.0, f"{m['model']}: reference ends at 1")

# Table: human header with units, one row per sample.
rc, out, err = run("step", "--model", "case1", "--modes", 2, "--time", 0.1,
                   "--dt", 0.01)
check(rc == 0 and "hub [rad]" in out and "voltage [V]" in out and "t [s]" in out,
      f"table header: {out[:300]!r}")
check(len([l for l in out.splitlines() if l and not l.startswith("#")]) == 1 + 11,
      "table: header + 11 samples")

# Free response from rest at the angle: starts at the equilibrium.
d = run_json("step", "--model", "case1", "--modes", 2, "--profile", "free",
             "--angle", 0.3, "--time", 0.2, "--dt", 0.001)
if d:
    close(d["series"]["hub_angle"][0], 0.3, 1e-12, 0, "free: hub starts at angle")
    check(all(v == 0 for v in d["series"]["theta_ref"]), "free: zero input")
# Free response from an explicit state.
x0 = ",".join(["0.1"] + ["0"] * 5)
d = run_json("step", "--model", "case1", "--modes", 2, "--profile", "free",
             "--x0", x0, "--time", 0.01, "--dt", 0.001)
if d:
    close(d["series"]["hub_angle"][0], 0.1, 1e-15, 0, "free --x0: hub starts at 0.1")

# Defaults: a sensible grid chosen from the poles.
d = run_json("step", "--model", "case1", "--modes", 4)
if d:
    check(1000 < d["samples"] <= 200000, f"default samples {d['samples']}")
    check(d["angle"] == 1.0 and d["profile"] == "step", "default step of 1 rad")

# Without --model: the most accurate model (servo); the paper's auto stays.
d = run_json("step", "--time", 0.01, "--dt", 0.001)
if d:
    check(d["model"] == "servo", f"default model {d['model']}")
d = run_json("step", "--model", "auto", "--time", 0.01, "--dt", 0.001)
if d:
    check(d["model"] == "case2", f"auto at kL/EI = 1: {d['model']}")

# The default window waits for the slowest pole to settle: the hub ends
# within 2 % of the commanded radian, on every example and on a slow rig (a
# Quanser-like 0.42 m strip on a 70:1 geared servo at Kp = 1.65, whose
# overdamped servo pole at about 3.65 rad/s lies far below the first beam
# mode: a window scaled by the oscillation alone ended at 1.01 s with the
# hub at 0.949).
QUANSER = {"length": 0.42, "EI": 0.166, "rho": 0.122, "Kt": 0.00768,
           "Kb": 0.00768, "Ra": 2.6, "Im": 3.9e-7, "cv": 0, "ratio": 70,
           "inertia": 0, "Kp": 1.65, "Kv": 0}
rig = os.path.join(tmpdir(), "quanser.ini")
with open(rig, "w") as f:
    f.write("[beam]\nlength = {length}\nEI = {EI}\nrho = {rho}\n"
            "[motor]\nKt = {Kt}\nKb = {Kb}\nRa = {Ra}\nIm = {Im}\ncv = {cv}\n"
            "[gear]\nratio = {ratio}\n[hub]\ninertia = {inertia}\n"
            "[servo]\nKp = {Kp}\nKv = {Kv}\n".format(**QUANSER))
EXAMPLES = os.path.join(HERE, "..", "..", "examples")
systems = sorted(os.path.join(EXAMPLES, n) for n in os.listdir(EXAMPLES)
                 if n.endswith(".ini")) + [rig]
for path in systems:
    name = os.path.basename(path)
    d = run_json("step", path, "--format", "json")
    if not d:
        continue
    hub = d["series"]["hub_angle"]
    check(d["model"] == "servo", f"{name}: default model {d['model']}")
    check(abs(hub[-1] - 1) < 0.02,
          f"{name}: hub at {hub[-1]:.4f} of 1 rad at the end ({d['t'][-1]:.4g} s)")
# The rig's slow pole, derived here as a rigid beam on the geared servo
# (J s^2 + c s + k, J = N^2 Im + rho L^3 / 3, c = N^2 Kt Kb / Ra + N^2 cv,
# k = N Kt Kp / Ra): the window lasts at least its 2 % settling time.
q = QUANSER
J = q["ratio"] ** 2 * q["Im"] + q["rho"] * q["length"] ** 3 / 3
c_ = q["ratio"] ** 2 * (q["Kt"] * q["Kb"] / q["Ra"] + q["cv"])
k = q["ratio"] * q["Kt"] * q["Kp"] / q["Ra"]
sigma = (c_ - math.sqrt(c_ * c_ - 4 * J * k)) / (2 * J)
d = run_json("step", rig, "--format", "json")
if d:
    check(abs(sigma - 3.65) < 0.1, f"rigid-body slow pole {sigma}")
    check(d["t"][-1] >= 0.97 * math.log(50) / sigma,
          f"rig window {d['t'][-1]} s, settling {math.log(50) / sigma:.4g} s")

# Output to a file, plot, and the aliasing warning.
tmp = tmpdir()
o = os.path.join(tmp, "s.json")
png = os.path.join(tmp, "s.png")
rc, out, err = run("step", "--model", "case1", "--modes", 2, "--profile",
                   "quintic", "--duration", 1, "--format", "json", "-o", o,
                   "--plot", png)
check(rc == 0 and out == "" and err == "", f"-o/--plot: rc {rc} {err!r}")
check(os.path.getsize(png) > 1000, "plot written")
with open(o) as f:
    check(len(json.load(f)["t"]) > 10, "-o JSON readable")
check(sorted(os.listdir(tmp)) == ["s.json", "s.png"], f"no temporaries: {os.listdir(tmp)}")
rc, out, err = run("step", "--model", "case1", "--modes", 5, "--dt", 0.01,
                   "--time", 0.1, "--format", "csv")
check(rc == 0 and "alias" in err and len(err.splitlines()) == 1,
      f"aliasing warning: {err!r}")

# --- errors ----------------------------------------------------------------
for v in ["0", "-1", "nan", "inf", "abc", ""]:
    bad(["step", "--dt", v], "--dt")
bad(["step", "--time", "-1"], "--time")
bad(["step", "--angle", "nan"], "--angle")
bad(["step", "--duration", "0"], "--duration")
bad(["step", "--profile", "bogus"], "unknown profile")
bad(["step", "--model", "bogus"], "unknown model")
bad(["step", "--model", "case1,,case2"], "--model")
bad(["step", "--modes", "0"], "--modes")
bad(["step", "--modes", "100000"], "--modes")
bad(["step", "--time", "1e6", "--dt", "1e-6"], "limit")
bad(["step", "--bogus"], "unknown option")
bad(["step", "--dt"], "needs a value")
bad(["step", "--format", "mat"], "--format")
bad(["step", "--plot", os.path.join(tmp, "x.pdf")], ".svg or .png")
bad(["step", "-o", "/nonexistent/dir/x.json"], "cannot write")
bad(["step", "nonexistent.ini"], "nonexistent.ini")
bad(["step", "a.ini", "b.ini"], "more than one")
bad(["step", "--x0", "1,2"], "profile free")
bad(["step", "--profile", "free", "--x0", "1,2", "--model", "case1"], "states")
bad(["step", "--profile", "free", "--x0", "1,nan", "--model", "case1"], "--x0")
bad(["step", "--profile", "free", "--model", "case1,case2", "--x0", "1"], "one model")
bad(["step", "--profile", "free", "--model", "open-pinned"], "--x0")
bad(["step", "--model", "case1,open-clamped"], "different inputs")
d = run_json("step", "--model", "open-clamped", "--modes", 2, "--time", 0.01,
             "--dt", 0.001, "--angle", 0.1)
if d:
    check("torque_in" in d["series"] and "theta_ref" not in d["series"],
          "open loop: the input column is the torque")
    check(all(v == 0.1 for v in d["series"]["torque_in"]), "torque step of 0.1 N m")
check(sorted(os.listdir(tmp)) == ["s.json", "s.png"], "errors left no files")

# --- step metrics: the JSON's metrics are those of its own series ------------
HUBX = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                    "examples", "hub-inertia.ini")
d = run_json("step", HUBX, "--profile", "cycloidal", "--angle", "0.5", "--duration", "1",
             "--time", "40")
if d:
    m, sr, t = d["metrics"], d["series"], d["t"]
    close(m["peak_tip_deflection"], max(abs(v) for v in sr["tip_deflection"]), 1e-15,
          what="metrics peak tip deflection")
    close(m["peak_voltage"], max(abs(v) for v in sr["voltage"]), 1e-15,
          what="metrics peak voltage")
    close(m["overshoot"], max(0, max(sr["hub_angle"]) / 0.5 - 1), 1e-12, 1e-15,
          what="metrics overshoot")
    ts = m["settling_time"]
    check(ts is not None and ts >= 1.0, f"settled after the profile's end: {ts}")
    if ts is not None:
        after = [abs(h / 0.5 - 1) for tk, h in zip(t, sr["hub_angle"]) if tk > ts + 1e-9]
        check(max(after) <= 0.02, "in the 2 % band after the settling time")
    check(m["rise_time"] is not None and 0 < m["rise_time"] < 1, "rise time")
rc, out, err = run("step", "--profile", "quintic", "--duration", "1", "--time", "3")
check(rc == 0 and re.search(r"^# servo metrics: rise \S+ s, .*peak current \S+ A$", out, re.M)
      is not None, "the table's metrics line")

# --- help and bench ----------------------------------------------------------
rc, out, err = run("step", "--help")
check(rc == 0 and "usage: slew step" in out and err == "", "step --help")
rc, out, err = run("bench", "step", "--modes", 3, "--steps", 20000)
check(rc == 0 and re.fullmatch(r"steps=20000 seconds=\S+ steps_per_s=\d+\n", out) is not None,
      f"bench step line: {out!r}")
rc, out, err = run("bench", "step", "--help")
check(rc == 0 and "usage: slew bench step" in out, "bench step --help")
bad(["bench", "step", "--steps", "0"], "--steps")
bad(["bench", "step", "--modes", "x"], "--modes")
bad(["bench", "step", "extra"], "unexpected")

finish()
