# Several mistakes; the parser reports the first one it reaches.
study: monte_carlo
name: ".."
trials: "100"
seed: -1
noise_generation: aggregat
positions: fibonacci:0
samples_per_position: 4100
sample_rate_hz: .nan
accelerometer:
  method: mmpm
  scale_factor: [5.0e-4, 5.0e-4]
  bias_mg: [2.0, 2.0, 2.0]
  nonorthogonality_deg: [0.05, 0.05, 0.05]
  noise: {white_sigma_mg: 0}
