"""slew info / model / poles end to end: numbers against the mpmath
reference (ref/models.json, gen_models.py), every output format, and every
error path (one stderr line, nothing on stdout, no file left behind)."""
import csv
import io
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from slewtest import bad, check, close, finish, ref, run, run_json, tmpdir  # noqa: E402

EX = os.path.join("..", "examples")
REF = ref("models.json")
SYSTEMS = {s["name"]: s for s in REF["systems"]}


def sysfile(name):
    p = os.path.join(EX, name + ".ini")
    return p if os.path.exists(p) else None


def entry(name, model, modes):
    for m in SYSTEMS[name]["models"]:
        if m["model"] == model and m["modes"] == modes:
            return m
    raise KeyError((name, model, modes))


def close_matrix(got, want, what, rtol=1e-12):
    if not check(len(got) == len(want), f"{what}: {len(got)} rows, want {len(want)}"):
        return
    big = max((abs(x) for row in want for x in (row if isinstance(row, list) else [row])), default=0)
    for i, (g, w) in enumerate(zip(got, want)):
        g = g if isinstance(g, list) else [g]
        w = w if isinstance(w, list) else [w]
        check(len(g) == len(w), f"{what}[{i}]: length")
        worst = max((abs(a - b) - rtol * abs(b) for a, b in zip(g, w)), default=-1)
        check(worst <= rtol * big, f"{what}[{i}]: {g} vs {w}")


# ---- info ----------------------------------------------------------------
for name in ("default", "direct-drive", "geared", "hub-inertia"):
    args = ["info"] + ([sysfile(name)] if name != "default" else [])
    j = run_json(*args)
    if j:
        d = SYSTEMS[name]["derived"]
        for k in ("k", "b_v", "J", "I_b", "ratio", "hub_inertia_nd", "damping_nd", "tau0"):
            close(j[k], d[k], 1e-14, what=f"info {name} {k}")
        check(j["case"] == d["case"], f"info {name} case {j['case']} vs {d['case']}")
rc, out, err = run("info")
check(rc == 0 and "servo stiffness" in out and "N m/rad" in out, "info table has units")
rc, out, err = run("info", "--format", "csv")
rows = list(csv.DictReader(io.StringIO(out)))
check(rc == 0 and rows and set(rows[0]) == {"quantity", "value", "unit"}, "info csv header")
vals = {r["quantity"]: float(r["value"]) for r in rows}
close(vals.get("ratio"), 1.0, 1e-15, what="info csv ratio")

# ---- model ---------------------------------------------------------------
EXPORTED = {"M": "M", "Dmp": "D", "K": "K", "F": "B",
            "A": "A", "B": "Bu", "C": "C", "D": "Du"}
for name, model, modes in [("default", "case2", 5), ("geared", "case1", 2),
                           ("hub-inertia", "servo", 5), ("direct-drive", "open-pinned", 2),
                           ("default", "case3", 5), ("direct-drive", "open-clamped", 5)]:
    args = ["model"] + ([sysfile(name)] if name != "default" else []) + \
        ["--model", model, "--modes", modes]
    j = run_json(*args)
    if not j:
        continue
    e = entry(name, model, modes)
    check(j["model"] == model and j["modes"] == modes, f"model {model} echo")
    # Exported names (state space A, B, C, D as control tools spell it;
    # second-order M, Dmp, K, F) -> the reference's struct names.
    for key, ref_key in EXPORTED.items():
        close_matrix(j.get(key, []), e[ref_key], f"{name} {model} {key}")
    check(not {"Bu", "Du"} & set(j), f"{name} {model}: no old names Bu, Du")
    check(j["outputs"] == ["hub_angle", "tip_deflection", "tip_angle", "voltage", "current", "torque",
                           "root_angle", "root_moment", "strain", "tip_acceleration",
                           "payload_position"],
          "outputs names")
    check(len(j["states"]) == len(j["A"]) and j["states"][-1].endswith("_dot"), "states names")

# auto resolves to the paper's case
j = run_json("model", "--modes", 2)
check(j and j["model"] == "case2", "auto on the default system is case2")
j = run_json("model", sysfile("geared"), "--model", "auto", "--modes", 2)
check(j and j["model"] == "case1", "auto on the geared system is case1")

