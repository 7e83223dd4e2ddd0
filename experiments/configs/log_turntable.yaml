# SPDX-License-Identifier: BSD-3-Clause
# A turntable calibration of the gyroscope (MMPM) as a logger records it: the IMU
# mounted in 26 orientations (cube26), the table turning at 30 deg/s both ways for 5 s
# at each, stopped and remounted between them, the first 40 s static; 100 Hz with
# +-10 % timestamp jitter, raw ADC counts.
#
#   mpcal simulate-log experiments/configs/log_turntable.yaml --out /tmp/table/imu.csv
#   mpcal calibrate /tmp/table/imu.csv --sensor gyroscope --units counts \
#       --nominal-scale 100 --nominal-unit dps --columns 0,4,5,6 \
#       --turntable-rate-dps 30 --out /tmp/table/calibration

study: monte_carlo
name: log_turntable
trials: 2000
seed: 11
noise_generation: raw
positions: cube26
samples_per_position: 500     # 5 s at 100 Hz, each sense
sample_rate_hz: 100.0

log:
  initial_static_s: 40.0
  motion_s: 3.0                # stopping, remounting
  handheld_deg: 3.0
  timestamp_jitter: 0.1
  adc_offset_counts: 32768
  accelerometer_counts_per_mps2: 300
  gyroscope_counts_per_dps: 100

accelerometer:
  method: mpm
  scale_factor: [0.004, -0.003, 0.006]
  bias_mg: [12.0, -8.0, 20.0]
  nonorthogonality_deg: [0.08, -0.05, 0.12]
  noise:
    white_sigma_mg: 4.7

gyroscope:
  method: mmpm
  turntable_rate_dps: 30.0
  scale_factor: [0.002, 0.003, -0.002]
  bias_dps: [0.3, -0.2, 0.1]
  nonorthogonality_deg: [0.03, 0.05, -0.04]
  noise:
    white_sigma_dps: 0.60
  rig:
    both_directions: true
