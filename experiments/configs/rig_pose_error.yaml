# SPDX-License-Identifier: BSD-3-Clause
# The price of assuming known orientations (issue: position sets, item 4): SPM and
# MSPM take every position's direction as known, MPM/MMPM read only the input's
# magnitude. Each position's true direction is off the nominal one by a random small
# rotation of sigma pose_error_deg (per component); the same data go to all three
# methods at each value (one seed per value).
#
# The Table 1 design otherwise: cube26 (SPM uses its six faces), 4100 samples per
# position, datasheet white noise, a 30 deg/s table. RMS/CRLB is against the bound
# of the ideal rig: what the pose error costs.

study: parameter_sweep
name: rig_pose_error
trials: 2000
seed: 11
noise_generation: aggregate
positions: cube26
samples_per_position: 4100
sample_rate_hz: 819.2

sweep:
  keys: [accelerometer.rig.pose_error_deg, gyroscope.rig.pose_error_deg]
  values: [0, 0.0003, 0.001, 0.003, 0.01, 0.03, 0.1, 0.3, 1.0]
  methods: [spm, mspm, mpm]

accelerometer:
  method: mpm                 # replaced by sweep.methods at every point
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
