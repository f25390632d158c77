"""End-to-end tests of `slew sweep` and `slew sweep-merge`: rows equal the
single-point runs of `slew poles`, identical for every thread count,
sharded runs merged equal the unsharded one, bad input refused in one
line."""
import csv
import json
import os

from slewtest import bad, check, close, finish, run, run_json, tmpdir

TMP = tmpdir()


def sweep(*args):
    rc, out, err = run("sweep", *args)
    check(rc == 0, f"slew sweep {' '.join(args)}: exit {rc}: {err.strip()}")
    return out


def rows(text):
    lines = [l for l in text.splitlines() if not l.startswith("#")]
    return list(csv.DictReader(lines))


# ---- a grid: the rows are the single-point answers ------------------------
out = sweep("--vary", "Kp=10:300:3", "--vary", "hub.inertia=0:0.02:2",
            "--compute", "derived,poles", "--modes", "3")
check(out.startswith("# slew sweep: points=6 first=0 count=6 shard=1/1\n"),
      "sweep CSV head")
rs = rows(out)
check(len(rs) == 6, "six points")
check([r["point"] for r in rs] == [str(i) for i in range(6)], "points in order")
for r in rs[::5]:
    sysf = os.path.join(TMP, "p.ini")
    with open(sysf, "w") as f:
        f.write("[beam]\nlength = 1.0\nEI = 7.875\nrho = 0.405\n"
                "[motor]\nKt = 0.1\nKb = 0.1\nRa = 2.0\nIm = 1e-4\ncv = 1e-4\n"
                f"[hub]\ninertia = {r['hub.inertia']}\n[servo]\nKp = {r['servo.Kp']}\n")
    d = run_json("poles", sysf, "--model", "exact", "--modes", "3")
    if d:
        for i, p in enumerate(d["poles"]):
            close(float(r[f"wn{i + 1}"]), p["wn"], 1e-15, what=f"sweep wn{i + 1}")
            close(float(r[f"zeta{i + 1}"]), p["zeta"], 1e-15, 1e-300,
                  what=f"sweep zeta{i + 1}")
    check(r["status"] == "ok", "status ok")

# ---- Monte Carlo: threads, shards, merge ----------------------------------
mc = ["--monte-carlo", "500", "--dist", "EI=normal(7.875,0.4)",
      "--dist", "payload.mass=uniform(0,0.05)", "--seed", "11",
      "--compute", "poles", "--modes", "2"]
one = sweep(*mc, "--threads", "1")
two = sweep(*mc, "--threads", "2")
check(one == two, "the same rows on 1 and 2 threads")
other = sweep(*mc[:-6], "--seed", "12", "--compute", "poles", "--modes", "2")
check(other != one, "another seed, other points")
files = []
for i in (1, 2, 3):
    f = os.path.join(TMP, f"shard{i}.csv")
    rc, _, err = run("sweep", *mc, "--shard", f"{i}/3", "-o", f)
    check(rc == 0, f"shard {i}: {err.strip()}")
    files.append(f)
merged = os.path.join(TMP, "merged.csv")
rc, _, err = run("sweep-merge", files[2], files[0], files[1], "-o", merged)
check(rc == 0, f"sweep-merge: {err.strip()}")
with open(merged) as f:
    check(f.read() == one, "merged shards = the unsharded run, byte for byte")
bad(["sweep-merge", files[0], files[2]], "missing")
bad(["sweep-merge", files[0], files[0], files[1], files[2]], "twice")
with open(files[1]) as f:
    cut = f.read().splitlines(True)[:-3]
trunc = os.path.join(TMP, "cut.csv")
with open(trunc, "w") as f:
    f.writelines(cut)
bad(["sweep-merge", files[0], trunc, files[2]], "unfinished")

# ---- JSON Lines -------------------------------------------------------------
js = sweep("--vary", "Kp=50:60:2", "--compute", "poles", "--modes", "1",
           "--format", "jsonl").splitlines()
check(len(js) == 3, "jsonl: head and two rows")
head = json.loads(js[0])["sweep"]
check(head["points"] == 2 and head["columns"] == ["servo.Kp", "wn1", "zeta1"],
      "jsonl head")
check(json.loads(js[2])["point"] == 1, "jsonl rows")

# ---- a point that cannot be computed is a row, not a failure ---------------
out = sweep("--vary", "EI=-1:1:3", "--compute", "derived")
rs = rows(out)
check(rs[0]["status"].startswith("system: EI") and rs[0]["k"] == "",
      "an unphysical point: its reason, no numbers")
check(rs[2]["status"] == "ok", "the physical point")

# ---- samples ----------------------------------------------------------------
smp = os.path.join(TMP, "samples.csv")
with open(smp, "w") as f:
    f.write("# two points\nKp,payload.mass\n100,0\n100,0.05\n")
rs = rows(sweep("--samples", smp, "--compute", "poles", "--modes", "1"))
check(len(rs) == 2 and float(rs[1]["wn1"]) < float(rs[0]["wn1"]),
      "samples: a payload lowers the first pole")

# ---- metrics: those of slew step for the same system ------------------------
HUBX = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                    "examples", "hub-inertia.ini")
rs = rows(sweep(HUBX, "--vary", "Kv=4:4:1", "--compute", "metrics", "--modes", "3",
                "--profile", "cycloidal", "--duration", "1.5", "--angle", "0.3"))
d = run_json("step", HUBX, "--modes", "3", "--profile", "cycloidal", "--duration", "1.5",
             "--angle", "0.3")
if d and rs:
    for k in ("rise_time", "settling_time", "overshoot", "peak_tip_deflection",
              "residual_tip_vibration", "peak_voltage", "peak_current"):
        if d["metrics"][k] is None:
            check(rs[0][k] == "", f"sweep metrics {k}: absent as in step")
        else:
            close(float(rs[0][k]), d["metrics"][k], 1e-15, 1e-300, what=f"sweep metrics {k}")

# ---- bad input --------------------------------------------------------------
bad(["sweep", "--vary", "nonsense=1:2:3", "--compute", "poles"], "not a system key")
bad(["sweep", "--vary", "inertia=1:2:3", "--compute", "poles"], "more than one key")
bad(["sweep", "--vary", "Kp=1:2", "--compute", "poles"], "KEY=FROM:TO:N")
bad(["sweep", "--vary", "Kp=1:2:3"], "--compute")
bad(["sweep", "--vary", "Kp=1:2:3", "--compute", "nonsense"], "unknown item")
bad(["sweep", "--vary", "Kp=1:2:3", "--monte-carlo", "3", "--dist", "EI=normal(1,1)",
     "--compute", "poles"], "exactly one")
bad(["sweep", "--monte-carlo", "3", "--dist", "EI=normal(1,-1)", "--compute", "poles"],
    "SD > 0")
bad(["sweep", "--vary", "Kp=1:2:3", "--compute", "poles", "--shard", "4/3"], "I/N")
bad(["sweep", "--vary", "Kp=1:2:100000", "--vary", "EI=1:2:100000", "--compute", "poles"],
    "--shard")
bad(["sweep", "--samples", os.path.join(TMP, "none.csv"), "--compute", "poles"],
    "no such file")

finish()
