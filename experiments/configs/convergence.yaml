# SPDX-License-Identifier: BSD-3-Clause
# [Paper, Fig. 3 and Fig. 2b]: the relative RMS error against the sample size per
# position, for the Table 1 design under white noise. scripts/reproduce runs it at
# the noise and turntable rate fitted to the paper's Table 1 (mpcal fit-table).

study: sample_size_sweep
name: convergence
trials: 20000
seed: 2
noise_generation: aggregate
positions: cube26
samples_per_position: [16, 32, 64, 128, 256, 500, 1000, 2000, 4100, 7000, 10000, 20000]
trials_at_samples_per_position: [500, 7000]   # every fit here goes to trials.csv (Fig. 2b)
sample_rate_hz: 819.2

accelerometer:
  method: mpm
  scale_factor: [5.0e-4, 5.0e-4, 5.0e-4]
  bias_mg: [2.0, 2.0, 2.0]
  nonorthogonality_deg: [0.05, 0.05, 0.05]
  noise:
    white_sigma_mg: 4.7

gyroscope:
  method: mmpm
  turntable_rate_dps: 30.0
  scale_factor: [3.0e-4, 3.0e-4, 3.0e-4]
  bias_dps: [0.05, 0.05, 0.05]
  nonorthogonality_deg: [0.02, 0.02, 0.02]
  noise:
    white_sigma_dps: 0.60
