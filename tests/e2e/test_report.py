"""End-to-end tests of `slew report`: the report is produced for the default
system and for every example, every figure it references exists and is a
non-empty SVG (or PNG), every data file parses, the numbers in its pole and
derived-quantity tables are those of `slew poles` / `slew info` (which other
tests check against the references), and every error path leaves no output.

While a subcommand the report uses is still a stub ("not implemented yet"),
its sections must say they are unavailable (and name it); once every
subcommand exists, no section may be missing."""
import csv
import glob
import pty
import subprocess
import xml.etree.ElementTree as ET
import json
import math
import os
import re
import shutil

from slewtest import SLEW, bad, check, close, finish, run, tmpdir

EXAMPLES = sorted(os.path.normpath(p) for p in glob.glob(os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                         "..", "..", "examples", "*.ini")))
USED = ["info", "eigen", "modes", "poles", "bode", "compare", "step"]
MODELS = ["case1", "case2", "case3", "servo"]
MODES = 4  # the report's default


def is_stub(cmd):
    rc, out, err = run(cmd, "--help")
    return rc != 0 and "not implemented yet" in err


# Every subcommand the report uses has landed: from now on a stub is a
# regression, and no section of the report may be unavailable.
ALLOW_STUBS = False
STUBS = {c for c in USED if is_stub(c)}
if STUBS:
    print("subcommands still stubs (their sections may be unavailable):", sorted(STUBS))
    check(ALLOW_STUBS, f"subcommands the report uses are stubs: {sorted(STUBS)}")


def leftovers(parent, name):
    """Temporary siblings a report run may have left behind."""
    return [p for p in os.listdir(parent) if p.startswith(name + ".tmp-") or p.startswith(name + ".old-")]


def md_tables(md):
    """{heading: [rows as lists of cells]} for every Markdown table, keyed by
    the nearest heading above it."""
    tables, heading, rows = {}, None, None
    for line in md.splitlines():
        if line.startswith("#"):
            heading = line.lstrip("#").strip()
        if line.startswith("|"):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if rows is None:
                rows = []
                tables.setdefault(heading, []).append(rows)
            if not all(re.fullmatch(r"-+:?|:?-+:?", c) for c in cells):
                rows.append(cells)
        else:
            rows = None
    return tables


def number(cell):
    try:
        return float(cell)
    except ValueError:
        return None


def check_files(d, md, fig_ext, what):
    # Every figure referenced exists and is a real, non-empty image.
    figs = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", md)
    check(len(figs) > 0 or STUBS, f"{what}: report.md references no figure")
    for f in figs:
        p = os.path.join(d, f)
        ok = os.path.isfile(p) and os.path.getsize(p) > 0
        check(ok, f"{what}: figure {f} missing or empty")
        check(f.endswith(fig_ext), f"{what}: figure {f} is not {fig_ext}")
        if ok:
            with open(p, "rb") as fp:
                head = fp.read(4096)
            if fig_ext == ".svg":
                check(b"<svg" in head, f"{what}: {f} is not SVG")
                try:
                    root = ET.parse(p).getroot()
                    check(root.tag.endswith("svg") and len(list(root.iter())) > 20,
                          f"{what}: {f} is an empty SVG")
                except ET.ParseError as e:
                    check(False, f"{what}: {f} is not well-formed XML: {e}")
            else:
                check(head.startswith(b"\x89PNG"), f"{what}: {f} is not PNG")
    # Every linked data file exists; every data file in the directory parses.
    for f in re.findall(r"\]\(([^)]+\.(?:json|csv))\)", md):
        check(os.path.isfile(os.path.join(d, f)), f"{what}: linked data file {f} missing")
    for f in sorted(os.listdir(d)):
        p = os.path.join(d, f)
        if f.endswith(".json"):
            try:
                with open(p) as fp:
                    json.load(fp)
                check(True, "")
            except ValueError as e:
                check(False, f"{what}: {f} does not parse: {e}")
        elif f.endswith(".csv"):
            with open(p, newline="") as fp:
                rows = list(csv.reader(fp))
            check(len(rows) >= 2, f"{what}: {f} has no data rows")
            width = len(rows[0]) if rows else 0
            good = all(len(r) == width for r in rows)
            numeric = all(all(number(c) is not None and math.isfinite(float(c))
                              for c in r if not re.fullmatch(r"[A-Za-z][\w-]*", c))
                          for r in rows[1:])
            check(good and numeric, f"{what}: {f} is not a rectangular numeric CSV")
    # Each figure has a data file beside it (same stem, or named in its caption).
    for f in figs:
        stem = os.path.splitext(f)[0]
        has = any(os.path.isfile(os.path.join(d, stem + e)) for e in (".json", ".csv"))
        check(has or stem == "maneuver", f"{what}: figure {f} has no data file {stem}.json/.csv")
    check(os.path.isfile(os.path.join(d, "maneuver.csv")) or "maneuver" + fig_ext not in figs,
          f"{what}: maneuver figure without maneuver.csv")


