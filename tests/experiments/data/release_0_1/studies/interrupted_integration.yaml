# integration.yaml at 200 trials: long enough to be interrupted after its first
# checkpoint.

study: monte_carlo
name: interrupted_integration
trials: 200
seed: 2024
noise_generation: raw          # the rotations are integrated from the samples
positions: fibonacci:36
samples_per_position: 300      # 3 s at 100 Hz
sample_rate_hz: 100.0

log:                           # the motion between the poses
  initial_static_s: 45.0
  motion_s: 2.0
  handheld_deg: 5.0
  twist_deg: 30.0
  timestamp_jitter: 0.1

accelerometer:
  method: mpm
  scale_factor: [0.004, -0.003, 0.006]
  bias_mg: [12.0, -8.0, 20.0]
  nonorthogonality_deg: [0.08, -0.05, 0.12]
  noise:
    white_sigma_mg: 4.7

gyroscope:
  method: integration
  turntable_rate_dps: 30.0     # MMPM's reference; not used by integration
  scale_factor: [0.002, 0.003, -0.002]
  bias_dps: [0.3, -0.2, 0.1]
  nonorthogonality_deg: [0.03, 0.05, -0.04]
  frame_rotation_deg: [0.5, -0.8, 0.3]
  noise:
    white_sigma_dps: 0.60
