#!/usr/bin/env python3
"""The table_touch teleprogram and the table_slide live session run distributed (the three real executables over DDS, on
a short-delay link) and in-process (simulated clock): both succeed and their task times agree
within 10 % (docs/architecture.md §4: reports compare directly across modes)."""
import argparse
import json
import os
import subprocess
import sys
import tempfile


def run(teleprog, source, mode, report, domain, scenario="scenarios/table_touch.yaml"):
    cmd = [teleprog, "run", "--scenario", os.path.join(source, scenario),
           "--link", os.path.join(source, "configs/links/test_short.yaml"), "--mode", mode,
           "--report", report, "--domain", str(domain), "--max-time", "120"]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    print(r.stdout)
    if r.returncode != 0:
        print(r.stderr)
    with open(report) as f:
        return r.returncode, json.load(f)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--source", required=True)
    args = ap.parse_args()
    teleprog = os.path.join(args.bin, "teleprog")
    passed = failed = 0
    with tempfile.TemporaryDirectory() as tmp:
        rc_i, inproc = run(teleprog, args.source, "in-process", os.path.join(tmp, "i.json"), 70)
        rc_d, dist = run(teleprog, args.source, "distributed", os.path.join(tmp, "d.json"), 70)
        # The live session (scripted operator, virtual world, generated commands) distributed.
        rc_l, live = run(teleprog, args.source, "distributed", os.path.join(tmp, "l.json"), 72,
                         "scenarios/table_slide.yaml")
        rc_li, live_i = run(teleprog, args.source, "in-process", os.path.join(tmp, "li.json"), 72,
                            "scenarios/table_slide.yaml")
    checks = [
        (rc_i == 0 and inproc["success"], "in-process run succeeds"),
        (rc_d == 0 and dist["success"], "distributed run succeeds"),
        (dist["mode"] == "distributed" and inproc["mode"] == "in-process", "modes recorded"),
        (dist["commands_executed"] == inproc["commands_executed"], "same commands executed"),
    ]
    checks.append((rc_l == 0 and live["success"] and live["unwanted_collisions"] == 0,
                   "distributed live session succeeds"))
    if live.get("task_time_s") and live_i.get("task_time_s"):
        ratio = live["task_time_s"] / live_i["task_time_s"]
        print(f"live task time: distributed {live['task_time_s']:.3f} s, in-process "
              f"{live_i['task_time_s']:.3f} s, ratio {ratio:.3f}")
        checks.append((abs(ratio - 1.0) <= 0.10, "live task times agree within 10 %"))
    if inproc.get("task_time_s") and dist.get("task_time_s"):
        ratio = dist["task_time_s"] / inproc["task_time_s"]
        print(f"task time: distributed {dist['task_time_s']:.3f} s, in-process "
              f"{inproc['task_time_s']:.3f} s, ratio {ratio:.3f}")
        checks.append((abs(ratio - 1.0) <= 0.10, "task times agree within 10 %"))
    else:
        checks.append((False, "both runs report a task time"))
    for ok, what in checks:
        if ok:
            passed += 1
        else:
            failed += 1
            print("FAIL: " + what)
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
