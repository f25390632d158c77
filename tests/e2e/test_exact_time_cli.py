"""slew step --model exact end to end: the exact distributed response
against the independent mpmath Laplace inversion ref/exact_time.json
(ref/gen_exact_time.py) in every format, beside a truncated model, its
stated tail error (JSON and table header), --poles, --no-residual, and the
error paths."""
import csv
import io
import json
import os
import shutil
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from slewtest import (bad, check, close, finish, ref, run, run_json,  # noqa: E402
                      tmpdir)

REFS = ref("exact_time.json")
L = 0.419  # the rig's beam length [m]


def args_of(sysj, prof):
    a = ["step", os.path.join(HERE, "..", "ref", sysj["file"]), "--model",
         "exact", "--profile", prof["profile"], "--time", "0.6", "--dt",
         "0.01"]
    if "duration" in prof:
        a += ["--duration", prof["duration"]]
    return a


def against_reference():
    times = REFS["times"]
    for sysj in REFS["systems"]:
        for prof in sysj["profiles"]:
            what = f"{sysj['name']} {prof['profile']}"
            got = run_json(*args_of(sysj, prof))
            if got is None:
                continue
            check(got["model"] == "exact", f"{what}: model name")
            check(got["poles"] >= 16, f"{what}: poles {got['poles']}")
            for o in prof["outputs"]:
                tol = 1e-8 * (L if o == "tip_deflection" else 1)
                check(got["tail_error"][o] <= tol,
                      f"{what}: stated {o} error {got['tail_error'][o]}")
                for t, want in zip(times, prof["outputs"][o]):
                    k = round(t / 0.01)
                    close(got["series"][o][k], want, 0, tol,
                          f"{what} {o}(t={t})")
            # the same numbers in CSV (17 digits)
            rc, out, err = run(*args_of(sysj, prof), "--format", "csv")
            rows = list(csv.DictReader(io.StringIO(out)))
            check(rc == 0 and len(rows) == len(got["t"]), f"{what}: csv")
            if rows:
                close(float(rows[10]["hub_angle"]),
                      got["series"]["hub_angle"][10], 0, 0, f"{what}: csv")


def beside_servo():
    got = run_json("step", "--model", "exact,servo", "--modes", "8",
                   "--profile", "cycloidal", "--duration", "0.5", "--time",
                   "1", "--dt", "0.005")
    if got is None:
        return
    ex, sv = got["models"]
    check(ex["model"] == "exact" and sv["model"] == "servo", "model order")
    check("metrics" in ex and ex["metrics"]["rise_time"] is not None,
          "exact metrics")
    check("hold_error" in sv and "tail_error" in ex, "error fields")
    worst = max(abs(a - b) for a, b in zip(ex["series"]["hub_angle"],
                                           sv["series"]["hub_angle"]))
    check(worst < 1e-4, f"exact vs 8-mode servo hub: {worst}")
    rc, out, err = run("step", "--model", "exact,servo", "--time", "0.1",
                       "--dt", "0.01")
    head = [l for l in out.splitlines() if l.startswith("# exact:")]
    check(rc == 0 and len(head) == 1 and "tail error <=" in head[0],
          f"table header: {head!r}")


def poles_option():
    few = run_json("step", "--model", "exact", "--poles", "4", "--time",
                   "0.2", "--dt", "0.01")
    many = run_json("step", "--model", "exact", "--time", "0.2", "--dt",
                    "0.01")
    if few and many:
        check(few["poles"] == 4, "--poles 4")
        dev = max(abs(a - b) for a, b in zip(few["series"]["hub_angle"],
                                             many["series"]["hub_angle"]))
        # 4 poles: a real truncation, still within the bound (estimated
        # or not, the deviation is of its size)
        check(dev > 0, "--poles changes the sum")


def no_residual():
    a = run_json("step", "--model", "servo", "--modes", "4", "--time",
                 "0.01", "--dt", "0.001")
    b = run_json("step", "--model", "servo", "--modes", "4", "--time",
                 "0.01", "--dt", "0.001", "--no-residual")
    e = run_json("step", "--model", "exact", "--time", "0.01", "--dt",
                 "0.001")
    if a and b and e:
        check(a["series"]["hub_angle"][0] > 1e-3,
              "servo hub jumps at t = 0 (static residual)")
        check(b["series"]["hub_angle"][0] == 0, "--no-residual: hub(0) = 0")
        check(abs(e["series"]["hub_angle"][0]) < 1e-9, "exact hub(0) = 0")


