# SPDX-License-Identifier: BSD-3-Clause
# The bound and the best estimator under drift (results/drift/): the design point of
# convergence_drift.yaml (cube26, 4100 samples a position, 10 s to turn the sensor
# between positions, bias instability and rate random walk at ADIS16354-like levels)
# as one Monte Carlo point, fitted with the full weight: the covariance of the
# positions' means under the whole noise model, so that the fit is efficient under
# drift. `mpcal order` (run by scripts/reproduce) varies the number of positions, their
# dwell and their order at the same total time from here.

study: monte_carlo
name: drift
trials: 4000
seed: 6
noise_generation: aggregate
positions: cube26
samples_per_position: 4100
sample_rate_hz: 819.2
transition_s: 10.0            # turning the sensor to the next position

accelerometer:
  method: mpm
  weighting: full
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
  weighting: full
  turntable_rate_dps: 30.0
  scale_factor: [3.0e-4, 3.0e-4, 3.0e-4]
  bias_dps: [0.05, 0.05, 0.05]
  nonorthogonality_deg: [0.02, 0.02, 0.02]
  noise:
    white_sigma_dps: 0.60
    bias_instability_dps: 0.015
    bias_instability_tau_s: 100.0
    random_walk_dps_per_sqrt_s: 0.002
