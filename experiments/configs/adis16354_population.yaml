# SPDX-License-Identifier: BSD-3-Clause
# A population of ADIS16354 parts [Paper, Table 3]: each trial calibrates a sensor
# of its own, its nine true parameters per sensor drawn from the datasheet's spread
# (mean, SD per parameter), by MPM (accelerometer) and MMPM (gyroscope, turntable)
# on cube26 with the paper's 4100 samples per position. summary.csv reports absolute
# errors (the truth crosses zero), the quantiles of |error| and the yield against
# `spec`; navigation.csv the position error the residuals leave after an outage.
#
# The noise is the datasheet figure of table1.yaml (not from the paper); the
# turntable rate our choice, as there.
#
# The spec (our choice): the residual each parameter may leave so that, alone, it
# keeps the horizontal error of a 60 s outage within L = 10 m by Eq. (1)'s term for
# it (navigation: below; g = 9.80665, dt = 60 s, A = 90 deg, V = 10 m/s):
#   accelerometer bias          2 L / dt^2            = 5.56e-3 m/s^2 = 0.57 mg
#   accelerometer SF and theta  2 L / (g dt^2), f = g = 5.7e-4 (0.032 deg)
#   gyroscope bias              6 L / (g dt^3)        = 2.83e-5 rad/s = 0.0016 deg/s
#   gyroscope SF                L / (A V dt)          = 0.0106
#   gyroscope theta             2 L / (A g dt^2)      = 3.6e-4 rad = 0.021 deg
# Each limit alone; every parameter at its limit at once would exceed L.

study: monte_carlo
name: adis16354_population
trials: 2000
seed: 15
noise_generation: aggregate
positions: cube26
samples_per_position: 4100
sample_rate_hz: 819.2

accelerometer:
  method: mpm
  gravity_mps2: 9.80665
  scale_factor: [0.0, 0.0, 0.0]          # Table 3 mean
  bias_mg: [-1.0, -1.0, -1.0]
  nonorthogonality_deg: [0.05, 0.05, 0.05]
  population_sd:                          # Table 3 SD
    scale_factor: [0.0033, 0.0033, 0.0033]
    bias_mg: [1.0, 1.0, 1.0]
    nonorthogonality_deg: [0.05, 0.05, 0.05]
  spec:
    scale_factor: [5.7e-4, 5.7e-4, 5.7e-4]
    bias_mg: [0.57, 0.57, 0.57]
    nonorthogonality_deg: [0.032, 0.032, 0.032]
  noise:
    white_sigma_mg: 4.7

gyroscope:
  method: mmpm
  turntable_rate_dps: 30.0
  scale_factor: [0.0, 0.0, 0.0]
  bias_dps: [0.0, 0.0, 0.0]
  nonorthogonality_deg: [0.0, 0.0, 0.0]
  population_sd:
    scale_factor: [0.0033, 0.0033, 0.0033]
    bias_dps: [0.25, 0.25, 0.25]
    nonorthogonality_deg: [0.02, 0.02, 0.02]
  spec:
    scale_factor: [0.0106, 0.0106, 0.0106]
    bias_dps: [0.0016, 0.0016, 0.0016]
    nonorthogonality_deg: [0.021, 0.021, 0.021]
  noise:
    white_sigma_dps: 0.60

navigation:
  durations_s: [1, 2, 5, 10, 20, 30, 60, 120, 180, 300]
  speed_mps: 10
  turn_deg: 90
  turn_rate_dps: 30
  mount_roll_deg: 20
  mount_pitch_deg: 10
