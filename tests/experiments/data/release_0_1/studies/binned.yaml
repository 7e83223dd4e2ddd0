# One point of more than 1024 trials: its blocks bin their sketches from the start
# (the histogram form of quantile_sketch.h). The accelerometer by SPM on six
# positions, 1100 trials.
study: monte_carlo
name: binned
trials: 1100
seed: 4
noise_generation: aggregate
positions: six
samples_per_position: 1000
sample_rate_hz: 819.2

accelerometer:
  method: spm
  scale_factor: [5.0e-4, 5.0e-4, 5.0e-4]
  bias_mg: [2.0, 2.0, 2.0]
  nonorthogonality_deg: [0.05, 0.05, 0.05]
  noise:
    white_sigma_mg: 4.7
