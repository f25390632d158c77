"""CLI-wide checks of `slew`: --version, --help, unknown commands, `slew
bench` dispatch, and for every subcommand: --help on stdout with exit 0, an
unknown option rejected with one stderr line, --format checked, -o FILE
writing the data atomically (nothing on stdout, no file on failure)."""
import os
import re

from slewtest import bad, check, finish, run, tmpdir

# Each subcommand with the smallest valid invocation (besides -o/--format).
SUBCOMMANDS = {
    "eigen": ["--bc", "clamped"],
    "table2": [],
    "modes": ["--bc", "clamped"],
    "slope": [],
    "info": [],
    "model": ["--model", "case1", "--modes", "2"],
    "poles": ["--model", "case1", "--modes", "2"],
    "bode": ["--model", "case1", "--modes", "2", "--output", "hub"],
    "compare": ["--modes", "2"],
    "step": ["--model", "case1", "--modes", "2"],
    "report": None,  # writes a directory: see test_report.py
}
BENCH = {"eigen": ["--ratios", "3", "--modes", "10"], "step": ["--modes", "2", "--steps", "1000"],
         "locus": ["--points", "20", "--modes", "3"]}


def help_ok(args):
    rc, out, err = run(*args, "--help")
    what = f"slew {' '.join(args)} --help"
    check(rc == 0, f"{what}: exit {rc}; stderr {err.strip()[:200]!r}")
    check(err == "", f"{what}: stderr not empty: {err[:200]!r}")
    check(re.search(r"usage", out, re.I) is not None, f"{what}: no usage line on stdout")


def main():
    d = tmpdir()
    rc, out, err = run("--version")
    check(rc == 0 and re.fullmatch(r"slew \d+\.\d+\.\d+\n", out) is not None and err == "",
          f"--version: {rc} {out!r} {err!r}")
    for h in ("--help", "-h"):
        rc, out, err = run(h)
        check(rc == 0 and err == "", f"slew {h}: {rc} {err!r}")
        for name in list(SUBCOMMANDS) + ["bench"]:
            check(re.search(rf"^\s+{name}\s", out, re.M) is not None, f"slew {h} does not list {name}")
    bad([], "usage", "slew without a command")
    bad(["frobnicate"], "unknown command")
    # Control characters quoted from an argument do not break the line.
    bad(["info", "no\nsuch\r.ini"], "no?such?.ini")
    bad(["frob\nnicate"], "frob?nicate")
    bad(["--frobnicate"], "unknown command")
    bad(["bench"], "bench")
    bad(["bench", "frobnicate"], "unknown benchmark")
    rc, out, err = run("bench", "--help")
    check(rc == 0 and out != "" and err == "", f"slew bench --help: {rc} {err!r}")

    for name, args in BENCH.items():
        cmd = ["bench", name]
        help_ok(cmd)
        bad(cmd + ["--no-such-option"], "unknown option")
        rc, out, err = run(*cmd, *args, timeout=300)
        check(rc == 0 and re.search(r"seconds=", out) is not None, f"slew bench {name} {args}: {rc} {out!r} {err!r}")

    for name, args in SUBCOMMANDS.items():
        help_ok([name])
        bad([name, "--no-such-option"], "unknown option")
        bad([name, "-Q"], "unknown option")
        if args is None:
            continue
        bad([name, *args, "--format", "nonsense"], "format")
        # -o FILE: the data goes to the file, nothing to stdout.
        out_file = os.path.join(d, f"{name}.json")
        rc, out, err = run(name, *args, "--format", "json", "-o", out_file, timeout=300)
        check(rc == 0, f"slew {name} -o: exit {rc}: {err.strip()[:300]}")
        check(out == "", f"slew {name} -o: stdout not empty: {out[:100]!r}")
        check(os.path.isfile(out_file) and os.path.getsize(out_file) > 0, f"slew {name} -o: no file")
        rc2, out2, _ = run(name, *args, "--format", "json", "--output", out_file + ".2", timeout=300)
        check(rc2 == 0 and os.path.isfile(out_file + ".2"), f"slew {name} --output: {rc2}")
        if rc == 0 and rc2 == 0:
            check(open(out_file).read() == open(out_file + ".2").read(), f"slew {name}: -o and --output differ")
        # An unwritable -o: one line, no file, no temporary left behind.
        missing = os.path.join(d, "no-such-dir", f"{name}.json")
        bad([name, *args, "--format", "json", "-o", missing], "no-such-dir")
        check(not os.path.exists(os.path.dirname(missing)), f"slew {name}: created {missing}")
        bad([name, *args, "--format", "json", "-o", d], "directory")
    leftovers = [f for f in os.listdir(d) if ".tmp-" in f]
    check(leftovers == [], f"temporary files left: {leftovers}")
    finish()


main()
