# Underwater acoustic link at the low end of the modem range: the acoustic_1mile geometry (1 mile
# of water, 1609 m / 1460 m/s = 1.1020548 s one way; seed §2.4) at 80 bit/s, the slowest rate of
# the 80-5400 bit/s range the seed cites for acoustic modems. Everything else as acoustic_1mile:
# 16 bytes of modem framing per message, |N(0, 50 ms)| multipath jitter with order kept, 1 %
# independent loss plus Gilbert-Elliott fades (~2.9 % in all), a 16 message / 4096 byte modem
# buffer that drops the newest when full, full duplex. At this rate a 100 byte message occupies
# the transmitter for 11.6 s: the link, not the propagation delay, sets the pace.
name: acoustic_80bps
description: Acoustic modem over 1 mile of water, 1.10 s each way, 80 bit/s, bursty loss
uplink:
  delay_s: 1.1020548
  jitter: {distribution: normal, scale_s: 0.05, allow_reorder: false}
  bandwidth_bps: 80
  framing_overhead_bytes: 16
  queue: {limit_messages: 16, limit_bytes: 4096, policy: drop_newest}
  loss:
    probability: 0.01
    burst: {p_good_to_bad: 0.01, p_bad_to_good: 0.25, loss_in_good: 0.0, loss_in_bad: 0.5}
downlink:
  delay_s: 1.1020548
  jitter: {distribution: normal, scale_s: 0.05, allow_reorder: false}
  bandwidth_bps: 80
  framing_overhead_bytes: 16
  queue: {limit_messages: 16, limit_bytes: 4096, policy: drop_newest}
  loss:
    probability: 0.01
    burst: {p_good_to_bad: 0.01, p_bad_to_good: 0.25, loss_in_good: 0.0, loss_in_bad: 0.5}
