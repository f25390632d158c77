"""End-to-end tests of `slew eigen` and `slew modes` with a tip payload
(--tip-mass, --tip-inertia, --tip-offset, and a SYSTEM file's [payload]):
roots and modal quantities from the CLI's JSON against the mpmath references
of tests/ref/gen_eigen_payload.py, and bad values (one stderr line, exit 2,
nothing on stdout)."""
import os

from slewtest import bad, check, close, finish, ref, run_json, tmpdir

PAY = ref("eigen_payload.json")


def args(c):
    a = ["--bc", c["bc"]]
    if c["bc"] == "spring":
        a += ["--ratio", repr(c["ratio"]), "--hub-inertia", repr(c["hub_inertia"])]
    return a + ["--tip-mass", repr(c["tip_mass"]), "--tip-inertia", repr(c["tip_inertia"]),
                "--tip-offset", repr(c["tip_offset"])]


for c in PAY["cases"]:
    n = len(c["beta"])
    out = run_json("eigen", *args(c), "--modes", n)
    if out is None:
        continue
    what = f"eigen {' '.join(args(c))}"
    for i, m in enumerate(out["modes"]):
        want = c["beta"][i]
        if want == 0:
            check(m["beta"] == 0, f"{what}: rigid mode beta {m['beta']}")
        else:
            close(m["beta"], want, 1e-13, 0, f"{what} beta_{i + 1}")
        scale = 1 + want
        for key in ("slope0", "tip", "inertia"):
            close(m[key], c[key][i], 1e-12, 1e-12 * scale, f"{what} {key}_{i + 1}")

# The duality: the cantilever with tip mass MU and the spring kappa = 1/MU.
for d in PAY["duality"]:
    a = run_json("eigen", "--bc", "clamped", "--tip-mass", repr(d["tip_mass"]), "--modes", 10)
    b = run_json("eigen", "--bc", "spring", "--ratio", repr(d["ratio"]), "--modes", 10)
    if a and b:
        for x, y, w in zip(a["modes"], b["modes"], d["beta"]):
            close(x["beta"], w, 1e-13, 0, f"duality MU={d['tip_mass']} cantilever")
            close(y["beta"], w, 1e-13, 0, f"duality kappa={d['ratio']} spring")

# A SYSTEM file's payload reaches eigen and modes: the default beam (rho L =
# 0.405 kg) with m = 0.405 kg, J_p = 0.00405 kg m^2 and c = 0.1 m is MU = 1,
# IOTA = 0.01, C = 0.1 on a spring kL/EI = 1 (j = Im / (rho L^3)).
d = tmpdir()
path = os.path.join(d, "payload.ini")
with open(os.path.join(os.path.dirname(__file__), "..", "..", "examples", "default.ini")) as f:
    text = f.read()
with open(path, "w") as f:
    f.write(text + "\n[payload]\nmass = 0.405\ninertia = 0.00405\noffset = 0.1\n")
sysout = run_json("eigen", path, "--modes", 5)
direct = run_json("eigen", "--bc", "spring", "--ratio", "1", "--hub-inertia", repr(1e-4 / 0.405),
                  "--tip-mass", "1", "--tip-inertia", "0.01", "--tip-offset", "0.1", "--modes", 5)
if sysout and direct:
    for x, y in zip(sysout["modes"], direct["modes"]):
        close(x["beta"], y["beta"], 1e-14, 0, "eigen SYSTEM with [payload] beta")
        close(x["tip"], y["tip"], 1e-12, 1e-14, "eigen SYSTEM with [payload] tip")
modes = run_json("modes", "--bc", "clamped", "--tip-mass", "1", "--modes", 2, "--points", 11)
if modes:
    close(modes["modes"][0]["beta"], 1.2479174096064694, 1e-14, 0, "modes --tip-mass beta_1")

# Bad values: one line, exit 2.
bad(["eigen", "--tip-mass", "-1"], "--tip-mass")
bad(["eigen", "--tip-inertia", "nan"], "--tip-inertia")
bad(["eigen", "--tip-offset", "-1"], "--tip-offset")
bad(["eigen", "--tip-offset", "11"], "--tip-offset")
bad(["eigen", "--tip-mass", "2e12"], "--tip-mass")
bad(["eigen", "--ratio", "1e-299", "--tip-mass", "1e12", "--tip-offset", "5"], "--ratio")
bad(["eigen", path, "--tip-mass", "1"], "SYSTEM")
bad(["modes", "--tip-mass", "x"], "--tip-mass")
finish()
