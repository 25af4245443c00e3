# Ouster OS0-128 (rev 7 datasheet): 128 beams over 90 deg, 1024 x 10 Hz, range 0.5 m to 50 m at
# 10 % reflectivity; precision +-1.5 cm to 15 m, +-5 cm beyond. Noise: the datasheet's precision,
# 1 % missing returns, none past 80 deg incidence, half the returns at depth edges mixed.
name: os0-128
pattern: spinning
horizontal_fov_deg: 360
elevation_deg: [-45, 45]
channels: 128
columns: 1024
range_m: [0.5, 50]
rate_hz: 10
noise:
  sigma_m: 0.01
  sigma_per_m: 0.001
  dropout: 0.01
  grazing_limit_deg: 80
  mixed_pixels: 0.5
