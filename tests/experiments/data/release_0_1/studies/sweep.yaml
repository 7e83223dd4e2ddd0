# Several points: the sample-size sweep of both sensors at 100 and 1000 samples per
# position, 20 trials a point, the fits at 100 kept for trials.csv.
study: sample_size_sweep
name: sweep
trials: 20
seed: 2
noise_generation: aggregate
positions: cube26
samples_per_position: [100, 1000]
trials_at_samples_per_position: [100]
sample_rate_hz: 819.2

accelerometer:
  method: mpm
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
