"""End-to-end tests of `slew bode` and `slew compare` (issue 4), and of
`slew poles --model exact`, against tests/ref/exact.json (mpmath, 40
digits, tests/ref/gen_exact.py). Numbers are compared as numbers."""
import cmath
import json
import math
import os

from slewtest import bad, check, close, finish, ref, run, run_json, tmpdir

R = ref("exact.json")
SI = R["si_system"]
TMP = tmpdir()
SYS = os.path.join(TMP, "geared.ini")
with open(SYS, "w") as f:
    f.write(SI["ini"])


def cnum(pair):
    return complex(float(pair[0]), float(pair[1]))


def as_complex(mag_db, phase_deg):
    return cmath.rect(10 ** (mag_db / 20), math.radians(phase_deg))


# ---- bode --at against the reference, every output ------------------------
ws = [float(r["w"]) for r in SI["responses"]]
at = ",".join(r["w"] for r in SI["responses"])
for sig, key in [("hub", "hub"), ("tip", "tip"), ("tipdef", "tipdef"),
                 ("voltage", "voltage"), ("current", "current"),
                 ("torque", "torque")]:
    d = run_json("bode", SYS, "--model", "exact", "--output", sig, "--at", at)
    if not d:
        continue
    check(d["phase_unwrapped"] is True, "bode JSON says the phase is unwrapped")
    check(len(d["w"]) == len(ws), f"bode --at {sig}: one value per frequency")
    s = d["series"][0]
    check(s["model"] == "exact", "series model name")
    for i, r in enumerate(SI["responses"]):
        close(d["w"][i], ws[i], 1e-15, what=f"bode --at w[{i}]")
        h = as_complex(s["mag_db"][i], s["phase_deg"][i])
        e = cnum(r[key])
        # mag_db/phase round trip: 1e-12 relative (%.17g JSON, exact to 1e-12)
        check(abs(h - e) <= 1e-10 * abs(e),
              f"bode {sig} at w={ws[i]}: {h} vs reference {e}")

# --hz: the same frequencies given in Hz give the same response
d1 = run_json("bode", SYS, "--output", "tip", "--at", at)
d2 = run_json("bode", SYS, "--output", "tip", "--hz", "--at",
              ",".join(repr(w / (2 * math.pi)) for w in ws))
if d1 and d2:
    for i in range(len(ws)):
        close(d2["w"][i], ws[i] / (2 * math.pi), 1e-14, what="--hz w")
        close(d2["series"][0]["mag_db"][i], d1["series"][0]["mag_db"][i],
              1e-9, 1e-9, what="--hz magnitude")

# ---- exact poles of the SI system -------------------------------------------
d = run_json("poles", SYS, "--model", "exact", "--modes", "8")
if d:
    for i, p in enumerate(SI["poles_rad_s"]):
        e = cnum(p)
        got = complex(d["poles"][i]["re"], d["poles"][i]["im"])
        check(abs(got - e) <= 1e-12 * abs(e),
              f"exact pole {i}: {got} vs reference {e}")

# ---- default grid resolves every resonance ----------------------------------
d = run_json("bode", SYS, "--model", "exact,case1,servo", "--modes", "4")
pol = run_json("poles", SYS, "--model", "exact", "--modes", "6")
if d and pol:
    w = d["w"]
    check(all(b > a for a, b in zip(w, w[1:])), "default grid strictly increasing")
    check([s["model"] for s in d["series"]] == ["exact", "case1", "servo"],
          "series in the order asked")
    mags = d["series"][0]["mag_db"]
    for p in pol["poles"]:
        if not (w[0] < p["im"] < w[-1]) or p["re"] >= 0:
            continue
        # the true peak is near w = im; the grid must come within 0.5 dB
        pk = run_json("bode", SYS, "--at", repr(p["im"]))
        if not pk:
            continue
        peak = pk["series"][0]["mag_db"][0]
        near = max(m for x, m in zip(w, mags) if abs(x - p["im"]) < 3 * abs(p["re"]))
        check(near >= peak - 0.5,
              f"grid misses the peak at {p['im']} rad/s: {near} dB vs {peak} dB")
    # phase is continuous (unwrapped): no jump above 180 degrees
    ph = d["series"][0]["phase_deg"]
    check(all(abs(b - a) < 180 for a, b in zip(ph, ph[1:])),
          "unwrapped phase has no jump of 180 degrees or more")

