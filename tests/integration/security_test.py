#!/usr/bin/env python3
"""DDS Security on the inter-site topics (issue 19 item 5), in the loopback namespace.

scripts/make-certs makes two credential sets: the deployment's and another CA's. Two phases run
link_emulator, remote_workcell (scenarios/table_slide.yaml) and operator_station (its live plan) over
configs/links/test_short.yaml while two intruders (tests/integration/dds_probe:
one without credentials, one with a gateway's certificate, governance and permissions of the
other CA) join both domains, read every inter-site topic and keep publishing a command stream of their own (a Move), and
a raw socket captures every packet on the loopback interface:
  - secured (--security on all three): the run succeeds; neither intruder reads a message, the
    workcell receives nothing from them (its --received-csv) and none of their commands runs; the
    teleprogram's symbolic forces (F_contact, F_slide) never appear in the captured bytes;
  - the control, without --security: the same intruder reads the commands, gets its own Move
    executed by the workcell, and the symbols are in the captured bytes. So the checks of the
    secured phase can fail. (The station then finds the workcell mid-mission, the intruder's
    Move having taken seq 1, and joins it rather than have its own seq 1 taken for the
    intruder's.)
Every process the test starts is stopped by it."""
import csv
import json
import os
import socket
import subprocess
import sys
import tempfile
import threading
import time

from harness import Checker, arguments, stop

SECRETS = [b"F_contact", b"F_slide"]  # symbols of table_slide's commands, CDR strings in a stream


class Capture(threading.Thread):
    """Every packet on `lo` (AF_PACKET raw socket: needs root, as the namespace does)."""

    def __init__(self):
        super().__init__(daemon=True)
        self.sock = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.ntohs(0x0003))
        self.sock.bind(("lo", 0))
        self.sock.settimeout(0.2)
        self.data = bytearray()
        self.packets = 0
        self.rtps_packets = 0
        self.stopping = threading.Event()

    def run(self):
        while not self.stopping.is_set():
            try:
                packet = self.sock.recv(65535)
            except socket.timeout:
                continue
            self.packets += 1
            self.rtps_packets += b"RTPS" in packet
            self.data += packet

    def stop(self):
        self.stopping.set()
        self.join()
        self.sock.close()


def sources_received(path):
    if not os.path.exists(path):
        return set()
    with open(path, newline="") as f:
        return {row["source"] for row in csv.DictReader(f)}


def run_phase(args, tmp, secured, good, rogue):
    """Runs the three executables and the intruders; returns what each saw."""
    a, b = args.domains
    bin_ = lambda name: os.path.join(args.bin, name)
    src = lambda rel: os.path.join(args.source, rel)
    sec = ["--security", good] if secured else []
    tag = "secured" if secured else "control"
    logs = {k: open(os.path.join(tmp, f"{tag}_{k}.log"), "w") for k in ("link", "workcell", "station", "probe")}
    received_csv = os.path.join(tmp, f"{tag}_workcell_received.csv")
    report = os.path.join(tmp, f"{tag}_report.json")
    capture = Capture()
    capture.start()
    procs = []
    try:
        procs.append(subprocess.Popen(
            [bin_("link_emulator"), "--profile", src("configs/links/test_short.yaml"), "--domain-a", str(a),
             "--domain-b", str(b), "--duration", "150"] + sec, stderr=logs["link"]))
        procs.append(subprocess.Popen(
            [bin_("remote_workcell"), "--scenario", src("scenarios/table_slide.yaml"), "--domain", str(b),
             "--received-csv", received_csv, "--duration", "150"] + sec, stderr=logs["workcell"]))
        intruders = {"no credentials": []}
        if secured:
            intruders["another CA"] = ["--security", rogue, "--identity", "link_emulator"]
        probes = {}
        for name, creds in intruders.items():
            out = os.path.join(tmp, f"{tag}_{name.replace(' ', '_')}.json")
            probes[name] = (subprocess.Popen(
                [bin_("dds_probe"), "--domain", str(a), "--domain", str(b), "--inject-every", "0.5",
                 "--duration", "150", "--out", out] + creds, stderr=logs["probe"]), out)
            procs.append(probes[name][0])
        time.sleep(2.0)  # the intruders are there before the first command
        station = subprocess.run(
            [bin_("operator_station"), "--domain", str(a), "--scenario", src("scenarios/table_slide.yaml"),
             "--link", src("configs/links/test_short.yaml"),
             "--report", report, "--peer-timeout", "60", "--duration", "120"] + sec,
            stdout=logs["station"], stderr=subprocess.STDOUT, timeout=200)
        time.sleep(1.0)
        seen = {}
        for name, (proc, out) in probes.items():
            stop(proc)
            with open(out) as f:
                seen[name] = json.load(f)
    finally:
        for p in procs:
            stop(p)
        capture.stop()
        for f in logs.values():
            f.close()
    success = False
    if os.path.exists(report):
        with open(report) as f:
            success = json.load(f)["success"]
    return {"station_rc": station.returncode, "success": success, "probes": seen,
            "workcell_sources": sources_received(received_csv), "capture": capture}


