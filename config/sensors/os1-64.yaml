# Ouster OS1-64 (rev 7 datasheet): 64 beams over 45 deg, 1024 x 10 Hz, 0.5 m to 90 m at 10 %
# reflectivity (100 m here, the 50 % figure); precision +-1.5 cm to 20 m, +-5 cm beyond.
name: os1-64
pattern: spinning
horizontal_fov_deg: 360
elevation_deg: [-22.5, 22.5]
channels: 64
columns: 1024
range_m: [0.5, 100]
rate_hz: 10
noise:
  sigma_m: 0.01
  sigma_per_m: 0.001
  dropout: 0.01
  grazing_limit_deg: 80
  mixed_pixels: 0.5
