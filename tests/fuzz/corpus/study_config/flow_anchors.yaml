{study: monte_carlo, name: flow.1, trials: 10, seed: 0, noise_generation: aggregate,
 positions: "random:30:5", samples_per_position: 10, sample_rate_hz: 819.2,
 write_trials: true,
 accelerometer: {method: mspm, gravity_mps2: 9.8, scale_factor: &v [1e-4, 1e-4, 1e-4],
   bias_mg: *v, nonorthogonality_deg: *v, noise: {white_sigma_mg: 1}}}
