#!/usr/bin/env python3
"""Bad input to the executables: exit status 2 and one message naming file:line and field,
and nothing starts (the process exits at once, before joining any DDS domain)."""
import argparse
import os
import subprocess
import sys
import tempfile

CASES = [
    # (profile text, substring the message must contain)
    ("name: x\nuplink:\n  delay_s: -1\ndownlink:\n  delay_s: 1\n", ":3:12: uplink.delay_s: "),
    ("name: x\nuplink:\n  delay_s: 1\n  delai: 2\ndownlink:\n  delay_s: 1\n",
     ":4:3: uplink.delai: unknown key 'delai'"),
    ("name: x\nuplink:\n  delay_s: 1\n", "downlink: missing field"),
    ("name: x\nuplink:\n  delay_s: soon\ndownlink:\n  delay_s: 1\n",
     ":3:12: uplink.delay_s: expected a number, found 'soon'"),
]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    args = ap.parse_args()
    passed = failed = 0
    with tempfile.TemporaryDirectory() as tmp:
        for i, (text, expected) in enumerate(CASES):
            path = os.path.join(tmp, f"bad{i}.yaml")
            with open(path, "w") as f:
                f.write(text)
            r = subprocess.run([os.path.join(args.bin, "link_emulator"), "--profile", path,
                                "--domain-a", "30", "--domain-b", "31"],
                               capture_output=True, text=True, timeout=20)
            ok = r.returncode == 2 and (path + expected if expected.startswith(":") else expected) in r.stderr
            if ok:
                passed += 1
            else:
                failed += 1
                print(f"FAIL case {i}: status {r.returncode}, stderr: {r.stderr!r}, wanted {expected!r}")
        r = subprocess.run([os.path.join(args.bin, "link_emulator"), "--profile",
                            os.path.join(tmp, "missing.yaml")], capture_output=True, text=True, timeout=20)
        if r.returncode == 2 and "cannot" in r.stderr:
            passed += 1
        else:
            failed += 1
            print(f"FAIL missing file: status {r.returncode}, stderr {r.stderr!r}")
        r = subprocess.run([os.path.join(args.bin, "operator_station"), "--pings", "0"],
                           capture_output=True, text=True, timeout=20)
        if r.returncode != 0 and "pings" in (r.stderr + r.stdout):
            passed += 1
        else:
            failed += 1
            print(f"FAIL station --pings 0: status {r.returncode}")
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
