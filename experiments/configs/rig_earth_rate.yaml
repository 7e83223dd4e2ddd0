# SPDX-License-Identifier: BSD-3-Clause
# The Earth's rotation on a vertical-axis turntable, against the site latitude
# (56.5 deg is Tomsk, where [Paper] calibrated). Its axial part W sin(lat) adds to the
# table rate in one sense and subtracts in the other: turning one way, every SF is
# off by about W sin(lat) / w = 1.4e-4 sin(lat) at 30 deg/s (half the true SF, 3e-4).
# scripts/reproduce runs this file again with
#   --set gyroscope.rig.both_directions=true --set name=rig_earth_rate_both
# where each mount is visited turning both ways (52 visits) and the pair cancels it.

study: parameter_sweep
name: rig_earth_rate
trials: 4000
seed: 14
noise_generation: aggregate
positions: cube26
samples_per_position: 4100
sample_rate_hz: 819.2

sweep:
  keys: [gyroscope.rig.site_latitude_deg]
  values: [0, 15, 30, 45, 56.5, 75, 90]
  methods: [spm, mspm, mpm]

gyroscope:
  method: mmpm                # replaced by sweep.methods at every point
  turntable_rate_dps: 30.0
  scale_factor: [3.0e-4, 3.0e-4, 3.0e-4]
  bias_dps: [0.05, 0.05, 0.05]
  nonorthogonality_deg: [0.02, 0.02, 0.02]
  noise:
    white_sigma_dps: 0.60
