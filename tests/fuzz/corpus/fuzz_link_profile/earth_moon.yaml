# Earth <-> Moon, light time only. Mean Earth-Moon distance 384 400 km / c (299 792.458 km/s)
# = 1.282 s; rounded to 1.28 s one way, so a round trip is 2.56 s (seed §2.1 names the
# earth-moon case; §2.4 "shallow space (e.g., moon)"). No jitter, no loss: the case that isolates
# pure delay. 2 Mbit/s each way is a round modelling choice (serialisation of a few-hundred-byte
# command stream then costs about 1 ms, negligible against the delay).
name: earth_moon
description: Earth-Moon light time, 1.28 s each way, no jitter, no loss
uplink:
  delay_s: 1.28
  bandwidth_bps: 2.0e6
downlink:
  delay_s: 1.28
  bandwidth_bps: 2.0e6