def check_sections(md, err, what):
    """Unavailable sections name a subcommand that is still a stub; with no
    stubs left, none may be unavailable and stderr must be silent."""
    missing = re.findall(r"\*\*[^*]*unavailable:\*\*(.*)", md, flags=re.I)
    for line in missing:
        m = re.search(r"\(slew (\w+)", line) or re.search(r"`slew (\w+)`", line)
        cmd = m.group(1) if m else None
        check(cmd in STUBS or ("needs the system's derived quantities" in line and "info" in STUBS),
              f"{what}: section unavailable although its subcommand exists: {line.strip()}")
    if not STUBS:
        check(not missing, f"{what}: {len(missing)} section(s) unavailable: {missing[:3]}")
        check(err.strip() == "", f"{what}: warnings on stderr: {err.strip()[:300]!r}")
    for line in err.splitlines():
        check(line.startswith("slew: report: "), f"{what}: stray stderr line {line!r}")
    for h in ["## Summary", "## 1. The system", "## 2. Compliance ratio", "## 3. Beam eigenvalues",
              "## 4. Closed-loop poles", "## 5. Frequency responses", "## 6. A slew maneuver",
              "## 7. Which model to trust"]:
        check(h in md, f"{what}: heading {h!r} missing")


def json_of(*args):
    rc, out, err = run(*args, "--format", "json")
    if rc != 0:
        return None
    return json.loads(out)


def check_numbers(md, system, what):
    """The pole table holds the poles of `slew poles`, the derived table those
    of `slew info` (both printed with 6 significant digits)."""
    sysarg = [system] if system else []
    tables = md_tables(md)
    rtol = 1e-5
    info = None
    if "info" not in STUBS:
        info = json_of("info", *sysarg)
        rows = tables.get("Derived quantities", [[]])[0]
        keys = {"k": "k", "b_v": "b_v", "J": "J", "I_b": "I_b", "kL/EI": "ratio",
                "j": "hub_inertia_nd", "b": "damping_nd", "τ0": "tau0", "case": "case"}
        seen = 0
        for r in rows[1:]:
            if r[0] in keys and info is not None:
                close(number(r[1]), info[keys[r[0]]], rtol, 1e-300, f"{what}: derived {r[0]}")
                seen += 1
        check(seen == len(keys), f"{what}: derived-quantities table has {seen} of {len(keys)} rows")
    if "eigen" not in STUBS and "info" not in STUBS and info is not None:
        t = tables.get("3. Beam eigenvalues and mode shapes")
        if check(t, f"{what}: no eigenvalue table"):
            head, rows = t[0][0], t[0][1:]
            kappa, j = info["ratio"], info["hub_inertia_nd"]
            cols = {"pinned-free β (f)": ["--bc", "pinned"],
                    "spring-free β (f)": ["--bc", "spring", "--ratio", repr(kappa)],
                    "spring + hub inertia β (f)": ["--bc", "spring", "--ratio", repr(kappa),
                                                   "--hub-inertia", repr(j)],
                    "clamped-free β (f)": ["--bc", "clamped"]}
            for name, args in cols.items():
                if name not in head:
                    check(name.startswith("spring + hub") and j == 0, f"{what}: no column {name}")
                    continue
                col = head.index(name)
                ref = json_of("eigen", *args, "--modes", len(rows))
                if not check(ref is not None, f"{what}: slew eigen {args} failed"):
                    continue
                for r, m in zip(rows, ref["modes"]):
                    cell = r[col]
                    beta = number(cell.split()[0])
                    close(beta, m["beta"], rtol, 1e-300, f"{what}: {name} mode {r[0]}")
                    hz = re.search(r"\(([-+0-9.e]+) Hz\)", cell)
                    if m["beta"] > 0 and check(hz, f"{what}: {name} cell {cell!r} lacks Hz"):
                        close(float(hz.group(1)), m["beta"] ** 2 / info["tau0"] / (2 * math.pi), 1e-3, 0,
                              f"{what}: {name} mode {r[0]} in Hz")
    if "poles" in STUBS:
        return
    t = tables.get("4. Closed-loop poles")
    if not check(t, f"{what}: no pole table"):
        return
    head, rows = t[0][0], t[0][1:]
    check(len(rows) > 0, f"{what}: empty pole table")
    exact = json_of("poles", *sysarg, "--model", "exact", "--modes", MODES + 2)
    if exact is not None:
        col = head.index("exact f_n [Hz]")
        check(len(rows) == len(exact["poles"]), f"{what}: pole table rows {len(rows)} vs exact poles {len(exact['poles'])}")
        for r, p in zip(rows, exact["poles"]):
            close(number(r[col]), p["wn"] / (2 * math.pi), rtol, 0, f"{what}: exact f_n")
            close(number(r[col + 1]), p["zeta"], rtol, 1e-12, f"{what}: exact zeta")
    for m in MODELS:
        name = f"{m} f_n [Hz]"
        if name not in head:
            check(m in STUBS or "poles" in STUBS, f"{what}: no {m} column in the pole table")
            continue
        col = head.index(name)
        js = json_of("poles", *sysarg, "--model", m, "--modes", MODES)
        if not check(js is not None, f"{what}: slew poles --model {m} failed"):
            continue
        poles = [(p["wn"] / (2 * math.pi), p["zeta"]) for p in js["poles"]]
        used = set()
        for r in rows:
            f, z = number(r[col]), number(r[col + 1])
            if f is None:
                check(r[col] == "—", f"{what}: {m} cell {r[col]!r}")
                continue
            hit = [i for i, (pf, pz) in enumerate(poles)
                   if abs(f - pf) <= rtol * pf and abs(z - pz) <= rtol * abs(pz) + 1e-12 and i not in used]
            check(len(hit) >= 1, f"{what}: {m} pole {f} Hz, zeta {z} is not a pole of slew poles")
            used.update(hit[:1])


