"""slew sim / slew friction-map / slew bench sim end to end: sim prints
what step prints (same columns, JSON keys, t_k = k dt) and, with no
nonlinear element, the same numbers to 1e-8 of each peak; the system file's
nonlinear keys reach the simulation (a voltage limit is kept) and info; the
release starts at the tip deflection asked; every error path is one stderr
line."""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from slewtest import bad, check, close, finish, run, run_json, tmpdir  # noqa: E402

SHAPE = ["hub_angle", "tip_deflection", "tip_angle", "voltage", "current",
         "torque", "root_angle", "payload_position"]

DEFAULT = open(os.path.join(HERE, "..", "..", "examples", "default.ini")).read()


def system(extra, gear=""):
    d = tmpdir()
    path = os.path.join(d, "sys.ini")
    with open(path, "w") as f:
        f.write(DEFAULT.replace("[gear]\n", "[gear]\n" + gear) + "\n" + extra)
    return path


def linear_limit():
    args = ["--modes", "4", "--time", "0.8", "--dt", "0.002"]
    step = run_json("step", *args)
    sim = run_json("sim", *args)
    if step is None or sim is None:
        return
    check(set(step.keys()) == set(sim.keys()),
          f"sim's JSON keys {sorted(sim.keys())} != step's")
    check(sim["t"] == step["t"], "sim's t_k are step's")
    check(set(sim["series"].keys()) == set(step["series"].keys()),
          "sim's series are step's")
    for s in SHAPE:
        a, b = step["series"][s], sim["series"][s]
        peak = max(abs(v) for v in a)
        err = max(abs(x - y) for x, y in zip(a, b))
        check(err <= 1e-8 * peak, f"sim {s}: {err:.3g} from step (peak {peak:.3g})")
    # the table and CSV have step's columns
    for fmt in ("csv", "table"):
        rc1, o1, _ = run("step", *args, "--format", fmt)
        rc2, o2, e2 = run("sim", *args, "--format", fmt)
        check(rc2 == 0 and e2 == "", f"sim --format {fmt}: rc {rc2} {e2!r}")
        h1 = [l for l in o1.splitlines() if not l.startswith("#")][0]
        h2 = [l for l in o2.splitlines() if not l.startswith("#")][0]
        check(h1 == h2, f"sim --format {fmt}: header {h2!r} != step's {h1!r}")


def voltage_limit():
    path = system("[amplifier]\nvmax = 20\n")
    got = run_json("sim", path, "--modes", "3", "--time", "1", "--dt", "0.005")
    if got is None:
        return
    v = got["series"]["voltage"]
    check(max(abs(x) for x in v) <= 20, "the voltage stays within vmax")
    check(max(abs(x) for x in v) > 19.9, "the voltage reaches vmax")
    # step analyses the linear part: its voltage is not limited, quietly
    rc, out, err = run("step", path, "--modes", "3", "--time", "1", "--dt",
                       "0.005", "--format", "json")
    check(rc == 0 and "slew:" not in err, f"step with vmax: {rc} {err!r}")


def release():
    got = run_json("sim", "--modes", "4", "--profile", "release",
                   "--tip-deflection", "0.02", "--time", "0.2", "--dt", "0.01")
    if got is None:
        return
    close(got["series"]["tip_deflection"][0], 0.02, 1e-12, 0,
          "release: tip deflection at t = 0")
    check(all(v == 0 for v in got["series"]["theta_ref"]),
          "release: theta_ref = the hub angle, 0")


