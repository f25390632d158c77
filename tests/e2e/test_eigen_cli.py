"""End-to-end tests of `slew eigen`, `slew table2`, `slew modes`, `slew slope`
and `slew bench eigen`: numbers from the CLI's JSON against the mpmath
references of tests/ref/gen_eigen.py (eigen_roots.json, eigen_modes.json,
and eigen_si.json for SYSTEM files in SI),
bad inputs (one stderr line, non-zero exit, nothing on stdout), plots
written, and no output file clobbered or half-written on failure."""
import json
import math
import os

from slewtest import bad, check, close, finish, ref, run, run_json, tmpdir

ROOTS = ref("eigen_roots.json")
MODES = ref("eigen_modes.json")
SI = ref("eigen_si.json")


def num(s):
    return math.inf if s == "inf" else float(s)


def find(table, bc, ratio, j):
    for c in table["cases"]:
        if c["bc"] == bc and num(c["ratio"]) == num(ratio) and float(c["hub_inertia"]) == float(j):
            return c
    raise KeyError((bc, ratio, j))


def bc_args(bc, ratio, j):
    if bc != "spring":
        return ["--bc", bc]
    return ["--bc", "spring", "--ratio", ratio, "--hub-inertia", j]


# --- slew eigen: roots against the references, to 1e-15 relative ---------
for bc, ratio, j, n in [("clamped", "inf", "0", 40), ("pinned", "0", "0", 40), ("spring", "1e-10", "0", 40),
                        ("spring", "1", "0", 300), ("spring", "1e12", "0", 40), ("spring", "1", "1", 300),
                        ("spring", "1", "10", 40), ("spring", "0", "1", 40), ("spring", "1e3", "10", 40)]:
    c = find(ROOTS, bc, ratio, j)
    out = run_json("eigen", *bc_args(bc, ratio, j), "--modes", n)
    if out is None:
        continue
    check(out["bc"] == bc, f"eigen bc {out['bc']} != {bc}")
    check(len(out["modes"]) == n, f"eigen {bc} {ratio} {j}: {len(out['modes'])} modes, expected {n}")
    got = {m["index"]: m for m in out["modes"]}
    for i, want in c["roots"]:
        if i <= n:
            w = float(want)
            if w == 0:
                check(got[i]["beta"] == 0, f"eigen {bc} {ratio}: rigid mode beta {got[i]['beta']}")
            else:
                close(got[i]["beta"], w, 1e-15, 0, f"eigen {bc} kappa={ratio} j={j} beta_{i}")
                close(got[i]["omega"], w * w, 3e-15, 0, f"eigen {bc} kappa={ratio} j={j} omega_{i}")

# Modal quantities against the mode references.
for c in MODES["cases"]:
    bc, ratio, j = c["bc"], c["ratio"], c["hub_inertia"]
    idx = [m["index"] for m in c["modes"] if m["index"] <= 100]
    out = run_json("eigen", *bc_args(bc, ratio, j), "--modes", max(idx))
    if out is None:
        continue
    for m in c["modes"]:
        i = m["index"]
        if i > max(idx):
            continue
        g = out["modes"][i - 1]
        tol = 1e-14 * (1 + i / 10)
        for key in ("slope0", "tip", "inertia"):
            close(g[key], float(m[key]), tol, 1e-15, f"eigen {bc} kappa={ratio} j={j} mode {i} {key}")

# SI columns: omega = beta^2 / tau0, tau0 = L^2 sqrt(rho/EI), phi_dim = phi / sqrt(rho L).
L, EI, rho = 0.75, 12.5, 0.4
c = find(MODES, "spring", "10", "1")
out = run_json("eigen", "--ratio", "10", "--hub-inertia", "1", "--modes", "3", "--length", L, "--EI", EI,
               "--rho", rho)
