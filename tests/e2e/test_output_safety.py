"""End-to-end tests of what -o, --plot and `report -o` do to what is already
there (issue 8, sections 1 and 4): a device, FIFO, symbolic link or hard
link is never replaced, a file keeps its mode (and owner, as root), a
directory is replaced by a report only when it is an earlier report, two
outputs naming one file (or the output naming the input) are refused before
anything is written, a signal removes the temporaries and exits 128+signal,
and gnuplot's messages become one slew line.

Every check here failed on the code before this test was written. Checks
that need root (mknod, chown) are skipped without it; no test touches
/dev/null itself (a regression there would break the machine)."""
import glob
import os
import shutil
import signal
import socket
import stat
import subprocess
import time

from slewtest import SLEW, bad, check, finish, run, tmpdir

ROOT = os.geteuid() == 0
EXAMPLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples", "default.ini")


def write(path, text):
    with open(path, "w") as fp:
        fp.write(text)


def read(path):
    try:
        with open(path) as fp:
            return fp.read()
    except OSError:
        return None


def mknod(path, kind, major, minor):
    """A private device node (root only); None where it cannot be made."""
    try:
        os.mknod(path, 0o666 | kind, os.makedev(major, minor))
        return path
    except OSError:
        return None


def rm_f(path):
    if os.path.lexists(path):
        os.remove(path)


def temps(d):
    return [f for f in os.listdir(d) if ".tmp-" in f or ".old-" in f]


def ok(args, what):
    rc, out, err = run(*args)
    check(rc == 0 and err == "", f"{what}: exit {rc}, stderr {err[:300]!r}")
    return rc == 0


