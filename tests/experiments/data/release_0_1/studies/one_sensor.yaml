# The accelerometer alone, by the six-position method (SPM leaves the
# non-orthogonality unestimated): 30 trials.
study: monte_carlo
name: one_sensor
trials: 30
seed: 3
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