if out:
    tau0 = L * L * math.sqrt(rho / EI)
    close(out["si"]["tau0"], tau0, 1e-15, 0, "eigen SI tau0")
    for m in c["modes"]:
        i = m["index"]
        if i > 3:
            continue
        g = out["modes"][i - 1]
        close(g["omega_si"], float(m["omega"]) / tau0, 1e-14, 0, f"eigen SI omega_{i}")
        close(g["freq_hz"], float(m["omega"]) / tau0 / (2 * math.pi), 1e-14, 0, f"eigen SI freq_{i}")
        close(g["slope0_si"], float(m["slope0"]) / (L * math.sqrt(rho * L)), 1e-13, 0, f"eigen SI Gamma_{i}")
        close(g["tip_si"], float(m["tip"]) / math.sqrt(rho * L), 1e-13, 0, f"eigen SI tip_{i}")
        close(g["inertia_si"], float(m["inertia"]) * math.sqrt(rho * L ** 3), 1e-13, 0, f"eigen SI inertia_{i}")

# A SYSTEM file: the beam on its servo spring, kL/EI and j from the file,
# SI frequencies f = beta^2 sqrt(EI / (rho L^4)) / (2 pi) (eigen_si.json).
for sysref in SI["systems"]:
    path = os.path.join("..", sysref["file"])
    out = run_json("eigen", path, "--modes", 4)
    if out is None:
        continue
    what = f"eigen {sysref['name']}"
    check(out["bc"] == "spring", f"{what}: bc {out['bc']}")
    close(out["ratio"], float(sysref["ratio"]), 1e-15, 0, f"{what} kL/EI")
    close(out["hub_inertia"], float(sysref["hub_inertia"]), 1e-15, 0, f"{what} j")
    close(out["si"]["tau0"], float(sysref["tau0"]), 1e-15, 0, f"{what} tau0")
    for key in ("length", "EI", "rho"):
        close(out["si"][key], float(sysref[key]), 1e-15, 0, f"{what} {key}")
    for m in sysref["modes"]:
        g = out["modes"][m["index"] - 1]
        close(g["beta"], float(m["beta"]), 1e-14, 0, f"{what} beta_{m['index']}")
        for key in ("omega_si", "freq_hz", "slope0_si", "tip_si", "inertia_si"):
            close(g[key], float(m[key]), 1e-13, 1e-15, f"{what} mode {m['index']} {key}")
    # modes SYSTEM --si: x = xi L, phi_si = phi / sqrt(rho L), f_i; without
    # --si the same shapes nondimensional.
    mo = run_json("modes", path, "--si", "--modes", 4, "--points", 5)
    mn = run_json("modes", path, "--modes", 4, "--points", 5)
    if mo is None or mn is None:
        continue
    L, rho = float(sysref["length"]), float(sysref["rho"])
    check(mo["xi"] == [0, 0.25, 0.5, 0.75, 1], f"modes {sysref['name']} --si xi")
    for k, x in enumerate(mo["x"]):
        close(x, 0.25 * k * L, 1e-15, 0, f"modes {sysref['name']} --si x[{k}]")
    for m in sysref["modes"]:
        i = m["index"]
        g, gn = mo["modes"][i - 1], mn["modes"][i - 1]
        close(g["freq_hz"], float(m["freq_hz"]), 1e-13, 0, f"modes {sysref['name']} f_{i}")
        for k, want in enumerate(m["phi_si"]):
            close(g["phi_si"][k], float(want), 1e-13, 1e-13, f"modes {sysref['name']} --si phi_{i}[{k}]")
            close(gn["phi"][k], float(want) * math.sqrt(rho * L), 1e-13, 1e-13,
                  f"modes {sysref['name']} phi_{i}[{k}]")
        check("freq_hz" not in gn and "x" not in mn, f"modes {sysref['name']}: SI only with --si")
rc, table, err = run("modes", os.path.join("..", "examples", "geared.ini"), "--si", "--points", 3)
check(rc == 0 and "x [m]" in table and "f [Hz]" in table, f"modes --si table: {rc} {err!r}")

# Default: spring kL/EI = 1, 4 modes; table and csv carry the same numbers.
out = run_json("eigen")
c = find(ROOTS, "spring", "1", "0")
if out:
    check(len(out["modes"]) == 4 and out["ratio"] == 1.0, "eigen default: 4 modes, kL/EI = 1")
    close(out["modes"][3]["beta"], float(c["roots"][3][1]), 1e-15, 0, "eigen default beta_4")
