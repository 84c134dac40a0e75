#!/usr/bin/env python3
"""A station restarted mid-task joins the mission (issue 19, item 4): the real operator_station, link_emulator and
remote_workcell over the earth-moon link; the station is killed (SIGKILL) while the workcell executes its commands and
a new operator_station is started in its place. The new one must find the workcell mid-mission, take its model from the
workcell's state, number its commands above anything the old one sent, and finish the task; by the workcell's own
execution log no command runs twice and nothing of the old station runs after the new one's resume."""
import collections
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

from harness import Checker, arguments, stop

JOIN_SEQ = 1 << 32  # transport::join_seq of a first station's numbering


def log_lines(path):
    """The execution log's event lines as (letter, seq), in order."""
    out = []
    if os.path.exists(path):
        with open(path) as f:
            for line in f:
                parts = line.split()
                if len(parts) >= 2 and len(parts[0]) == 1 and parts[0] in "RJSDFXA":
                    out.append((parts[0], int(parts[1])))
    return out


def wait_for_event(path, event, seq, timeout_s):
    """Waits until the log has `event` for `seq`; False on timeout."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if (event, seq) in log_lines(path):
            return True
        time.sleep(0.05)
    return False


def main():
    args = arguments([160, 161])
    a, b = args.domains
    c = Checker()
    scenario = os.path.join(args.source, "scenarios/table_slide.yaml")
    link = os.path.join(args.source, "configs/links/earth_moon.yaml")
    with tempfile.TemporaryDirectory() as tmp:
        exec_log, report = os.path.join(tmp, "exec.log"), os.path.join(tmp, "report.json")
        station_cmd = [os.path.join(args.bin, "operator_station"), "--scenario", scenario, "--link", link,
                       "--domain", str(a), "--peer-timeout", "60", "--duration", "200"]
        logs = {n: open(os.path.join(tmp, n + ".log"), "w+") for n in ("emulator", "workcell", "first", "second")}
        procs = [
            subprocess.Popen([os.path.join(args.bin, "link_emulator"), "--profile", link, "--domain-a", str(a),
                              "--domain-b", str(b), "--duration", "240"], stderr=logs["emulator"]),
            subprocess.Popen([os.path.join(args.bin, "remote_workcell"), "--scenario", scenario, "--link", link,
                              "--domain", str(b), "--exec-log", exec_log, "--duration", "240"],
                             stderr=logs["workcell"]),
        ]
        second = None
        try:
            first = subprocess.Popen(station_cmd, stdout=logs["first"], stderr=subprocess.STDOUT)
            procs.append(first)
            # Killed once the slide along the table (seq 16 of table_slide's 20) is done: the lift-off's
            # stream is in the link or queued, and the new station's join stops what runs of it. (Joined
            # with the tool still on the table, the plan, run again from its first step, a free move_to,
            # would stay frozen in the contact: a scripted plan starts in free space.)
            mid = wait_for_event(exec_log, "D", 16, 120)
            first.send_signal(signal.SIGKILL)
            first.wait()
            c.check(mid, "the first station's slide was done by the workcell")
            done_before = sum(1 for e, _ in log_lines(exec_log) if e == "D")
            t0 = time.monotonic()
            second = subprocess.run(station_cmd + ["--report", report], stdout=logs["second"],
                                    stderr=subprocess.STDOUT, timeout=220)
            print(f"the second station finished in {time.monotonic() - t0:.1f} s with status {second.returncode}; "
                  f"{done_before} commands were done when the first was killed")
        finally:
            t_stop = time.monotonic()
            statuses = [stop(p) for p in procs[:2]]
            print(f"emulator and workcell stopped in {time.monotonic() - t_stop:.1f} s")
            for f in logs.values():
                f.flush()
        second_log = open(os.path.join(tmp, "second.log")).read()
        events = log_lines(exec_log)
        c.check(second is not None and second.returncode == 0, "the second station succeeds")
        c.check(statuses == [0, 0], f"emulator and workcell stop cleanly on SIGTERM (status {statuses})")
        c.check("joining it" in second_log and "joined the mission in progress" in second_log,
                "the second station found the workcell mid-mission and joined it")
        runs = collections.Counter((e, s) for e, s in events if e in "SD")
        twice = sorted({s for (e, s), n in runs.items() if n > 1})
        c.check(not twice, f"no command started or done twice by the workcell's log ({twice[:10]})")
        resumed = [i for i, (e, s) in enumerate(events) if e == "A" and s >= JOIN_SEQ]
        c.check(len(resumed) == 1, "the workcell resumed once at the joined numbering")
        if resumed:
            late = [s for e, s in events[resumed[0]:] if e in "SD" and s < JOIN_SEQ]
            c.check(not late, f"nothing of the first station runs after the join ({late[:10]})")
        new_done = [s for e, s in events if e == "D" and s >= JOIN_SEQ]
        c.check(len(new_done) > 0, "the second station's commands were executed")
        if os.path.exists(report):
            with open(report) as f:
                r = json.load(f)
            print(f"second station: task time {r.get('task_time_s')} s, {r.get('commands_executed')} commands "
                  f"executed, final pose error {r.get('final_pose_error_m')} m")
            c.check(r.get("success"), "its report says success")
        else:
            c.check(False, "the second station wrote its report")
        if c.failed:
            for n, f in logs.items():
                f.seek(0)
                text = f.read()
                print(f"--- {n}.log\n" + (text if len(text) < 6000 else text[:3000] + "\n...\n" + text[-3000:]))
        for f in logs.values():
            f.close()
    print(f"{c.passed} passed, {c.failed} failed")
    return 1 if c.failed else 0


if __name__ == "__main__":
    sys.exit(main())
