study: monte_carlo
name: gyro-list
trials: 3
seed: 4294967295
noise_generation: raw
positions:
  - [1, 0, 0]
  - [-1, 0, 0]
  - [0, 1, 0]
  - [0, -1, 0]
  - [0, 0, 1]
  - [0, 0, -1]
samples_per_position: 1
sample_rate_hz: 100
gyroscope:
  method: spm
  turntable_rate_dps: -30
  scale_factor: [0, -1.0e-3, 4.9e-1]
  bias_dps: [0, 0, 0]
  nonorthogonality_deg: [-9.9, 0, 9.9]
  noise:
    white_sigma_dps: 1e-9
