# Local area network: operator station and workcell in the same building.
# Numbers: ~0.5 ms one way is a typical switched-Ethernet + host-stack latency for small UDP
# datagrams (a modelling choice of this order, not a measurement of a particular network);
# 100 Mbit/s is Fast Ethernet (IEEE 802.3u). Framing overhead 90 bytes per message: Ethernet
# header + FCS 18, preamble + inter-frame gap 20, IPv4 20, UDP 8, RTPS header and DATA
# submessage ~24. Jitter: up to 0.1 ms, uniform, order kept. No loss.
name: lan
description: Switched 100 Mbit/s Ethernet, 0.5 ms one way
uplink:
  delay_s: 0.0005
  jitter: {distribution: uniform, scale_s: 0.0001, allow_reorder: false}
  bandwidth_bps: 100.0e6
  framing_overhead_bytes: 90
downlink:
  delay_s: 0.0005
  jitter: {distribution: uniform, scale_s: 0.0001, allow_reorder: false}
  bandwidth_bps: 100.0e6
  framing_overhead_bytes: 90
