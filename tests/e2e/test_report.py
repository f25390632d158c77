"""End-to-end tests of `slew report`, fast: one report's data files carry
the numbers of the subcommands (`slew poles/bode/compare/step --format
json` on the same system give the same JSON), the directory is well formed
(the manifest lists exactly its files, every figure is a well-formed SVG
or PNG, every link resolves), the wording follows the poles (overdamped
ones in time constants), and every error is one line with nothing left
behind. What `report -o` may replace, signals and gnuplot's absence are in
tests/e2e/test_output_safety.py; the computes behind the numbers are
tested in tests/unit (test_analysis*.c)."""
import glob
import json
import math
import os
import pty
import re
import shutil
import subprocess
import xml.etree.ElementTree as ET

from slewtest import SLEW, bad, check, finish, run, run_json, tmpdir

EXAMPLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples", "hub-inertia.ini")
DEFAULT_INI = os.path.join(os.path.dirname(EXAMPLE), "default.ini")
MODES = 4  # the report's default


def leftovers(parent, name):
    """Temporary siblings a report run may have left behind."""
    return [p for p in os.listdir(parent) if p.startswith(name + ".tmp-") or p.startswith(name + ".old-")]


def report(d, *args):
    rc, out, err = run("report", *args, "-o", d, timeout=300)
    check(rc == 0 and out == os.path.join(d, "report.md") + "\n" and err == "",
          f"report {' '.join(args)} -o {d}: exit {rc}, stdout {out!r}, stderr {err[:300]!r}")
    return open(os.path.join(d, "report.md")).read() if rc == 0 else ""


def same(a, b, where):
    """JSON values equal (reals to 1e-12 relative: the same computation)."""
    if isinstance(a, dict) and isinstance(b, dict):
        if not check(sorted(a) == sorted(b), f"{where}: keys {sorted(a)} vs {sorted(b)}"):
            return False
        return all(same(a[k], b[k], f"{where}.{k}") for k in a)
    if isinstance(a, list) and isinstance(b, list):
        if not check(len(a) == len(b), f"{where}: {len(a)} vs {len(b)} items"):
            return False
        return all(same(x, y, f"{where}[{i}]") for i, (x, y) in enumerate(zip(a, b)))
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return check(a == b or abs(a - b) <= 1e-12 * max(abs(a), abs(b)), f"{where}: {a!r} vs {b!r}")
    return check(a == b, f"{where}: {a!r} vs {b!r}")


def load(path):
    with open(path) as fp:
        return json.load(fp)


def numbers_are_the_subcommands(d):
    """Each data file of the report against the subcommand that prints it."""
    step = load(os.path.join(d, "step.json"))
    models = step["models"]
    m0 = models[0]
    cases = {
        "poles-exact.json": ["poles", "--model", "exact", "--modes", MODES + 2],
        "bode-hub.json": ["bode", "--model", "exact,case1,case2,case3,servo", "--modes", MODES, "--output", "hub"],
        "bode-tip.json": ["bode", "--model", "exact,case1,case2,case3,servo", "--modes", MODES, "--output", "tip"],
        "compare.json": ["compare", "--modes", f"1..{MODES}"],
        "compare-map.json": ["compare", "--map", "--modes", MODES],
        "step.json": ["step", "--model", ",".join(m["model"] for m in models), "--modes", MODES,
                      "--profile", "cycloidal", "--angle", repr(m0["angle"]), "--duration", repr(m0["duration"]),
                      "--time", repr(m0["t"][-1]), "--dt", repr(m0["dt"])],
    }
    for m in ("case1", "case2", "case3", "servo"):
        cases[f"poles-{m}.json"] = ["poles", "--model", m, "--modes", MODES]
    for f, args in cases.items():
        rc, out, err = run(*args, "--format", "json", timeout=300)
        if check(rc == 0, f"slew {' '.join(map(str, args))}: exit {rc}: {err.strip()[:200]}"):
            same(load(os.path.join(d, f)), json.loads(out), f)
    # The statements of report.md come from those files: the best model is
    # the compare row with the smallest response error, and the pole table
    # pairs each exact pole with the nearest model pole.
    md = open(os.path.join(d, "report.md")).read()
    rows = [r for r in load(os.path.join(d, "compare.json"))["models"]
            if r["modes"] == MODES and not r["model"].startswith("open")
            and isinstance(r.get("hub_response_error"), (int, float))
            and isinstance(r.get("tip_response_error"), (int, float))]
    best = min(rows, key=lambda r: max(r["hub_response_error"], r["tip_response_error"]))
    check(f"Most accurate model with {MODES} modes: **`{best['model']}`**" in md,
          f"report.md does not name {best['model']} the most accurate model")
    exact = load(os.path.join(d, "poles-exact.json"))["poles"]
    f1 = exact[0]["wn"] / (2 * math.pi)
    check(f"{f1:.4g} Hz" in md, f"report.md lacks the first exact pole {f1:.4g} Hz")


