"""End-to-end tests of `slew locus`: the JSON of the issue, branches equal
to `slew poles --model exact` at a value, the plot, bad input."""
import os

from slewtest import bad, check, close, finish, run, run_json, tmpdir

TMP = tmpdir()
d = run_json("locus", "--param", "Kp", "--from", "10", "--to", "400", "--points", "12",
             "--modes", "3", "--model", "exact,servo")
if d:
    check(d["param"] == "Kp" and len(d["values"]) >= 12, "locus JSON param and values")
    check([m["model"] for m in d["models"]] == ["exact", "servo"], "locus models")
    ex = d["models"][0]["poles"]
    check(len(ex) == len(d["values"]), "one inner list per value")
    check(all(p["im"] >= 0 for row in ex for p in row), "upper half plane")
    check(d["unstable"] is None and d["best"]["zeta"] > 0, "stable; best damping")
    # the last value's branches are the exact poles there
    sysf = os.path.join(TMP, "kp.ini")
    with open(sysf, "w") as f:
        f.write("[beam]\nlength = 1.0\nEI = 7.875\nrho = 0.405\n[motor]\nKt = 0.1\n"
                "Kb = 0.1\nRa = 2.0\nIm = 1e-4\ncv = 1e-4\n[servo]\n"
                f"Kp = {d['values'][-1]!r}\n")
    p = run_json("poles", sysf, "--model", "exact", "--modes", "3")
    if p:
        got = sorted((complex(q["re"], q["im"]) for q in ex[-1]), key=abs)
        want = sorted((complex(q["re"], q["im"]) for q in p["poles"]), key=abs)
        for g, w in zip(got, want):
            check(abs(g - w) <= 1e-12 * abs(w), f"locus branch {g} = exact pole {w}")
d = run_json("locus", "--param", "Kv", "--from", "-1", "--to", "1", "--points", "9",
             "--modes", "2")
if d:
    check(d["unstable"] is not None and d["unstable"]["from"] == -1, "negative Kv: unstable")
    close(d["unstable"]["to"], -0.102, 1e-9, what="instability boundary: b_v = 0")
png = os.path.join(TMP, "l.png")
rc, out, err = run("locus", "--param", "ratio", "--from", "0.1", "--to", "100",
                   "--points", "10", "--modes", "3", "--plot", png)
check(rc == 0 and os.path.getsize(png) > 1000, f"locus --plot: {err.strip()}")
check("# slew locus: ratio" in out, "locus table head")
bad(["locus", "--from", "1", "--to", "2"], "--param")
bad(["locus", "--param", "Kq", "--from", "1", "--to", "2"], "Kp, Kv or ratio")
bad(["locus", "--param", "Kp", "--from", "2", "--to", "1"], "below")
bad(["locus", "--param", "Kp", "--from", "-1", "--to", "1"], ">= 0")
bad(["locus", "--param", "Kp", "--from", "1", "--to", "2", "--model", "open-pinned"],
    "open loop")
finish()
