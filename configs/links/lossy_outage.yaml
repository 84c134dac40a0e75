# A stress profile, not a real link: the earth-moon light time (1.28 s each way, 2 Mbit/s) made as
# hostile as the command protocol must survive (issue 19): 30 % independent loss plus
# Gilbert-Elliott bursts (good -> bad 2 %, bad -> good 30 %, 60 % loss while bad; ~33 % in all),
# 10 % of the delivered messages duplicated, uniform jitter up to 0.5 s with reordering, one 60 s
# outage both ways 10 s into the run and a 15 s outage every 150 s after it.
name: lossy_outage
description: Earth-moon delay with ~33 % loss, duplication, reordering and outages up to 60 s
uplink:
  delay_s: 1.28
  jitter: {distribution: uniform, scale_s: 0.5, allow_reorder: true}
  bandwidth_bps: 2.0e6
  loss:
    probability: 0.3
    burst: {p_good_to_bad: 0.02, p_bad_to_good: 0.3, loss_in_good: 0.0, loss_in_bad: 0.6}
  duplicate_probability: 0.1
  outages:
    - {start_s: 10, duration_s: 60}
    - {start_s: 150, duration_s: 15, period_s: 150}
downlink:
  delay_s: 1.28
  jitter: {distribution: uniform, scale_s: 0.5, allow_reorder: true}
  bandwidth_bps: 2.0e6
  loss:
    probability: 0.3
    burst: {p_good_to_bad: 0.02, p_bad_to_good: 0.3, loss_in_good: 0.0, loss_in_bad: 0.6}
  duplicate_probability: 0.1
  outages:
    - {start_s: 10, duration_s: 60}
    - {start_s: 150, duration_s: 15, period_s: 150}
