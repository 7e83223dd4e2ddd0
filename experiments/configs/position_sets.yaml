# SPDX-License-Identifier: BSD-3-Clause
# Which positions, and how many? The Table 1 sensor (MPM accelerometer, MMPM gyro)
# over position sets of the paper's cube and others, at 4100 samples per position.
# scripts/reproduce also runs it at equal total measuring time
# (--set total_samples=106600, i.e. 26 x 4100) and with the noise fitted to Table 1.

study: position_sets
name: position_sets
trials: 4000
seed: 3
noise_generation: aggregate
# corners8 and six do not determine every parameter of MPM/MMPM: they are here to be
# scored against the others (the report's unobservable column), so the study allows them.
allow_unidentifiable: true
positions: [cube26, fibonacci:26, random:26, cap:26:90, cube18, cube20, cube14, fibonacci:14,
            cap:14:90, cap:14:45, edges12, corners8, six]
samples_per_position: 4100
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
