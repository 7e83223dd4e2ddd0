# A population of ADIS16354 parts [Paper, Table 3]: each trial calibrates a sensor
# of its own, its nine true parameters per sensor drawn from the datasheet's spread
# (mean, SD per parameter), by MPM (accelerometer) and MMPM (gyroscope, turntable)
# on cube26 with the paper's 4100 samples per position. summary.csv reports absolute
# errors (the truth crosses zero), the quantiles of |error| and the yield against
# `spec`; navigation.csv the position error the residuals leave after an outage.
#
# The noise is the datasheet figure of table1.yaml (not from the paper); the
# turntable rate our choice, as there. The spec is one tenth of Table 3's SD for the
# scale factor and bias (a calibration should remove 90 % of the part-to-part
# spread) and the non-orthogonality's mean: see results/navigation/report.md.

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
    scale_factor: [3.3e-4, 3.3e-4, 3.3e-4]
    bias_mg: [0.1, 0.1, 0.1]
    nonorthogonality_deg: [0.005, 0.005, 0.005]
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
    scale_factor: [3.3e-4, 3.3e-4, 3.3e-4]
    bias_dps: [0.025, 0.025, 0.025]
    nonorthogonality_deg: [0.002, 0.002, 0.002]
  noise:
    white_sigma_dps: 0.60

navigation:
  durations_s: [1, 2, 5, 10, 20, 30, 60, 120, 180, 300]
  speed_mps: 10
  turn_deg: 90
  turn_rate_dps: 30
  mount_roll_deg: 20
  mount_pitch_deg: 10
