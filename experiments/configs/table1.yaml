# SPDX-License-Identifier: BSD-3-Clause
# [Paper, Table 1]: simulation of the multi-position methods (MPM for the
# accelerometers, MMPM for the gyros), 26 positions, 4100 samples per position, true
# values SF 5e-4 / 3e-4, bias 2 mg / 0.05 deg/s, non-orthogonality 0.05 / 0.02 deg.
#
# The paper does NOT state the noise sigma, the turntable rate or the number of
# trials M. The white-noise sigmas below are the commonly quoted ADIS16354 datasheet
# figures (accelerometer 4.7 mg rms, gyro 0.60 deg/s rms, unfiltered; not verified
# here); the rate (30 deg/s) and M are our choices. `mpcal fit-table` finds the noise
# and rate that explain the paper's table; scripts/reproduce runs the study at both.

study: monte_carlo
name: table1
trials: 10000
seed: 1
noise_generation: aggregate
positions: cube26             # 6 faces + 12 edges + 8 corners of a cube
samples_per_position: 4100    # [Paper]: sample size 4100 per position
sample_rate_hz: 819.2         # ADIS16354 default output rate (4100 samples ~ 5.0 s)

accelerometer:
  method: mpm
  gravity_mps2: 9.80665
  scale_factor: [5.0e-4, 5.0e-4, 5.0e-4]
  bias_mg: [2.0, 2.0, 2.0]
  nonorthogonality_deg: [0.05, 0.05, 0.05]
  noise:
    white_sigma_mg: 4.7       # datasheet figure, not from the paper

gyroscope:
  method: mmpm
  turntable_rate_dps: 30.0    # not stated in the paper
  scale_factor: [3.0e-4, 3.0e-4, 3.0e-4]
  bias_dps: [0.05, 0.05, 0.05]
  nonorthogonality_deg: [0.02, 0.02, 0.02]
  noise:
    white_sigma_dps: 0.60     # datasheet figure, not from the paper
