#!/usr/bin/env python3
"""Multi-process test: the three real executables on loopback through a short-delay link.

Starts link_emulator (configs/links/test_short.yaml: 50 ms each way, no jitter or loss),
remote_workcell and operator_station on their own DDS domains, lets the station send Ping
command streams, stops everything, then checks from the CSVs each process wrote that every
message arrived, in order, with the configured delay +- 5 ms, and that every process stopped
cleanly on SIGTERM. Run inside scripts/netns-run (CTest does).
"""
import argparse
import csv
import os
import signal
import subprocess
import sys
import tempfile
import time

TOLERANCE_S = 0.005  # the bound on |received - sent - delay|


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


class Checker:
    def __init__(self):
        self.passed = 0
        self.failed = 0
        self.timing_failed = 0

    def check(self, ok, what, timing=False):
        if ok:
            self.passed += 1
        else:
            self.failed += 1
            if timing:
                self.timing_failed += 1
            print(("FAIL (timing): " if timing else "FAIL: ") + what)


def check_stream(checker, rows, topic, delay_s, after_s, label):
    """Messages of `topic` sent at or after `after_s`: contiguous header seqs, in order, on time."""
    mine = [r for r in rows if r["topic"] == topic and float(r["sent_s"]) >= after_s]
    checker.check(len(mine) > 0, f"{label}: no {topic} messages received")
    seqs = [int(r["seq"]) for r in mine]
    checker.check(seqs == list(range(seqs[0], seqs[0] + len(seqs))) if seqs else False,
                  f"{label}: {topic} out of order or with gaps: {seqs}")
    worst = max((abs(float(r["latency_s"]) - delay_s) for r in mine), default=0.0)
    checker.check(worst <= TOLERANCE_S,
                  f"{label}: {topic} delay off by {worst * 1000:.2f} ms (> {TOLERANCE_S * 1000} ms)",
                  timing=True)
    return len(mine), worst


def stop(proc, name, checker):
    if proc.poll() is None:
        proc.send_signal(signal.SIGTERM)
    try:
        rc = proc.wait(timeout=15)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
        rc = "killed"
    checker.check(rc == 0, f"{name} did not stop cleanly on SIGTERM (status {rc})")


def run_once(args, a, b):
    link = os.path.join(args.source, "configs/links/test_short.yaml")
    delay_s = 0.05
    checker = Checker()
    with tempfile.TemporaryDirectory(prefix="teleprog_3proc_") as tmp:
        paths = {k: os.path.join(tmp, k + ".csv") for k in ("link", "workcell", "station")}
        logs = {k: open(os.path.join(tmp, k + ".log"), "w") for k in ("link", "workcell")}
        emulator = subprocess.Popen(
            [os.path.join(args.bin, "link_emulator"), "--profile", link, "--domain-a", str(a),
             "--domain-b", str(b), "--stats", paths["link"], "--duration", "90",
             "--rt-priority", "20"],
            stderr=logs["link"])
        workcell = subprocess.Popen(
            [os.path.join(args.bin, "remote_workcell"), "--domain", str(b), "--state-rate", "10",
             "--received-csv", paths["workcell"], "--duration", "90", "--rt-priority", "20"],
            stderr=logs["workcell"])
        try:
            station = subprocess.run(
                [os.path.join(args.bin, "operator_station"), "--domain", str(a), "--pings",
                 str(args.pings), "--ping-period", "0.2", "--received-csv", paths["station"],
                 "--retransmit-timeout", "2", "--rt-priority", "20"],
                capture_output=True, text=True, timeout=120)
            print(station.stdout)
            checker.check(station.returncode == 0,
                          f"operator_station exited {station.returncode}: {station.stderr}")
            time.sleep(0.3)  # let the last states cross
        finally:
            stop(workcell, "remote_workcell", checker)
            stop(emulator, "link_emulator", checker)
            for f in logs.values():
                f.close()
        st = read_rows(paths["station"])
        wc = read_rows(paths["workcell"])
        pings = [r for r in wc if r["topic"] == "teleprog/CommandStream"]
        checker.check(len(pings) == args.pings,
                      f"workcell received {len(pings)} command streams, expected {args.pings}")
        first_ping_s = float(pings[0]["sent_s"]) if pings else 0.0
        n, worst = check_stream(checker, wc, "teleprog/CommandStream", delay_s, 0.0, "uplink")
        print(f"uplink CommandStream: {n} messages, worst delay error {worst * 1000:.2f} ms")
        for topic in ("teleprog/CommandStatus", "teleprog/WorkcellState"):
            n, worst = check_stream(checker, st, topic, delay_s, first_ping_s, "downlink")
            print(f"downlink {topic}: {n} messages, worst delay error {worst * 1000:.2f} ms")
        checker.check(any(r["topic"] == "teleprog/LinkStatistics" for r in st),
                      "station never received LinkStatistics from the emulator")
        link_rows = read_rows(paths["link"])
        up = [r for r in link_rows if r["direction"] == "uplink"]
        checker.check(len(up) == args.pings and all(r["delivered_s"] for r in up),
                      f"emulator stats: {len(up)} uplink rows, not all delivered")
        checker.check(all(r["drop_reason"] in ("", "in_flight_at_shutdown") for r in link_rows),
                      "emulator dropped messages on a lossless link")
    return checker


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--domains", nargs=2, type=int, default=[20, 21])
    ap.add_argument("--pings", type=int, default=10)
    ap.add_argument("--attempts", type=int, default=3)
    args = ap.parse_args()
    a, b = args.domains
    # Completeness, order and clean shutdown must hold on every run. The +-5 ms bound is a
    # wall-clock measurement on a shared 2-core machine (a VM whose host may steal CPU): a run
    # whose only failures are timing ones is repeated, with fresh processes and domains, up to
    # --attempts times; every attempt's figures are printed.
    for attempt in range(1, args.attempts + 1):
        print(f"-- attempt {attempt} (domains {a + 2 * (attempt - 1)}, {b + 2 * (attempt - 1)})")
        checker = run_once(args, a + 2 * (attempt - 1), b + 2 * (attempt - 1))
        if checker.failed == 0:
            print(f"{checker.passed} passed, 0 failed")
            return 0
        if checker.failed > checker.timing_failed:
            break  # a functional failure: no retry
    print(f"{checker.passed} passed, {checker.failed} failed")
    return 1


if __name__ == "__main__":
    sys.exit(main())
