# two_sensors.yaml with raw noise (a trial ~1 ms) and 2000 trials: long enough to be
# interrupted after its first checkpoint.
study: monte_carlo
name: interrupted_two_sensors
trials: 2000
seed: 1
noise_generation: raw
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
