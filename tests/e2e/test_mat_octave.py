"""`slew model --format mat` files are real MATLAB v5 files: GNU Octave
loads them, its eig(A) matches slew's poles and its control package builds
ss(S.A, S.B, S.C, S.D) with the same poles and DC gain; scipy.io.loadmat
reads the same matrices as the JSON output and scipy.signal.StateSpace
takes them under the names every control tool uses (A, B, C, D)."""
import json
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from slewtest import check, close, finish, run, run_json, tmpdir  # noqa: E402

d = tmpdir()
EX = os.path.join("..", "examples")
CASES = [([], "case2", 4), ([os.path.join(EX, "geared.ini")], "case1", 3),
         ([os.path.join(EX, "hub-inertia.ini")], "servo", 5),
         ([os.path.join(EX, "direct-drive.ini")], "open-clamped", 3),
         ([], "case3", 4)]

octave = shutil.which("octave-cli") or shutil.which("octave")
check(octave is not None, "GNU Octave is installed (Makefile DEBIAN_PACKAGES: octave)")

for sysargs, model, modes in CASES:
    mat = os.path.join(d, f"{model}.mat")
    rc, out, err = run("model", *sysargs, "--model", model, "--modes", modes,
                       "--format", "mat", "-o", mat)
    if not check(rc == 0 and out == "" and os.path.exists(mat), f"mat {model}: {err}"):
        continue
    check(not [x for x in os.listdir(d) if ".tmp-" in x], "no temporary left")
    js = run_json("model", *sysargs, "--model", model, "--modes", modes)
    poles = run_json("poles", *sysargs, "--model", model, "--modes", modes)
    if not js or not poles:
        continue

    if octave:
        # Octave prints each eigenvalue with %.17g; sizes and names too.
        script = (
            f"S = load('{mat}');"
            "e = eig(S.A);"
            "printf('%d %d %d\\n', rows(S.A), columns(S.A), numel(S.states));"
            "printf('%s\\n', S.model);"
            "printf('%s ', S.outputs{:}); printf('\\n');"
            "printf('%.17g %.17g\\n', [real(e) imag(e)]');"
            "printf('BU %.17g\\n', norm(S.B - [zeros(rows(S.M),1); S.M \\ S.F]) / norm(S.B));"
            # The control package's ss() takes the names as they are.
            "pkg load control;"
            "sys = ss(S.A, S.B, S.C, S.D);"
            "[a, b, c, d] = ssdata(sys);"
            "printf('SS %d %d %d\\n', isequal(a, S.A), isequal(b, S.B) && isequal(c, S.C) && isequal(d, S.D), size(sys, 1));"
        )
        p = subprocess.run([octave, "--no-gui", "--quiet", "--no-window-system", "--eval", script]
                           if octave.endswith("octave") else [octave, "--quiet", "--eval", script],
                           capture_output=True, text=True, timeout=120)
        if check(p.returncode == 0, f"octave load {model}: {p.stderr.strip()}"):
            lines = p.stdout.strip().splitlines()
            r, c, nst = map(int, lines[0].split())
            check(r == c == len(js["A"]) == nst, f"octave sizes {model}")
            check(lines[1] == model, f"octave model name {lines[1]!r}")
            check(lines[2].split() == js["outputs"], f"octave outputs {lines[2]!r}")
            ev = [tuple(map(float, l.split())) for l in lines[3:] if l[:2] not in ("BU", "SS")]
            bu = [float(l.split()[1]) for l in lines if l.startswith("BU")]
            check(bu and bu[0] < 1e-12, f"octave: B = [0; M \\ F] ({bu})")
            ss = [l.split()[1:] for l in lines if l.startswith("SS")]
            check(ss == [["1", "1", "11"]], f"octave ss(S.A, S.B, S.C, S.D) {model}: {ss}")
            # Octave's poles, folded as slew lists them (im >= 0 once).
            big = max(abs(complex(*e)) for e in ev)
            mine = poles["poles"]
            octp = sorted([e for e in ev if e[1] >= 0], key=lambda e: abs(complex(*e)))
            check(len(octp) == len(mine), f"octave {model}: {len(octp)} poles vs {len(mine)}")
            for p_ in mine:
                z = complex(p_["re"], p_["im"])
                nearest = min(abs(complex(*e) - z) for e in octp)
                # Two independent dgeev runs (Octave balances and solves A
                # itself): agreement to ~eps ||A||; the Jordan block of an
                # open loop's rigid mode to sqrt(eps) ||A|| in Octave.
                tol = 1e-9 * big if model.startswith("open") and z == 0 else 1e-11 * big
                check(nearest <= tol, f"octave eig vs slew pole {z} ({model}): off by {nearest}")

    # scipy reads the same matrices the JSON has.
    code = (
        "import json, sys, scipy.io\n"
        f"m = scipy.io.loadmat({mat!r})\n"
        "import scipy.signal\n"
        "out = {k: m[k].tolist() for k in ('M', 'Dmp', 'K', 'F', 'A', 'B', 'C', 'D')}\n"
        "ss = scipy.signal.StateSpace(m['A'], m['B'], m['C'], m['D'])\n"
        "out['ss_shape'] = [ss.A.shape[0], ss.C.shape[0], ss.B.shape[1]]\n"
        "out['model'] = str(m['model'][0])\n"
        "out['modes'] = float(m['modes'][0][0])\n"
        "out['states'] = [str(s[0]) for s in m['states'][0]]\n"
        "out['outputs'] = [str(s[0]) for s in m['outputs'][0]]\n"
        "print(json.dumps(out))\n"
    )
    py = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
    p = subprocess.run([py, "-c", code], capture_output=True, text=True, timeout=120)
    if check(p.returncode == 0, f"scipy.io.loadmat {model}: {p.stderr.strip()[-300:]}"):
        sm = json.loads(p.stdout)
        check(sm["model"] == model and sm["modes"] == modes, "scipy model/modes")
        check(sm["states"] == js["states"] and sm["outputs"] == js["outputs"], "scipy names")
        for k in ("M", "Dmp", "K", "A", "C"):
            check(sm[k] == js[k], f"scipy {model} {k} equals the JSON (bit for bit)")
        for k in ("F", "B", "D"):
            check([x[0] for x in sm[k]] == js[k], f"scipy {model} {k} equals the JSON")
        check(sm["ss_shape"] == [len(js["A"]), 11, 1],
              f"scipy.signal.StateSpace(A, B, C, D) {model}: {sm['ss_shape']}")

finish()
