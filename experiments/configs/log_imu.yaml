# SPDX-License-Identifier: BSD-3-Clause
# A whole IMU calibrated without a turntable, as a new user records it: turned by
# hand through 36 poses, 3 s at each, 2 s moves with a wobble and a random twist, the
# first 45 s static, 100 Hz with +-10 % timestamp jitter, raw 16-bit ADC counts
# (offset 32768, 300 counts per m/s^2 and 100 counts per deg/s). The gyroscope's axes
# are turned by half a degree or so from the accelerometer's (frame_rotation_deg),
# which the rotations between the poses reveal and a turntable would not.
#
#   mpcal simulate-log experiments/configs/log_imu.yaml --out /tmp/imu/imu.csv
#   mpcal calibrate /tmp/imu/imu.csv --sensor imu --units counts --nominal-scale 300 \
#       --gyro-nominal-scale 100 --out /tmp/imu/calibration

study: monte_carlo
name: log_imu
trials: 2000
seed: 7
noise_generation: raw
positions: fibonacci:36
samples_per_position: 300     # 3 s at 100 Hz
sample_rate_hz: 100.0

log:
  initial_static_s: 45.0
  motion_s: 2.0                # each reorientation by hand
  handheld_deg: 5.0            # its wobble
  twist_deg: 30.0              # and a random turn about the new up
  timestamp_jitter: 0.1        # +-10 % of the sample period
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
  method: mspm                 # the dwells are static; calibrate --sensor imu fits it
  turntable_rate_dps: 30.0     # by integration (this key is not used by the log)
  scale_factor: [0.002, 0.003, -0.002]
  bias_dps: [0.3, -0.2, 0.1]
  nonorthogonality_deg: [0.03, 0.05, -0.04]
  frame_rotation_deg: [0.5, -0.8, 0.3]
  noise:
    white_sigma_dps: 0.60
