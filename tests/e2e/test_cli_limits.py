"""Limits and consistency of the command line (issue 8, sections 3 and 4):
no command runs away (every total of work has a limit and a one-line
refusal), numbers are read by one grammar (the system file's) everywhere,
every comma list refuses empty items, and an option that would have no
effect is refused instead of ignored."""
import os
import stat
import subprocess
import sys

from slewtest import SLEW, bad, check, finish, run, tmpdir

EX = os.path.join("..", "examples")


def refused_quickly(args, needle):
    """bad(), but a command that runs on past the timeout fails the check
    instead of stopping the script (the old code ran for minutes)."""
    try:
        bad(args, needle)
    except subprocess.TimeoutExpired:
        check(False, f"slew {' '.join(map(str, args))}: still running after the timeout")


# --- one number grammar: the system file's ----------------------------------
d = tmpdir()
with open(os.path.join(EX, "default.ini")) as f:
    default_ini = f.read()


def system_with_kp(text):
    path = os.path.join(d, "kp.ini")
    with open(path, "w") as f:
        f.write(default_ini.replace("Kp = 157.5", f"Kp = {text}"))
    return path


for text in ["0x10", "0X1p3", "INF", "inf", "-inf", "Infinity", "nan", "NaN", "nan(1)",
             "1e", "1e+", "+", "-", ".", "e5", "5x", "1,5", "1.2.3", "--1", "1_000", "1e5."]:
    # The system file and the command line refuse the same texts.
    bad(["poles", system_with_kp(text)], "kp", f"system file Kp = {text}")
    if text != "inf":  # the word inf is --ratio's clamp, documented
        bad(["eigen", "--ratio", text], "not a number", f"eigen --ratio {text!r}")
    bad(["step", "--angle", text], "--angle", f"step --angle {text!r}")
for text in [" 5", "5 ", "\t5"]:  # spaces: the INI format trims them, options do not
    bad(["eigen", "--ratio", text], "not a number", f"eigen --ratio {text!r}")
    bad(["eigen", "--modes", text], "whole number", f"eigen --modes {text!r}")
for text in ["0x10", "1e3", "+-3", "3.0"]:
    bad(["eigen", "--modes", text], "whole number", f"eigen --modes {text!r}")
for text, value in [(".5", 0.5), ("3.", 3.0), ("+2", 2.0), ("1E1", 10.0), ("2.5e+0", 2.5)]:
    rc, out, err = run("poles", system_with_kp(text), "--model", "servo", "--modes", 1)
    check(rc == 0, f"system file Kp = {text}: exit {rc} {err!r}")
    rc, out, err = run("eigen", "--ratio", text, "--modes", 1, "--format", "json")
    check(rc == 0 and f'"ratio": {value}' in out, f"eigen --ratio {text}: {rc} {out[:80]!r} {err!r}")

# --- every comma list refuses an empty item -----------------------------------
for args in (["bode", "--model", "servo,"], ["bode", "--model", ",servo"],
             ["bode", "--model", "exact,,servo"], ["bode", "--at", "1,"], ["bode", "--at", "1,,2"],
             ["step", "--model", "case1,"], ["step", "--model", "case1,,servo"],
             ["compare", "--model", "servo,"], ["compare", "--map", "--model", ",servo"],
             ["step", "--profile", "free", "--model", "case1", "--modes", "1", "--x0", "1,2,,3"]):
    bad(args, "empty item")
bad(["bode", "--model", ","], "empty item")
bad(["bode", "--model", ""], "empty list")

# --- options without effect are refused -------------------------------------
bad(["compare", "--map", "--points", "1", "--to", "10"], "--to")
rc, out, err = run("compare", "--map", "--points", "1", "--from", "1e5", "--format", "json")
check(rc == 0 and err == "", f"compare --map --points 1 --from 1e5 (no --to): {rc} {err!r}")
bad(["step", "--duration", "2"], "--duration")
bad(["step", "--profile", "free", "--duration", "2"], "--duration")
bad(["step", "--profile", "free", "--model", "case1", "--modes", "1",
     "--x0", "0,0,0,0", "--angle", "1"], "--angle")
bad(["bode", "--at", "1,2", "--modes", "3"], "--modes")

# --- work that would run away: refused, one line, naming the limit ----------
refused_quickly(["bode", "--modes", "400", "--model", "servo", "--points", "5"], "limit")
# A wide band of the exact model alone: millions of frequencies clustered at
# the hub zeros (found by fuzz_cli: bode --from 1.556e9 wrote 2e6 lines).
refused_quickly(["bode", "--from", "1556082420."], "limit")
refused_quickly(["bode", "--from", "15560820000"], "limit")
refused_quickly(["bode", "--from", "15202595"], "limit")  # 13 x 7800 hub zeros
refused_quickly(["compare", "--modes", "300..310"], "limit")
refused_quickly(["compare", "--map", "--modes", "400"], "limit")
refused_quickly(["step", "--model", "case1,case2,case3,servo,auto,case1,case2,servo",
                 "--time", "5", "--dt", "1e-6"], "limit")  # 8 x 5e6 samples
refused_quickly(["bench", "step", "--steps", "1000000000"], "limit")
refused_quickly(["bench", "step", "--modes", "200", "--steps", "100000000"], "limit")
refused_quickly(["bode", "--from", "1", "--to", "1000", "--points", "100000",
                 "--plot", os.path.join(d, "b.svg")], "--plot")
check(not os.path.exists(os.path.join(d, "b.svg")), "bode: no plot after a refusal")

# --- plots: what reaches gnuplot is bounded ----------------------------------
# A stand-in gnuplot counts the data lines it is sent and writes the plot.
fake = os.path.join(d, "bin")
os.mkdir(fake)
log = os.path.join(d, "gnuplot-lines")
with open(os.path.join(fake, "gnuplot"), "w") as f:
    f.write(f"""#!{sys.executable}
import re, sys
text = sys.stdin.read()
data = sum(1 for l in text.splitlines() if l[:1].isdigit() or l[:1] == '-')
numbers = sum(len(l.split()) for l in text.splitlines() if l[:1].isdigit() or l[:1] == '-')
open({log!r}, 'a').write(f"{{data}} {{numbers}}\\n")
m = re.search(r'set output "(.*)"', text)
open(m.group(1), 'w').write('<svg/>')
""")
os.chmod(os.path.join(fake, "gnuplot"), stat.S_IRWXU)
env = dict(os.environ, PATH=fake + os.pathsep + os.environ["PATH"])
for args in (["modes", "--bc", "pinned", "--modes", "10000", "--points", "1000"],
             ["modes", "--points", "1000000"],
             ["step", "--model", "case1,case2,case3,servo,auto,case1,case2,servo"]):
    if os.path.exists(log):
        os.remove(log)
    try:
        p = subprocess.run([SLEW, *args, "--plot", os.path.join(d, "m.svg"), "-o", os.devnull],
                           capture_output=True, text=True, env=env, timeout=120)
    except subprocess.TimeoutExpired:
        check(False, f"{args}: still running after the timeout")
        continue
    check(p.returncode == 0, f"{args}: exit {p.returncode} {p.stderr!r}")
    if os.path.exists(log):
        lines, numbers = map(int, open(log).read().split())
        # at most 20000 points of all curves (x and one y each: 40000 numbers,
        # the x column once per line for a table of curves)
        check(numbers <= 40000, f"{args}: {lines} lines, {numbers} numbers sent to gnuplot")
    else:
        check(False, f"{args}: gnuplot not run")

finish()
