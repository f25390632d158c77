"""`slew info` echoes the beam's mass rho L, the inertia I_b + J about the
axis and the beam's first clamped-free frequency beta_1^2 / (2 pi tau0) in
Hz, checked here at 30 digits with mpmath from beta_1 of
tests/ref/eigen_roots.json (gen_eigen.py), and warns on values that look
like unit slips - one stderr line each, exit status 0, the field named in
the JSON "warnings"."""
import csv
import io
import json
import os
import sys

import mpmath as mp

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from slewtest import check, close, finish, ref, run, run_json, tmpdir  # noqa: E402

mp.mp.dps = 30
BETA1 = mp.mpf(next(c for c in ref("eigen_roots.json")["cases"]
                    if c["bc"] == "clamped")["roots"][0][1])
check(abs(BETA1 - mp.mpf("1.8751040687119611664")) < mp.mpf("1e-18"),
      f"beta_1 of the reference is 1.87510406871196... ({BETA1})")
d = tmpdir()


def system(name, length, EI, rho, Im="1e-4", ratio="1", hub="0"):
    path = os.path.join(d, name + ".ini")
    with open(path, "w") as f:
        f.write(f"[beam]\nlength = {length}\nEI = {EI}\nrho = {rho}\n"
                f"[motor]\nKt = 0.1\nKb = 0.1\nRa = 2.0\nIm = {Im}\n"
                f"[gear]\nratio = {ratio}\n[hub]\ninertia = {hub}\n"
                "[servo]\nKp = 10\n")
    return path


def expected(length, EI, rho, Im, ratio, hub):
    L, EI, rho = mp.mpf(length), mp.mpf(EI), mp.mpf(rho)
    tau0 = L**2 * mp.sqrt(rho / EI)
    return {"beam_mass": rho * L,
            "rotating_inertia": rho * L**3 / 3 + mp.mpf(Im) * mp.mpf(ratio)**2 + mp.mpf(hub),
            "f1_clamped": BETA1**2 / (2 * mp.pi * tau0)}


# A steel strip 0.42 m x 19 mm x 0.9 mm (rho 7850 kg/m^3 x area = 0.134
# kg/m, EI = 200 GPa x 1.154e-12 m^4), the user's rig; the slips are
# its rho in kg/m^3, its E in GPa and its length in mm.
CASES = [
    # name, (length, EI, rho, Im, ratio, hub), warnings
    ("strip", ("0.42", "0.2309", "0.134", "1e-4", "1", "0"), []),
    ("geared", ("1.0", "7.875", "0.405", "2e-6", "50", "0.003"), []),
    # a steel shim 0.3 m x 20 mm x 0.1 mm: thin, but no slip
    ("thin-shim", ("0.3", "3.333e-4", "0.0157", "1e-6", "1", "0"), []),
    ("rho-volumetric", ("0.42", "0.2309", "7850", "1e-4", "1", "0"), ["rho"]),
    ("E-in-GPa", ("0.42", "2.309e-10", "0.134", "1e-4", "1", "0"), ["EI"]),
    ("length-mm", ("420", "0.2309", "0.134", "1e-4", "1", "0"), ["length"]),
    ("two-slips", ("420", "0.2309", "7850", "1e-4", "1", "0"), ["rho", "length"]),
]
WORDS = {"rho": "a density in kg/m^3?", "EI": "E in GPa?", "length": "in millimetres?"}

for name, params, warns in CASES:
    path = system(name, *params)
    rc, out, err = run("info", path, "--format", "json")
    check(rc == 0, f"{name}: info exits 0 ({rc}, {err.strip()})")
    lines = [l for l in err.splitlines() if l.strip()]
    check(len(lines) == len(warns), f"{name}: {len(warns)} warning lines, got {lines}")
    for w in warns:
        check(any(l.startswith("slew: warning: ") and WORDS[w] in l for l in lines),
              f"{name}: a warning about {w} ({lines})")
    j = json.loads(out) if rc == 0 else {}
    check(j.get("warnings") == warns, f"{name}: JSON warnings {j.get('warnings')} vs {warns}")
    for key, want in expected(*params).items():
        close(j.get(key), float(want), 1e-14, what=f"{name} {key}")

# The default system: f1 = beta_1^2 / (2 pi L^2 sqrt(rho/EI)) = 2.4676 Hz,
# in every format, with no warning.
want = expected("1.0", "7.875", "0.405", "1e-4", "1", "0")
rc, out, err = run("info")
check(rc == 0 and err == "", f"default: no warning ({err!r})")
check("f1_clamped" in out and "Hz" in out and "beam_mass" in out, "info table shows mass and f1")
rc, out, err = run("info", "--format", "csv")
vals = {r["quantity"]: (float(r["value"]), r["unit"]) for r in csv.DictReader(io.StringIO(out))}
close(vals.get("f1_clamped", (None,))[0], float(want["f1_clamped"]), 1e-14, what="csv f1_clamped")
check(vals.get("f1_clamped", (0, ""))[1] == "Hz", "csv f1 unit Hz")
close(vals.get("beam_mass", (None,))[0], 0.405, 1e-15, what="csv beam_mass")
j = run_json("info")
close(j and j["f1_clamped"], float(want["f1_clamped"]), 1e-14, what="json f1_clamped")
check(j and j["warnings"] == [], "default JSON warnings empty")

finish()
