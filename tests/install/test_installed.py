"""The installed package, as a user sees it.

`cmake --install` of the build into a fresh staging prefix, then:
  - the layout: headers, shared and static libraries, slew.pc, slew_io.pc
    and the CMake package;
  - the shared libraries export exactly the slew_* functions the headers
    declare, and libslew does not link the file-format libraries;
  - examples/c built three ways against the staged prefix: with its
    Makefile (pkg-config, shared libraries), with pkg-config --static and
    the archives, and with its CMakeLists.txt (find_package, shared and
    static targets);
  - every build run and its numbers checked against the committed mpmath
    references: beta_i, Gamma_i, phi_i(1) (ref/eigen_roots.json,
    ref/eigen_modes.json) to 1e-12, and the servo model's response of the
    default system (ref/models.json, re-simulated by ref/gen_sim.py) to
    1e-9 of each series' scale.

Run by CTest from tests/:
  python3 install/test_installed.py --build B --stage S --libdir L --cc CC --cmake CMAKE
"""
import argparse
import os
import re
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.normpath(os.path.join(HERE, "..", ".."))
EXAMPLES = os.path.join(SOURCE, "examples", "c")
sys.path.insert(0, os.path.join(HERE, "..", "e2e"))
sys.path.insert(0, os.path.join(HERE, "..", "ref"))
from slewtest import check, close, finish, ref  # noqa: E402
import gen_sim  # noqa: E402  (reference responses, mpmath)

# What the examples are run with, and the reference cases that match.
MODES_ARGS = [("1", "0", "3"), ("10", "1", "3")]  # kappa, j, n (refs: modes 1-3)
SYSTEM = os.path.join(SOURCE, "examples", "default.ini")  # = the default
STEP_RUNS = [("step", 0.5), ("cycloidal", 0.5)]  # profile, duration
STEP_SERIES = {"theta_ref": None, "hub_angle": 0, "tip_deflection": 1,
               "voltage": 3}  # column -> reference output index (None: u)
STEP_DT, STEP_EVERY, STEP_MODES = 1e-3, 50, 5


def sh(cmd, env=None, cwd=None):
    """Runs cmd; returns (returncode, stdout, stderr)."""
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=cwd,
                       timeout=600, stdin=subprocess.DEVNULL)
    return p.returncode, p.stdout, p.stderr


def must(cmd, what, **kw):
    rc, out, err = sh(cmd, **kw)
    check(rc == 0, f"{what}: {' '.join(cmd)} exited {rc}: {err.strip()[-2000:]}")
    return rc == 0, out


def table(text):
    """The numeric rows of an example's output ('#' lines are comments)."""
    return [[float(v) for v in line.split()] for line in text.splitlines()
            if line.strip() and not line.startswith("#")]


def needed(path):
    """The DT_NEEDED entries of an ELF file."""
    rc, out, _ = sh(["readelf", "-d", path])
    return re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", out) if rc == 0 else None


# --- references -------------------------------------------------------------

def mode_reference(kappa, j):
    """[(beta, Gamma, tip)] per mode for a spring hub, from the references."""
    def same(c):
        return (c["bc"] == "spring" and float(c["ratio"]) == float(kappa)
                and float(c["hub_inertia"]) == float(j))
    roots = next(c for c in ref("eigen_roots.json")["cases"] if same(c))["roots"]
    modes = next(c for c in ref("eigen_modes.json")["cases"] if same(c))["modes"]
    beta = {i: float(b) for i, b in roots}
    shape = {m["index"]: (float(m["slope0"]), float(m["tip"])) for m in modes}
    return beta, shape


def step_reference(profile, duration):
    """Rows [t, theta_ref, hub, tip deflection, voltage] of the printed
    samples, from the reference servo model of the default system."""
    system = next(s for s in ref("models.json")["systems"] if s["name"] == "default")
    model = next(m for m in system["models"]
                 if m["model"] == "servo" and m["modes"] == STEP_MODES)
    model = {"nstates": len(model["A"]), "A": model["A"], "Bu": model["Bu"],
             "C": model["C"], "Du": model["Du"]}
    import mpmath as mp
    ks = range(0, round(2 * duration / STEP_DT) + 1, STEP_EVERY)
    times = [k * mp.mpf(STEP_DT) for k in ks]
    rows = gen_sim.response(model, profile, 1.0, duration, None, times)
    out = []
    for k, r in zip(ks, rows):
        out.append([k * STEP_DT] + [float(r["u"]) if o is None else float(r["y"][o])
                                    for o in STEP_SERIES.values()])
    return out