rc, csv, err = run("eigen", "--format", "csv", "--modes", "10")
rows = [l.split(",") for l in csv.strip().splitlines()]
check(rc == 0 and rows[0][:2] == ["index", "beta"] and len(rows) == 11, "eigen csv: header + 10 rows")
if rc == 0:
    close(float(rows[10][1]), float(c["roots"][9][1]), 1e-15, 0, "eigen csv beta_10")
rc, table, err = run("eigen", "--modes", "3")
check(rc == 0 and "beta" in table and len(table.strip().splitlines()) >= 6, "eigen table output")

# --- slew table2 -------------------------------------------------------------
t2 = run_json("table2")
PRINTED = {0: [0.0, 3.9266, 7.0686, 10.2101], 0.001: [0.2340, 3.9267, 7.0691, 10.2103],
           0.01: [0.4159, 3.9278, 7.0693, 10.2107], 0.1: [0.7358, 3.9385, 7.0756, 10.2150],
           1: [1.2479, 4.0311, 7.1341, 10.2566], 10: [1.7227, 4.3995, 7.4510, 10.5218],
           100: [1.8568, 4.6497, 7.7827, 10.8976], 1000: [1.8732, 4.6894, 7.8470, 10.9847],
           math.inf: [1.8751, 4.6941, 7.8548, 10.9955]}
REFCASE = {0: ("pinned", "0"), math.inf: ("clamped", "inf"), 0.001: ("spring", "1e-3"), 0.01: ("spring", "0.01"),
           0.1: ("spring", "0.1"), 1: ("spring", "1"), 10: ("spring", "10"), 100: ("spring", "100"),
           1000: ("spring", "1e3")}
if t2:
    check(len(t2["rows"]) == 9, f"table2: {len(t2['rows'])} rows, expected 9")
    check(t2["rows"][0]["ratio"] == 0 and t2["rows"][-1]["ratio"] == "inf", "table2: limits first and last")
    nflag = 0
    for row in t2["rows"]:
        r = num(row["ratio"]) if isinstance(row["ratio"], str) else row["ratio"]
        bc, rs = REFCASE[r]
        c = find(ROOTS, bc, rs, "0")
        want = [float(v) for i, v in c["roots"][:4]]
        for i in range(4):
            if want[i] == 0:
                check(row["computed"][i] == 0, "table2 pinned a1L = 0")
            else:
                close(row["computed"][i], want[i], 1e-15, 0, f"table2 kL/EI={r} a{i + 1}L")
            check(row["printed"][i] == PRINTED[r][i], f"table2 printed kL/EI={r} a{i + 1}L {row['printed'][i]}")
            # Independent flag: the printed 4-decimal entry vs the mpmath value rounded.
            flag = round(want[i] * 1e4) != round(PRINTED[r][i] * 1e4)
            check(row["mismatch"][i] == flag, f"table2 mismatch flag kL/EI={r} a{i + 1}L")
            nflag += flag
    check(nflag == 4, f"table2: {nflag} mismatches (expected the 4 known misprints)")

# --- slew modes: shapes at xi = 0, 1/4, 1/2, 3/4, 1 against the references --
for c in MODES["cases"]:
    bc, ratio, j = c["bc"], c["ratio"], c["hub_inertia"]
    nmax = max(m["index"] for m in c["modes"])
    out = run_json("modes", *bc_args(bc, ratio, j), "--modes", nmax, "--points", 5)
    if out is None:
        continue
    check(out["xi"] == [0, 0.25, 0.5, 0.75, 1], f"modes xi grid {out['xi']}")
    for m in c["modes"]:
        i = m["index"]
        g = out["modes"][i - 1]
        check(g["index"] == i, "modes index")
        close(g["beta"], float(m["beta"]), 1e-15, 0, f"modes {bc} {ratio} {j} beta_{i}")
        for q, x in enumerate(m["xi"]):
            x = float(x)
            if x in (0.0, 0.25, 0.5, 1.0):
                k = int(round(x * 4))
                # (1e-14 + 5e-15 i): 5e-12 at mode 1000 (issue: 1e-10), see test_modes.c.
                close(g["phi"][k], float(m["d"][q][0]), 0, 1e-14 + 5e-15 * i,
                      f"modes {bc} kappa={ratio} j={j} phi_{i}({x})")

