# Underwater acoustic link to a vehicle one mile away.
# Seed §2.4: "with the sound transmission underwater being limited to 1460 m/s, a round-trip time
# delay over a distance of 1 mile exceeds 2 seconds" [Sheridan 1990].
# Delay: 1609 m / 1460 m/s = 1.1020548 s one way. Rate: 1200 bit/s, from the 80-5400 bit/s range
# of acoustic modems (a modelling choice in that range). Framing: 16 bytes per message (modem
# frame header, sync and CRC; a modelling choice). Multipath spreads arrivals: |N(0, 50 ms)|
# jitter, order kept (one modem frame after another). Loss: 1 % independent plus
# Gilbert-Elliott bursts (fades: good -> bad 1 %, bad -> good 25 % per message, 50 % loss while
# bad; stationary burst loss 0.5 * 0.01 / 0.26 = 1.9 %, total ~2.9 %). Small modem buffer: 16
# messages / 4096 bytes, newest dropped when full. Full duplex is assumed (real acoustic modems
# are often half duplex).
name: acoustic_1mile
description: Acoustic modem over 1 mile of water, 1.10 s each way, 1200 bit/s, bursty loss
uplink:
  delay_s: 1.1020548
  jitter: {distribution: normal, scale_s: 0.05, allow_reorder: false}
  bandwidth_bps: 1200
  framing_overhead_bytes: 16
  queue: {limit_messages: 16, limit_bytes: 4096, policy: drop_newest}
  loss:
    probability: 0.01
    burst: {p_good_to_bad: 0.01, p_bad_to_good: 0.25, loss_in_good: 0.0, loss_in_bad: 0.5}
downlink:
  delay_s: 1.1020548
  jitter: {distribution: normal, scale_s: 0.05, allow_reorder: false}
  bandwidth_bps: 1200
  framing_overhead_bytes: 16
  queue: {limit_messages: 16, limit_bytes: 4096, policy: drop_newest}
  loss:
    probability: 0.01
    burst: {p_good_to_bad: 0.01, p_bad_to_good: 0.25, loss_in_good: 0.0, loss_in_bad: 0.5}