# --- checks of one build of the examples --------------------------------------

def check_examples(bindir, env, how):
    beam_modes = os.path.join(bindir, "beam_modes")
    step_response = os.path.join(bindir, "step_response")
    for args in MODES_ARGS:
        ok, out = must([beam_modes, *args], f"{how}: beam_modes", env=env)
        if not ok:
            continue
        rows = table(out)
        beta, shape = mode_reference(args[0], args[1])
        check(len(rows) == int(args[2]), f"{how}: beam_modes {args}: {len(rows)} rows")
        for row in rows:
            i = int(row[0])
            what = f"{how}: beam_modes {' '.join(args)} mode {i}"
            close(row[1], beta[i], 1e-12, 0.0, f"{what} beta")
            close(row[2], beta[i] ** 2, 1e-12, 0.0, f"{what} beta^2")
            close(row[3], shape[i][0], 1e-12, 1e-12, f"{what} Gamma")
            close(row[4], shape[i][1], 1e-12, 1e-12, f"{what} phi(1)")
    for profile, duration in STEP_RUNS:
        ok, out = must([step_response, SYSTEM, profile, str(duration)],
                       f"{how}: step_response {profile}", env=env)
        if not ok:
            continue
        rows, want = table(out), REFERENCES[(profile, duration)]
        check(len(rows) == len(want), f"{how}: step_response {profile}: {len(rows)} rows")
        for c, name in enumerate(STEP_SERIES, start=1):
            scale = max(abs(w[c]) for w in want)
            for got, w in zip(rows, want):
                close(got[0], w[0], 0.0, 1e-12, f"{how}: step_response {profile} t")
                close(got[c], w[c], 1e-9, 1e-9 * scale,
                      f"{how}: step_response {profile} {name}(t = {w[0]:g})")
    # A bad file: one line on stderr, no samples, a non-zero exit.
    rc, out, err = sh([step_response, os.path.join(bindir, "missing.ini")], env=env)
    check(rc == 2 and out == "" and len(err.splitlines()) == 1 and "missing.ini" in err,
          f"{how}: step_response missing.ini: rc {rc}, stdout {out!r}, stderr {err!r}")


