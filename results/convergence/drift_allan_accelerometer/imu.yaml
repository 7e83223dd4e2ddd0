# made by: mpcal allan
# Kalibr-style IMU noise of the accelerometer (the largest of its three axes), SI: m/s^2/sqrt(Hz) and m/s^3/sqrt(Hz). The other sensor's keys come from allan on its columns.
accelerometer_noise_density: 0.0017039291
accelerometer_random_walk: 0.00033728897
update_rate: 819.2
