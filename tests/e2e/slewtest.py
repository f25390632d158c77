"""Shared helpers for the end-to-end tests of the slew CLI.

Each test script is run by CTest as `python3 test_X.py PATH_TO_SLEW` from the
tests/ folder. Numbers are compared as numbers, never as text."""
import json
import math
import os
import subprocess
import sys
import tempfile

SLEW = sys.argv[1] if len(sys.argv) > 1 else os.environ.get("SLEW", "slew")
REF = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "ref")
_failures = []
_passed = 0


def run(*args, timeout=120, stdin=None):
    """Runs slew with args; returns (returncode, stdout, stderr)."""
    p = subprocess.run([SLEW, *map(str, args)], capture_output=True, text=True,
                       timeout=timeout, stdin=subprocess.DEVNULL if stdin is None else stdin)
    return p.returncode, p.stdout, p.stderr


def run_json(*args, **kw):
    rc, out, err = run(*args, "--format", "json", **kw)
    check(rc == 0, f"slew {' '.join(map(str, args))} exited {rc}: {err.strip()}")
    return json.loads(out) if rc == 0 else None


def ref(name):
    with open(os.path.join(REF, name)) as f:
        return json.load(f)


def check(cond, what):
    global _passed
    if cond:
        _passed += 1
    else:
        _failures.append(what)
        print("FAIL:", what, file=sys.stderr)
    return cond


def close(a, b, rtol, atol=0.0, what=""):
    ok = a is not None and b is not None and math.isfinite(a) and abs(a - b) <= atol + rtol * abs(b)
    return check(ok, f"{what}: {a!r} vs reference {b!r} (rtol {rtol}, atol {atol})")


def bad(args, needle, what=None):
    """The command must fail with exactly one stderr line containing needle,
    print nothing on stdout, and not crash (exit code 1 or 2)."""
    rc, out, err = run(*args)
    lines = [l for l in err.splitlines() if l.strip()]
    desc = what or f"slew {' '.join(map(str, args))}"
    check(rc in (1, 2), f"{desc}: exit code {rc} (expected 1 or 2); stderr={err!r}")
    check(len(lines) == 1, f"{desc}: expected one stderr line, got {lines!r}")
    check(needle.lower() in err.lower(), f"{desc}: stderr {err!r} lacks {needle!r}")
    check(out == "", f"{desc}: stdout not empty: {out[:200]!r}")


def tmpdir():
    return tempfile.mkdtemp(prefix="slew-e2e-")


def finish():
    print(f"{_passed} passed, {len(_failures)} failed")
    sys.exit(1 if _failures else 0)
