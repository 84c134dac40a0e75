#!/usr/bin/env python3
"""Bad input to every executable: exit status 2 and one message naming the file (and line and
field where there is one), and nothing starts (the process exits at once, before joining any DDS
domain). Covers every executable and subcommand's parse errors, the numeric flags (nan, inf,
negative seeds), teleprograms (empty, binary, magnitudes beyond the language's limits), scenarios
(a misspelt key, a plan's typo, a key yaml-cpp cannot convert) and link profiles."""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import time

PROFILE_CASES = [
    # (profile text, substring the message must contain)
    ("name: x\nuplink:\n  delay_s: -1\ndownlink:\n  delay_s: 1\n", ":3:12: uplink.delay_s: "),
    ("name: x\nuplink:\n  delay_s: 1\n  delai: 2\ndownlink:\n  delay_s: 1\n",
     ":4:3: uplink.delai: unknown key 'delai'"),
    ("name: x\nuplink:\n  delay_s: 1\n", "downlink: missing field"),
    ("name: x\nuplink:\n  delay_s: soon\ndownlink:\n  delay_s: 1\n",
     ":3:12: uplink.delay_s: expected a number, found 'soon'"),
    # A key yaml-cpp cannot convert to text: once "yaml-cpp: error ...: bad conversion", no file.
    ("name: x\nuplink: {delay_s: 1, [x]: 2}\ndownlink: {delay_s: 1}\n",
     ":2:22: uplink: expected a key (a plain name), found a list"),
]


class Checker:
    def __init__(self, bin_dir):
        self.bin = bin_dir
        self.passed = self.failed = 0

    def run(self, argv, timeout=30):
        exe = os.path.join(self.bin, argv[0])
        t0 = time.monotonic()
        r = subprocess.run([exe] + argv[1:], capture_output=True, text=True, timeout=timeout)
        return r, time.monotonic() - t0

    def expect(self, argv, status, needle="", one_line=False, within_s=None):
        r, took = self.run(argv)
        text = r.stderr + r.stdout
        lines = [l for l in r.stderr.splitlines() if l.strip()]
        problems = []
        if r.returncode != status:
            problems.append(f"status {r.returncode}, wanted {status}")
        if needle and needle not in text:
            problems.append(f"no {needle!r} in the output")
        if one_line and len(lines) != 1:
            problems.append(f"{len(lines)} lines on stderr, wanted one")
        if within_s is not None and took > within_s:
            problems.append(f"took {took:.1f} s (> {within_s} s): something started")
        if problems:
            self.failed += 1
            print(f"FAIL {' '.join(argv)}: {'; '.join(problems)}\n  stderr: {r.stderr[-600:]!r}")
        else:
            self.passed += 1


def write(tmp, name, text, mode="w"):
    path = os.path.join(tmp, name)
    with open(path, mode) as f:
        f.write(text)
    return path


def scenario_variant(source, tmp, name, edit):
    """scenarios/table_slide.yaml with `edit` applied and the robot file made absolute."""
    with open(os.path.join(source, "scenarios/table_slide.yaml")) as f:
        text = f.read().replace("../configs/robots/", os.path.join(source, "configs/robots/"))
    changed = edit(text)
    assert changed != text, name
    return write(tmp, name, changed)


def command_line_errors(c):
    """Every executable and subcommand: a parse error is status 2 (never CLI11's 105-114)."""
    for argv in (["operator_station", "--bogus"], ["operator_station", "--pings", "x"],
                 ["remote_workcell", "--bogus"], ["remote_workcell", "--program", "p.tp"],
                 ["link_emulator"], ["link_emulator", "--profile", "x", "--bogus"],
                 ["teleprog"], ["teleprog", "bogus"], ["teleprog", "robot"], ["teleprog", "robot", "fk"],
                 ["teleprog", "robot", "fk", "--q", "1", "2"], ["teleprog", "robot", "ik", "--xyz", "1"],
                 ["teleprog", "world"], ["teleprog", "world", "check"], ["teleprog", "lang"],
                 ["teleprog", "lang", "check"], ["teleprog", "lang", "fmt", "--bogus"], ["teleprog", "run"],
                 ["teleprog", "run", "--scenario", "s", "--link", "l", "--report", "r", "--mode", "remote"]):
        c.expect(argv, 2)
    if os.path.exists(os.path.join(c.bin, "link_bench")):
        c.expect(["link_bench", "--bogus"], 2)
    for argv in (["operator_station", "--help"], ["remote_workcell", "--help"], ["link_emulator", "--help"],
                 ["teleprog", "--help"], ["teleprog", "run", "--help"], ["teleprog", "robot", "fk", "--help"]):
        c.expect(argv, 0)