def report_ok(d, system=None, extra=(), fig_ext=".svg", numbers=True):
    what = f"report {system or 'default'}{' ' + ' '.join(extra) if extra else ''}"
    args = ["report"] + ([system] if system else []) + ["-o", d] + list(extra)
    rc, out, err = run(*args, timeout=900)
    if not check(rc == 0, f"{what}: exit {rc}: {err.strip()[:500]}"):
        return None
    check(out == os.path.join(d, "report.md") + "\n", f"{what}: stdout {out!r} is not the report's path")
    check(os.path.isfile(os.path.join(d, "report.md")), f"{what}: no report.md")
    with open(os.path.join(d, "report.md")) as fp:
        md = fp.read()
    check(len(md) > 2000, f"{what}: report.md is short ({len(md)} chars)")
    check(not re.search(r"\b(nan|inf)\b", md, flags=re.I), f"{what}: nan/inf in report")
    check_files(d, md, fig_ext, what)
    check_sections(md, err, what)
    if numbers:
        check_numbers(md, system, what)
    check(leftovers(os.path.dirname(d), os.path.basename(d)) == [], f"{what}: temporary directories left")
    return md


def main():
    base = tmpdir()
    # The default system, into a fresh directory whose parent must be made.
    d = os.path.join(base, "out", "report")
    report_ok(d)
    # A file slew did not write makes it no longer an earlier report: the
    # second run refuses and touches nothing (tests/e2e/test_output_safety.py
    # has the rest); without it the report is replaced as a whole.
    with open(os.path.join(d, "stale.txt"), "w") as fp:
        fp.write("old")
    before = sorted(os.listdir(d))
    bad(["report", "-o", d, "--modes", "2"], "refusing")
    check(sorted(os.listdir(d)) == before, "a refused run changed the report")
    os.remove(os.path.join(d, "stale.txt"))
    report_ok(d, numbers=False)
    # A trailing slash names the same directory.
    rc, out, err = run("report", "-o", d + "/", "--modes", "2", timeout=900)
    check(rc == 0 and out.strip() == os.path.join(d, "report.md"), f"-o DIR/: {rc} {out!r} {err[:200]!r}")
    # Every example system.
    for ex in EXAMPLES:
        report_ok(os.path.join(base, "ex-" + os.path.basename(ex)), ex)
    # PNG figures.
    report_ok(os.path.join(base, "png"), extra=["--figures", "png"], fig_ext=".png", numbers=False)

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
    # Without gnuplot the figures go missing but the report is still made
    # (no SIGPIPE death, no half directory), every gap saying why.
    if not STUBS:
        ng = os.path.join(base, "nognuplot")
        p = subprocess.run([SLEW, "report", "--modes", "2", "-o", ng], capture_output=True, text=True,
                           stdin=subprocess.DEVNULL, timeout=900, env={"PATH": "/nonexistent"})
        check(p.returncode == 0, f"report without gnuplot: exit {p.returncode}: {p.stderr[:300]!r}")
        if os.path.isfile(os.path.join(ng, "report.md")):
            md = open(os.path.join(ng, "report.md")).read()
            for f in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", md):
                check(os.path.isfile(os.path.join(ng, f)), f"report without gnuplot references missing {f}")
            gaps = re.findall(r"\*\*[^*]*unavailable:\*\*(.*)", md, flags=re.I)
            check(len(gaps) > 0, "report without gnuplot: no section says a figure is missing")
            for g in gaps:
                check("gnuplot" in g or "figure" in g, f"report without gnuplot: unexpected gap {g.strip()!r}")
        lines = p.stderr.splitlines()
        check(lines and all(l.startswith("slew: report: ") for l in lines),
              f"report without gnuplot: stderr {p.stderr[:300]!r}")
        check(leftovers(base, "nognuplot") == [], "report without gnuplot: temporary directories left")
    # --help: stdout, exit 0.
    rc, out, err = run("report", "--help")
    check(rc == 0 and "usage: slew report" in out and err == "", f"report --help: {rc} {err!r}")

    shutil.rmtree(base, ignore_errors=True)
    finish()


main()
