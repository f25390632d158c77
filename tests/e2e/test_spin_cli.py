"""`slew poles --spin RATE` (docs/physics.md §19): the poles of a truncated
model linearized about a steady slew, with the centripetal stiffening
K + RATE^2 G, against the spinning slewing beam solved directly at 40 digits
(ref/spin.json "hubs", tests/ref/gen_spin.py): the undamped servo loop on
its own hub, bare and with a payload, at several rates; what is refused
says so in one line."""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from slewtest import bad, check, close, finish, ref, run_json, tmpdir  # noqa: E402

# The embedded default system's beam, motor and gear (README); the hub of
# each reference entry through Kp, Im and [hub] inertia; no damper.
L, EI, RHO, KT, RA, NG = 1.0, 7.875, 0.405, 0.1, 2.0, 1.0
TAU0 = L * L * math.sqrt(RHO / EI)
d = tmpdir()


def system_file(i, h):
    rl3 = RHO * L ** 3
    path = os.path.join(d, f"hub{i}.ini")
    with open(path, "w") as f:
        f.write(f"[beam]\nlength = {L!r}\nEI = {EI!r}\nrho = {RHO!r}\n"
                f"[motor]\nKt = {KT!r}\nKb = 0\nRa = {RA!r}\n"
                f"Im = {h['j_motor'] * rl3 / NG ** 2!r}\ncv = 0\n"
                f"[gear]\nratio = {NG!r}\n[hub]\ninertia = {h['j_hub'] * rl3!r}\n"
                f"[servo]\nKp = {h['kappa'] * RA * EI / (L * NG * KT)!r}\nKv = 0\n"
                f"[shaft]\nstiffness = {h['shaft'] * EI / L!r}\n"
                f"[payload]\nmass = {h['tip_mass'] * RHO * L!r}\n"
                f"inertia = {h['tip_inertia'] * RHO * L ** 3!r}\n"
                f"offset = {h['tip_offset'] * L!r}\n")
    return path


hubs = [h for h in ref("spin.json")["hubs"] if h["model"] == "servo"]
check(len(hubs) >= 2, "reference servo hubs present")
for i, h in enumerate(hubs):
    path = system_file(i, h)
    for W, om in zip(h["rates"], h["omega1"]):
        j = run_json("poles", path, "--model", "servo", "--modes", 32,
                     "--spin", repr(W / TAU0))
        if not j:
            continue
        if W != 0:
            close(j["spin_rate"], W / TAU0, 1e-15, what=f"hub {i} spin_rate")
        else:
            check("spin_rate" not in j, f"hub {i}: no spin_rate at rest")
        close(j["poles"][0]["wn"] * TAU0, float(om), 1e-8,
              what=f"hub {i} first pole at W = {W}")

bad(["poles", "--model", "exact", "--spin", "1"], "--spin")
bad(["poles", "--spin", "fast"], "--spin")
bad(["poles", "--spin", "inf"], "--spin")
finish()
