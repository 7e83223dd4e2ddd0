# A population with a spec and a navigation section
# (experiments/configs/adis16354_population.yaml at 24 trials, outages of 1 and
# 10 s): sketches, within-spec counts and navigation cells.

study: monte_carlo
name: population
trials: 24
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
  durations_s: [1, 10]
  speed_mps: 10
  turn_deg: 90
  turn_rate_dps: 30
  mount_roll_deg: 20
  mount_pitch_deg: 10
