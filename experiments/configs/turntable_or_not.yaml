# SPDX-License-Identifier: BSD-3-Clause
# Do you need a turntable? The gyroscope calibrated without one, by the rotations
# between the accelerometer's static poses (method: integration [Tedaldi2014]), at the
# ADIS16354's per-sample noise [Paper, Table 1 fit] and the handheld motion of
# log_imu.yaml: 36 poses by hand, 3 s at each, 2 s moves, 45 s static first, 100 Hz.
# scripts/reproduce runs it against MMPM on a turntable at the same total time
# (cube26, both senses; scripts/turntable_design.py) and at a better and a worse
# gyroscope, into results/turntable_or_not/.
#
#   mpcal run experiments/configs/turntable_or_not.yaml --out /tmp/turntable_or_not

study: monte_carlo
name: turntable_or_not
trials: 1000
seed: 2024
noise_generation: raw          # the rotations are integrated from the samples
positions: fibonacci:36
samples_per_position: 300      # 3 s at 100 Hz
sample_rate_hz: 100.0

log:                           # the motion between the poses
  initial_static_s: 45.0
  motion_s: 2.0
  handheld_deg: 5.0
  twist_deg: 30.0
  timestamp_jitter: 0.1

accelerometer:
  method: mpm
  scale_factor: [0.004, -0.003, 0.006]
  bias_mg: [12.0, -8.0, 20.0]
  nonorthogonality_deg: [0.08, -0.05, 0.12]
  noise:
    white_sigma_mg: 4.7

gyroscope:
  method: integration
  turntable_rate_dps: 30.0     # MMPM's reference; not used by integration
  scale_factor: [0.002, 0.003, -0.002]
  bias_dps: [0.3, -0.2, 0.1]
  nonorthogonality_deg: [0.03, 0.05, -0.04]
  frame_rotation_deg: [0.5, -0.8, 0.3]
  noise:
    white_sigma_dps: 0.60
