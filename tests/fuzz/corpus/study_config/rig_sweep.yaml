study: parameter_sweep
name: rig-sweep
trials: 3
seed: 2
noise_generation: aggregate
positions: cube14
samples_per_position: 10
sample_rate_hz: 100
sweep:
  keys: [gyroscope.rig.pose_error_deg]
  values: [0, 0.5]
  methods: [spm, mmpm]
gyroscope:
  method: mmpm
  turntable_rate_dps: 30
  scale_factor: [0, 0, 0]
  bias_dps: [0, 0, 0]
  nonorthogonality_deg: [0, 0, 0]
  noise:
    white_sigma_dps: 0.6
  rig:
    rate_error_ppm: -20
    rate_jitter_ppm: 5
    both_directions: true
    site_latitude_deg: -33.9
