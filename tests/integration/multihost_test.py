#!/usr/bin/env python3
"""Across hosts, not only loopback (issue 19 item 8): the station, the link emulator and the
workcell each in a network namespace of their own ("hosts"), joined by two veth pairs with
private addresses that exist only inside those namespaces:

    station 10.231.1.2 --veth-- 10.231.1.1 emulator 10.231.2.1 --veth-- 10.231.2.2 workcell

The emulator is the only gateway: no IP forwarding, no route between the two sites, so every
message crosses it at the application level. Each process gets configs/dds/multihost.xml with
exactly the two edits the README's deployment section names (interfaceWhiteList: this host's
addresses; initialPeersList: the peers it talks to), and the default scenario
(scenarios/table_slide.yaml, the live scripted operator) runs to success over
configs/links/test_short.yaml on DDS domains of its own. Every namespace (and with it every veth)
and every process the test creates is removed or stopped by it, and checked gone. Needs root
(CTest runs it inside scripts/netns-run)."""
import json
import os
import re
import subprocess
import sys
import tempfile
import time

from harness import Checker, arguments, stop

SITE_A = "10.231.1"  # the station's side: .2 the station, .1 the emulator
SITE_B = "10.231.2"  # the workcell's side: .2 the workcell, .1 the emulator


def sh(*args, check=True):
    return subprocess.run(list(args), check=check, capture_output=True, text=True)


class Hosts:
    """Three named network namespaces and two veth pairs; removed by close()."""

    def __init__(self, tag):
        self.names = {role: f"tp{tag}{role[0]}" for role in ("station", "emulator", "workcell")}
        self.created = []

    def ns(self, role):
        return self.names[role]

    def build(self):
        for role, name in self.names.items():
            sh("ip", "netns", "add", name)
            self.created.append(name)
            sh("ip", "-n", name, "link", "set", "lo", "up")
        self._pair("station", f"{SITE_A}.2", f"{SITE_A}.1", "a")
        self._pair("workcell", f"{SITE_B}.2", f"{SITE_B}.1", "b")

    def _pair(self, role, address, emulator_address, side):
        site, gw = f"{self.ns(role)}v", f"{self.ns('emulator')}{side}"
        sh("ip", "link", "add", site, "type", "veth", "peer", "name", gw)
        sh("ip", "link", "set", site, "netns", self.ns(role))
        sh("ip", "link", "set", gw, "netns", self.ns("emulator"))
        sh("ip", "-n", self.ns(role), "addr", "add", f"{address}/24", "dev", site)
        sh("ip", "-n", self.ns("emulator"), "addr", "add", f"{emulator_address}/24", "dev", gw)
        sh("ip", "-n", self.ns(role), "link", "set", site, "up")
        sh("ip", "-n", self.ns("emulator"), "link", "set", gw, "up")

    def bytes_received(self, side):
        """Bytes the emulator received on its interface towards side "a" (station) or "b" (workcell)."""
        dev = f"{self.ns('emulator')}{side}"
        r = sh(*self.exec_prefix("emulator"), "cat", f"/sys/class/net/{dev}/statistics/rx_bytes", check=False)
        return int(r.stdout.strip() or 0)

    def exec_prefix(self, role):
        return ["ip", "netns", "exec", self.ns(role)]

    def close(self):
        for name in reversed(self.created):
            sh("ip", "netns", "del", name, check=False)
        self.created = []

    def left_over(self):
        listed = sh("ip", "netns", "list", check=False).stdout
        return [n for n in self.names.values() if re.search(rf"^{n}\b", listed, re.M)]


def profile_for(source, whitelist, peers):
    """configs/dds/multihost.xml with this host's interfaces and its peers (the README's edits)."""
    with open(os.path.join(source, "configs/dds/multihost.xml")) as f:
        text = f.read()
    addresses = "".join(f"\n          <address>{a}</address>" for a in whitelist)
    text, n1 = re.subn(r"<interfaceWhiteList>.*?</interfaceWhiteList>",
                       f"<interfaceWhiteList>{addresses}\n        </interfaceWhiteList>", text, flags=re.S)
    locators = "".join(f"\n            <locator><udpv4><address>{a}</address></udpv4></locator>" for a in peers)
    text, n2 = re.subn(r"<initialPeersList>.*?</initialPeersList>",
                       f"<initialPeersList>{locators}\n          </initialPeersList>", text, flags=re.S)
    assert n1 == 1 and n2 == 1, "configs/dds/multihost.xml no longer has one whitelist and one peer list"
    return text


