# For multi-process tests: a short, clean, deterministic link (50 ms each way, 100 Mbit/s,
# no jitter, no loss) so tests finish quickly while the delay is still clearly measurable.
name: test_short
description: Test link, 50 ms each way, no jitter, no loss
uplink:
  delay_s: 0.05
  bandwidth_bps: 100.0e6
downlink:
  delay_s: 0.05
  bandwidth_bps: 100.0e6
