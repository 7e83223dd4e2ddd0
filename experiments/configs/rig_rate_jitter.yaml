# SPDX-License-Identifier: BSD-3-Clause
# The scatter of the turntable's rate from visit to visit (sigma in ppm of the rate,
# about the nominal): noise along the input that averaging the samples of a position
# does not reduce. It matches the white noise of a position's mean at
# sigma_white / (sqrt(N) w) = 0.60 / (64 * 30) = 310 ppm.

study: parameter_sweep
name: rig_rate_jitter
trials: 4000
seed: 13
noise_generation: aggregate
positions: cube26
samples_per_position: 4100
sample_rate_hz: 819.2

sweep:
  keys: [gyroscope.rig.rate_jitter_ppm]
  values: [0, 10, 30, 100, 300, 1000, 3000]
  methods: [spm, mspm, mpm]

gyroscope:
  method: mmpm                # replaced by sweep.methods at every point
  turntable_rate_dps: 30.0
  scale_factor: [3.0e-4, 3.0e-4, 3.0e-4]
  bias_dps: [0.05, 0.05, 0.05]
  nonorthogonality_deg: [0.02, 0.02, 0.02]
  noise:
    white_sigma_dps: 0.60