# csv: long format with names; table: labelled
rc, out, err = run("model", "--model", "case3", "--modes", 3, "--format", "csv")
rows = list(csv.DictReader(io.StringIO(out)))
check(rc == 0 and rows and list(rows[0]) == ["matrix", "row", "col", "value"], "model csv header")
e = entry("default", "case3", 5)
# M of case 3 is diagonal (Eq. 31a); the first entry is I_b + J
m00 = [float(r["value"]) for r in rows if r["matrix"] == "M" and r["row"] == "theta" and r["col"] == "theta"]
close(m00[0] if m00 else None, e["M"][0][0], 1e-15, what="csv M[theta][theta]")
check(any(r["row"] == "q2" for r in rows), "case3 states start at q2")
rc, out, err = run("model")
check(rc == 0 and "theta_dot" in out and "hub_angle" in out, "model table")

# -o writes the file atomically, nothing on stdout
d = tmpdir()
target = os.path.join(d, "m.json")
rc, out, err = run("model", "--format", "json", "-o", target)
check(rc == 0 and out == "" and os.path.exists(target), "model -o file")
with open(target) as f:
    check(json.load(f)["model"] == "case2", "model -o content")
check(not [x for x in os.listdir(d) if ".tmp-" in x], "no temporary left")

# ---- poles ---------------------------------------------------------------
for name, model, modes in [("default", "case2", 5), ("default", "servo", 5),
                           ("geared", "case1", 5), ("hub-inertia", "case2", 2),
                           ("stiff", None, 0), ("direct-drive", "open-clamped", 5)]:
    if model is None:
        continue
    args = ["poles"] + ([sysfile(name)] if name != "default" else []) + \
        ["--model", model, "--modes", modes]
    j = run_json(*args)
    if not j:
        continue
    want = entry(name, model, modes)["poles"]
    check(len(j["poles"]) == len(want), f"poles {name} {model}: count {len(j['poles'])} vs {len(want)}")
    big = max(p["wn"] for p in want)
    for g, w in zip(j["poles"], want):
        for k in ("re", "im", "wn"):
            close(g[k], w[k], 0, atol=1e-10 * w["wn"] + 1e-13 * big, what=f"poles {name} {model} {k}")
        close(g["hz"], w["wn"] / (2 * math.pi), 1e-12, atol=1e-13 * big, what="hz")
        check(g["stable"] == (w["re"] < 0), "stable flag")
    wns = [p["wn"] for p in j["poles"]]
    check(wns == sorted(wns), "poles sorted by wn")

rc, out, err = run("poles", "--format", "csv")
rows = list(csv.DictReader(io.StringIO(out)))
check(rc == 0 and rows and list(rows[0]) == ["re", "im", "wn", "hz", "zeta", "stable"], "poles csv")
rc, out, err = run("poles", "--model", "open-clamped")
check(rc == 0 and "marginal" in out and "f [Hz]" in out, "poles table: units, marginal rigid mode")

# exact: one pole per entry, the counted roots reported
rc, out, err = run("poles", "--model", "exact", "--modes", 4, "--format", "json")
if rc == 0:
    j = json.loads(out)
    check(len(j["poles"]) == 4 and j["model"] == "exact" and "counted" in j, "exact poles json")
else:
    lines = [l for l in err.splitlines() if l.strip()]
    check(rc in (1, 2) and len(lines) == 1 and out == "", f"exact unavailable: one line: {err!r}")

# plot
png = os.path.join(d, "poles.png")
rc, out, err = run("poles", "--plot", png, "-o", os.path.join(d, "p.txt"))
check(rc == 0 and os.path.getsize(png) > 1000, f"poles --plot: {err}")

# ---- errors --------------------------------------------------------------
bsdir = os.path.join("ref", "bad_systems")
with open(os.path.join(bsdir, "expected.json")) as f:
    expected = json.load(f)