# --- slew slope: mode-1 hub slope against the mode references ----------------
out = run_json("slope", "--from", "1e-3", "--to", "1e3", "--points", 7)
if out:
    check(len(out["ratio"]) == 7, "slope: 7 ratios")
    for k, r in enumerate(out["ratio"]):
        close(r, 10.0 ** (-3 + k), 1e-13, 0, f"slope ratio {k}")
    for rs, k in (("1", 3), ("1e3", 6)):
        m1 = find(MODES, "spring", rs, "0")["modes"][0]
        close(out["slope0"][k], float(m1["slope0"]), 1e-14, 0, f"slope kL/EI={rs} slope0")
        close(out["tip"][k], float(m1["tip"]), 1e-14, 0, f"slope kL/EI={rs} tip")
        close(out["slope0_unit_tip"][k], float(m1["slope0"]) / float(m1["tip"]), 1e-14, 0,
              f"slope kL/EI={rs} unit tip")
    s = out["slope0"]
    check(all(s[k] > s[k + 1] for k in range(6)), "slope decreases with kL/EI")

# --- slew bench eigen: the checksum of the scipy peer -------------------------
# peer_eigen_scipy.py 100 100 (brentq, xtol 1e-15) printed checksum=1564101.073586152168.
PEER_100_100 = 1564101.073586152168
rc, line, err = run("bench", "eigen", "--ratios", 100, "--modes", 100)
lines = line.strip().splitlines()
check(rc == 0 and len(lines) == 1, f"bench eigen: one line, got {line!r} {err!r}")
if rc == 0:
    kv = dict(f.split("=") for f in lines[0].split())
    check(set(kv) == {"roots", "seconds", "roots_per_s", "checksum"}, f"bench eigen fields {kv}")
    check(kv["roots"] == "10000", "bench eigen roots=10000")
    close(float(kv["checksum"]), PEER_100_100, 1e-9, 0, "bench eigen checksum vs scipy peer")
    check(len(kv["checksum"].split(".")[1]) == 12, "bench eigen checksum has 12 decimals")

# --- plots ----------------------------------------------------------------------
d = tmpdir()
for name, args in (("fig4.png", ["modes"]), ("fig4.svg", ["modes"]), ("pinned.svg", ["modes", "--bc", "pinned", "--modes", 4]),
                   ("fig6.png", ["slope"]), ("fig6.svg", ["slope", "--points", 11])):
    path = os.path.join(d, name)
    rc, out, err = run(*args, "--plot", path, "-o", os.path.join(d, name + ".txt"))
    check(rc == 0 and os.path.getsize(path) > 1000 if os.path.exists(path) else False,
          f"plot {name} written: rc={rc} {err.strip()}")
    if name.endswith(".png") and os.path.exists(path):
        with open(path, "rb") as f:
            check(f.read(8) == b"\x89PNG\r\n\x1a\n", f"{name} is a PNG")
    if name.endswith(".svg") and os.path.exists(path):
        with open(path, encoding="utf-8") as f:  # must be valid UTF-8
            check("</svg>" in f.read(), f"{name} is a complete SVG")

# -o writes exactly what stdout would, atomically; failures leave files alone.
target = os.path.join(d, "eigen.json")
rc, out, err = run("eigen", "--modes", 5, "--format", "json", "-o", target)
check(rc == 0 and out == "", "eigen -o: nothing on stdout")
rc2, out2, _ = run("eigen", "--modes", 5, "--format", "json")
with open(target) as f:
    check(json.load(f) == json.loads(out2), "eigen -o file equals stdout")
keep = os.path.join(d, "keep.json")
with open(keep, "w") as f:
    f.write("keep")
for args in (["eigen", "--modes", 0], ["modes", "--plot", os.path.join(d, "x.pdf")],
             ["modes", "--plot", os.path.join(d, "no", "such", "x.png")], ["slope", "--from", "-1"],
             ["table2", "--format", "xml"]):
    rc, out, err = run(*args, "-o", keep, "--format", "json") if "--format" not in args else run(*args, "-o", keep)
    check(rc != 0, f"{args}: must fail")
    with open(keep) as f:
        check(f.read() == "keep", f"{args}: output file clobbered")
