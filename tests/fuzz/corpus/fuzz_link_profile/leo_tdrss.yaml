# Ground station <-> workcell in low Earth orbit through geosynchronous relays (TDRSS-like).
# Seed §2.4: "Round-trip communication link delays between the ground station and a slave
# workcell in low earth orbit (e.g., Space Shuttle) are normally in the 2 - 8 second range,
# depending on the number of intermediate geosynchronous satellite relay stations, the exact
# nature of the computer processing/buffering ..." [Kim et al. 1990], [Sheridan 1990].
# Physics: one geosynchronous hop (ground -> GEO at 35 786 km -> LEO) is ~0.25 s of light time;
# the rest is relay chains, ground processing and buffering. Model: 1.6 s one way plus 0 to 0.4 s
# uniform jitter (order kept: a relay chain is FIFO), so one way is 1.6-2.0 s and the round trip
# 3.2-4.0 s, inside the seed's 2-8 s range.
# Bandwidth 1 Mbit/s each way and 64 bytes of framing per message are round modelling choices
# of the order of relay-satellite data services, not a quoted specification; 0.1 % independent
# loss stands for residual frame errors after coding.
name: leo_tdrss
description: LEO workcell via geosynchronous relays, round trip 3.2-4.0 s (seed §2.4 range 2-8 s)
uplink:
  delay_s: 1.6
  jitter: {distribution: uniform, scale_s: 0.4, allow_reorder: false}
  bandwidth_bps: 1.0e6
  framing_overhead_bytes: 64
  loss: {probability: 0.001}
downlink:
  delay_s: 1.6
  jitter: {distribution: uniform, scale_s: 0.4, allow_reorder: false}
  bandwidth_bps: 1.0e6
  framing_overhead_bytes: 64
  loss: {probability: 0.001}
