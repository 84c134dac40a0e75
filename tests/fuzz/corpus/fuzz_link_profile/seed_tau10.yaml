# The seed's worked example (§2.2, eq. 1 and Figure 1; §4.10, eq. 3 and Figure 3): a one-way
# delay tau = 10 s. With T_task = 20 min and t = 1 s, move-and-wait takes (1 + 2 tau / t) T_task
# = 21 * 20 min = 420 min. Pure delay: unlimited bandwidth, no jitter, no loss, so tau is
# exactly 10 s each way.
name: seed_tau10
description: The seed's worked example, tau = 10 s each way
uplink:
  delay_s: 10.0
downlink:
  delay_s: 10.0
