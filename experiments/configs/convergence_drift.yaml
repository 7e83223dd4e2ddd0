# SPDX-License-Identifier: BSD-3-Clause
# The convergence sweep of convergence.yaml with time-correlated noise, to test the
# paper's "beyond ~7000 samples no significant improvement": bias instability
# (first-order Gauss-Markov) and rate random walk at ADIS16354-like levels, positions
# held in sequence with a repositioning time between them, so drift correlates them.
# The levels are illustrative, not measured: the gyro's 0.015 deg/s is the commonly
# quoted in-run bias stability of the part; the rest are chosen of the same order.

study: sample_size_sweep
name: convergence_drift
trials: 20000
seed: 4
noise_generation: aggregate
positions: cube26
samples_per_position: [16, 32, 64, 128, 256, 500, 1000, 2000, 4100, 7000, 10000, 20000]
trials_at_samples_per_position: []
sample_rate_hz: 819.2
transition_s: 10.0            # turning the sensor to the next position

accelerometer:
  method: mpm
  scale_factor: [5.0e-4, 5.0e-4, 5.0e-4]
  bias_mg: [2.0, 2.0, 2.0]
  nonorthogonality_deg: [0.05, 0.05, 0.05]
  noise:
    white_sigma_mg: 4.7
    bias_instability_mg: 0.2
    bias_instability_tau_s: 100.0
    random_walk_mg_per_sqrt_s: 0.02

gyroscope:
  method: mmpm
  turntable_rate_dps: 30.0
  scale_factor: [3.0e-4, 3.0e-4, 3.0e-4]
  bias_dps: [0.05, 0.05, 0.05]
  nonorthogonality_deg: [0.02, 0.02, 0.02]
  noise:
    white_sigma_dps: 0.60
    bias_instability_dps: 0.015
    bias_instability_tau_s: 100.0
    random_walk_dps_per_sqrt_s: 0.002
