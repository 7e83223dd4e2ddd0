# SPDX-License-Identifier: BSD-3-Clause
# An example study file: every key of the schema, with its meaning.
# Each key is documented in README.md beside this file. Units are in the key names.
# Run it with:  mpcal run experiments/configs/example.yaml --out out/
# Change a key without editing the file:  --set trials=100 --set gyroscope.method=mspm

study: monte_carlo            # monte_carlo | sample_size_sweep | position_sets | parameter_sweep
name: example                 # the output folder's name: [A-Za-z0-9_.-]+
trials: 2000                  # Monte Carlo trials, >= 1
seed: 1                       # in [0, 2^32); same seed -> same bits
noise_generation: aggregate   # aggregate (position means from their exact law) | raw
positions: cube26             # a named set (six, cube26, fibonacci:N, ...) or a list of [x, y, z]
samples_per_position: 4100    # samples averaged at each position, >= 1
sample_rate_hz: 819.2         # > 0; ADIS16354 default output rate
# transition_s: 0             # optional (default 0): seconds without samples between positions
write_trials: false           # optional (default false): also write trials.csv

accelerometer:                # optional section; at least one sensor is required
  method: mpm                 # spm | mspm | mpm
  weighting: diagonal         # optional: diagonal (the paper's G) | full (mpm: the means' covariance under drift)
  gravity_mps2: 9.80665       # optional (default 9.80665): the reference magnitude, > 0
  scale_factor: [5.0e-4, 5.0e-4, 5.0e-4]     # SF_x SF_y SF_z [1]
  bias_mg: [2.0, 2.0, 2.0]                   # b_x b_y b_z [mg], 1 mg = 9.80665e-3 m/s^2
  nonorthogonality_deg: [0.05, 0.05, 0.05]   # th_yz, th_zy, th_zx [deg]
  noise:
    white_sigma_mg: 4.7       # per-sample white noise sigma [mg], > 0
    # Optional (sim/noise_process.h; all off by default):
    # white_density_mg_per_sqrt_hz: 0.16  # instead of white_sigma_mg: sigma = N sqrt(fs)
    # bias_instability_mg: 0.05           # Gauss-Markov sigma_b [mg], with ...
    # bias_instability_tau_s: 100         # ... its correlation time [s]
    # random_walk_mg_per_sqrt_s: 0.002    # rate random walk K [mg/sqrt(s)]
    # quantization_mg: 0.4672             # LSB [mg]; needs noise_generation: raw
    # turn_on_bias_mg: 1.0                # per-trial offset sigma [mg]
  # rig:                      # optional (sim/rig.h): the ideal rig when absent
  #   pose_error_deg: 0.1     # sigma of a random small rotation of each position [deg]

gyroscope:                    # optional section
  method: mmpm                # spm | mspm | mmpm
  weighting: diagonal         # optional: diagonal | full (mmpm only)
  turntable_rate_dps: 30.0    # the reference rate [deg/s], non-zero; sign = direction
  scale_factor: [3.0e-4, 3.0e-4, 3.0e-4]     # SF_x SF_y SF_z [1]
  bias_dps: [0.05, 0.05, 0.05]               # b_x b_y b_z [deg/s]
  nonorthogonality_deg: [0.02, 0.02, 0.02]   # th_yz, th_zy, th_zx [deg]
  noise:
    white_sigma_dps: 0.60     # per-sample white noise sigma [deg/s], > 0
    # The same optional keys in deg/s: white_density_dps_per_sqrt_hz,
    # bias_instability_dps + bias_instability_tau_s, random_walk_dps_per_sqrt_s,
    # quantization_dps, turn_on_bias_dps.
  # rig:                      # optional (sim/rig.h): the ideal rig and turntable when absent
  #   pose_error_deg: 0.1     # sigma of a random small rotation of each mount [deg]
  #   rate_error_ppm: 100     # systematic relative error of the table's rate [ppm]
  #   rate_jitter_ppm: 50     # each visit's own relative rate error, sigma [ppm]
  #   both_directions: true   # visit each mount turning +rate, then -rate
  #   site_latitude_deg: 56.5 # add the Earth's rotation at this latitude
