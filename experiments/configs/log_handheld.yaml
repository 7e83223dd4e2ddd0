# SPDX-License-Identifier: BSD-3-Clause
# A calibration as a new user records one, for `mpcal simulate-log` and the README's
# worked example: an IMU turned by hand through 40 poses, 5 s at each, the first
# 50 s static, 100 Hz with +-10 % timestamp jitter, raw 16-bit ADC counts (offset
# 32768, 300 counts per m/s^2 and 100 counts per deg/s). The true errors are those of
# an uncalibrated MEMS part (of the order of the ADIS16354's datasheet spread,
# [Paper, Table 3]); the noise is the datasheet's per-sample figure.
#
#   mpcal simulate-log experiments/configs/log_handheld.yaml --out /tmp/log/imu.csv
#   mpcal calibrate /tmp/log/imu.csv --sensor accelerometer --units counts \
#       --nominal-scale 300 --out /tmp/log/calibration

study: monte_carlo
name: log_handheld
trials: 2000
seed: 7
noise_generation: raw
positions: fibonacci:40
samples_per_position: 500     # 5 s at 100 Hz
sample_rate_hz: 100.0

log:
  initial_static_s: 50.0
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
  method: mspm                 # not mmpm: no turntable, the dwells are static
  turntable_rate_dps: 30.0     # (not used by the log)
  scale_factor: [0.002, 0.003, -0.002]
  bias_dps: [0.3, -0.2, 0.1]
  nonorthogonality_deg: [0.03, 0.05, -0.04]
  noise:
    white_sigma_dps: 0.60
