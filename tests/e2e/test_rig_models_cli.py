"""The rig in the truncated models through the CLI (issue 10): a system file
with a payload, a compliant shaft, structural and modal damping, a strain
gauge and the armature inductance builds every closed-loop model; the model
matrices against the mpmath reference (ref/models.json, gen_models.py,
system rig-shaft-inductance); the new outputs by name in model, step and
bode; what is refused says so in one line."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from slewtest import bad, check, close, finish, ref, run, run_json, tmpdir  # noqa: E402

OUTPUTS = ["hub_angle", "tip_deflection", "tip_angle", "voltage", "current", "torque",
           "root_angle", "root_moment", "strain", "tip_acceleration", "payload_position"]
REF = {s["name"]: s for s in ref("models.json")["systems"]}

d = tmpdir()


def system_file(name, extra):
    s = REF[name]["system"]
    path = os.path.join(d, name + ".ini")
    with open(path, "w") as f:
        f.write(f"[beam]\nlength = {s['length']!r}\nEI = {s['EI']!r}\nrho = {s['rho']!r}\n"
                f"kelvin_voigt = {s['kelvin_voigt']!r}\nmodal_damping = {s['modal_damping']!r}\n"
                f"[motor]\nKt = {s['Kt']!r}\nKb = {s['Kb']!r}\nRa = {s['Ra']!r}\n"
                f"Im = {s['Im']!r}\ncv = {s['cv']!r}\nLa = {s['La']!r}\n"
                f"[gear]\nratio = {s['gear_ratio']!r}\n[hub]\ninertia = {s['hub_inertia']!r}\n"
                f"[servo]\nKp = {s['Kp']!r}\nKv = {s['Kv']!r}\n"
                f"[shaft]\nstiffness = {s['shaft_stiffness']!r}\n"
                f"[sensor]\nthickness = {s['thickness']!r}\ngauge_at = {s['gauge_at']!r}\n"
                + extra)
    return path


def close_matrix(got, want, what):
    big = max((abs(x) for row in want for x in row), default=0)
    ok = len(got) == len(want) and all(
        len(g) == len(w) and all(abs(a - b) <= 1e-10 * abs(b) + 1e-10 * big
                                 for a, b in zip(g, w)) for g, w in zip(got, want))
    check(ok, what)


# Matrices of the inductive shaft rig against the reference.
inductive = system_file("rig-shaft-inductance", "")
for e in REF["rig-shaft-inductance"]["models"]:
    j = run_json("model", inductive, "--model", e["model"], "--modes", e["modes"])
    if not j:
        continue
    what = f"rig-shaft-inductance {e['model']} {e['modes']}"
    check(j["outputs"] == OUTPUTS, f"{what}: output names")
    check(len(j["A"]) == 2 * j["ndof"] + 1 and j["states"][-1] == "i_a",
          f"{what}: the current is the last state")
    for key, rk in (("M", "M"), ("K", "K"), ("Dmp", "D"), ("A", "A"), ("C", "C")):
        close_matrix(j[key], e[rk], f"{what}: {key}")

# A payload on top builds every closed-loop model; the static outputs of a
# step are the rigid rotation (servo's residual correction included).
payload = system_file("rig-shaft", "[payload]\nmass = 0.1\ninertia = 2e-5\noffset = 0.02\n")
for model in ("case1", "case2", "case3", "servo"):
    j = run_json("model", payload, "--model", model, "--modes", 3)
    check(j is not None and j["outputs"] == OUTPUTS, f"payload rig: {model} builds")
# its slowest pole decays at 0.0076 /s: at rest after 4000 s
j = run_json("step", payload, "--model", "servo", "--modes", 4, "--time", 4000, "--dt", 20)
if j:
    last = {k: v[-1] for k, v in j["series"].items()}
    close(last["hub_angle"], 1.0, 0, 1e-6, "payload rig: hub at rest")
    close(last["payload_position"], 1.02, 0, 1e-6, "payload rig: payload at L + c")
    close(last["strain"], 0.0, 0, 1e-9, "payload rig: no strain at rest")
    close(last["root_moment"], 0.0, 0, 1e-6, "payload rig: no root moment at rest")

# bode takes the new outputs for truncated models; the exact solution
# refuses them in one line
rc, out, err = run("bode", "--model", "servo", "--output", "moment", "--at", "1,10")
check(rc == 0 and "moment [N m/rad]" in out, f"bode --output moment: {err.strip()}")
# the exact solution has them too: the servo model converges to it
bad(["bode", "--output", "strain", "--at", "1"], "thickness")
RIG_ALL = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "ref", "rig",
                       "all.ini")
for sig in ("root", "moment", "strain", "tipacc", "payload"):
    e = run_json("bode", RIG_ALL, "--model", "exact", "--output", sig, "--at", "1,30")
    m = run_json("bode", RIG_ALL, "--model", "servo", "--modes", "24", "--output", sig,
                 "--at", "1,30")
    if e and m:
        for i in range(2):
            close(m["series"][0]["mag_db"][i], e["series"][0]["mag_db"][i], 0, 1e-3,
                  what=f"bode {sig}: servo (24 modes) against exact, dB")
bad(["bode", "--output", "nonsense", "--at", "1"], "payload")  # the list names them
# the voltage plant: its input is the armature voltage, in every format
dv = run_json("model", "--model", "open-voltage", "--modes", "2")
check(dv is not None and dv.get("input") == "voltage", "open-voltage: input voltage")
RIG_ALL = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "ref", "rig",
                       "all.ini")
rc, out, err = run("step", RIG_ALL, "--model", "open-voltage", "--modes", "2", "--time", "0.05",
                   "--dt", "0.01", "--format", "csv")
check(rc == 0 and out.startswith("t,voltage_in,"), f"open-voltage step CSV: {err.strip()}")
bad(["step", "--model", "open-voltage,servo", "--time", "0.05"], "different inputs")
# a torque input with an inductance: refused, naming the key
bad(["model", inductive, "--model", "open-pinned"], "motor.La")

# a shaft without motor-side inertia: M is singular, said with the key
with open(payload) as f:
    text = f.read()
noim = os.path.join(d, "noim.ini")
with open(noim, "w") as f:
    f.write("\n".join("Im = 0.0" if l.startswith("Im =") else l for l in text.splitlines()))
bad(["model", noim, "--model", "case1"], "motor.Im")

finish()
