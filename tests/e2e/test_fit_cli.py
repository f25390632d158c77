"""slew fit end to end: the JSON of the issue, the fitted system file (-o),
the time-record fit, the plot, unidentifiable pairs, and one clear line
for every bad input. Data: tests/ref/gen_fit.py (mpmath)."""
import json
import os
import shutil

from slewtest import REF, bad, check, close, finish, run, run_json, tmpdir

CASES = json.load(open(os.path.join(REF, "fit.json")))["cases"]


def case_files(name, data="frf.csv"):
    """The start file and the measurement of a case of ref/fit.json."""
    d = os.path.join(REF, CASES[name]["dir"])
    return os.path.join(d, "start.ini"), os.path.join(d, data)


def free_names(case, spell):
    return [spell.get(k, k) for k in case["free"]]


# --- the JSON of the issue, noise-free recovery with the user's names
SPELL = {"beam.EI": "EI", "servo.Kp": "Kp", "servo.Kv": "Kv",
         "payload.mass": "payload.mass", "hub.inertia": "hub.inertia",
         "shaft.stiffness": "shaft.stiffness",
         "beam.kelvin_voigt": "beam.kelvin_voigt"}
for name in ("base2", "payload3", "shaft4"):
    c = CASES[name]
    start, frf = case_files(name)
    names = free_names(c, SPELL)
    j = run_json("fit", start, "--frf", frf, "--signal", c["signal"],
                 "--free", ",".join(names))
    if j is None:
        continue
    for key in ("params", "stderr", "correlation", "residual_rms",
                "iterations", "converged", "start", "unidentifiable"):
        check(key in j, f"{name}: JSON lacks {key}")
    check(j["converged"] is True, f"{name}: not converged")
    check(j["unidentifiable"] == [], f"{name}: unidentifiable {j['unidentifiable']}")
    check(len(j["correlation"]) == len(names), f"{name}: correlation size")
    for k, n in enumerate(names):
        close(j["params"].get(n), c["truth"][k], 1e-6, what=f"{name} {n}")
        close(j["start"].get(n), c["start"][k], 1e-15, what=f"{name} start {n}")
        check(isinstance(j["stderr"].get(n), float), f"{name}: stderr of {n}")

# --- noise: within 3 standard errors
for seed in (1, 2, 3):
    c = CASES["noise%d" % seed]
    start, frf = case_files("noise%d" % seed)
    j = run_json("fit", start, "--frf", frf, "--signal", "tipdef",
                 "--free", "EI,Kp,Kv")
    if j:
        for k, n in enumerate(("EI", "Kp", "Kv")):
            z = (j["params"][n] - c["truth"][k]) / j["stderr"][n]
            check(abs(z) < 3, f"noise{seed} {n}: {z:.2f} standard errors off")

# --- the table
start, frf = case_files("base2")
rc, out, err = run("fit", start, "--frf", frf, "--free", "EI,Kp")
check(rc == 0 and "converged" in out and "EI" in out and "Correlation" in out,
      f"table: rc {rc}, {out[:300]!r} {err!r}")

# --- -o: the start file with the fitted values, comments kept, and a file
# the rest of slew reads (a second fit from it starts at the solution)
tmp = tmpdir()
start, frf = case_files("payload3")
fitted = os.path.join(tmp, "fitted.ini")
rc, out, err = run("fit", start, "--frf", frf, "--signal", "tip", "--free",
                   "EI,payload.mass,hub.inertia", "-o", fitted)
check(rc == 0 and os.path.exists(fitted), f"-o: rc {rc}, {err!r}")
if os.path.exists(fitted):
    a = open(start).read().splitlines()
    b = open(fitted).read().splitlines()
    check(len(a) == len(b), "-o: the line count changed")
    changed = [(x, y) for x, y in zip(a, b) if x != y]
    check(len(changed) == 3, f"-o: changed lines {changed}")
    check(all(x.split("=")[0] == y.split("=")[0] and
              ("#" in x) == ("#" in y) for x, y in changed),
          f"-o: keys or comments lost: {changed}")
    rc, out, err = run("info", fitted)
    check(rc == 0 and "0.28" in out, f"info of the fitted file: {err!r}")
    j = run_json("fit", fitted, "--frf", frf, "--signal", "tip", "--free",
                 "EI,payload.mass,hub.inertia")
    if j:
        check(j["global_step"] is False and j["iterations"] <= 3,
              f"refit from -o: {j['iterations']} iterations")
        close(j["params"]["EI"], 0.28, 1e-6, what="refit EI")

# -o refused where the fit has an unidentifiable combination
start, frf = case_files("unid_kt_ra")
out_ini = os.path.join(tmp, "unid.ini")
bad(["fit", start, "--frf", frf, "--free", "Kt,Ra", "-o", out_ini],
    "unidentifiable")
check(not os.path.exists(out_ini), "-o written despite an unidentifiable fit")
j = run_json("fit", start, "--frf", frf, "--free", "Kt,Ra")
if j:
    check(len(j["unidentifiable"]) == 1 and j["stderr"]["Kt"] is None and
          j["stderr"]["Ra"] is None, f"Kt, Ra: {j['unidentifiable']}")
    comb = j["unidentifiable"][0]["combination"] if j["unidentifiable"] else {}
    close(comb.get("Kt"), comb.get("Ra"), 1e-3, what="Kt^a Ra^a")
start, frf = case_files("unid_ei_rho")
j = run_json("fit", start, "--frf", frf, "--signal", "tipdef", "--free",
             "EI,rho")