def numeric_flags(c, source):
    scenario = os.path.join(source, "scenarios/table_touch.yaml")
    program = os.path.join(source, "scenarios/table_touch.tp")
    link = os.path.join(source, "configs/links/test_short.yaml")
    run = ["teleprog", "run", "--scenario", scenario, "--link", link, "--report", "/dev/null"]
    for argv, needle in (
            (["operator_station", "--seed", "-1"], "--seed: expected a non-negative integer"),
            (["link_emulator", "--profile", link, "--seed", "-1"], "--seed: expected a non-negative integer"),
            (run + ["--seed", "-1"], "--seed: expected a non-negative integer"),
            (["teleprog", "robot", "fk", "--q", "0", "0", "0", "0", "0", "nan"], "--q: expected a finite number"),
            (["teleprog", "robot", "ik", "--xyz", "0.4", "0", "inf", "--rpy", "0", "0", "0"], "expected a finite"),
            (run + ["--max-time", "nan"], "--max-time: expected a finite number > 0, got 'nan'"),
            (["remote_workcell", "--scenario", scenario, "--program", program, "--max-time", "nan"],
             "--max-time: expected a finite number > 0"),
            (["operator_station", "--duration", "inf"], "--duration: expected a finite number >= 0"),
            (["operator_station", "--operator-speed", "-0.1"], "expected a finite number > 0"),
            (["operator_station", "--security", "/nonexistent/credentials"], "/nonexistent/credentials"),
            (run + ["--security", source], "--security secures the DDS traffic of --mode distributed")):
        c.expect(argv, 2, needle, within_s=5)


def teleprograms(c, source, tmp):
    scenario = os.path.join(source, "scenarios/table_touch.yaml")
    link = os.path.join(source, "configs/links/test_short.yaml")
    empty = write(tmp, "empty.tp", "# nothing but a comment\n")
    binary = write(tmp, "binary.tp", bytes(range(256)) * 16, "wb")
    huge = write(tmp, "huge.tp", "FreeSpace ()\nMove (<0, 0, 1e308>, 0)\n")
    takers = lambda p: ([["operator_station", "--program", p], ["remote_workcell", "--scenario", scenario, "--program", p],
                         ["teleprog", "run", "--scenario", scenario, "--link", link, "--report", "/dev/null", "--program", p]])
    for path, needle in ((empty, ":1:1: no commands: the teleprogram is empty"),
                         (binary, ":1:1: not a text file: byte 0x00 at offset 0"),
                         (huge, ":2:7: Move: p element 3 is 1e+308, beyond the limit |x| <= 10 m")):
        for argv in takers(path):
            c.expect(argv, 2, path + needle, one_line=True, within_s=5)
    for path, needle in ((empty, ":1:1: no commands"), (binary, ":1:1: not a text file")):
        c.expect(["teleprog", "lang", "check", path], 2, path + needle, one_line=True)
        c.expect(["teleprog", "lang", "fmt", path], 2, path + needle, one_line=True)
    # lang check reports a program's errors with status 1, as documented.
    c.expect(["teleprog", "lang", "check", huge], 1, huge + ":2:7: Move: p element 3 is 1e+308")


def scenarios(c, source, tmp):
    link = os.path.join(source, "configs/links/test_short.yaml")
    misspelt = scenario_variant(source, tmp, "misspelt.yaml", lambda t: t.replace("\nplan:", "\nplna:", 1))
    plan_typo = scenario_variant(source, tmp, "plan_typo.yaml",
                                 lambda t: t.replace("      until: {contact_with: table}", "      untill: {contact_with: table}", 1))
    bad_key = scenario_variant(source, tmp, "bad_key.yaml", lambda t: t.replace("\nplan:", "\n[a, b]: 1\nplan:", 1))
    cases = [(misspelt, re.escape(misspelt) + r":\d+:1: plna: unknown key 'plna'"),
             (plan_typo, re.escape(plan_typo) + r":\d+:7: plan\.steps\[1\]\.untill: unknown key 'untill'"),
             (bad_key, re.escape(bad_key) + r":\d+:1: \(top\): expected a key")]
    for path, pattern in cases:
        for argv in (["teleprog", "world", "check", path],
                     ["teleprog", "run", "--scenario", path, "--link", link, "--report", "/dev/null"],
                     # Distributed: reported before any of the three processes starts.
                     ["teleprog", "run", "--scenario", path, "--link", link, "--report", "/dev/null", "--mode",
                      "distributed", "--domain", "34"],
                     ["operator_station", "--scenario", path]):
            r, took = c.run(argv)
            ok = r.returncode == 2 and re.search(pattern, r.stderr) and len(r.stderr.strip().splitlines()) == 1
            ok = ok and took < 5
            c.passed += bool(ok)
            c.failed += not ok
            if not ok:
                print(f"FAIL {' '.join(argv)}: status {r.returncode} in {took:.1f} s, stderr {r.stderr[-600:]!r}, "
                      f"wanted /{pattern}/")
    # The workcell reads the whole scenario but not the station's plan.
    c.expect(["remote_workcell", "--scenario", misspelt], 2, "unknown key 'plna'", one_line=True, within_s=5)


def link_profiles(c, tmp):
    for i, (text, expected) in enumerate(PROFILE_CASES):
        path = write(tmp, f"bad{i}.yaml", text)
        c.expect(["link_emulator", "--profile", path, "--domain-a", "30", "--domain-b", "31"], 2,
                 path + expected if expected.startswith(":") else expected, one_line=True, within_s=5)
    c.expect(["link_emulator", "--profile", os.path.join(tmp, "missing.yaml")], 2, "cannot", one_line=True)
    c.expect(["operator_station", "--pings", "0"], 2, "pings")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--source", required=True)
    args = ap.parse_args()
    c = Checker(args.bin)
    with tempfile.TemporaryDirectory() as tmp:
        command_line_errors(c)
        numeric_flags(c, args.source)
        teleprograms(c, args.source, tmp)
        scenarios(c, args.source, tmp)
        link_profiles(c, tmp)
    print(f"{c.passed} passed, {c.failed} failed")
    return 0 if c.failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