check(not any(".tmp-" in n for n in os.listdir(d)), f"temporary files left: {os.listdir(d)}")
check(not os.path.exists(os.path.join(d, "x.pdf")), "no plot file on failure")

# --- bad input: one stderr line, non-zero exit, nothing on stdout -----------
for args, needle in [
    (["eigen", "--ratio", "-1"], "--ratio"), (["eigen", "--ratio", "nan"], "nan"),
    (["eigen", "--ratio", "abc"], "not a number"), (["eigen", "--ratio", "1e-310"], "ratio"),
    (["eigen", "--ratio", "1e999"], "ratio"), (["eigen", "--modes", "0"], "--modes"),
    (["eigen", "--modes", "-3"], "--modes"), (["eigen", "--modes", "100001"], "--modes"),
    (["eigen", "--modes", "2.5"], "--modes"), (["eigen", "--bc", "free"], "--bc"),
    (["eigen", "--bc", "clamped", "--ratio", "2"], "spring"), (["eigen", "--bc", "pinned", "--hub-inertia", "1"], "spring"),
    (["eigen", "--hub-inertia", "inf"], "--hub-inertia"), (["eigen", "--hub-inertia", "-0.1"], "--hub-inertia"),
    (["eigen", "--hub-inertia", "1e13"], "--hub-inertia"), (["eigen", "--length", "1"], "--rho"),
    (["eigen", "--length", "0", "--EI", "1", "--rho", "1"], "--length"),
    (["eigen", "--length", "1", "--EI", "inf", "--rho", "1"], "--EI"), (["eigen", "--format", "xml"], "format"),
    (["eigen", "--length", "1e15", "--EI", "1e-300", "--rho", "1e15"], "not a representable number"),
    (["eigen", "--frobnicate"], "unknown option"), (["eigen", "extra"], "extra"), (["eigen", "--ratio"], "needs a value"),
    (["eigen", "-o", "/nonexistent/dir/x.json"], "cannot write"),
    (["eigen", "../examples/geared.ini", "--ratio", "2"], "SYSTEM"),
    (["eigen", "../examples/geared.ini", "--length", "1", "--EI", "1", "--rho", "1"], "SYSTEM"),
    (["eigen", "../examples/geared.ini", "../examples/default.ini"], "more than one"),
    (["eigen", "no-such-system.ini"], "no-such-system.ini"),
    (["modes", "../examples/geared.ini", "--bc", "pinned"], "SYSTEM"),
    (["modes", "--si"], "--si"),
    (["table2", "--format", "mat"], "format"), (["table2", "extra"], "extra"),
    (["table2", "-o", "/nonexistent/dir/t.txt"], "cannot write"),
    (["modes", "--points", "1"], "--points"), (["modes", "--points", "1000001"], "--points"),
    (["modes", "--modes", "10001"], "--modes"), (["modes", "--modes", "10000", "--points", "10000"], "exceeds"),
    (["modes", "--plot", "fig.pdf"], ".svg or .png"), (["modes", "--bc", "clamped", "--hub-inertia", "2"], "spring"),
    (["modes", "--ratio", "-2"], "--ratio"),
    (["slope", "--from", "0"], "--from"), (["slope", "--from", "10", "--to", "1"], "larger"),
    (["slope", "--to", "inf"], "--to"), (["slope", "--points", "1"], "--points"), (["slope", "--points", "x"], "--points"),
    (["slope", "--plot", "/nonexistent/dir/f.png"], "cannot write"),
    (["bench", "eigen", "--ratios", "0"], "--ratios"), (["bench", "eigen", "--modes", "0"], "--modes"),
    (["bench", "eigen", "--ratios", "100000", "--modes", "100000"], "exceeds"),
    (["bench", "eigen", "--modes", "1e3"], "--modes"),
]:
    bad(args, needle)

for cmd in (["eigen"], ["table2"], ["modes"], ["slope"], ["bench", "eigen"]):
    rc, out, err = run(*cmd, "--help")
    check(rc == 0 and "usage:" in out and err == "", f"{cmd} --help")

finish()