def run(args, hosts, tmp, c):
    a, b = args.domains
    src = lambda rel: os.path.join(args.source, rel)
    profiles = {
        "station": profile_for(args.source, [f"{SITE_A}.2"], [f"{SITE_A}.1"]),
        "emulator": profile_for(args.source, [f"{SITE_A}.1", f"{SITE_B}.1"], [f"{SITE_A}.2", f"{SITE_B}.2"]),
        "workcell": profile_for(args.source, [f"{SITE_B}.2"], [f"{SITE_B}.1"]),
    }
    paths = {}
    for role, text in profiles.items():
        paths[role] = os.path.join(tmp, f"{role}.xml")
        with open(paths[role], "w") as f:
            f.write(text)
    logs = {role: open(os.path.join(tmp, f"{role}.log"), "w") for role in profiles}
    scenario, link = src("scenarios/table_slide.yaml"), src("configs/links/test_short.yaml")
    report = os.path.join(tmp, "report.json")
    procs = []
    try:
        procs.append(subprocess.Popen(hosts.exec_prefix("emulator") + [
            os.path.join(args.bin, "link_emulator"), "--profile", link, "--domain-a", str(a), "--domain-b", str(b),
            "--dds-profile", paths["emulator"], "--duration", "300"], stderr=logs["emulator"]))
        procs.append(subprocess.Popen(hosts.exec_prefix("workcell") + [
            os.path.join(args.bin, "remote_workcell"), "--scenario", scenario, "--domain", str(b),
            "--dds-profile", paths["workcell"], "--duration", "300"], stderr=logs["workcell"]))
        t0 = time.monotonic()
        station = subprocess.run(hosts.exec_prefix("station") + [
            os.path.join(args.bin, "operator_station"), "--scenario", scenario, "--link", link, "--domain", str(a),
            "--dds-profile", paths["station"], "--report", report, "--peer-timeout", "60", "--duration", "240"],
            stdout=logs["station"], stderr=subprocess.STDOUT, timeout=280)
        print(f"station finished in {time.monotonic() - t0:.1f} s with status {station.returncode}")
    finally:
        statuses = [stop(p) for p in procs]
        for f in logs.values():
            f.close()
    c.check(station.returncode == 0, f"the station succeeds across the three hosts (status {station.returncode})")
    c.check(statuses == [0, 0], f"emulator and workcell stop cleanly on SIGTERM (status {statuses})")
    from_station, from_workcell = hosts.bytes_received("a"), hosts.bytes_received("b")
    print(f"the emulator received {from_station} B from the station's host, {from_workcell} B from the workcell's")
    c.check(from_station > 10000 and from_workcell > 10000, "the traffic crossed both veth pairs")
    if os.path.exists(report):
        with open(report) as f:
            r = json.load(f)
        print(f"task time {r.get('task_time_s')} s, {r.get('commands_executed')} commands executed, "
              f"{r.get('recoveries')} recoveries, uplink {r.get('uplink_bytes')} B")
        c.check(r["success"] and r["commands_executed"] > 0, "the report says success")
    else:
        c.check(False, "the station wrote a report")
    if c.failed:
        for role in profiles:
            print(f"--- {role}.log\n" + open(os.path.join(tmp, f"{role}.log")).read()[-3000:])


def main():
    args = arguments([84, 85])
    c = Checker()
    hosts = Hosts(os.getpid() % 100000)
    try:
        hosts.build()
        # The sites are separate hosts: neither can reach the other except through the emulator.
        r = sh(*hosts.exec_prefix("station"), "ip", "route", "get", f"{SITE_B}.2", check=False)
        c.check(r.returncode != 0, f"the station has no route to the workcell ({r.stdout.strip()})")
        r = sh(*hosts.exec_prefix("emulator"), "cat", "/proc/sys/net/ipv4/ip_forward", check=False)
        c.check(r.stdout.strip() == "0", "the emulator's host does not forward IP")
        with tempfile.TemporaryDirectory(prefix="teleprog_multihost_") as tmp:
            run(args, hosts, tmp, c)
    finally:
        hosts.close()
    c.check(not hosts.left_over(), f"every namespace removed (left: {hosts.left_over()})")
    print(f"{c.passed} passed, {c.failed} failed")
    return 0 if c.failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