def files(d):
    eigen = run("eigen")[1]
    # A symbolic link to a regular file: the target is replaced, the link
    # stays a link.
    real, link = os.path.join(d, "real.txt"), os.path.join(d, "link.txt")
    write(real, "keep\n")
    os.symlink("real.txt", link)
    ok(["eigen", "-o", link], "eigen -o LINK")
    check(os.path.islink(link) and os.readlink(link) == "real.txt", "-o LINK: the link was replaced")
    check(read(real) == eigen, "-o LINK: the link's target did not get the output")
    # A link into another directory: the temporary goes beside the target.
    sub = os.path.join(d, "sub")
    os.mkdir(sub)
    write(os.path.join(sub, "far.txt"), "x")
    os.symlink(os.path.join("sub", "far.txt"), os.path.join(d, "far-link"))
    ok(["eigen", "-o", os.path.join(d, "far-link")], "eigen -o LINK-to-subdir")
    check(read(os.path.join(sub, "far.txt")) == eigen and os.path.islink(os.path.join(d, "far-link")),
          "-o LINK into another directory")
    # A dangling link: its target is created (like the shell and curl -o).
    os.symlink("made.txt", os.path.join(d, "dangling"))
    ok(["eigen", "-o", os.path.join(d, "dangling")], "eigen -o DANGLING")
    check(os.path.islink(os.path.join(d, "dangling")) and read(os.path.join(d, "made.txt")) == eigen,
          "-o DANGLING: target not created or link replaced")
    # A hard link is not broken: every name sees the new content.
    h1, h2 = os.path.join(d, "h1"), os.path.join(d, "h2")
    write(h1, "old\n")
    os.link(h1, h2)
    ino = os.stat(h1).st_ino
    ok(["eigen", "-o", h1], "eigen -o HARDLINK")
    check(os.stat(h1).st_ino == ino and os.stat(h2).st_ino == ino, "-o HARDLINK: the hard link was broken")
    check(read(h2) == eigen, "-o HARDLINK: the other name did not get the output")
    # A failure before the output is complete leaves a hard-linked file
    # untouched (bad option: nothing opened; then a failing plot).
    write(h1, "old\n")
    bad(["eigen", "--modes", "0", "-o", h1], "--modes")
    check(read(h2) == "old\n", "a failed run changed a hard-linked file")
    # The mode is kept: a 0600 file stays 0600.
    p = os.path.join(d, "private.txt")
    write(p, "secret\n")
    os.chmod(p, 0o600)
    ok(["eigen", "-o", p], "eigen -o 0600-file")
    check(stat.S_IMODE(os.stat(p).st_mode) == 0o600, f"-o 0600 file came back {oct(os.stat(p).st_mode)}")
    pm = os.path.join(d, "private.mat")
    write(pm, "secret\n")
    os.chmod(pm, 0o640)
    ok(["model", "--format", "mat", "-o", pm], "model --format mat -o 0640-file")
    check(stat.S_IMODE(os.stat(pm).st_mode) == 0o640, f"mat -o 0640 file came back {oct(os.stat(pm).st_mode)}")
    # A FIFO is written through, never replaced.
    fifo = os.path.join(d, "fifo")
    os.mkfifo(fifo)
    rd = os.open(fifo, os.O_RDONLY | os.O_NONBLOCK)
    ok(["eigen", "-o", fifo], "eigen -o FIFO")
    data = b""
    while True:
        try:
            c = os.read(rd, 65536)
        except BlockingIOError:
            break
        if not c:
            break
        data += c
    os.close(rd)
    check(stat.S_ISFIFO(os.lstat(fifo).st_mode), "-o FIFO: the FIFO was replaced")
    check(data.decode() == eigen, "-o FIFO: the output did not come through the FIFO")
    # A socket is refused with one line and stays.
    sock_path = os.path.join(d, "sock")
    s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    s.bind(sock_path)
    bad(["eigen", "-o", sock_path], "socket")
    check(stat.S_ISSOCK(os.lstat(sock_path).st_mode), "-o SOCKET: the socket was replaced")
    s.close()
    # Descriptor names write to the open descriptor: appending to a file
    # through /dev/stdout keeps what was there. (/proc/self/fd/1, which
    # /dev/stdout leads to: a regression cannot replace anything there.)
    log = os.path.join(d, "log.txt")
    write(log, "first\n")
    with open(log, "a") as fp:
        rc = subprocess.run([SLEW, "eigen", "-o", "/proc/self/fd/1"], stdout=fp, stderr=subprocess.PIPE,
                            stdin=subprocess.DEVNULL).returncode
    check(rc == 0 and read(log) == "first\n" + eigen, "-o /dev/stdout >> FILE: not appended")
    if ROOT:
        # A character device (a private copy of /dev/null) stays one, also
        # for the MAT writer (the reproducer was -o /dev/null as root).
        null = mknod(os.path.join(d, "null"), stat.S_IFCHR, 1, 3)
        if null:
            os.symlink("null", os.path.join(d, "null.svg"))
            for args in (["model", "--format", "mat", "-o", null], ["eigen", "-o", null],
                         ["poles", "--plot", os.path.join(d, "null.svg")]):
                rc, out, err = run(*args)
                check(rc == 0, f"{' '.join(args)} to a device: exit {rc} {err!r}")
                check(stat.S_ISCHR(os.lstat(null).st_mode), f"{' '.join(args)}: the character device was replaced")
        blk = mknod(os.path.join(d, "blk"), stat.S_IFBLK, 7, 200)
        if blk:
            bad(["eigen", "-o", blk], "block device")
            check(stat.S_ISBLK(os.lstat(blk).st_mode), "-o BLOCKDEV: replaced")
        # As root the owner and group are kept.
        own = os.path.join(d, "owned.txt")
        write(own, "x")
        os.chown(own, 12345, 23456)
        ok(["eigen", "-o", own], "eigen -o OTHER-USERS-FILE")
        st = os.stat(own)
        check((st.st_uid, st.st_gid) == (12345, 23456), f"-o as root: owner became {st.st_uid}:{st.st_gid}")
    check(temps(d) == [] and temps(sub) == [], f"temporaries left: {temps(d)} {temps(sub)}")