def well_formed(d, md, ext, nfig=8):
    """The manifest lists every file with its size; figures parse; links
    resolve."""
    listed = {}
    with open(os.path.join(d, ".slew-report")) as fp:
        for line in fp:
            if not line.startswith("#"):
                name, size = line.split()
                listed[name] = int(size)
    present = {f: os.path.getsize(os.path.join(d, f)) for f in os.listdir(d) if f != ".slew-report"}
    check(listed == present, f"manifest {sorted(listed)} vs directory {sorted(present)}")
    figs = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", md)
    check(len(figs) == nfig, f"{d}: {len(figs)} figures referenced, expected {nfig}")
    for f in figs:
        p = os.path.join(d, f)
        check(f.endswith(ext) and os.path.isfile(p), f"{d}: figure {f} missing or not {ext}")
        if not os.path.isfile(p):
            continue
        if ext == ".svg":
            try:
                root = ET.parse(p).getroot()
                check(root.tag.endswith("svg") and len(list(root.iter())) > 20, f"{f} is an empty SVG")
            except ET.ParseError as e:
                check(False, f"{f} is not well-formed XML: {e}")
        else:
            with open(p, "rb") as fp:
                check(fp.read(8) == b"\x89PNG\r\n\x1a\n", f"{f} is not PNG")
    for f in re.findall(r"\]\(([^)]+\.json)\)", md):
        check(os.path.isfile(os.path.join(d, f)), f"{d}: linked {f} missing")
    check("nnavailable" not in md, f"{d}: a section is unavailable")


def wording(base):
    """Real poles are overdamped, in time constants; a deflection that
    keeps its sign after the maneuver is a lag, not a vibration."""
    damped = os.path.join(base, "damped.ini")
    with open(EXAMPLE.replace("hub-inertia", "default")) as fp:
        text = fp.read()
    with open(damped, "w") as fp:
        fp.write(re.sub(r"(?m)^Kv = .*$", "Kv = 30.0", text))
    md = report(os.path.join(base, "damped"), damped, "--modes", "2")
    check("overdamped, time constant" in md, "a real exact pole is not called overdamped")
    check("Hz (ζ = 1)" not in md, "a real pole given in Hz")
    check("quasi-static lag deflection" in md, "a lag deflection is not called one")


def locus_matches(d, sysfile):
    """The report's locus.json is what `slew locus` prints for the same
    command (the design section's numbers have one definition)."""
    with open(os.path.join(d, "report.md")) as fp:
        md = fp.read()
    m = re.search(r"slew locus (.*?) --format json -o \S+", md)
    if not check(m is not None, "the report names the locus command"):
        return
    args = m.group(1).split()
    if sysfile:
        args = [a for a in args if a != sysfile]
    rc, out, err = run("locus", *([sysfile] if sysfile else []), *args, "--format", "json")
    with open(os.path.join(d, "locus.json")) as fp:
        check(rc == 0 and out == fp.read(), f"locus.json = slew locus: {err.strip()}")