if j:
    check(len(j["unidentifiable"]) == 1 and abs(j["correlation"][0][1]) > 0.999,
          f"EI, rho: {j['unidentifiable']}, {j['correlation']}")

# an output naming the start file or the data is refused
start, frf = case_files("base2")
copy = os.path.join(tmp, "start.ini")
shutil.copy(start, copy)
bad(["fit", copy, "--frf", frf, "--free", "EI", "-o", copy], "start.ini")
bad(["fit", copy, "--frf", frf, "--free", "EI", "-o", frf], "frf.csv")

# --- the free-decay record: EI and the Kelvin-Voigt damping
c = CASES["decay"]
start, resp = case_files("decay", "response.csv")
j = run_json("fit", start, "--response", resp, "--signal", "tipdef",
             "--free", "EI,kelvin_voigt")
if j:
    close(j["params"]["EI"], c["truth"][0], 1e-9, what="decay EI")
    close(j["params"]["kelvin_voigt"], c["truth"][1], 1e-9, what="decay T")
    check(j["domain"] == "time", "decay: domain")

# --- the plot
if shutil.which("gnuplot"):
    start, frf = case_files("base2")
    svg = os.path.join(tmp, "fit.svg")
    rc, out, err = run("fit", start, "--frf", frf, "--free", "EI,Kp",
                       "--plot", svg)
    check(rc == 0 and os.path.getsize(svg) > 1000, f"--plot: rc {rc} {err!r}")
    start, resp = case_files("decay", "response.csv")
    svg = os.path.join(tmp, "decay.svg")
    rc, out, err = run("fit", start, "--response", resp, "--signal", "tipdef",
                       "--free", "EI,kelvin_voigt", "--plot", svg)
    check(rc == 0 and os.path.getsize(svg) > 1000,
          f"--plot of a time fit: rc {rc} {err!r}")

# --- bad input: one line each, naming file, line and column
BAD = {
    "nohdr.csv": ("1,2,3\n4,5,6\n", "nohdr.csv:1: missing header"),
    "nonnum.csv": ("w,re,im\n1,2,3\n2,x1,3\n", "nonnum.csv:3: column 2 (re)"),
    "nan.csv": ("w,re,im\n1,2,3\n2,1,nan\n", "nan.csv:3: column 3 (im): 'nan' "
                "is not a finite number"),
    "unsorted.csv": ("w,re,im\n1,2,3\n3,1,1\n2,1,1\n", "unsorted.csv:4: column "
                     "1 (w)"),
    "dup.csv": ("f_hz,mag_db,phase_deg\n1,2,3\n1,2,3\n", "dup.csv:3: column 1 "
                "(f_hz): 1 repeats"),
    "single.csv": ("w,re,im\n1,2,3\n", "single.csv:2: only one data row"),
}
start, _ = case_files("base2")
for fn, (text, needle) in BAD.items():
    p = os.path.join(tmp, fn)
    with open(p, "w") as f:
        f.write(text)
    bad(["fit", start, "--frf", p, "--free", "EI"], needle)
p = os.path.join(tmp, "t.csv")
with open(p, "w") as f:
    f.write("t,tipdef\n0,1\n0.1,x\n")
bad(["fit", start, "--response", p, "--free", "EI"], "t.csv:3: column 2 (tipdef)")
_, frf = case_files("base2")
bad(["fit", start, "--free", "EI"], "--frf")
bad(["fit", start, "--frf", frf], "--free")
bad(["fit", "--frf", frf, "--free", "EI"], "START.ini")
bad(["fit", start, "--frf", frf, "--response", frf, "--free", "EI"], "one of")
bad(["fit", start, "--frf", frf, "--free", "EX"], "EX")
bad(["fit", start, "--frf", frf, "--free", "inertia"], "inertia")
bad(["fit", start, "--frf", frf, "--free", "EI,EI"], "twice")
bad(["fit", start, "--frf", frf, "--free", "modal_damping"], "exact model")
bad(["fit", start, "--frf", frf, "--free", "La"], "positive start")
bad(["fit", start, "--frf", frf, "--free", "EI", "--signal", "foo"], "foo")
bad(["fit", start, "--frf", frf, "--free", "EI", "--weights", "foo"], "foo")
bad(["fit", start, "--frf", frf, "--free", "EI", "--format", "csv"], "csv")
bad(["fit", start, "--frf", frf, "--free", "EI", "--plot",
     os.path.join(tmp, "x.pdf")], "x.pdf")
bad(["fit", start, "--frf", os.path.join(tmp, "missing.csv"), "--free", "EI"],
    "missing.csv")
# --- the report: the measurement overlaid, the fitted values beside the
# nominal ones
start, frf = case_files("payload3")
rep = os.path.join(tmp, "report")
rc, out, err = run("report", start, "--measured", frf, "--measured-signal",
                   "tip", "--fit", "EI,payload.mass,hub.inertia", "-o", rep)
check(rc == 0, f"report --measured: rc {rc}, {err!r}")
if rc == 0:
    md = open(os.path.join(rep, "report.md")).read()
    sec = md[md.find("### Measured response"):]
    check("### Measured response" in md and "| `EI` | 0.364 | 0.28 |" in sec
          and "| `payload.mass` | 0.021 | 0.03 |" in sec,
          f"report: the measured section: {sec[:600]!r}")
bad(["report", start, "--measured", os.path.join(tmp, "nan.csv"), "-o", rep],
    "nan.csv:3: column 3 (im)")
bad(["report", start, "--fit", "EI", "-o", rep], "--measured")
shutil.rmtree(tmp)
finish()