def main():
    ap = argparse.ArgumentParser()
    for opt in ("--build", "--stage", "--libdir", "--cc", "--cmake"):
        ap.add_argument(opt, required=True)
    a = ap.parse_args()
    stage = os.path.abspath(a.stage)
    libdir = os.path.join(stage, a.libdir)
    work = os.path.join(os.path.abspath(a.build), "install-test")
    for d in (stage, work):
        shutil.rmtree(d, ignore_errors=True)
    os.makedirs(work)

    # --- the install and its layout ------------------------------------------
    ok, _ = must([a.cmake, "--install", a.build, "--prefix", stage], "cmake --install")
    if not ok:
        finish()
    for f in ["include/slew.h", "include/slew_io.h", "include/slew_analysis.h", "include/slew_sweep.h",
              "include/slew_fit.h", "include/slew_nlsim.h", "include/slew_bench.h",
              f"{a.libdir}/libslew.a", f"{a.libdir}/libslew_io.a",
              f"{a.libdir}/pkgconfig/slew.pc", f"{a.libdir}/pkgconfig/slew_io.pc",
              f"{a.libdir}/cmake/slew/slewConfig.cmake",
              f"{a.libdir}/cmake/slew/slewConfigVersion.cmake"]:
        check(os.path.isfile(os.path.join(stage, f)), f"installed {f}")
    core_so = os.path.join(libdir, "libslew.so")
    io_so = os.path.join(libdir, "libslew_io.so")
    for so in (core_so, io_so):
        check(os.path.islink(so) and os.path.isfile(so), f"{so}: a link to the versioned library")

    # --- exported symbols, dependencies of the core ---------------------------
    declared = set()
    for h in ("slew.h", "slew_io.h", "slew_analysis.h", "slew_sweep.h", "slew_fit.h", "slew_nlsim.h",
              "slew_bench.h"):
        with open(os.path.join(stage, "include", h)) as f:
            declared |= set(re.findall(r"\b(slew_\w+)\(", f.read()))
    exported = set()
    for so in (core_so, io_so):
        rc, out, _ = sh(["nm", "-D", "--defined-only", so])
        check(rc == 0, f"nm {so}")
        exported |= {l.split()[2] for l in out.splitlines() if len(l.split()) == 3}
    # The silent LAPACK error handlers (src/numcheck.c) are exported too.
    exported -= {"xerbla_", "LAPACKE_xerbla"}
    check(exported == declared,
          f"exported symbols = declared functions: extra {sorted(exported - declared)}, "
          f"missing {sorted(declared - exported)}")
    core_needs = needed(core_so) or []
    check(any("lapack" in n for n in core_needs), f"libslew needs LAPACK: {core_needs}")
    check(not any(x in n for n in core_needs for x in ("inih", "matio", "jansson", "slew_io")),
          f"libslew links no file-format library: {core_needs}")

    env = dict(os.environ, PKG_CONFIG_PATH=os.path.join(libdir, "pkgconfig"),
               LD_LIBRARY_PATH=libdir)
    env.pop("PKG_CONFIG_LIBDIR", None)

    # --- pkg-config, shared: the examples' own Makefile -------------------------
    out_make = os.path.join(work, "make")
    os.makedirs(out_make)
    ok, _ = must(["make", "-s", "-C", out_make, "-f", os.path.join(EXAMPLES, "Makefile"),
                  f"VPATH={EXAMPLES}", f"CC={a.cc}", "CFLAGS=-O2 -Wall -Wextra -Werror"],
                 "make (pkg-config)", env=env)
    if ok:
        needs = needed(os.path.join(out_make, "beam_modes")) or []
        check(any(n.startswith("libslew.so") for n in needs)
              and not any("slew_io" in n or "inih" in n or "matio" in n for n in needs),
              f"beam_modes (shared) needs libslew only: {needs}")
        check_examples(out_make, env, "pkg-config")

    # --- pkg-config --static: the archives in place of -lslew_io -lslew -----------
    out_static = os.path.join(work, "static")
    os.makedirs(out_static)
    archives = {"-lslew": os.path.join(libdir, "libslew.a"),
                "-lslew_io": os.path.join(libdir, "libslew_io.a")}
    for prog, pkg in (("beam_modes", "slew"), ("step_response", "slew_io")):
        ok, flags = must(["pkg-config", "--static", "--cflags", "--libs", pkg],
                         f"pkg-config --static {pkg}", env=env)
        if not ok:
            continue
        args = [archives.get(t, t) for t in flags.split()]
        ok, _ = must([a.cc, "-O2", "-o", os.path.join(out_static, prog),
                      os.path.join(EXAMPLES, prog + ".c"), *args],
                     f"cc {prog} (pkg-config --static)", env=env)
        if ok:
            needs = needed(os.path.join(out_static, prog)) or []
            check(not any(n.startswith("libslew") for n in needs),
                  f"{prog} (static) needs no libslew: {needs}")
    check_examples(out_static, env, "pkg-config --static")

    # --- find_package: the examples' CMakeLists.txt, shared and static -----------
    for flavour in ("OFF", "ON"):
        how = f"find_package (static {flavour})"
        bdir = os.path.join(work, f"cmake-static-{flavour}")
        ok, _ = must([a.cmake, "-S", EXAMPLES, "-B", bdir, f"-DCMAKE_C_COMPILER={a.cc}",
                      f"-DCMAKE_PREFIX_PATH={stage}", f"-DSLEW_EXAMPLES_STATIC={flavour}",
                      "-DCMAKE_C_FLAGS=-Wall -Wextra -Werror"], f"{how}: configure", env=env)
        if not ok:
            continue
        with open(os.path.join(bdir, "CMakeCache.txt")) as f:
            found = re.search(r"^slew_DIR:PATH=(.*)$", f.read(), re.M)
        check(found and found.group(1).startswith(stage), f"{how}: slew found in the stage: {found}")
        ok, _ = must([a.cmake, "--build", bdir], f"{how}: build", env=env)
        if ok:
            # The shared flavour runs through CMake's rpath, not the environment.
            check_examples(bdir, dict(env, LD_LIBRARY_PATH=""), how)
    finish()


REFERENCES = {run: step_reference(*run) for run in STEP_RUNS}

if __name__ == "__main__":
    main()
