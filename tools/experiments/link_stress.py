#!/usr/bin/env python3
"""Link stress sweep (issue 19): every live scenario over a link profile for several link seeds,
in-process (simulated clock), one CSV row per run and a summary per scenario.

  tools/experiments/link_stress.py --link configs/links/lossy_outage.yaml --seeds 1-20
  tools/experiments/link_stress.py --link configs/links/acoustic_80bps.yaml --seeds 1 \
      --scenarios table_slide pick_and_place --max-time 7200

Columns: scenario, seed, success, failure_reason, task_time_s, retransmissions, uplink_bytes, stream_bytes,
downlink_bytes, commands_sent, commands_executed, errors_detected, recoveries, statuses_inferred.
Exit status 0 when every run succeeded, 1 otherwise (2: the runner itself failed).
"""
import argparse
import concurrent.futures
import csv
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LIVE = ["table_slide", "corner_slide", "tumble", "push_with_block", "peg_in_hole", "pick_and_place",
        "push_along_wall"]
FIELDS = ["scenario", "seed", "success", "failure_reason", "task_time_s", "retransmissions", "uplink_bytes",
          "stream_bytes", "downlink_bytes", "commands_sent", "commands_executed", "errors_detected", "recoveries",
          "statuses_inferred"]


def seeds_of(spec):
    out = []
    for part in spec:
        if "-" in part:
            lo, hi = part.split("-")
            out += list(range(int(lo), int(hi) + 1))
        else:
            out.append(int(part))
    return out


def run_one(teleprog, scenario, link, seed, max_time, policy, tmp):
    report = os.path.join(tmp, f"{scenario}.{seed}.json")
    cmd = [teleprog, "run", "--scenario", os.path.join(ROOT, "scenarios", scenario + ".yaml"), "--link", link,
           "--seed", str(seed), "--policy", policy, "--report", report, "--max-time", str(max_time),
           "--log-level", "error"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode not in (0, 1) or not os.path.exists(report):
        return {"scenario": scenario, "seed": seed, "success": False,
                "failure_reason": f"runner exit {r.returncode}: {r.stderr.strip()[-300:]}"}
    with open(report) as f:
        j = json.load(f)
    row = {k: j.get(k) for k in FIELDS}
    row["scenario"], row["seed"] = scenario, seed
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--link", required=True)
    ap.add_argument("--seeds", nargs="+", default=["1"])
    ap.add_argument("--scenarios", nargs="+", default=LIVE)
    ap.add_argument("--policy", default="teleprogramming")
    ap.add_argument("--max-time", type=float, default=1800)
    ap.add_argument("--bin", default=os.path.join(ROOT, "build/bin"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default="")
    args = ap.parse_args()
    teleprog = os.path.join(args.bin, "teleprog")
    link = os.path.abspath(args.link)
    rows = []
    with tempfile.TemporaryDirectory() as tmp, concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        jobs = [pool.submit(run_one, teleprog, s, link, seed, args.max_time, args.policy, tmp)
                for s in args.scenarios for seed in seeds_of(args.seeds)]
        rows = [j.result() for j in jobs]
    if args.out:
        with open(args.out, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=FIELDS)
            w.writeheader()
            w.writerows(rows)
    bad = 0
    for s in args.scenarios:
        mine = [r for r in rows if r["scenario"] == s]
        ok = [r for r in mine if r["success"]]
        bad += len(mine) - len(ok)
        def mean(k):
            v = [r[k] for r in mine if r.get(k) is not None]
            return sum(v) / len(v) if v else float("nan")
        ratio = [r["uplink_bytes"] / r["stream_bytes"] for r in mine if r.get("stream_bytes")]
        print(f"{s:16s} {len(ok):3d}/{len(mine):<3d} succeeded; mean task {mean('task_time_s'):8.1f} s, "
              f"retransmissions {mean('retransmissions'):7.1f}, uplink {mean('uplink_bytes'):8.0f} B "
              f"(max {max(ratio) if ratio else float('nan'):.3f}x its streams), downlink {mean('downlink_bytes'):8.0f} B")
        for r in mine:
            if not r["success"]:
                print(f"    seed {r['seed']}: {r.get('failure_reason')}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
