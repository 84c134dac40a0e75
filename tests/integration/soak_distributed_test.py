#!/usr/bin/env python3
"""A short distributed soak (issue 19, item 9): the soak's teleprogram (`teleprog soak --write-program`) sent by the
real operator_station through the real link_emulator to the real remote_workcell over a faulty short-delay link
(loss, duplication, reordering, an outage both ways); every command must be executed exactly once by the workcell's
own execution log (remote_workcell/app/execution_log.h), not by the station's counters, and the run must succeed.
The long in-process soak is `teleprog soak --commands 10000`."""
import argparse
import collections
import json
import os
import subprocess
import sys
import tempfile

# 50 ms each way, 20 % loss, 10 % duplicated, jitter with reordering, 3 s down both ways 4 s in.
LINK = """name: soak_short
description: Short faulty link for the distributed soak
uplink:
  delay_s: 0.05
  jitter: {distribution: uniform, scale_s: 0.03, allow_reorder: true}
  bandwidth_bps: 1.0e6
  loss: {probability: 0.2}
  duplicate_probability: 0.1
  outages: [{start_s: 4, duration_s: 3}]
downlink:
  delay_s: 0.05
  jitter: {distribution: uniform, scale_s: 0.03, allow_reorder: true}
  bandwidth_bps: 1.0e6
  loss: {probability: 0.2}
  duplicate_probability: 0.1
  outages: [{start_s: 4, duration_s: 3}]
"""


def executions(log_path):
    """seq -> Counter of the log's event letters for it."""
    events = collections.defaultdict(collections.Counter)
    with open(log_path) as f:
        for line in f:
            parts = line.split()
            if len(parts) >= 2 and parts[0] in "RJSDFXA" and len(parts[0]) == 1:
                events[int(parts[1])][parts[0]] += 1
    return events


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--commands", type=int, default=80)
    ap.add_argument("--domain", type=int, default=144)
    args = ap.parse_args()
    teleprog = os.path.join(args.bin, "teleprog")
    with tempfile.TemporaryDirectory() as tmp:
        program, link = os.path.join(tmp, "soak.tp"), os.path.join(tmp, "soak_short.yaml")
        log, report = os.path.join(tmp, "exec.log"), os.path.join(tmp, "report.json")
        with open(link, "w") as f:
            f.write(LINK)
        subprocess.run([teleprog, "soak", "--commands", str(args.commands), "--write-program", program], check=True)
        cmd = [teleprog, "run", "--scenario", os.path.join(args.source, "scenarios/table_touch.yaml"), "--program",
               program, "--link", link, "--mode", "distributed", "--exec-log", log, "--report", report,
               "--domain", str(args.domain), "--seed", "3", "--max-time", "240"]
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=400)
        print(r.stdout)
        if r.returncode != 0:
            print(r.stderr)
        with open(report) as f:
            rep = json.load(f)
        events = executions(log)
    n = (args.commands + 3) // 4 * 4
    done_once = [s for s in range(1, n + 1) if events[s]["D"] == 1 and events[s]["S"] <= 1]
    twice = [s for s in range(1, n + 1) if events[s]["D"] > 1 or events[s]["S"] > 1]
    lost = [s for s in range(1, n + 1) if events[s]["D"] == 0]
    print(f"distributed soak: {n} commands, {len(done_once)} executed once, {len(twice)} more than once, "
          f"{len(lost)} not done; {rep.get('retransmissions')} retransmissions, uplink {rep.get('uplink_bytes')} B")
    checks = [
        (r.returncode == 0 and rep.get("success"), "the run succeeds"),
        (len(done_once) == n, "every command executed exactly once by the workcell's log"),
        (not twice, f"none executed twice ({twice[:10]})"),
        (not lost, f"none lost ({lost[:10]})"),
        ((rep.get("retransmissions") or 0) > 0, "the link did lose messages (retransmissions > 0)"),
    ]
    failed = 0
    for ok, what in checks:
        if not ok:
            failed += 1
            print("FAIL: " + what)
    print(f"{len(checks) - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
