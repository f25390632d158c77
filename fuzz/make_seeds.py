#!/usr/bin/env python3
"""Writes the seed inputs of fuzz_params and fuzz_cli from the examples.

fuzz_params: the 12 doubles of slew_system (little-endian, the struct's
order) read from each examples/*.ini, then the bytes modes-1, model-kind
mask (0: all), profile. fuzz_cli: NUL-separated argument lists.
Run from the repository root: python3 fuzz/make_seeds.py
"""
import configparser
import pathlib
import struct

ROOT = pathlib.Path(__file__).resolve().parent.parent
FIELDS = [("beam", "length", None), ("beam", "EI", None), ("beam", "rho", None),
          ("motor", "Kt", None), ("motor", "Kb", None), ("motor", "Ra", None),
          ("motor", "Im", None), ("motor", "cv", 0.0), ("gear", "ratio", 1.0),
          ("hub", "inertia", 0.0), ("servo", "Kp", None), ("servo", "Kv", 0.0)]


def system_values(path):
    ini = configparser.ConfigParser(inline_comment_prefixes=("#", ";"))
    ini.optionxform = str
    ini.read(path)
    values = []
    for section, key, default in FIELDS:
        if ini.has_option(section, key):
            values.append(float(ini.get(section, key)))
        elif key == "EI":
            values.append(float(ini.get(section, "E")) * float(ini.get(section, "I")))
        elif key == "rho":
            values.append(float(ini.get(section, "density")) * float(ini.get(section, "area")))
        else:
            values.append(default)
    return values


def params_seeds():
    out = ROOT / "fuzz/corpus/fuzz_params"
    out.mkdir(parents=True, exist_ok=True)
    for path in sorted((ROOT / "examples").glob("*.ini")):
        values = system_values(path)
        for modes, kinds, profile in [(1, 0, 2), (3, 0x3f, 0), (0, 0x20, 5)]:
            data = struct.pack("<12d", *values) + bytes([modes, kinds, profile])
            name = f"{path.stem}-m{modes + 1}-k{kinds:02x}-p{profile}"
            (out / name).write_bytes(data)


CLI_SEEDS = {
    "help": ["--help"],
    "version": ["--version"],
    "info": ["info", "geared.ini"],
    "info-json": ["info", "--format", "json", "default.ini", "-o", "info.json"],
    "eigen": ["eigen", "--bc", "spring", "--ratio", "1", "--modes", "3"],
    "eigen-si": ["eigen", "--length", "1", "--EI", "7.875", "--rho", "0.405",
                 "--format", "csv"],
    "table2": ["table2", "--format", "json"],
    "modes": ["modes", "--bc", "pinned", "--modes", "2", "--points", "5"],
    "slope": ["slope", "--from", "0.1", "--to", "10", "--points", "4"],
    "model": ["model", "geared.ini", "--model", "case1", "--modes", "2",
              "--format", "mat", "-o", "m.mat"],
    "poles": ["poles", "hub-inertia.ini", "--model", "exact", "--modes", "2"],
    "poles-servo": ["poles", "--model", "servo", "-n", "3", "--format", "csv"],
    "bode": ["bode", "direct-drive.ini", "--model", "servo,case2", "--modes",
             "2", "--points", "4", "--signal", "tip"],
    "bode-at": ["bode", "--at", "1,10,100", "--hz", "--format", "json"],
    "compare": ["compare", "--model", "case2", "--modes", "1..2"],
    "compare-map": ["compare", "--map", "--from", "0.1", "--to", "100",
                    "--points", "3"],
}


def cli_seeds():
    out = ROOT / "fuzz/corpus/fuzz_cli"
    out.mkdir(parents=True, exist_ok=True)
    for name, args in CLI_SEEDS.items():
        (out / name).write_bytes(b"\0".join(a.encode() for a in args))


if __name__ == "__main__":
    params_seeds()
    cli_seeds()