def same_file(d):
    # Two outputs that are one file: refused before anything is written.
    x = os.path.join(d, "x.svg")
    bad(["poles", "--plot", x, "-o", x], "same file")
    check(not os.path.exists(x), "--plot x -o x: wrote x")
    bad(["bode", "--at", "1,2", "--plot", x, "-o", os.path.join(d, ".", "x.svg")], "same file")
    check(not os.path.exists(x), "--plot x -o ./x: wrote x")
    bad(["bode", "--at", "1,2", "--output", x, "--plot", x], "same file")
    check(not os.path.exists(x), "bode --output x --plot x: wrote x")
    write(x, "keep")
    os.symlink("x.svg", os.path.join(d, "lx.svg"))
    for cmd in (["poles"], ["modes"], ["step"], ["compare", "--modes", "1..2"], ["slope"]):
        bad([*cmd, "--plot", os.path.join(d, "lx.svg"), "-o", x], "same file", f"{cmd[0]} --plot LINK -o TARGET")
    check(read(x) == "keep", "--plot LINK -o TARGET: the file was written")
    # The output naming the input SYSTEM file.
    sysf = os.path.join(d, "sys.ini")
    shutil.copy(EXAMPLE, sysf)
    before = read(sysf)
    bad(["info", sysf, "-o", sysf], "SYSTEM")
    os.symlink("sys.ini", os.path.join(d, "sys-link.ini"))
    bad(["poles", os.path.join(d, "sys-link.ini"), "--format", "json", "-o", sysf], "SYSTEM")
    os.symlink("sys.ini", os.path.join(d, "sys-link.svg"))
    bad(["bode", sysf, "--at", "1", "--plot", os.path.join(d, "sys-link.svg")], "SYSTEM")
    check(read(sysf) == before, "the SYSTEM file was overwritten")
    # Different files are fine, and so is the same option given twice.
    ok(["poles", "--plot", os.path.join(d, "p.svg"), "-o", os.path.join(d, "p.txt")], "poles --plot A -o B")
    ok(["eigen", "-o", os.path.join(d, "e.txt"), "-o", os.path.join(d, "e.txt")], "eigen -o A -o A")
    check(temps(d) == [], f"temporaries left: {temps(d)}")


def report_dirs(d):
    # The reproducer: an unrelated project directory is refused, untouched.
    proj = os.path.join(d, "proj")
    os.makedirs(os.path.join(proj, "src"))
    write(os.path.join(proj, "report.md"), "x")
    write(os.path.join(proj, "thesis.tex"), "y")
    write(os.path.join(proj, "src", "main.c"), "z")
    bad(["report", "-o", proj, "--modes", "2"], "refusing")
    check(sorted(os.listdir(proj)) == ["report.md", "src", "thesis.tex"] and
          read(os.path.join(proj, "thesis.tex")) == "y" and read(os.path.join(proj, "src", "main.c")) == "z",
          "report -o PROJECT touched the project")
    # An earlier report is replaced; with a foreign file or an edited file
    # in it, it no longer is one.
    rep = os.path.join(d, "rep")
    ok(["report", "-o", rep, "--modes", "2"], "report -o NEW")
    check(os.path.isfile(os.path.join(rep, ".slew-report")), "report: no manifest")
    ok(["report", "-o", rep, "--modes", "2"], "report -o EARLIER-REPORT")
    write(os.path.join(rep, "notes.txt"), "mine")
    bad(["report", "-o", rep, "--modes", "2"], "notes.txt")
    check(os.path.isfile(os.path.join(rep, "notes.txt")), "report deleted a file it did not write")
    rm_f(os.path.join(rep, "notes.txt"))
    with open(os.path.join(rep, "report.md"), "a") as fp:
        fp.write("my annotation\n")
    bad(["report", "-o", rep, "--modes", "2"], "changed")
    check((read(os.path.join(rep, "report.md")) or "").endswith("my annotation\n"),
          "report replaced an edited report.md")
    # A subdirectory is never part of a report.
    rm_f(os.path.join(rep, "report.md"))
    os.mkdir(os.path.join(rep, "report.md"))
    bad(["report", "-o", rep, "--modes", "2"], "refusing")
    check(os.path.isdir(os.path.join(rep, "report.md")), "report replaced a directory inside the report")
    # -o LINK to a directory: the link stays, the report goes where it points.
    tgt = os.path.join(d, "target")
    os.mkdir(tgt)
    lnk = os.path.join(d, "rlink")
    os.symlink("target", lnk)
    for i in range(2):
        rc, out, err = run("report", "-o", lnk, "--modes", "2", timeout=900)
        check(rc == 0 and out == os.path.join(lnk, "report.md") + "\n", f"report -o LINK ({i}): {rc} {err[:200]!r}")
        check(os.path.islink(lnk) and os.readlink(lnk) == "target", f"report -o LINK ({i}): the link was replaced")
        check(os.path.isfile(os.path.join(tgt, "report.md")), f"report -o LINK ({i}): no report in the target")
    check(temps(d) == [], f"report: temporaries left: {temps(d)}")