def main():
    base = tmpdir()
    # The default system into a fresh directory whose parent must be made.
    d = os.path.join(base, "out", "report")
    md = report(d)
    if md:
        numbers_are_the_subcommands(d)
        well_formed(d, md, ".svg")
        locus_matches(d, None)
        check("Hub friction" not in md and
              not os.path.exists(os.path.join(d, "friction-map.json")),
              "the default system (no friction) has a friction section")
    # Hub friction: its section, the map's numbers and its figure.
    fr = os.path.join(base, "friction.ini")
    with open(fr, "w") as fp:
        fp.write(open(DEFAULT_INI).read() +
                 "\n[friction]\nstatic = 0.05\ncoulomb = 0.04\n")
    p = os.path.join(base, "friction")
    md = report(p, fr, "--modes", "2")
    if md:
        well_formed(p, md, ".svg", nfig=9)
        check("## 9. Hub friction" in md and "friction-map.svg" in md,
              "friction: no Hub friction section or figure")
        fm = load(os.path.join(p, "friction-map.json"))
        check(len(fm["torque"]) == 7, f"friction map points {len(fm['torque'])}")
        cmd = run_json("friction-map", fr, "--points", "7")
        if cmd:
            same(fm, cmd, "friction-map.json vs slew friction-map")
        # T_s = 0.05 N m: the map's nearest torque (0.0236 N m) rings at the
        # clamped-free frequency, the hub stuck almost all the time
        check("the hub sticks" in md and "the hub slips" not in md,
              "friction: the verdict is not 'the hub sticks'")
    # An example with PNG figures; a trailing slash names the directory.
    p = os.path.join(base, "png")
    md = report(p + "/", EXAMPLE, "--modes", "2", "--figures", "png")
    if md:
        well_formed(p, md, ".png")
    wording(base)

    # Error paths: one line, non-zero exit, nothing on stdout, no output.
    target = os.path.join(base, "err", "report")

    def nothing(what):
        check(not os.path.exists(target), f"{what}: created {target}")
        parent = os.path.dirname(target)
        if os.path.isdir(parent):
            check(leftovers(parent, "report") == [], f"{what}: temporary directories left")

    bad(["report", "--no-such-option", "-o", target], "unknown option")
    nothing("unknown option")
    bad(["report", "-o"], "needs a value")
    bad(["report", "--modes", "0", "-o", target], "--modes")
    bad(["report", "--modes", "many", "-o", target], "--modes")
    bad(["report", "--modes", "100000", "-o", target], "--modes")
    bad(["report", "--angle", "nan", "-o", target], "--angle")
    bad(["report", "--angle", "-1", "-o", target], "--angle")
    bad(["report", "--duration", "inf", "-o", target], "--duration")
    bad(["report", "--figures", "gif", "-o", target], "--figures")
    bad(["report", "a.ini", "b.ini", "-o", target], "unexpected argument")
    nothing("bad options")
    bad(["report", os.path.join(base, "missing.ini"), "-o", target], "missing.ini")
    nothing("missing system file")
    broken = os.path.join(base, "broken.ini")
    with open(broken, "w") as fp:
        fp.write("[beam]\nlength = -1\n")
    bad(["report", broken, "-o", target], "broken.ini")
    nothing("bad system file")
    # DIR is a file: refused, the file untouched.
    f = os.path.join(base, "afile")
    with open(f, "w") as fp:
        fp.write("keep")
    bad(["report", "-o", f], "not a directory")
    check(open(f).read() == "keep", "DIR-is-a-file: file changed")
    check(leftovers(base, "afile") == [], "DIR-is-a-file: temporary directories left")
    # DIR under a file, or where nothing can be created.
    bad(["report", "-o", os.path.join(f, "sub")], "afile")
    bad(["report", "-o", "/proc/slew-report-test"], "/proc/slew-report")
    # A directory that is not a report is never replaced.
    foreign = os.path.join(base, "foreign")
    os.makedirs(foreign)
    with open(os.path.join(foreign, "precious.txt"), "w") as fp:
        fp.write("keep")
    bad(["report", "-o", foreign], "refusing")
    check(os.path.isfile(os.path.join(foreign, "precious.txt")), "foreign directory was touched")
    check(leftovers(base, "foreign") == [], "foreign: temporary directories left")
    # A bad option leaves an existing report alone.
    before = sorted(os.listdir(d))
    bad(["report", "--modes", "0", "-o", d], "--modes")
    check(sorted(os.listdir(d)) == before, "a failed run changed the existing report")
    # Progress goes to stderr only when stderr is a terminal; stdout is
    # still just the path.
    master, slave = pty.openpty()
    p = subprocess.run([SLEW, "report", "--modes", "2", "-o", os.path.join(base, "tty")],
                       stdout=subprocess.PIPE, stderr=slave, stdin=subprocess.DEVNULL, timeout=900)
    os.close(slave)
    chunks = []
    while True:
        try:
            c = os.read(master, 65536)
        except OSError:
            break
        if not c:
            break
        chunks.append(c)
    os.close(master)
    tty_err = b"".join(chunks).decode(errors="replace")
    check(p.returncode == 0, f"report with a terminal on stderr: exit {p.returncode}")
    check("report:" in tty_err and "done" in tty_err, f"no progress on a terminal: {tty_err[:200]!r}")
    check(p.stdout.decode() == os.path.join(base, "tty", "report.md") + "\n",
          f"stdout with a terminal on stderr: {p.stdout[:200]!r}")
    # --help: stdout, exit 0.
    rc, out, err = run("report", "--help")
    check(rc == 0 and "usage: slew report" in out and err == "", f"report --help: {rc} {err!r}")

    shutil.rmtree(base, ignore_errors=True)
    finish()


main()
