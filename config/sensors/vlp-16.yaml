# Velodyne VLP-16 (Puck datasheet): 16 beams over 30 deg (2 deg apart), 0.2 deg azimuth at 10 Hz
# (1800 points per revolution), 100 m; accuracy +-3 cm.
name: vlp-16
pattern: spinning
horizontal_fov_deg: 360
elevation_deg: [-15, 15]
channels: 16
columns: 1800
range_m: [0.5, 100]
rate_hz: 10
noise:
  sigma_m: 0.015
  dropout: 0.01
  grazing_limit_deg: 80
  mixed_pixels: 0.5
