# made by: mpcal allan
# Kalibr-style IMU noise of the gyroscope (the largest of its three axes), SI: rad/s/sqrt(Hz) and rad/s^2/sqrt(Hz). The other sensor's keys come from allan on its columns.
gyroscope_noise_density: 0.000379082357
gyroscope_random_walk: 4.59678797e-05
update_rate: 819.2
