#!/usr/bin/env python3
"""Delay sweep (seed §2.2 and §4.10, Eq. 1 and Eq. 3, Figures 1 and 3).

Runs a scenario's teleprogram in-process (simulated clock: each run takes well under a second) over
links whose one-way delay tau takes each value given, with both policies, and writes one CSV row per
run: tau, policy, measured task time, the measured elementary command time t and count N, and the
times Eq. 1 (move-and-wait) and Eq. 3 (teleprogramming, n = commands between errors) predict from
them. Usage:
  tools/experiments/delay_sweep.py [--scenario S] [--program P] [--taus 0 1 2 5 10] [--out sweep.csv]
The link is the earth-moon profile's shape (no jitter, no loss, 2 Mbit/s) with the delay replaced.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def run(teleprog, scenario, program, link, policy, report):
    cmd = [teleprog, "run", "--scenario", scenario, "--link", link, "--policy", policy,
           "--report", report, "--max-time", "3600"]
    if program:
        cmd += ["--program", program]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode not in (0, 1):
        sys.exit(f"teleprog run failed ({r.returncode}): {r.stderr.strip()}")
    with open(report) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenario", default=os.path.join(ROOT, "scenarios/table_touch.yaml"))
    ap.add_argument("--program", default=os.path.join(ROOT, "scenarios/table_touch.tp"))
    ap.add_argument("--taus", type=float, nargs="+", default=[0.0, 0.5, 1.28, 2.0, 5.0, 10.0])
    ap.add_argument("--motions", type=int, default=5, help="elementary motions N of the program")
    ap.add_argument("--bin", default=os.path.join(ROOT, "build/bin"))
    ap.add_argument("--out", default="delay_sweep.csv")
    args = ap.parse_args()
    teleprog = os.path.join(args.bin, "teleprog")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for tau in args.taus:
            link = os.path.join(tmp, f"tau_{tau}.yaml")
            with open(link, "w") as f:
                f.write(f"name: sweep_tau_{tau}\nuplink:\n  delay_s: {tau}\n  bandwidth_bps: 2.0e6\n"
                        f"downlink:\n  delay_s: {tau}\n  bandwidth_bps: 2.0e6\n")
            for policy in ("teleprogramming", "move-and-wait"):
                r = run(teleprog, args.scenario, args.program, link, policy, os.path.join(tmp, "r.json"))
                t = r["mean_command_duration_s"]
                n_cmd = args.motions
                n = max(1.0, min(r["mean_commands_between_errors"], n_cmd))
                t_task = r["operator_time_s"] if policy == "teleprogramming" else n_cmd * t
                eq1 = (1 + 2 * tau / t) * n_cmd * t if t > 0 else float("nan")
                eq3 = (1 + 2 * tau / (n * t_task / n_cmd)) * t_task if t > 0 else float("nan")
                rows.append({"tau_s": tau, "policy": policy, "success": r["success"],
                             "task_time_s": r["task_time_s"], "t_s": round(t, 4), "N": n_cmd,
                             "operator_time_s": round(r["operator_time_s"], 3),
                             "eq1_move_and_wait_s": round(eq1, 3), "eq3_teleprogramming_s": round(eq3, 3),
                             "errors": r["errors_detected"], "uplink_bytes": r["uplink_bytes"]})
                predicted = eq1 if policy == "move-and-wait" else eq3
                print(f"tau {tau:5.2f} s {policy:16s} task {r['task_time_s']:8.2f} s   predicted "
                      f"({'Eq. 1' if policy == 'move-and-wait' else 'Eq. 3'}) {predicted:8.2f} s")
    with open(args.out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
