"""Bad numbers reaching the numerics (issue 8, section 2): each reproducer
fails with one "slew: ..." line naming the cause, never hangs, never lets
LAPACK print, and never prints inf or NaN. Every run has a timeout: a hang
fails the test instead of stalling the suite."""
import json
import math
import os
import re
import subprocess

from slewtest import SLEW, check, finish, run, tmpdir

BS = os.path.join("ref", "bad_systems")
NONFINITE = re.compile(r"\b(inf|-inf|nan|infinity)\b", re.I)


def run_bounded(*args):
    try:
        return run(*args, timeout=60)
    except subprocess.TimeoutExpired:
        return None


def refused(args, needle, what=None, forbid=()):
    """One stderr line containing needle, exit 1 or 2, nothing on stdout,
    no LAPACK chatter, within the timeout."""
    desc = what or "slew " + " ".join(map(str, args))
    r = run_bounded(*args)
    if not check(r is not None, f"{desc}: timed out (hang)"):
        return
    rc, out, err = r
    lines = [l for l in err.splitlines() if l.strip()]
    check(rc in (1, 2), f"{desc}: exit code {rc}; stderr={err!r}")
    check(len(lines) == 1 and lines[0].startswith("slew: "),
          f"{desc}: expected one 'slew:' line, got {lines!r}")
    check(needle.lower() in err.lower(), f"{desc}: stderr {err!r} lacks {needle!r}")
    check(out == "", f"{desc}: stdout not empty: {out[:200]!r}")
    for word in ("DGEBAL", "illegal value", "was incorrect") + tuple(forbid):
        check(word not in out + err, f"{desc}: output contains {word!r}: {err!r}")


def system(d, name, **changes):
    """examples/default.ini with some keys replaced."""
    with open(os.path.join("..", "examples", "default.ini")) as f:
        text = f.read()
    for key, value in changes.items():
        text, n = re.subn(rf"(?m)^{key} = .*$", f"{key} = {value}", text)
        assert n == 1, key
    path = os.path.join(d, name)
    with open(path, "w") as f:
        f.write(text)
    return path


d = tmpdir()

# A hang: subnormal rho and Ra (a fuzzer's system) spun in dgebal.
hang = os.path.join(BS, "subnormal_rho_Ra.ini")
for args in (["poles", hang, "--modes", "2"], ["poles", hang, "--model", "servo"],
             ["bode", hang, "--points", "3"], ["step", hang], ["compare", hang]):
    refused(args, "rho is a subnormal number")

# EI = 1e308 with Ra = 1e300: NaN in the servo model, LAPACK's XERBLA
# printing; and kL/EI underflowing to 0 read as "Kp = 0 or Kt = 0".
big = os.path.join(BS, "overflow_EI_Ra.ini")
for args in (["poles", big, "--model", "servo"], ["poles", big],
             ["bode", big, "--points", "3"], ["step", big, "--model", "servo"]):
    refused(args, "tau0", forbid=("Kp = 0",))

# cv = 1e308: b = 5.6e307 is finite, but the model's D overflows.
cvbig = system(d, "cvbig.ini", cv="1e308", Kb="2.2250738585072014e-308")
for model in ("servo", "case3", "open-pinned"):
    refused(["poles", cvbig, "--model", model], "inf or NaN")

# kL/EI = 6e-313 (subnormal) though Kp = 157.5.
tiny = os.path.join(BS, "subnormal_ratio.ini")
for args in (["bode", tiny, "--points", "3"], ["poles", tiny, "--model", "exact"],
             ["poles", tiny, "--model", "servo"], ["info", tiny]):
    refused(args, "kL/EI", forbid=("Kp = 0",))

# A 1e-300 s cycloid: "hold_error": inf made invalid JSON.
refused(["step", "--profile", "cycloidal", "--duration", "1e-300", "--format", "json"],
        "--duration")
refused(["step", "--profile", "quintic", "--duration", "1e-90"], "--duration")
r = run_bounded("step", "--profile", "cycloidal", "--duration", "1e-3", "--time", "0.01",
                "--format", "json")
if check(r is not None and r[0] == 0, f"short cycloid runs: {r and r[2]!r}"):
    doc = json.loads(r[1], parse_constant=lambda c: check(False, f"JSON holds {c}"))

# eigen with a 5e-324 m beam: tau0 = 0 s and infinite frequencies.
refused(["eigen", "--length", "4.9e-324", "--EI", "1", "--rho", "1"], "tau0")
refused(["eigen", "--bc", "pinned", "--length", "1e-200", "--EI", "1", "--rho", "1"],
        "tau0")

# Kp = 0 with the servo model: say why, in the user's terms.
kp0 = system(d, "kp0.ini", Kp="0")
for cmd in ("step", "poles", "model"):
    refused([cmd, kp0, "--model", "servo"], "Kp = 0", forbid=("invalid argument",))
refused(["bode", kp0, "--points", "3"], "Kp = 0", forbid=("Kt = 0",))

# tau0 = 1e70 s with the band up to 1e15 rad/s: the hub-zero count
# (1e42) was cast to size_t unchecked (clang's float-cast-overflow).
slow = system(d, "slow.ini", length="1e35", EI="1", rho="1", Kp="1e40")
r = run_bounded("bode", slow, "--to", "1e15", "--points", "3")
check(r is not None and r[0] == 0 and not NONFINITE.search(r[1]) and r[2] == "",
      f"bode on a tau0 = 1e70 s system: {r and r[2]!r}")

# A sweep of extreme values through every command that prints numbers:
# each either succeeds with finite numbers only, or fails with one line.
extremes = {
    "length": ["1e-100", "1e100"], "EI": ["1e-200", "1e250"], "rho": ["1e-250", "1e200"],
    "Kt": ["1e-300", "1e300"], "Kb": ["1e300", "2.2250738585072014e-308"],
    "Ra": ["1e-300", "1e300"], "Im": ["1e-320", "1e200"], "cv": ["1e308"],
    "inertia": ["4.9e-324", "1e100"], "Kp": ["1e-290", "1e308"], "Kv": ["1e300"],
}
commands = [["poles", "--modes", "2"], ["poles", "--model", "servo", "--modes", "2"],
            ["poles", "--model", "open-pinned", "--modes", "2"], ["poles", "--model", "exact"],
            ["bode", "--points", "3", "--modes", "2"], ["info"],
            ["step", "--model", "servo", "--modes", "2", "--format", "json"]]
for key, values in sorted(extremes.items()):
    for value in values:
        path = system(d, f"x_{key}_{value}.ini", **{key: value})
        for c in commands:
            args = [c[0], path] + c[1:]
            desc = f"slew {' '.join(args)} ({key} = {value})"
            r = run_bounded(*args)
            if not check(r is not None, f"{desc}: timed out (hang)"):
                continue
            rc, out, err = r
            lines = [l for l in err.splitlines() if l.strip()]
            check(rc in (0, 1, 2), f"{desc}: exit code {rc}")
            check("DGEBAL" not in out + err and "illegal value" not in out + err,
                  f"{desc}: LAPACK printed: {err[:200]!r}")
            if rc == 0:
                check(not NONFINITE.search(out), f"{desc}: non-finite output")
            else:
                check(len(lines) == 1, f"{desc}: expected one stderr line, got {lines!r}")

finish()