def info_and_keys():
    path = system("[friction]\nstatic = 0.05\ncoulomb = 0.03\n"
                  "[controller]\nsample_rate = 500\nencoder_counts = 4096\n")
    got = run_json("info", path)
    if got is not None:
        close(got["system"]["friction_static"], 0.05, 0, 0, "info static")
        close(got["system"]["encoder_counts"], 4096, 0, 0, "info counts")
    rc, out, err = run("info", path)
    check(rc == 0 and "slew sim only" in out, "info says the nonlinear keys "
          "are for slew sim")
    rc, out, err = run("sim", path, "--modes", "3", "--time", "0.5", "--dt",
                       "0.01", "--format", "csv")
    check(rc == 0 and err == "", f"sim with friction and a sampled "
          f"controller: {rc} {err!r}")
    bad(["sim", system("[friction]\nstatic = 0.01\ncoulomb = 0.03\n")],
        "friction_static")
    bad(["sim", system("[controller]\nencoder_counts = 10.5\n")],
        "encoder_counts")
    bad(["sim", system("", gear="backlash = 0.01\n")], "shaft.stiffness")
    bad(["sim", system("[controller]\nsample_rate = 1e11\n"), "--time", "10"],
        "controller samples")


def errors():
    bad(["sim", "--profile", "release"], "--tip-deflection")
    bad(["sim", "--tip-deflection", "0.01"], "release")
    bad(["sim", "--profile", "free"], "--profile")
    bad(["sim", "--model", "open-pinned"], "torque")
    bad(["sim", "--rtol", "1"], "--rtol")
    bad(["sim", "--profile", "step", "--duration", "1"], "--duration")
    bad(["friction-map", "--from", "1"], "--to")
    bad(["bench", "sim", "--modes", "0"], "--modes")


def friction_map():
    got = run_json("friction-map", "--points", "3", "--modes", "3")
    if got is None:
        return
    check(len(got["torque"]) == 3, "friction-map: 3 torques")
    # the lines: the beam's clamped-free and free-hub frequencies
    close(got["f_clamped"], 2.46756529572342, 1e-9, 0, "f_clamped")
    # the largest torque (10 x the root moment) holds the hub: clamped-free
    close(got["freq_hz"][-1], got["f_clamped"], 0.01, 0, "held: clamped-free")
    check(got["transition"] > 0, "a torque held the hub")


def stiffening():
    """--stiffening adds Omega^2 G q: a term cubic in the slew, so its effect
    on the tip deflection vanishes for slow slews and grows like the cube of
    the angle (at a fixed duration) for small ones."""
    args = ["--model", "case1", "--modes", "4", "--profile", "cycloidal",
            "--duration", "0.5", "--time", "1", "--dt", "0.002"]

    def effect(angle):
        lin = run_json("sim", *args, "--angle", str(angle))
        stiff = run_json("sim", *args, "--angle", str(angle), "--stiffening")
        if lin is None or stiff is None:
            return None, None
        a, b = lin["series"]["tip_deflection"], stiff["series"]["tip_deflection"]
        return max(abs(x - y) for x, y in zip(a, b)), max(abs(v) for v in a)

    d1, p1 = effect(0.05)
    d2, p2 = effect(0.1)
    if d1 is None or d2 is None:
        return
    check(0 < d1 < 1e-3 * p1, f"--stiffening at a slow slew: {d1:.3g} of {p1:.3g}")
    close(d2 / d1, 8.0, 0.05, 0, "--stiffening: effect ~ angle^3")


def shaped():
    """--shaper: the linear limit of a shaped step is step --shaper's (every
    copy's jump a stop time of the integrator)."""
    args = ["--modes", "4", "--time", "1.5", "--dt", "0.002", "--shaper",
            "zvd", "--modes-to-cancel", "1,2"]
    step = run_json("step", *args)
    sim = run_json("sim", *args)
    if step is None or sim is None:
        return
    for s in SHAPE:
        a, b = step["series"][s], sim["series"][s]
        peak = max(abs(v) for v in a)
        err = max(abs(x - y) for x, y in zip(a, b))
        check(err <= 1e-7 * peak, f"sim --shaper {s}: {err:.3g} from step (peak {peak:.3g})")
    bad(["sim", "--modes-to-cancel", "1"], "--shaper")
    bad(["sim", "--profile", "release", "--tip-deflection", "0.01", "--shaper", "zv"], "--shaper")


linear_limit()
shaped()
stiffening()
voltage_limit()
release()
info_and_keys()
errors()
friction_map()
finish()
