"""-o FILE takes the format from its extension (.txt table, .csv, .json,
.mat for `model`, case-insensitive), refuses a contradiction with --format
and a figure extension (.svg/.png: figures come from --plot), and keeps
--format, or the table, for no or an unknown extension. A refusal is one
line on stderr, exit 2, and leaves no file (an existing one untouched)."""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from slewtest import bad, check, finish, run, tmpdir  # noqa: E402

d = tmpdir()
os.mkdir(os.path.join(d, "sub.d"))  # a dot in a directory is no extension

# Every data subcommand, with arguments that keep it fast; has_plot says
# whether it has --plot (the advice for -o x.png differs).
COMMANDS = [
    (["info"], False),
    (["model", "--modes", "2"], False),
    (["poles", "--modes", "2"], True),
    (["eigen", "--bc", "spring", "--ratio", "1", "--modes", "3"], False),
    (["table2"], False),
    (["modes", "--points", "5"], True),
    (["slope", "--points", "5"], True),
    (["bode", "--points", "5"], True),
    (["compare", "--modes", "2"], True),
    (["step", "--model", "servo", "--time", "0.1", "--dt", "0.001"], True),
]


def read(path):
    with open(path) as f:
        return f.read()


def is_mat5(header):
    """A MATLAB v5 header: 116 bytes of text, subsys offset, version 0x0100
    and the endian indicator IM/MI (MATLAB's MAT-file format, p. 1-6)."""
    return len(header) == 128 and header[126:128] in (b"IM", b"MI")


def listing():
    return sorted(os.listdir(d))


for args, has_plot in COMMANDS:
    name = args[0]
    # The extension picks the format: the file holds what --format prints.
    upper = [(".JSON", "json")] if name == "poles" else []  # case-insensitive
    for ext, fmt in [(".json", "json"), (".csv", "csv"), (".txt", "table")] + upper:
        target = os.path.join(d, f"{name}{ext.replace('.', '_')}{ext}")
        rc, out, err = run(*args, "-o", target)
        rc2, want, _ = run(*args, "--format", fmt)
        if check(rc == 0 and out == "" and os.path.exists(target),
                 f"{name} -o x{ext}: exit {rc}, {err.strip()}"):
            check(read(target) == want, f"{name} -o x{ext} holds --format {fmt}")
    try:
        json.loads(read(os.path.join(d, f"{name}_json.json")))
    except (OSError, ValueError) as e:
        check(False, f"{name} -o x.json is JSON: {e}")

    # Agreeing --format and extension: fine.
    target = os.path.join(d, f"{name}-agree.csv")
    rc, out, err = run(*args, "--format", "csv", "-o", target)
    check(rc == 0 and os.path.exists(target), f"{name} --format csv -o x.csv: {err.strip()}")

    # No or an unknown extension: --format when given, else the table.
    rc, table, _ = run(*args)
    for base in ("noext", "out.dat", "sub.d/plain"):
        target = os.path.join(d, base)
        rc, out, err = run(*args, "-o", target)
        check(rc == 0 and read(target) == table, f"{name} -o {base} is the table ({err.strip()})")
        os.remove(target)
    target = os.path.join(d, f"{name}.dat")
    rc, out, err = run(*args, "--format", "json", "-o", target)
    check(rc == 0 and json.loads(read(target)) is not None, f"{name} --format json -o x.dat")
    os.remove(target)

    # A contradiction: one line, exit 2, no file.
    before = listing()
    target = os.path.join(d, f"{name}-contra.json")
    bad([*args, "--format", "csv", "-o", target], "contradicts", f"{name} --format csv -o x.json")
    check(not os.path.exists(target), f"{name}: nothing written on a contradiction")
    rc, _, _ = run(*args, "--format", "table", "-o", target)
    check(rc == 2, f"{name} --format table -o x.json: exit {rc}")

    # A figure extension: the advice depends on whether there is --plot.
    for ext in (".png", ".svg") + ((".PNG",) if name == "poles" else ()):
        target = os.path.join(d, f"{name}-fig{ext}")
        bad([*args, "-o", target], "--plot" if has_plot else "draws no figures",
            f"{name} -o x{ext}")
        check(not os.path.exists(target), f"{name} -o x{ext}: no file")
    check(listing() == before, f"{name}: refusals leave no file or temporary")

    # MAT files are model's only.
    if name != "model":
        target = os.path.join(d, f"{name}.mat")
        bad([*args, "-o", target], "does not write mat", f"{name} -o x.mat")
        check(not os.path.exists(target), f"{name} -o x.mat: no file")

# The user's case: an existing poles.png is not overwritten with a table.
png = os.path.join(d, "poles.png")
with open(png, "wb") as f:
    f.write(b"\x89PNG keep me")
bad(["poles", "-o", png], "use --plot", "slew poles -o poles.png")
with open(png, "rb") as f:
    check(f.read() == b"\x89PNG keep me", "poles -o poles.png leaves the existing file")

# model: .mat by extension writes a MAT file (scipy reads A, B, C, D);
# --format json against .mat is a contradiction; --format mat to a .dat
# file is what was asked.
mat = os.path.join(d, "m.mat")
rc, out, err = run("model", "--modes", "2", "-o", mat)
if check(rc == 0 and out == "" and os.path.exists(mat), f"model -o m.mat: {err.strip()}"):
    with open(mat, "rb") as f:
        check(is_mat5(f.read(128)), "model -o m.mat is a MATLAB v5 file")
    code = ("import scipy.io, sys\n"
            f"m = scipy.io.loadmat({mat!r})\n"
            "print(m['A'].shape[0], m['B'].shape[1], m['C'].shape[0], m['D'].shape[0])\n")
    py = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
    p = subprocess.run([py, "-c", code], capture_output=True, text=True, timeout=120)
    check(p.returncode == 0 and p.stdout.split() == ["6", "1", "11", "11"],
          f"scipy reads A, B, C, D from model -o m.mat: {p.stdout!r} {p.stderr[-200:]!r}")
bad(["model", "--format", "json", "-o", os.path.join(d, "j.mat")], "contradicts",
    "model --format json -o x.mat")
rc, out, err = run("model", "--format", "mat", "-o", os.path.join(d, "m.dat"))
with open(os.path.join(d, "m.dat"), "rb") as f:
    check(rc == 0 and is_mat5(f.read(128)), f"model --format mat -o m.dat: {err.strip()}")
bad(["model", "--format", "mat"], "give -o FILE", "model --format mat to stdout")

# "-" is standard output, in the format asked.
rc, out, err = run("poles", "--format", "json", "-o", "-")
check(rc == 0 and json.loads(out)["model"] == "case2", "poles --format json -o -")
rc, out, err = run("info", "-o", "-")
check(rc == 0 and out.startswith("System:"), "info -o - is the table")

check(not [x for x in os.listdir(d) if ".tmp-" in x], "no temporary left")
finish()
