# Intel RealSense D455 (datasheet): stereo depth 87 x 58 deg, 848 x 480 at 30 Hz, 0.4 m to 6 m
# (usable), RMS error below 2 % at 4 m: stereo error grows with depth squared (0.005 r^2). The
# simulator casts every 4th row and column (212 x 120 rays per frame); the geometry is the image's.
name: d455
pattern: pinhole
horizontal_fov_deg: 87
elevation_deg: [-29, 29]
channels: 480
columns: 848
cast_stride: 4
range_m: [0.4, 6]
rate_hz: 30
noise:
  sigma_per_m2: 0.005
  dropout: 0.02
  grazing_limit_deg: 75
  mixed_pixels: 0.5