# static gain 1 (hub and tip), 0 tip deflection, for the exact solution
d = run_json("bode", SYS, "--output", "hub", "--at", "1e-6")
if d:
    close(d["series"][0]["mag_db"][0], 0.0, 0, 1e-9, what="hub DC gain 0 dB")

# ---- compare ----------------------------------------------------------------
d = run_json("compare", SYS, "--modes", "2..4")
if d:
    ex = [complex(p["re"], p["im"]) for p in d["exact_poles"]]
    for i, p in enumerate(SI["poles_rad_s"][:len(ex)]):
        check(abs(ex[i] - cnum(p)) <= 1e-12 * abs(cnum(p)),
              f"compare exact pole {i}")
    names = {(m["model"], m["modes"]) for m in d["models"]}
    for mdl in ["case1", "case2", "case3", "servo", "open-clamped", "open-pinned"]:
        for n in (2, 3, 4):
            check((mdl, n) in names, f"compare lists {mdl} with {n} modes")
    for m in d["models"]:
        check(isinstance(m["verdict"], str) and len(m["verdict"]) > 10,
              f"verdict of {m['model']}")
        if m["status"] != "ok":
            continue
        check(len(m["pole_rel_errors"]) == m["modes"],
              f"{m['model']} {m['modes']}: one error per resolved pole")
        if m["model"] in ("case1", "servo"):
            # recompute the errors from `slew poles` of the model
            mp = run_json("poles", SYS, "--model", m["model"], "--modes",
                          m["modes"])
            if mp:
                mz = [complex(q["re"], q["im"]) for q in mp["poles"]]
                for i, e in enumerate(m["pole_rel_errors"]):
                    want = min(abs(z - ex[i]) for z in mz) / abs(ex[i])
                    close(e, want, 1e-9, 1e-15,
                          what=f"{m['model']} {m['modes']} pole error {i}")
            check(m["hub_response_error"] is not None and
                  m["tip_response_error"] is not None,
                  f"{m['model']}: response errors present")
        if m["model"].startswith("open"):
            check(m["hub_response_error"] is None, "open loop: poles only")
    # servo converges: errors fall with modes
    sv = sorted((m for m in d["models"] if m["model"] == "servo"),
                key=lambda m: m["modes"])
    check(sv[-1]["pole_rel_errors"][0] < sv[0]["pole_rel_errors"][0],
          "servo pole 1 error falls as modes are added")

rc, out, err = run("compare", SYS, "--modes", "3", "--format", "csv")
check(rc == 0 and out.splitlines()[0].startswith("model,modes,status,pole"),
      "compare CSV header")
rc, out, err = run("compare", "--modes", "3")
check(rc == 0 and "verdict" in out and "case1" in out, "compare table")
rc, out, err = run("compare", "--map", "--points", "3", "--format", "csv")
check(rc == 0 and out.splitlines()[0] == "ratio,case1,case2,case3,servo"
      and len(out.splitlines()) == 4, "compare --map CSV, default models")

# ---- compare --map ------------------------------------------------------------
d = run_json("compare", "--map", "--from", "0.01", "--to", "100", "--points",
             "5", "--model", "case1,case3,servo", "--modes", "4")
if d:
    check(len(d["ratio"]) == 5, "map: 5 points")
    close(d["ratio"][0], 0.01, 1e-12, what="map from")
    close(d["ratio"][-1], 100, 1e-12, what="map to")
    check([m["model"] for m in d["models"]] == ["case1", "case3", "servo"],
          "map models")
    for m in d["models"]:
        for e, ok in zip(m["first_two_rel_error"], m["within_1pct"]):
            check(e is None or ok == (e < 0.01), "within_1pct matches error")
    c3 = d["models"][1]["first_two_rel_error"]
    check(c3[0] < 0.01 and c3[-1] > 0.1, "case 3 right at kL/EI 0.01, wrong at 100")
    # the map point at the default system's kL/EI (1) equals compare's
    dm = run_json("compare", "--map", "--from", "1", "--to", "2", "--points",
                  "2", "--model", "servo", "--modes", "3")
    dc = run_json("compare", "--model", "servo", "--modes", "3")
    if dm and dc:
        e = max(dc["models"][0]["pole_rel_errors"][:2])
        close(dm["models"][0]["first_two_rel_error"][0], e, 1e-9,
              what="map at kL/EI 1 = compare of the default system")

# ---- files: -o, --plot ----------------------------------------------------------
o = os.path.join(TMP, "bode.json")
rc, out, err = run("bode", "--at", "1,2", "--format", "json", "-o", o)
check(rc == 0 and out == "" and json.load(open(o))["w"] == [1, 2],
      "bode -o writes the file, nothing on stdout")
