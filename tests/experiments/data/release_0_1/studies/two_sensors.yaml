# Both sensors of [Paper, Table 1] (experiments/configs/table1.yaml at 40 trials):
# MPM and MMPM on cube26, aggregate noise.
study: monte_carlo
name: two_sensors
trials: 40
seed: 1
noise_generation: aggregate
positions: cube26
samples_per_position: 4100
sample_rate_hz: 819.2

accelerometer:
  method: mpm
  gravity_mps2: 9.80665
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