def check_secured(c, r):
    c.check(r["station_rc"] == 0 and r["success"], f"secured run succeeds (station status {r['station_rc']})")
    for name, seen in r["probes"].items():
        print(f"  secured, intruder with {name}: {json.dumps(seen)}")
        c.check(seen["injected"] > 0, f"intruder with {name} published its stream")
        c.check(not seen["received"], f"intruder with {name} reads nothing (read {seen['received']})")
        c.check(seen["commands_read"] == 0, f"intruder with {name} reads no command")
        c.check(seen["own_executed"] == 0, f"intruder with {name} gets no command executed")
    c.check("intruder" not in r["workcell_sources"], "the workcell receives nothing from an intruder "
            f"(sources {sorted(r['workcell_sources'])})")
    cap = r["capture"]
    print(f"  secured: captured {cap.packets} packets ({cap.rtps_packets} RTPS, {len(cap.data)} bytes)")
    c.check(cap.rtps_packets > 100, "the capture saw the DDS traffic")
    for secret in SECRETS:
        c.check(secret not in cap.data, f"{secret.decode()} is not readable on the wire")


def check_control(c, r):
    seen = r["probes"]["no credentials"]
    print(f"  control, intruder with no credentials: {json.dumps(seen)}")
    c.check(seen["commands_read"] > 0 and "F_contact" in seen["symbols_read"],
            "control: without security the intruder reads the commands")
    c.check(seen["own_executed"] > 0, "control: without security the intruder's Move is executed")
    c.check("intruder" in r["workcell_sources"], "control: without security the workcell receives the intruder")
    cap = r["capture"]
    print(f"  control: captured {cap.packets} packets ({cap.rtps_packets} RTPS, {len(cap.data)} bytes)")
    for secret in SECRETS:
        c.check(secret in cap.data, f"control: {secret.decode()} is readable on the wire without security")


def check_secured_run(c, args, tmp, good):
    """teleprog run --mode distributed --security DIR passes the credentials to all three."""
    report = os.path.join(tmp, "run_report.json")
    r = subprocess.run([os.path.join(args.bin, "teleprog"), "run", "--scenario",
                        os.path.join(args.source, "scenarios/table_touch.yaml"), "--link",
                        os.path.join(args.source, "configs/links/test_short.yaml"), "--mode", "distributed",
                        "--security", good, "--domain", str(args.domains[0]), "--report", report],
                       capture_output=True, text=True, timeout=200)
    ok = r.returncode == 0 and json.load(open(report))["success"] if os.path.exists(report) else False
    c.check(ok, f"teleprog run --mode distributed --security succeeds (status {r.returncode}: {r.stderr[-300:]})")


def main():
    args = arguments([24, 25])
    c = Checker()
    with tempfile.TemporaryDirectory(prefix="teleprog_security_") as tmp:
        good, rogue = os.path.join(tmp, "deployment"), os.path.join(tmp, "other_ca")
        make_certs = os.path.join(args.source, "scripts/make-certs")
        for d, name in ((good, "teleprog test CA"), (rogue, "another CA")):
            subprocess.run([make_certs, d, "--ca-name", name], check=True, capture_output=True)
        before = {f: os.path.getmtime(os.path.join(good, f)) for f in os.listdir(good)}
        subprocess.run([make_certs, good], check=True, capture_output=True)
        after = {f: os.path.getmtime(os.path.join(good, f)) for f in os.listdir(good)}
        c.check(before == after, "make-certs is idempotent (a second run changes nothing)")
        t0 = time.monotonic()
        check_secured(c, run_phase(args, tmp, True, good, rogue))
        t1 = time.monotonic()
        check_control(c, run_phase(args, tmp, False, good, rogue))
        print(f"secured phase {t1 - t0:.1f} s, control phase {time.monotonic() - t1:.1f} s")
        check_secured_run(c, args, tmp, good)
        if c.failed:
            for name in sorted(os.listdir(tmp)):
                if name.endswith(".log"):
                    print(f"--- {name}\n" + open(os.path.join(tmp, name)).read()[-3000:])
    print(f"{c.passed} passed, {c.failed} failed")
    return 0 if c.failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