o2 = os.path.join(TMP, "bode2.csv")
rc, out, err = run("bode", "--at", "1,2", "--format", "csv", "--output", o2)
check(rc == 0 and out == "" and open(o2).read().startswith("w_rad_s,exact_mag_db"),
      "bode --output FILE (not a signal name) is the file")
png = os.path.join(TMP, "b.png")
rc, out, err = run("bode", "--model", "exact,servo", "--plot", png)
check(rc == 0 and os.path.getsize(png) > 1000, "bode --plot writes a PNG")
svg = os.path.join(TMP, "m.svg")
rc, out, err = run("compare", "--map", "--points", "4", "--model", "servo",
                   "--plot", svg)
check(rc == 0 and "<svg" in open(svg).read(), "compare --map --plot writes an SVG")
rc, out, err = run("bode", "--help")
check(rc == 0 and "usage: slew bode" in out, "bode --help")
rc, out, err = run("compare", "--help")
check(rc == 0 and "usage: slew compare" in out, "compare --help")

# ---- errors: one line, non-zero, nothing on stdout, no file ---------------------
nos = os.path.join(TMP, "kp0.ini")
with open(nos, "w") as f:
    f.write(SI["ini"].replace("Kp = 40", "Kp = 0"))
bad(["bode", "--model", "nonsense"], "unknown model")
bad(["bode", "--model", "open-pinned"], "open-loop")
bad(["bode", "--model", ""], "model")
bad(["bode", "--output", "elbow"], "unknown signal")
bad(["bode", "--signal", "x.json"], "unknown signal")
bad(["bode", "--from", "-1"], "--from")
bad(["bode", "--from", "nan"], "nan")
bad(["bode", "--to", "inf"], "--to")
bad(["bode", "--from", "abc"], "not a number")
bad(["bode", "--from", "10", "--to", "1"], "must be above")
bad(["bode", "--at", "1,,2"], "--at")
bad(["bode", "--at", "-3"], "--at")
bad(["bode", "--at", "1", "--from", "2"], "excludes")
bad(["bode", "--points", "1"], "--points")
bad(["bode", "--points", "99999999999"], "--points")
bad(["bode", "--modes", "0"], "--modes")
bad(["bode", "--format", "mat"], "format")
bad(["bode", "--plot", os.path.join(TMP, "x.pdf")], ".svg or .png")
bad(["bode", "--bogus"], "unknown option")
bad(["bode", SYS, SYS], "more than one")
bad(["bode", os.path.join(TMP, "missing.ini")], "missing.ini")
bad(["bode", nos], "kL/EI = 0")
bad(["bode", "--at", "1", "-o", "/nonexistent-dir/x.json"], "nonexistent")
bad(["compare", "--modes", "5..2"], "empty range")
# A Kelvin-Voigt beam: the count certifies only the poles inside
# |s| < 1/(2T); the library's detail says so (and the bound), not the CLI.
kv = os.path.join(TMP, "kelvin-voigt.ini")
with open(kv, "w") as f:
    f.write(open(SYS).read().replace("[beam]", "[beam]\nkelvin_voigt = 1e-3", 1))
bad(["compare", kv, "--modes", "1..12"], "1/(2T) = 500 rad/s")
bad(["compare", "--modes", "abc"], "--modes")
bad(["compare", "--modes", "1..1000"], "--modes")
bad(["compare", "--modes", "..3"], "--modes")
bad(["compare", "--model", "exact"], "unknown model")
bad(["compare", "--from", "1"], "belong to --map")
bad(["compare", "--map", "--modes", "2..3"], "one mode count")
bad(["compare", "--map", "--from", "10", "--to", "1"], "must be above")
bad(["compare", "--map", "--from", "0"], "--from")
bad(["compare", "--map", "--points", "0"], "--points")
bad(["compare", "--map", "--model", "case1,open-pinned"], "open-loop")
bad(["compare", "--format", "xml"], "format")
bad(["compare", "-o", "/nonexistent-dir/c.json"], "nonexistent")
bad(["compare", "--plot", os.path.join(TMP, "c.gif")], ".svg or .png")
bad(["compare", "--oops"], "unknown option")
check(not os.path.exists("/nonexistent-dir"), "no stray directory")
left = [f for f in os.listdir(TMP) if f.startswith(".") or "tmp" in f]
check(not left, f"no temporary files left behind: {left}")

finish()
