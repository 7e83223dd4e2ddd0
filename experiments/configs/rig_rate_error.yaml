# SPDX-License-Identifier: BSD-3-Clause
# The turntable's systematic rate error e: the table turns at (1 + e) times its
# nominal rate. Every method that takes the rate as its reference (SPM, MSPM, MMPM)
# sees T (1 + e) times too large: each SF is off by (1 + SF) e, each angle by e th,
# the biases not at all (tests/sim/rig_test.cc checks this without noise). The Table 1
# gyroscope otherwise; RMS/CRLB is against the bound of an exact table.

study: parameter_sweep
name: rig_rate_error
trials: 4000
seed: 12
noise_generation: aggregate
positions: cube26
samples_per_position: 4100
sample_rate_hz: 819.2

sweep:
  keys: [gyroscope.rig.rate_error_ppm]
  values: [0, 10, 30, 100, 300, 1000, 3000]
  methods: [spm, mspm, mpm]

gyroscope:
  method: mmpm                # replaced by sweep.methods at every point
  turntable_rate_dps: 30.0
  scale_factor: [3.0e-4, 3.0e-4, 3.0e-4]
  bias_dps: [0.05, 0.05, 0.05]
  nonorthogonality_deg: [0.02, 0.02, 0.02]
  noise:
    white_sigma_dps: 0.60