def interrupt(args, started, sig, left, what):
    """Runs slew args, sends sig once a file matching started exists, then
    checks the exit code and that nothing matching left remains."""
    p = subprocess.Popen([SLEW, *args], stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE)
    while p.poll() is None and not glob.glob(started):
        time.sleep(0.01)
    p.send_signal(sig)
    p.communicate(timeout=300)
    check(p.returncode == 128 + sig, f"{what}, {sig.name}: exit {p.returncode} (expected {128 + sig})")
    check(glob.glob(left) == [], f"{what}, {sig.name}: left {glob.glob(left)}")


def signals(d):
    """A signal during a long `step -o` or a `report`: the temporaries go,
    the exit code is 128 + the signal. The signal is sent once the
    temporary exists (no timing)."""
    st = os.path.join(d, "st.csv")
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        interrupt(["step", "--model", "case1,case2,servo", "--time", "300", "--dt", "1e-4", "--format", "csv",
                   "-o", st], st + ".tmp-*", sig, st + "*", "step -o")
    rep = os.path.join(d, "sigrep")
    for sig in (signal.SIGINT, signal.SIGTERM):
        interrupt(["report", "-o", rep], rep + ".tmp-*/*.json", sig, rep + "*", "report")


def gnuplot(d):
    # Warnings of a figure gnuplot did draw (a one-point range it widened)
    # are not passed through.
    b = os.path.join(d, "b.svg")
    rc, out, err = run("bode", "--at", "1", "--plot", b)
    check(rc == 0 and err == "", f"bode --at 1 --plot: exit {rc}, stderr {err!r}")
    check(os.path.isfile(b) and os.path.getsize(b) > 0, "bode --at 1 --plot: no figure")
    # gnuplot missing: one slew line that says so, not the shell's.
    env = dict(os.environ, PATH="/nonexistent")
    for args in (["bode", "--plot", os.path.join(d, "q.svg")], ["slope", "--plot", os.path.join(d, "s.svg")]):
        p = subprocess.run([SLEW, *args], capture_output=True, text=True, env=env, stdin=subprocess.DEVNULL)
        lines = p.stderr.splitlines()
        check(p.returncode == 1 and len(lines) == 1 and lines[0].startswith("slew: ") and "gnuplot" in lines[0],
              f"{args[0]} --plot without gnuplot: exit {p.returncode}, stderr {p.stderr!r}")
        check(not os.path.exists(args[-1]), f"{args[0]} --plot without gnuplot: wrote the figure")
    # report without gnuplot: one line for all its missing figures.
    ng = os.path.join(d, "nognuplot")
    p = subprocess.run([SLEW, "report", "--modes", "2", "-o", ng], capture_output=True, text=True, env=env,
                       stdin=subprocess.DEVNULL, timeout=900)
    check(p.returncode == 0 and len(p.stderr.splitlines()) == 1, f"report without gnuplot: {p.returncode} {p.stderr!r}")
    # report on a system where several parts fail: one line, and nothing
    # asks whether gnuplot is installed when it is. (Under the sanitizers
    # the huge system still stops in LAPACK's xerbla: issue 8 section 2.)
    kp0 = os.path.join(d, "kp0.ini")
    write(kp0, read(EXAMPLE).replace("Kp = 157.5 ", "Kp = 0 "))
    huge = os.path.join(d, "huge.ini")
    write(huge, read(EXAMPLE).replace("EI = 7.875 ", "EI = 1e308 ").replace("Ra = 2.0 ", "Ra = 1e300 "))
    for sysf in [kp0] + ([huge] if os.environ.get("SLEW_SANITIZE", "0") in ("0", "FALSE", "") else []):
        rc, out, err = run("report", sysf, "-o", os.path.join(d, "badrep"), timeout=900)
        lines = err.splitlines()
        check(len(lines) == 1 and lines[0].startswith("slew: ") and "is gnuplot installed" not in err,
              f"report on {os.path.basename(sysf)}: {len(lines)} stderr lines: {err[:400]!r}")
    check(temps(d) == [], f"gnuplot: temporaries left: {temps(d)}")


def main():
    d = tmpdir()
    for part in (files, same_file, report_dirs, signals, gnuplot):
        sub = os.path.join(d, part.__name__)
        os.mkdir(sub)
        part(sub)
    shutil.rmtree(d, ignore_errors=True)
    finish()


main()