for fname, e in sorted(expected.items()):
    path = os.path.join(bsdir, fname)
    prefix = f"{path}:{e['line']}:" if e["line"] else f"{path}:"
    for cmd in ("info", "model", "poles"):
        bad([cmd, path], prefix, f"{cmd} {fname}")
        rc, out, err = run(cmd, path)
        check(e["where"] in err and e["needle"] in err, f"{cmd} {fname}: {err!r}")
for cmd in ("info", "model", "poles"):
    bad([cmd, "no-such-system.ini"], "cannot open")
    bad([cmd, "/dev/zero"], "line too long")
    bad([cmd, "ref"], "read error")
    bad([cmd, "--bogus"], "unknown option")
    bad([cmd, "--format"], "needs a value")
    bad([cmd, "--format", "xml"], "unknown format")
    bad([cmd, sysfile("geared"), sysfile("direct-drive")], "more than one SYSTEM")
    bad([cmd, "-o", os.path.join(d, "no", "such", "dir", "x")], "cannot write")
    bad([cmd, "-o", d], "directory")
    rc, out, err = run(cmd, "--help")
    check(rc == 0 and out.startswith("usage: slew " + cmd) and err == "", f"{cmd} --help")
for cmd in ("model", "poles"):
    bad([cmd, "--model", "case4"], "unknown model")
    bad([cmd, "--modes", "0"], "outside the allowed range")
    bad([cmd, "--modes", "-3"], "must not be negative")
    bad([cmd, "--modes", "2.5"], "not a whole number")
    bad([cmd, "--modes", "abc"], "not a whole number")
    bad([cmd, "--modes", "100000000000000000000000"], "outside the allowed range")
    bad([cmd, "--modes", "401"], "outside the allowed range")
    bad([cmd, "--modes", ""], "empty value")
bad(["info", "--plot", "x.png"], "unknown option")
bad(["poles", "--plot", os.path.join(d, "x.pdf")], "must end in .svg or .png")
# a figure that cannot be written: the one line, and no data on stdout (the
# figure is drawn before the data is written, as for every --plot)
for cmd in (["poles"], ["locus", "--param", "Kp", "--from", "1", "--to", "10"], ["shape"]):
    bad(cmd + ["--plot", os.path.join(d, "nodir", "p.svg")], "cannot write")
bad(["model", "--format", "mat"], "give -o FILE")
bad(["model", "--format", "mat", "-o", "-"], "give -o FILE")
bad(["model", "--format", "mat", "-o", os.path.join(d, "nodir", "m.mat")], "cannot write")
bad(["poles", "--format", "mat"], "unknown format")

# A singular M (Eq. 30): no servo stiffness, no motor or hub inertia.
sing = os.path.join(d, "singular.ini")
with open(sing, "w") as f:
    f.write("[beam]\nlength = 1\nEI = 7.875\nrho = 0.405\n[motor]\nKt = 0.1\nKb = 0.1\n"
            "Ra = 2\nIm = 0\n[servo]\nKp = 0\n")
for cmd in ("model", "poles"):
    bad([cmd, sing, "--model", "case2"], "M is singular or badly conditioned")
    rc, out, err = run(cmd, sing, "--model", "case2")
    check("use case3 or servo" in err, f"{cmd} singular hint: {err!r}")
    rc, out, err = run(cmd, sing, "--model", "case3", "--format", "json")
    check(rc == 0, f"{cmd} case3 on the singular system works: {err!r}")
# Absurdly stiff servo: the case models refuse, servo works.
stiff = os.path.join(d, "stiff.ini")
with open(stiff, "w") as f:
    f.write("[beam]\nlength = 1\nEI = 7.875\nrho = 0.405\n[motor]\nKt = 0.1\nKb = 0.1\n"
            "Ra = 2\nIm = 1e-4\n[servo]\nKp = 1e150\n")
for cmd in ("model", "poles"):
    for model in ("case1", "case2", "case3", "auto"):
        bad([cmd, stiff, "--model", model], "use servo or exact")
    rc, out, err = run(cmd, stiff, "--model", "servo", "--format", "json")
    check(rc == 0, f"{cmd} servo on a very stiff servo: {err!r}")
check(not [x for x in os.listdir(d) if ".tmp-" in x], "no temporary left after errors")

finish()