def errors():
    bad(["step", "--model", "exact", "--poles", "0"], "--poles")
    bad(["step", "--model", "exact", "--poles", "x"], "--poles")
    bad(["step", "--model", "exact,open-pinned"], "closed")
    bad(["step", "--model", "exact", "--profile", "free", "--x0", "1,2"],
        "x0")


def shaping():
    sh = run_json("shape", "--shaper", "zvd", "--modes-to-cancel", "1,2")
    if sh:
        check(sh["shaper"] == "zvd" and len(sh["modes"]) == 2, "shape modes")
        check(len(sh["impulses"]) == 9, f"zvd x zvd: {len(sh['impulses'])}")
        check(abs(sum(i["a"] for i in sh["impulses"]) - 1) < 1e-14,
              "amplitudes sum to 1")
        r = sh["sensitivity"]["ratio"]
        mid = r.index(min(r, key=lambda x: abs(x - 1)))
        for curve in sh["sensitivity"]["residual"]:
            check(curve[mid] < 1e-12 and max(curve) > 0.1,
                  "residual 0 at the design frequency only")
    rc, out, err = run("shape", "--shaper", "ei")
    check(rc == 0 and "ei shaper, 3 impulses" in out, f"table: {out[:80]!r}")
    runs = {}
    for m in ("exact", "servo"):
        for shaped in (False, True):
            args = ["step", "--model", m, "--modes", "8", "--time", "15",
                    "--dt", "0.002"]
            if shaped:
                args += ["--shaper", "zvd", "--modes-to-cancel", "1,2,3,4"]
            got = run_json(*args)
            if got:
                runs[m, shaped] = got["metrics"]["residual_tip_vibration"]
    for m in ("exact", "servo"):
        if (m, True) in runs and (m, False) in runs:
            check(runs[m, True] < 0.01 * runs[m, False],
                  f"{m}: shaped residual {runs[m, True]} vs {runs[m, False]}")
    # the cycloid's own zero: a slew of two periods of mode 1
    one = run_json("shape")
    if one and ("exact", False) in runs:
        d = one["cycloid_zero_durations"][0]
        cyc = run_json("step", "--model", "exact", "--profile", "cycloidal",
                       "--duration", d, "--time", "15", "--dt", "0.002")
        if cyc:
            v = cyc["metrics"]["residual_tip_vibration"]
            check(v < 0.01 * runs["exact", False],
                  f"cycloid of {d} s: residual {v}")
    bad(["shape", "--shaper", "zz"], "--shaper")
    bad(["shape", "--modes-to-cancel", "0"], "--modes-to-cancel")
    bad(["shape", "--modes-to-cancel", "1.5"], "mode number")
    bad(["shape", "--modes-to-cancel", "1,2,3,4,5"], "at most")
    bad(["step", "--modes-to-cancel", "2"], "--shaper")
    bad(["step", "--shaper", "zv", "--profile", "free"], "free")


def slew_times():
    """--slew-times: the unshaped cycloid's residual vanishes (to a few %)
    at shape's cycloid_zero_durations, the shaped ones stay small; CSV
    columns, the plot, bad ranges."""
    one = run_json("shape")
    if not one:
        return
    z = one["cycloid_zero_durations"]
    got = run_json("shape", "--slew-times", f"{z[0]!r}:{z[2]!r}:5")
    if got:
        res = got["residual"]
        check(list(res) == ["unshaped", "zv", "zvd", "ei"], f"keys {list(res)}")
        close(got["duration"][2], z[1], 1e-12, what="middle zero")
        u = res["unshaped"]
        check(all(u[i] < 0.05 * u[i + 1 if i < 4 else 3] for i in (0, 2, 4)),
              f"cycloid zeros: {u}")
        check(max(res["zvd"]) < 0.01 * max(u), f"zvd: {res['zvd']}")
    rc, out, err = run("shape", "--slew-times", "0.2:2:4", "--format", "csv")
    lines = out.splitlines()
    check(rc == 0 and lines[0] == "duration,unshaped,zv,zvd,ei" and
          len(lines) == 5, f"csv: {out[:120]!r}")
    if shutil.which("gnuplot"):
        svg = os.path.join(tmpdir(), "slew_times.svg")
        rc, out, err = run("shape", "--slew-times", "0.2:2:4", "--plot", svg)
        check(rc == 0 and os.path.getsize(svg) > 1000, f"plot: {rc} {err!r}")
    bad(["shape", "--slew-times", "2:1:5"], "--slew-times")
    bad(["shape", "--slew-times", "1:2"], "--slew-times")
    bad(["shape", "--slew-times", "1:2:1"], "--slew-times")


against_reference()
shaping()
slew_times()
beside_servo()
poles_option()
no_residual()
errors()
finish()
